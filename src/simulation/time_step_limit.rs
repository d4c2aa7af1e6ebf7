//! The time-step limit: the largest stable Δt of the next step, and which limit set it.

use super::Simulation;
use crate::step::context::numerical_viscosity;
use rayon::prelude::*;
use serde::Serialize;
use std::collections::BTreeMap;

/// What set a step's Δt.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum StepLimit {
    /// Δt = C h / v with v the fastest fluid particle.
    CourantFlow,
    /// Δt = C h / v with v the body's speed (a body in the fluid's reach).
    CourantBody,
    /// Δt = C h / v with v the gravity-wave speed √(g H) of the initial water (the floor of v).
    CourantWaveSpeed,
    /// Δt = ¼ √(h / a), a the largest fluid acceleration of the last step.
    Acceleration,
    /// Δt = h² / (8 ν), ν the fluid's and the numerical viscosity.
    Viscosity,
    /// The body in the water moving at most 0.15 dx.
    BodyTravel,
    /// A body out of the fluid's reach closing at most half its gap to the water.
    BodyApproach,
    /// The free-surface repulsion's spring: √K Δt ≤ 0.5.
    Repulsion,
    /// `numerics.dt_max`.
    DtMax,
    /// A multiple of `numerics.sync_interval` (or the end of an `advance_to`) reached in a shorter step.
    SyncGrid,
    /// A step the caller made shorter than the stable one (`advance_by`: an output time, the end).
    Caller,
}

/// Steps taken under each limit (a measurement beside the state, never part of it).
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
#[serde(transparent)]
pub struct StepLimitCounts(BTreeMap<StepLimit, u64>);

impl StepLimitCounts {
    pub fn record(&mut self, limit: StepLimit) {
        *self.0.entry(limit).or_insert(0) += 1;
    }

    /// The steps taken under `limit`.
    pub fn count(&self, limit: StepLimit) -> u64 {
        self.0.get(&limit).copied().unwrap_or(0)
    }

    /// Each limit that set a step, with its count, in the order of [`StepLimit`].
    pub fn iter(&self) -> impl Iterator<Item = (StepLimit, u64)> + '_ {
        self.0.iter().map(|(&l, &c)| (l, c))
    }

    pub fn clear(&mut self) {
        self.0.clear();
    }
}

impl Simulation {
    /// The Δt the next step would take ([`Self::step_limit`]).
    pub fn stable_dt(&self) -> f64 {
        self.step_limit().0
    }

    /// The Δt the next step would take, and the limit that sets it: Δt ≤ C h / v, Δt ≤ ¼√(h/a), Δt ≤ h²/(8ν), the body moving at most
    /// 0.15 dx, and Δt ≤ `numerics.dt_max`. v is at least the gravity-wave speed √(g H) of the initial water.
    ///
    /// A body out of the fluid's reach (its surface farther than the kernel support plus dx from every
    /// fluid particle) moves ballistically and exactly (x += v Δt + ½ a Δt²), so neither its speed in the
    /// Courant limit nor the 0.15 dx limit applies: it may close half its gap to the fluid in a step. The
    /// reference drop falls 0.32 s through air at up to 3.13 m/s before it touches the water.
    pub fn step_limit(&self) -> (f64, StepLimit) {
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
        let courant = if v == max_speed {
            StepLimit::CourantFlow
        } else if v == courant_body_speed {
            StepLimit::CourantBody
        } else {
            StepLimit::CourantWaveSpeed
        };
        let mut limit = (n.cfl * self.h / v, courant);
        // The smallest bound and the first that reaches it (a tie keeps the earlier one).
        let mut bound = |dt: f64, which: StepLimit| {
            if dt < limit.0 {
                limit = (dt, which);
            }
        };
        if st.max_acceleration > 0.0 {
            bound(
                0.25 * (self.h / st.max_acceleration).sqrt(),
                StepLimit::Acceleration,
            );
        }
        let viscosity = self.scene.fluid.viscosity + self.artificial_viscosity();
        if viscosity > 0.0 {
            bound(0.125 * self.h * self.h / viscosity, StepLimit::Viscosity);
        }
        if body_speed > 0.0 {
            if body_in_reach {
                bound(0.15 * self.dx / body_speed, StepLimit::BodyTravel);
            } else {
                // The gap closes at most at the body's speed plus the fastest fluid particle's.
                let gap = (0.5 * clearance).max(0.15 * self.dx) / (body_speed + max_speed);
                bound(gap, StepLimit::BodyApproach);
            }
        }
        let stiffness = self.scene.free_surface.repulsion_stiffness;
        if stiffness > 0.0 {
            // The repulsion is an explicit spring of frequency √K: keep √K Δt ≤ 0.5.
            bound(0.5 / stiffness.sqrt(), StepLimit::Repulsion);
        }
        bound(n.dt_max, StepLimit::DtMax);
        limit
    }

    /// The numerical viscosity between fluid particles, ν_a = α h √(g H₀) (`numerics.artificial_viscosity`).
    pub fn artificial_viscosity(&self) -> f64 {
        numerical_viscosity(&self.scene, self.h, self.initial_fluid_height)
    }
}
