//! Where the water leaves the body, and the body's ring in air: which pressures of a step are given
//! rather than solved for.
//!
//! With `numerics.body_separation` (the default) a fluid particle next to the body whose solved
//! pressure is below the atmosphere's, and that air can reach (a chain of such particles from a
//! particle of given pressure), is given p = 0 and the system is solved again ([`separating_particles`]):
//! a grow-only active set for p ≥ 0 on the wetted surface that air can reach. With
//! `numerics.separation_memory` (opt-in) a step starts from last step's separated water where it still
//! touches the body ([`GivenPressure::at_start`]) and lets it return where its row's multiplier says it
//! would be pressed ([`reattaching_particles`]). With `numerics.dry_body_atmosphere` (the default) the
//! ring particles in air carry the atmosphere's pressure in the body's load ([`dry_body_particles`]).
//! Why: docs/notes/ (separation, the dry ring).

use super::assembly::{self, PoissonInputs};
use super::PreviousStep;
use crate::solver::neighbour_search::NeighbourLists;
use crate::step::free_surface::SurfaceDetection;
use nalgebra::Vector2;
use rayon::prelude::*;

/// Most solves of one step with `numerics.body_separation` (the first and its re-solves).
pub const MAX_SEPARATION_SOLVES: usize = 4;

/// A body particle is in air when no fluid particle lies within this many dx of the point of the
/// body's surface nearest to it. Next to a wetted wall the nearest fluid particle is dx/2 to about
/// 1 dx from a surface point (where the circle passes through a lattice site, the site is left out
/// and the next one is a whole dx away): at 1.0 dx the wetted ring particle at the water line of a
/// body held at the surface (its nearest fluid particle 10 mm off at dx = 10 mm) was taken as dry.
pub const DRY_DISTANCE: f64 = 1.5;

/// The fluid particles whose pressure is given, not solved for, and that pressure; the body
/// particles that are in air.
pub struct GivenPressure {
    /// Per fluid particle: the pressure is given (the free surface, or separated water).
    pub dirichlet: Vec<bool>,
    /// Per fluid particle: the given pressure (zero for separated water).
    pub pressure: Vec<f64>,
    /// Per body particle (empty: none dry).
    pub dry: Vec<bool>,
    /// Per fluid particle: given p = 0 because the water separated from the body (kept only with
    /// `numerics.separation_memory`; empty otherwise).
    pub separated: Vec<bool>,
}

impl GivenPressure {
    /// The given pressures a step starts from: the free surface's, the ring in air `dry`, and with
    /// `memory` last step's separated water where it still touches the body (a fluid particle with a
    /// body particle in its support).
    pub fn at_start(
        surface: &SurfaceDetection,
        fluid_lists: &NeighbourLists,
        previous: &PreviousStep,
        dry: Vec<bool>,
        memory: bool,
    ) -> Self {
        let nf = surface.free_surface.len();
        let mut given = GivenPressure {
            dirichlet: surface.free_surface.clone(),
            pressure: surface.pressure.clone(),
            dry,
            separated: vec![false; if memory { nf } else { 0 }],
        };
        if memory {
            let body_start = previous.body_start;
            let touches = |i: usize| {
                fluid_lists
                    .of(i)
                    .iter()
                    .any(|nb| nb.j as usize >= body_start)
            };
            for (i, _) in (previous.separated.iter().enumerate()).filter(|(_, &s)| s) {
                if i < nf && !given.dirichlet[i] && touches(i) {
                    given.dirichlet[i] = true;
                    given.pressure[i] = 0.0;
                    given.separated[i] = true;
                }
            }
        }
        given
    }

    /// Flips the particles `flips` found by [`separating_particles`] (and, with `memory`,
    /// [`reattaching_particles`]): separating water gets p = 0, returning water its surface pressure
    /// `surface_pressure` (and is solved for again unless it is on the free surface).
    pub fn apply(&mut self, flips: &[usize], surface_pressure: &[f64], memory: bool) {
        for &i in flips {
            // Without memory every flip is water separating (nothing returns).
            let returns = memory && self.separated[i];
            self.dirichlet[i] = !returns;
            self.pressure[i] = if returns { surface_pressure[i] } else { 0.0 };
            if memory {
                self.separated[i] = !returns;
            }
        }
    }
}

