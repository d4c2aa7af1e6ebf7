//! Pass 6: the correction uⁿ⁺¹ = u* − Δt ∇p/ρ₀ and the move xⁿ⁺¹ = xⁿ + Δt uⁿ⁺¹, with the pressure
//! gradient of the monotone-derivative kernel W̃.

use super::StepContext;
use crate::scene::PressureGradient;
use crate::solver::neighbour_search::NeighbourLists;
use nalgebra::{Matrix2, Vector2};
use rayon::prelude::*;

/// ∇p at each fluid particle.
///
/// `Corrected`: ∇pᵢ = Bᵢ⁻¹ Σⱼ Vⱼ (pⱼ − pᵢ) ∇W̃ᵢⱼ with Bᵢ = Σⱼ Vⱼ ∇W̃ᵢⱼ ⊗ (xⱼ − xᵢ) (Randles & Libersky 1996;
/// Bonet & Lok 1999), exact for a linear field even where the support is cut by the free surface. Where
/// Bᵢ is near-singular (a particle with few neighbours), B = I is used.
///
/// `Symmetric`: ∇pᵢ = ρ₀ Σⱼ mⱼ (pᵢ/ρ₀² + pⱼ/ρ₀²) ∇W̃ᵢⱼ = Σⱼ Vⱼ (pᵢ + pⱼ) ∇W̃ᵢⱼ (conserves momentum).
pub fn pressure_gradient(
    form: PressureGradient,
    neighbours: &NeighbourLists,
    pressure: &[f64],
    volume: f64,
    fluid_count: usize,
) -> Vec<Vector2<f64>> {
    (0..fluid_count)
        .into_par_iter()
        .map(|i| {
            let p_i = pressure[i];
            let list = neighbours.of(i);
            match form {
                PressureGradient::Symmetric => {
                    let mut g = Vector2::zeros();
                    for nb in list {
                        g += nb.r_ij()
                            * (volume * (p_i + pressure[nb.j as usize]) * nb.dw_gradient());
                    }
                    g
                }
                PressureGradient::Corrected => {
                    let mut g = Vector2::zeros();
                    let mut b = Matrix2::zeros();
                    for nb in list {
                        let grad = nb.r_ij() * nb.dw_gradient();
                        g += grad * (volume * (pressure[nb.j as usize] - p_i));
                        b -= grad * nb.r_ij().transpose() * volume;
                    }
                    if b.determinant() > 0.1 {
                        b.try_inverse().map(|inv| inv * g).unwrap_or(g)
                    } else {
                        g
                    }
                }
            }
        })
        .collect()
}

/// The corrected velocities of the fluid particles.
pub struct Correction {
    /// ∇pᵢ of each fluid particle (kept for the next step's surface pressure and Laplacian correction).
    pub gradient: Vec<Vector2<f64>>,
    /// uⁿ⁺¹ᵢ = u*ᵢ − Δt ∇pᵢ / ρ₀.
    pub velocity: Vec<Vector2<f64>>,
    /// maxᵢ |uⁿ⁺¹ᵢ − uⁿᵢ| / Δt, for the next step's time-step limit.
    pub max_acceleration: f64,
}

/// ∇p ([`pressure_gradient`] in the scene's form) and uⁿ⁺¹ᵢ = u*ᵢ − Δt ∇pᵢ / ρ₀ for the fluid particles
/// (the projection of Chorin 1968 as in Cummins & Rudman 1999), and the largest acceleration over the
/// step. `old_velocity` holds the fluid particles' uⁿ.
pub fn correct_velocities(
    ctx: &StepContext,
    neighbours: &NeighbourLists,
    pressure: &[f64],
    predicted: &[Vector2<f64>],
    old_velocity: &[Vector2<f64>],
) -> Correction {
    let nf = old_velocity.len();
    let (dt, rest_density) = (ctx.dt, ctx.rest_density);
    let form = ctx.numerics.pressure_gradient;
    let gradient = pressure_gradient(form, neighbours, pressure, ctx.volume, nf);
    let velocity: Vec<Vector2<f64>> = (0..nf)
        .into_par_iter()
        .map(|i| predicted[i] - gradient[i] * (dt / rest_density))
        .collect();
    let max_acceleration = (0..nf)
        .into_par_iter()
        .map(|i| (velocity[i] - old_velocity[i]).norm() / dt)
        .reduce(|| 0.0, f64::max);
    Correction {
        gradient,
        velocity,
        max_acceleration,
    }
}

/// xⁿ⁺¹ᵢ = xⁿᵢ + Δt uⁿ⁺¹ᵢ (the fluid particles are the first `velocity.len()`).
pub fn move_particles(positions: &mut [Vector2<f64>], velocity: &[Vector2<f64>], dt: f64) {
    for (x, v) in positions.iter_mut().zip(velocity) {
        *x += v * dt;
    }
}
