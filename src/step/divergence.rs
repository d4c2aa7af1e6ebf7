//! Pass 4: the divergence of the predicted velocity, the source of the pressure Poisson equation.

use crate::solver::neighbour_search::NeighbourLists;
use nalgebra::Vector2;
use rayon::prelude::*;

/// (∇·u*)ᵢ = Σⱼ Vⱼ (u*ⱼ − u*ᵢ)·∇ᵢWᵢⱼ (the difference form, zero for a uniform field), over all neighbours
/// (fluid, walls and body, whose u* the prediction gave).
pub fn velocity_divergence(
    neighbours: &NeighbourLists,
    predicted: &[Vector2<f64>],
    volume: f64,
    fluid_count: usize,
) -> Vec<f64> {
    (0..fluid_count)
        .into_par_iter()
        .map(|i| {
            let mut d = 0.0;
            for nb in neighbours.of(i) {
                d += volume * nb.dw() * (predicted[nb.j as usize] - predicted[i]).dot(&nb.r_ij());
            }
            d
        })
        .collect()
}