/// Fluid particles where the water leaves the body in this solve: not given (`dirichlet`, one flag
/// per fluid particle), a body particle (index ≥ `body_start`) in their support and a pressure below
/// the atmosphere's, reached from a given-pressure fluid particle (the free surface, or water already
/// separated) through such particles (a flood fill through the supports: the region of p = 0 grows
/// from the free surface along the body, where air can follow). In increasing order.
pub fn separating_particles(
    fluid_lists: &NeighbourLists,
    body_start: usize,
    dirichlet: &[bool],
    pressure: &[f64],
) -> Vec<usize> {
    let nf = dirichlet.len();
    let suction: Vec<bool> = (0..nf)
        .into_par_iter()
        .map(|i| {
            !dirichlet[i]
                && pressure[i] < 0.0
                && fluid_lists
                    .of(i)
                    .iter()
                    .any(|nb| nb.j as usize >= body_start)
        })
        .collect();
    let mut separating = vec![false; nf];
    let mut queue: Vec<usize> = (0..nf)
        .filter(|&i| {
            suction[i]
                && fluid_lists
                    .of(i)
                    .iter()
                    .any(|nb| (nb.j as usize) < nf && dirichlet[nb.j as usize])
        })
        .collect();
    for &i in &queue {
        separating[i] = true;
    }
    while let Some(i) = queue.pop() {
        for nb in fluid_lists.of(i) {
            let j = nb.j as usize;
            if j < nf && suction[j] && !separating[j] {
                separating[j] = true;
                queue.push(j);
            }
        }
    }
    (0..nf).filter(|&i| separating[i]).collect()
}

/// Separated particles (`separated`, one flag per fluid particle) whose water would be pressed, not
/// pulled, were they free ([`assembly::row_pressure`] > 0 with the solved `pressure` in the system
/// of `poisson`): with `numerics.separation_memory` the water returns to the body there. The active
/// set of p ≥ 0 is then a complementarity condition (given p = 0 only where the row's multiplier says
/// suction) rather than a set grown afresh each step. In increasing order.
pub fn reattaching_particles(
    poisson: &PoissonInputs,
    separated: &[bool],
    pressure: &[f64],
) -> Vec<usize> {
    (0..separated.len())
        .filter(|&i| separated[i] && assembly::row_pressure(poisson, i, pressure) > 0.0)
        .collect()
}

/// Where the body's ring is: the particles from `body_start` on (of `positions`, with their boundary
/// `layers`, 0 on the ring) of a circle of `centre` and `radius`.
pub struct BodyRing<'a> {
    pub positions: &'a [Vector2<f64>],
    pub layers: &'a [u8],
    pub fluid_count: usize,
    pub body_start: usize,
    pub centre: Vector2<f64>,
    pub radius: f64,
}

