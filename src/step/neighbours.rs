//! Pass 1: the neighbour lists of the step, from a cell-linked list over the start-of-step positions.

use crate::kernel::KernelPair;
use crate::solver::neighbour_search::{build_neighbour_lists, CellGrid, NeighbourLists};
use nalgebra::Vector2;

/// The two neighbour lists a step uses.
pub struct Neighbours {
    /// Of each fluid particle among all particles (fluid, walls, body): every sum over a fluid
    /// particle's support.
    pub fluid: NeighbourLists,
    /// Of each boundary particle (index w − fluid count) among the fluid particles: the Neumann rows.
    pub boundary: NeighbourLists,
}

/// Finds all pairs within the kernels' search radius, in a fixed order (by cell, then index), so that
/// every sum over them is the same for any thread count.
pub fn find_neighbours(
    kernels: &KernelPair,
    positions: &[Vector2<f64>],
    fluid_count: usize,
) -> Neighbours {
    let grid = CellGrid::build(positions, kernels.search_radius());
    let n = positions.len();
    Neighbours {
        fluid: build_neighbour_lists(&grid, positions, 0..fluid_count, |_| true, kernels),
        boundary: build_neighbour_lists(
            &grid,
            positions,
            fluid_count..n,
            |j| j < fluid_count,
            kernels,
        ),
    }
}
