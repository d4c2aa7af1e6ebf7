//! The layout at t = 0: the basin's particles, the body's rings, the state a run starts from.

use super::{Simulation, SimulationState};
use crate::boundary::{body_ring_offsets, body_sites, in_water, layer_count, layout_basin};
use crate::error::{SceneError, SimulationError};
use crate::kernel::KernelPair;
use crate::particles::{ParticleKind, WallSide};
use crate::rigid_body::RigidBody;
use crate::scene::{BodyMotion, DensityNearBody, Scene};
use crate::step::energy_budget::EnergyBudget;
use crate::step::PassTimings;
use crate::worker_pool::WorkerPool;
use crate::BodyLoad;
use nalgebra::Vector2;

impl Simulation {
    /// Lays out the scene's particles and body.
    pub fn new(mut scene: Scene) -> Result<Self, SimulationError> {
        scene.validate()?;
        scene.numerics.dx = lattice_spacing(scene.numerics.dx, scene.basin.width);
        let threads = scene.numerics.threads;
        let pool = WorkerPool::new(threads).map_err(|e| SceneError::new("numerics.threads", e))?;
        let dx = scene.numerics.dx;
        let h = scene.numerics.h_over_dx * dx;
        let kernels = KernelPair::new(scene.numerics.kernel, h);
        let layers = layer_count(kernels.search_radius(), dx);
        let body = scene.body.as_ref().map(RigidBody::new);
        let taken = body.as_ref().map_or_else(Default::default, |b| {
            body_sites(b.center, b.radius, dx, &|p| in_water(&scene.basin, p))
        });
        let excluded = |p: Vector2<f64>| {
            let site = ((p.x / dx).floor() as i64, (p.y / dx).floor() as i64);
            taken.contains(&site)
        };
        let mut particles = layout_basin(&scene, layers, &excluded);
        let mut body = body;
        if let Some(b) = body.as_mut() {
            for (offset, layer) in body_ring_offsets(b.radius, dx, layers) {
                let normal = if offset.norm() > 0.0 {
                    offset / offset.norm()
                } else {
                    Vector2::new(0.0, 1.0)
                };
                particles.push(
                    ParticleKind::Body,
                    b.center + offset,
                    layer,
                    normal,
                    WallSide::None,
                );
                b.offsets.push(offset);
            }
            let start = particles.body_start;
            for k in 0..b.offsets.len() {
                particles.velocity[start + k] = b.point_velocity(b.rotated_offset(k));
            }
        }
        if particles.fluid_count == 0 {
            return Err(
                SceneError::new("basin.water_depth", "the scene has no fluid particles").into(),
            );
        }
        let initial_fluid_height = particles.position[..particles.fluid_count]
            .iter()
            .map(|p| p.y)
            .fold(0.0, f64::max)
            + 0.5 * dx;
        let free_body = body.as_ref().is_some_and(|b| b.motion == BodyMotion::Free);
        let lattice_sum = kernels.smoothing.lattice_sum(dx);
        let half_lattice_factors = match scene.numerics.density_near_body {
            DensityNearBody::DiscIntegral => kernels.smoothing.half_lattice_factors(dx),
            DensityNearBody::Rest => Vec::new(),
        };
        let n = particles.len();
        let state = SimulationState {
            time: 0.0,
            steps: 0,
            free_surface: vec![false; particles.fluid_count],
            // Hydrostatic to start with: ∇p = ρ₀ g, pointing down (this said −ρ₀ g up to 118c9e7, which
            // gave the first step no surface pressure and the wrong sign of the Laplacian's correction).
            pressure_gradient: vec![
                Vector2::new(0.0, -scene.fluid.density * scene.fluid.gravity);
                particles.fluid_count
            ],
            particles,
            body,
            response_x: if free_body { vec![0.0; n] } else { Vec::new() },
            response_y: if free_body { vec![0.0; n] } else { Vec::new() },
            max_acceleration: 0.0,
            body_load: BodyLoad::default(),
            last_dt: 0.0,
            last_ppe_iterations: 0,
            ppe_iterations_total: 0,
            particles_reflected: 0,
            energy_budget: EnergyBudget::default(),
            separated: Vec::new(),
        };
        Ok(Self {
            scene,
            kernels,
            h,
            dx,
            initial_fluid_height,
            lattice_sum,
            half_lattice_factors,
            state,
            pool,
            added_mass_estimation: false,
            estimate_added_mass_now: false,
            timings: PassTimings::default(),
            step_limits: Default::default(),
        })
    }
}

/// The spacing the lattice uses: `dx` itself when the basin width is a whole number of spacings (to
/// rounding), else width / round(width / dx), the nearest spacing that is. With a spacing that does not
/// divide the width, the last fluid column sat 0.71 dx from the right wall's first boundary column at
/// dx = 3.5 mm in the 1 m basin: the crowded column squirted off the wall, and the still tank moved at
/// 0.1 m/s within 0.15 s (pressure error 6.6e-3 against 1e-5 at 5 mm).
fn lattice_spacing(dx: f64, width: f64) -> f64 {
    let columns = (width / dx).round().max(1.0);
    let fitted = width / columns;
    if ((fitted - dx) / dx).abs() < 1e-9 {
        dx
    } else {
        fitted
    }
}
#[cfg(test)]
mod tests {
    use super::lattice_spacing;

    #[test]
    fn a_spacing_that_divides_the_width_is_kept_bit_for_bit() {
        for dx in [0.01, 0.005, 0.0025, 0.02] {
            assert_eq!(lattice_spacing(dx, 1.0).to_bits(), dx.to_bits());
        }
        assert_eq!(lattice_spacing(0.005, 0.6).to_bits(), 0.005f64.to_bits());
    }

    #[test]
    fn a_spacing_that_does_not_divide_the_width_is_fitted_to_it() {
        for (dx, columns) in [(0.0035, 286.0), (0.0075, 133.0), (0.018, 56.0)] {
            let fitted = lattice_spacing(dx, 1.0);
            assert_eq!(fitted, 1.0 / columns);
            assert!((fitted * columns - 1.0).abs() < 1e-12);
        }
    }
}
