//! What a run reports at an output time: wall loads, run-up, energy, the body's motion and load.

use crate::particles::{ParticleKind, WallSide};
use crate::simulation::Simulation;
use crate::solver::parallel::ordered_sum;
use crate::step::energy_budget::EnergyBudget;
use serde::Serialize;

/// The body's motion and the fluid's load on it, per metre of span (fluid on body, gravity excluded).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct BodyObservables {
    pub x: f64,
    pub y: f64,
    pub vx: f64,
    pub vy: f64,
    pub ax: f64,
    pub ay: f64,
    pub angle: f64,
    pub angular_velocity: f64,
    /// Still-water level minus the cylinder's lowest point, m.
    pub penetration: f64,
    pub force_x: f64,
    pub force_y: f64,
    pub force_pressure_x: f64,
    pub force_pressure_y: f64,
    pub force_viscous_x: f64,
    pub force_viscous_y: f64,
    pub torque: f64,
    /// Heave added mass M_yy of the last step (free motion only; 0 otherwise), kg/m.
    pub added_mass: f64,
    /// The whole added-mass matrix M of the last step, row-major (`added_mass` is `[1][1]`): the fluid's
    /// force responds to the body's acceleration as ∂F_i/∂a_j = −M_ij, kg/m.
    pub added_mass_matrix: [[f64; 2]; 2],
    /// The body's mechanical energy ½ m |v|² + ½ I ω² + m g y_c, J/m.
    pub energy: f64,
}

/// Measurements at one instant.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct Observables {
    pub t: f64,
    /// Pressure force on the left wall, N/m (positive pushes the wall outward): Σ max(p, 0) dx over the
    /// wall's boundary particles (rectangle rule; negative gauge pressure is not counted).
    pub wall_left_force: f64,
    pub wall_right_force: f64,
    /// Water level at the left wall, m: the top of the water sheet connected to the floor within 2 dx of
    /// the wall (see [`connected_extent`]).
    pub runup_left: f64,
    pub runup_right: f64,
    /// ½ Σ m |u|² of the fluid, J/m.
    pub kinetic_energy: f64,
    /// Σ m g y of the fluid (y from the floor), J/m: with `kinetic_energy`, the fluid's mechanical energy,
    /// which the scheme must not raise (a body's work and the numerics' dissipation aside).
    pub potential_energy: f64,
    pub max_speed: f64,
    /// Vertical force of the fluid on the floor, N/m (only with `probes.floor_force`).
    pub floor_force: Option<f64>,
    /// Largest x of the fluid touching the floor, m (only with `probes.surge_front`).
    pub surge_front: Option<f64>,
    pub body: Option<BodyObservables>,
    pub dt: f64,
    pub ppe_iterations: u64,
    /// Work on the fluid by pass since t = 0 (`probes.energy_budget`).
    pub energy_budget: Option<EnergyBudget>,
    /// The body's load with its pressure part as the pairwise sum, [x, y] N/m (`probes.pairwise_force`).
    pub force_pairwise: Option<[f64; 2]>,
}

impl Simulation {
    /// The measurements of the current state (computed in the simulation's own thread pool).
    pub fn observables(&self) -> Observables {
        self.in_pool(|| self.observables_in_pool())
    }

