//! The energy budget of a step: the work each pass does on the fluid (`probes.energy_budget`).
//!
//! The fluid's mechanical energy is E = Σᵢ m (½|uᵢ|² + g yᵢ), m = ρ₀ V, per metre of span. A step changes
//! it pass by pass, and the budget records each change:
//!
//! - the prediction changes only u: ΔE = Σ ½m(|u*|² − |u|²) = Σ m (u* − u)·ū with ū = (u + u*)/2, split
//!   exactly into gravity Σ m g·ū Δt, repulsion Σ m a_rep·ū Δt and viscosity (the rest);
//! - the pressure correction, Σ ½m(|uⁿ⁺¹|² − |u*|²);
//! - the move x += Δt uⁿ⁺¹, Σ m g Δy;
//! - shifting, Σ m g δy (it leaves u alone);
//! - the safety net, the change of E over it.
//!
//! Their sum is the step's ΔE exactly. Beside it, the work the body did on the fluid, −F·v̄ Δt with F the
//! fluid's force on the body and v̄ the body's mean velocity over the step (rotation is not counted). In a
//! flow without numerical sources ΔE ≤ body work: a pass whose sum exceeds what physics allows for it (a
//! positive pressure work beyond the body's, a positive shifting or safety term) is an energy source.

use crate::particles::Particles;
use crate::solver::parallel::ordered_sum;
use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

/// Accumulated work on the fluid by pass since t = 0, J/m.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct EnergyBudget {
    pub gravity: f64,
    pub viscosity: f64,
    pub repulsion: f64,
    pub pressure: f64,
    pub motion: f64,
    pub shifting: f64,
    pub safety: f64,
    /// The work the body did on the fluid (not a pass: the input the others should account for).
    pub body_work: f64,
}

impl EnergyBudget {
    /// The columns of the budget in timeseries.csv, and their values.
    pub fn columns(&self) -> [(&'static str, f64); 8] {
        [
            ("work_gravity", self.gravity),
            ("work_viscosity", self.viscosity),
            ("work_repulsion", self.repulsion),
            ("work_pressure", self.pressure),
            ("work_motion", self.motion),
            ("work_shifting", self.shifting),
            ("work_safety", self.safety),
            ("work_body", self.body_work),
        ]
    }
}

/// Σᵢ m ½|uᵢ|² over the fluid particles (summed in a fixed order).
pub fn kinetic_energy(velocity: &[Vector2<f64>], mass: f64) -> f64 {
    ordered_sum(velocity.len(), |i| 0.5 * mass * velocity[i].norm_squared())
}

/// Σᵢ m g yᵢ over the fluid particles.
pub fn potential_energy(positions: &[Vector2<f64>], mass: f64, gravity: f64) -> f64 {
    ordered_sum(positions.len(), |i| mass * gravity * positions[i].y)
}

/// The prediction's change split by cause: (gravity, repulsion, viscosity) with Σ = Σ ½m(|u*|² − |u|²).
pub fn prediction_work(
    old: &[Vector2<f64>],
    predicted: &[Vector2<f64>],
    repulsion: &[Vector2<f64>],
    gravity: Vector2<f64>,
    mass: f64,
    dt: f64,
) -> (f64, f64, f64) {
    let nf = old.len();
    let mean = |i: usize| (old[i] + predicted[i]) * 0.5;
    let total = ordered_sum(nf, |i| {
        0.5 * mass * (predicted[i].norm_squared() - old[i].norm_squared())
    });
    let by_gravity = ordered_sum(nf, |i| mass * gravity.dot(&mean(i)) * dt);
    let by_repulsion = if repulsion.is_empty() {
        0.0
    } else {
        ordered_sum(nf, |i| mass * repulsion[i].dot(&mean(i)) * dt)
    };
    (by_gravity, by_repulsion, total - by_gravity - by_repulsion)
}

/// Records the budget of one step as the passes run; does nothing when off.
pub struct BudgetProbe {
    on: bool,
    budget: EnergyBudget,
    /// m = ρ₀ V, kg/m.
    mass: f64,
    gravity: Vector2<f64>,
    dt: f64,
}

impl BudgetProbe {
    /// A probe that adds this step's work to `budget` (the totals so far) when `on`.
    pub fn new(on: bool, budget: EnergyBudget, mass: f64, gravity: Vector2<f64>, dt: f64) -> Self {
        Self {
            on,
            budget,
            mass,
            gravity,
            dt,
        }
    }

    /// The prediction uⁿ → u* of the fluid particles; `repulsion` gives the repulsion's accelerations.
    pub fn prediction(
        &mut self,
        old: &[Vector2<f64>],
        predicted: &[Vector2<f64>],
        repulsion: impl FnOnce() -> Vec<Vector2<f64>>,
    ) {
        if self.on {
            let (g, r, v) = prediction_work(
                old,
                &predicted[..old.len()],
                &repulsion(),
                self.gravity,
                self.mass,
                self.dt,
            );
            self.budget.gravity += g;
            self.budget.repulsion += r;
            self.budget.viscosity += v;
        }
    }

    /// The correction u* → uⁿ⁺¹ of the fluid particles.
    pub fn correction(&mut self, predicted: &[Vector2<f64>], corrected: &[Vector2<f64>]) {
        if self.on {
            let nf = corrected.len();
            self.budget.pressure +=
                kinetic_energy(corrected, self.mass) - kinetic_energy(&predicted[..nf], self.mass);
        }
    }

    /// The fluid's energy now (positions and velocities of the fluid particles), to difference a pass
    /// that changes positions; `None` when off.
    pub fn energy(&self, positions: &[Vector2<f64>], velocity: &[Vector2<f64>]) -> Option<f64> {
        self.on.then(|| {
            kinetic_energy(velocity, self.mass)
                + potential_energy(positions, self.mass, -self.gravity.y)
        })
    }

    /// The change of energy over the move, shifting or the safety net, from [`Self::energy`] before it.
    pub fn moved(&mut self, pass: MovingPass, before: Option<f64>, after: Option<f64>) {
        if let (Some(before), Some(after)) = (before, after) {
            let change = after - before;
            match pass {
                MovingPass::Motion => self.budget.motion += change,
                MovingPass::Shifting => self.budget.shifting += change,
                MovingPass::Safety => self.budget.safety += change,
            }
        }
    }

    /// Runs the pass `f`, which moves the particles, and records the change of the fluid's energy over it
    /// (the fluid particles are the first `fluid_count`).
    pub fn moving<R>(
        &mut self,
        pass: MovingPass,
        particles: &mut Particles,
        fluid_count: usize,
        f: impl FnOnce(&mut Particles) -> R,
    ) -> R {
        let nf = fluid_count;
        let before = self.energy(&particles.position[..nf], &particles.velocity[..nf]);
        let result = f(particles);
        let after = self.energy(&particles.position[..nf], &particles.velocity[..nf]);
        self.moved(pass, before, after);
        result
    }

    /// The body's work on the fluid over the step, −F·(vⁿ + vⁿ⁺¹)/2 Δt.
    pub fn body_work(&mut self, force: Vector2<f64>, before: Vector2<f64>, after: Vector2<f64>) {
        if self.on {
            self.budget.body_work -= force.dot(&((before + after) * 0.5)) * self.dt;
        }
    }

    /// The totals with this step added.
    pub fn budget(&self) -> EnergyBudget {
        self.budget
    }
}

/// The passes that move particles.
#[derive(Clone, Copy, Debug)]
pub enum MovingPass {
    Motion,
    Shifting,
    Safety,
}
