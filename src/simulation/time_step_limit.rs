//! The time-step limit: the largest stable Δt of the next step.

use super::Simulation;
use crate::step::context::numerical_viscosity;
use rayon::prelude::*;

impl Simulation {
    /// The Δt the next step would take: Δt ≤ C h / v, Δt ≤ ¼√(h/a), Δt ≤ h²/(8ν), the body moving at most
    /// 0.15 dx, and Δt ≤ `numerics.dt_max`. v is at least the gravity-wave speed √(g H) of the initial water.
    ///
    /// A body out of the fluid's reach (its surface farther than the kernel support plus dx from every
    /// fluid particle) moves ballistically and exactly (x += v Δt + ½ a Δt²), so neither its speed in the
    /// Courant limit nor the 0.15 dx limit applies: it may close half its gap to the fluid in a step. The
    /// reference drop falls 0.32 s through air at up to 3.13 m/s before it touches the water.
    pub fn stable_dt(&self) -> f64 {
        let st = &self.state;
        let nf = st.particles.fluid_count;
        let max_speed = self.pool.install(|| {
            st.particles.velocity[..nf]
                .par_iter()
                .map(|v| v.norm())
                .reduce(|| 0.0, f64::max)
        });
        let body_speed = st.body.as_ref().map_or(0.0, |b| {
            b.velocity.norm() + b.angular_velocity.abs() * b.radius
        });
        // The moving body's clearance beyond the fluid's reach (≤ 0 in contact); a body at rest has no
        // speed limit to relax.
        let clearance = st
            .body
            .as_ref()
            .filter(|_| body_speed > 0.0)
            .map_or(0.0, |b| {
                let nearest = self.pool.install(|| {
                    st.particles.position[..nf]
                        .par_iter()
                        .map(|x| (x - b.center).norm())
                        .reduce(|| f64::INFINITY, f64::min)
                });
                nearest - b.radius - self.kernels.search_radius() - self.dx
            });
        let body_in_reach = clearance <= 0.0;
        let wave_speed = (self.scene.fluid.gravity * self.initial_fluid_height).sqrt();
        let courant_body_speed = if body_in_reach { body_speed } else { 0.0 };
        let v = max_speed.max(courant_body_speed).max(wave_speed).max(1e-6);
        let n = &self.scene.numerics;
        let mut dt = n.cfl * self.h / v;
        if st.max_acceleration > 0.0 {
            dt = dt.min(0.25 * (self.h / st.max_acceleration).sqrt());
        }
        let viscosity = self.scene.fluid.viscosity + self.artificial_viscosity();
        if viscosity > 0.0 {
            dt = dt.min(0.125 * self.h * self.h / viscosity);
        }
        if body_speed > 0.0 {
            dt = dt.min(if body_in_reach {
                0.15 * self.dx / body_speed
            } else {
                // The gap closes at most at the body's speed plus the fastest fluid particle's.
                (0.5 * clearance).max(0.15 * self.dx) / (body_speed + max_speed)
            });
        }
        let stiffness = self.scene.free_surface.repulsion_stiffness;
        if stiffness > 0.0 {
            // The repulsion is an explicit spring of frequency √K: keep √K Δt ≤ 0.5.
            dt = dt.min(0.5 / stiffness.sqrt());
        }
        dt.min(n.dt_max)
    }

    /// The numerical viscosity between fluid particles, ν_a = α h √(g H₀) (`numerics.artificial_viscosity`).
    pub fn artificial_viscosity(&self) -> f64 {
        numerical_viscosity(&self.scene, self.h, self.initial_fluid_height)
    }
}