    fn observables_in_pool(&self) -> Observables {
        let scene = self.scene();
        let p = self.particles();
        let st = self.state();
        let nf = p.fluid_count;
        let dx = scene.numerics.dx;
        let rho0 = scene.fluid.density;
        let mass = rho0 * dx * dx;
        let width = scene.basin.width;
        let wall_force = |side: WallSide| {
            ordered_sum(p.len() - nf, |k| {
                let w = nf + k;
                if p.kind[w] == ParticleKind::Wall && p.wall_side[w] == side && p.layer[w] == 0 {
                    // Above the water the Neumann extrapolation continues the hydrostatic line to negative
                    // values; the wall is dry there, so only compression loads it.
                    p.pressure[w].max(0.0) * dx
                } else {
                    0.0
                }
            })
        };
        let band = 2.0 * dx;
        let mut left_band = Vec::new();
        let mut right_band = Vec::new();
        let mut max_speed: f64 = 0.0;
        for i in 0..nf {
            let x = p.position[i];
            if x.x < band {
                left_band.push(x.y);
            }
            if x.x > width - band {
                right_band.push(x.y);
            }
            max_speed = max_speed.max(p.velocity[i].norm());
        }
        let runup_left = connected_extent(&mut left_band, dx);
        let runup_right = connected_extent(&mut right_band, dx);
        let kinetic_energy = ordered_sum(nf, |i| 0.5 * mass * p.velocity[i].norm_squared());
        let potential_energy = ordered_sum(nf, |i| mass * scene.fluid.gravity * p.position[i].y);
        let floor_force = scene.probes.floor_force.then(|| {
            // Pressure carried from the first row (dx/2 below the floor line) up to the floor by ρ₀g.
            ordered_sum(p.len() - nf, |k| {
                let w = nf + k;
                let x = p.position[w].x;
                if p.kind[w] == ParticleKind::Wall
                    && p.wall_side[w] == WallSide::Floor
                    && p.layer[w] == 0
                    && x > 0.0
                    && x < width
                    && p.pressure[w] != 0.0
                {
                    (p.pressure[w] - rho0 * scene.fluid.gravity * 0.5 * dx) * dx
                } else {
                    0.0
                }
            })
        });
        // The farthest particle on the floor. (The connected extent used for the run-up was tried here and
        // moved the front by < 1 % while the toe is whole, then lost it when the thin film tears.)
        let surge_front = scene.probes.surge_front.then(|| {
            (0..nf)
                .filter(|&i| p.position[i].y < 2.0 * dx)
                .map(|i| p.position[i].x + 0.5 * dx)
                .fold(0.0, f64::max)
        });
        let body = self.body().map(|b| {
            let load = st.body_load;
            let total = load.total();
            BodyObservables {
                x: b.center.x,
                y: b.center.y,
                vx: b.velocity.x,
                vy: b.velocity.y,
                ax: b.acceleration.x,
                ay: b.acceleration.y,
                angle: b.angle,
                angular_velocity: b.angular_velocity,
                penetration: scene.basin.water_depth - b.bottom(),
                force_x: total.x,
                force_y: total.y,
                force_pressure_x: load.pressure.x,
                force_pressure_y: load.pressure.y,
                force_viscous_x: load.viscous.x,
                force_viscous_y: load.viscous.y,
                torque: load.torque,
                added_mass: b.added_mass[1][1],
                added_mass_matrix: b.added_mass,
                energy: 0.5 * b.mass * b.velocity.norm_squared()
                    + 0.5 * b.inertia * b.angular_velocity * b.angular_velocity
                    + b.mass * scene.fluid.gravity * b.center.y,
            }
        });
        Observables {
            t: st.time,
            wall_left_force: wall_force(WallSide::Left),
            wall_right_force: wall_force(WallSide::Right),
            runup_left,
            runup_right,
            kinetic_energy,
            potential_energy,
            max_speed,
            floor_force,
            surge_front,
            body,
            energy_budget: scene.probes.energy_budget.then_some(st.energy_budget),
            force_pairwise: (scene.probes.pairwise_force && self.body().is_some()).then(|| {
                let f = st.body_load.pressure_pairwise + st.body_load.viscous;
                [f.x, f.y]
            }),
            dt: st.last_dt,
            ppe_iterations: st.last_ppe_iterations,
        }
    }
}

/// The largest gap between successive particles, in dx, that [`connected_extent`] still climbs: with
/// 2 dx the level dropped to 0.05–0.2 m for single outputs of disordered late sloshing, where the thin
/// band along the wall has holes.
pub const CONNECTED_GAP: f64 = 4.0;

/// How far the water reaches from a wall along a band of particles, as a gauge would read it: the
/// coordinates `ys` of the band's particles (heights along a side wall for the run-up), sorted, climbed
/// from the wall (the first within 2 dx of it) while successive values are at most `CONNECTED_GAP` dx
/// apart; the end of that climb + dx/2. Spray detached from the sheet does not count: the farthest
/// particle would make the maxima a matter of single drops. 0 where the band is dry at the wall.
pub fn connected_extent(ys: &mut [f64], dx: f64) -> f64 {
    ys.sort_by(f64::total_cmp);
    let Some(&lowest) = ys.first() else {
        return 0.0;
    };
    if lowest > 2.0 * dx {
        return 0.0;
    }
    let mut top = lowest;
    for &y in ys.iter().skip(1) {
        if y - top > CONNECTED_GAP * dx {
            break;
        }
        top = y;
    }
    top + 0.5 * dx
}

#[cfg(test)]
mod tests {
    use super::connected_extent;

    #[test]
    fn the_level_stops_at_the_first_gap_and_ignores_spray() {
        let dx = 0.01;
        let mut sheet: Vec<f64> = (0..30).map(|k| (k as f64 + 0.5) * dx).collect();
        sheet.push(0.5); // a drop high up the wall, 20 dx above the sheet
        assert!((connected_extent(&mut sheet, dx) - 0.30).abs() < 1e-12);
        let mut dry = vec![0.2, 0.21];
        assert_eq!(connected_extent(&mut dry, dx), 0.0);
        assert_eq!(connected_extent(&mut [], dx), 0.0);
    }
}