/// Ring particles in air (one flag per body particle, false off the ring): the surface point
/// x_c + R n̂ nearest each (n̂ from the centre) has no fluid particle within `distance`
/// (`boundary_lists`: each boundary particle's fluid neighbours, index w − fluid count). Their arcs of
/// the surface carry the atmosphere's pressure in the body's load (`BodySurface::force`), not the
/// Neumann extrapolation p_w = p_f + ρ₀ (g − a_w)·(x_w − x_f), which above the water line continues
/// the hydrostatic gradient into the air: −ρ₀ g d, about −170 Pa two rows above the surface at
/// dx = 10 mm, a suction on the dry part of a floating or entering body that also grows with the
/// body's own upward acceleration (a negative added mass). The fluid's own system keeps the
/// extrapolation: next to the water line it is what makes the pressure gradient of the fluid
/// particles beside the wall consistent (with p = 0 on those rows a body held at the water line
/// stirred still water: kinetic energy 1.7e-2 against 4.1e-4 J/m).
pub fn dry_body_particles(
    boundary_lists: &NeighbourLists,
    ring: &BodyRing,
    distance: f64,
) -> Vec<bool> {
    (ring.body_start..ring.positions.len())
        .into_par_iter()
        .map(|w| {
            // Only the ring carries the load (`BodySurface`).
            if ring.layers[w] != 0 {
                return false;
            }
            let offset = ring.positions[w] - ring.centre;
            let r = offset.norm();
            if r == 0.0 {
                return false;
            }
            // s − x_w, the way out to the surface; x_f = x_w − r_wf.
            let to_surface = offset * ((ring.radius - r) / r);
            !boundary_lists
                .of(w - ring.fluid_count)
                .iter()
                .any(|nb| (to_surface + nb.r_ij()).norm() <= distance)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kernel::{KernelChoice, KernelPair};
    use crate::step::neighbours::{find_neighbours, Neighbours};

    const DX: f64 = 0.01;
    const RADIUS: f64 = 0.055;
    const RHO_G: f64 = 1000.0 * 9.81;

    /// Water `columns` × `rows` on a square lattice of spacing DX from the origin, without the sites
    /// within RADIUS of `centre`, then one ring of body particles DX/2 inside that circle: the
    /// positions, the fluid count, the ring's layers (all 0) and the neighbour lists.
    struct WaterWithBody {
        positions: Vec<Vector2<f64>>,
        fluid_count: usize,
        layers: Vec<u8>,
        neighbours: Neighbours,
        depth: f64,
        centre: Vector2<f64>,
    }

    fn water_with_body(columns: usize, rows: usize, centre: Vector2<f64>) -> WaterWithBody {
        let mut positions = Vec::new();
        for r in 0..rows {
            for c in 0..columns {
                let p = Vector2::new((c as f64 + 0.5) * DX, (r as f64 + 0.5) * DX);
                if (p - centre).norm() > RADIUS {
                    positions.push(p);
                }
            }
        }
        let fluid_count = positions.len();
        let ring = RADIUS - 0.5 * DX;
        let count = (2.0 * std::f64::consts::PI * ring / DX).round() as usize;
        for k in 0..count {
            let angle = 2.0 * std::f64::consts::PI * k as f64 / count as f64;
            positions.push(centre + ring * Vector2::new(angle.cos(), angle.sin()));
        }
        let kernels = KernelPair::new(KernelChoice::QuarticSpline, 1.3 * DX);
        let neighbours = find_neighbours(&kernels, &positions, fluid_count);
        let layers = vec![0; positions.len()];
        let depth = rows as f64 * DX;
        WaterWithBody {
            positions,
            fluid_count,
            layers,
            neighbours,
            depth,
            centre,
        }
    }

    impl WaterWithBody {
        /// The top row is the free surface (given pressure).
        fn surface(&self) -> Vec<bool> {
            let top = self.depth - DX;
            self.positions[..self.fluid_count]
                .iter()
                .map(|p| p.y > top)
                .collect()
        }

        /// Hydrostatic ρg(d − y), with `suction` Pa instead where a fluid particle lies within 2 dx
        /// of the body's surface below its centre (the water a body pulled upwards drags on).
        fn pressure(&self, suction: Option<f64>) -> Vec<f64> {
            self.positions[..self.fluid_count]
                .iter()
                .map(|p| {
                    let gap = (p - self.centre).norm() - RADIUS;
                    match suction {
                        Some(s) if gap < 2.0 * DX && p.y < self.centre.y => s,
                        _ => RHO_G * (self.depth - p.y),
                    }
                })
                .collect()
        }

        /// Fluid particles with a body particle in their support.
        fn touching_body(&self) -> Vec<usize> {
            let lists = &self.neighbours.fluid;
            (0..self.fluid_count)
                .filter(|&i| {
                    lists
                        .of(i)
                        .iter()
                        .any(|nb| nb.j as usize >= self.fluid_count)
                })
                .collect()
        }

        fn separating(&self, pressure: &[f64]) -> Vec<usize> {
            let lists = &self.neighbours.fluid;
            separating_particles(lists, self.fluid_count, &self.surface(), pressure)
        }
    }

    #[test]
    fn water_at_rest_around_a_body_never_separates() {
        // Half submerged (the body's centre on the surface) and deep under water.
        for (rows, centre_y) in [(12, 0.12), (30, 0.15)] {
            let case = water_with_body(40, rows, Vector2::new(0.2, centre_y));
            assert!(!case.touching_body().is_empty());
            let separating = case.separating(&case.pressure(None));
            assert!(separating.is_empty(), "{separating:?} separate at rest");
        }
    }

    #[test]
    fn water_pulled_away_from_a_body_that_air_can_reach_separates() {
        let case = water_with_body(40, 12, Vector2::new(0.2, 0.12));
        let pressure = case.pressure(Some(-500.0));
        let separating = case.separating(&pressure);
        // Every particle pulled on next to the body is reached from the water line along the body.
        let pulled: Vec<usize> = (case.touching_body().into_iter())
            .filter(|&i| pressure[i] < 0.0 && !case.surface()[i])
            .collect();
        assert!(pulled.len() > 10, "{} particles pulled", pulled.len());
        for i in &pulled {
            assert!(
                separating.contains(i),
                "particle {i} pulled but not separated"
            );
        }
        // Nothing that is pressed separates.
        assert!(separating.iter().all(|&i| pressure[i] < 0.0));
    }

    #[test]
    fn water_pulled_away_from_a_body_deep_under_water_stays_on_it() {
        // The pulled water is cut off from the surface by pressed water: air cannot follow it there.
        let case = water_with_body(40, 30, Vector2::new(0.2, 0.15));
        let pressure = case.pressure(Some(-500.0));
        assert!(pressure.iter().any(|&p| p < 0.0));
        assert!(case.separating(&pressure).is_empty());
    }

    #[test]
    fn separated_water_returns_only_with_memory() {
        let case = water_with_body(40, 12, Vector2::new(0.2, 0.12));
        let surface_pressure = vec![7.0; case.fluid_count];
        let flagged = |memory: bool| GivenPressure {
            dirichlet: case.surface(),
            pressure: vec![0.0; case.fluid_count],
            dry: Vec::new(),
            separated: if memory {
                vec![false; case.fluid_count]
            } else {
                Vec::new()
            },
        };
        let i = case.touching_body()[0];
        let mut given = flagged(true);
        given.apply(&[i], &surface_pressure, true);
        assert!(given.dirichlet[i] && given.separated[i] && given.pressure[i] == 0.0);
        given.apply(&[i], &surface_pressure, true);
        assert!(!given.dirichlet[i] && !given.separated[i] && given.pressure[i] == 7.0);
        let mut given = flagged(false);
        given.apply(&[i], &surface_pressure, false);
        given.apply(&[i], &surface_pressure, false);
        assert!(given.dirichlet[i] && given.pressure[i] == 0.0);
    }

    #[test]
    fn the_ring_above_the_water_line_is_dry_and_below_it_wet() {
        let case = water_with_body(40, 12, Vector2::new(0.2, 0.12));
        let ring = BodyRing {
            positions: &case.positions,
            layers: &case.layers,
            fluid_count: case.fluid_count,
            body_start: case.fluid_count,
            centre: case.centre,
            radius: RADIUS,
        };
        let dry = dry_body_particles(&case.neighbours.boundary, &ring, DRY_DISTANCE * DX);
        for (k, &is_dry) in dry.iter().enumerate() {
            let height = case.positions[case.fluid_count + k].y - case.centre.y;
            if height > 2.0 * DX {
                assert!(
                    is_dry,
                    "ring particle {k} at {height:.3} m above the surface is wet"
                );
            } else if height < -0.5 * DX {
                assert!(
                    !is_dry,
                    "ring particle {k} at {height:.3} m under water is dry"
                );
            }
        }
    }
}
