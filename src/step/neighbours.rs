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
    // The boundary particles' queries look among the fluid only: the same cells holding the fluid
    // particles alone give them the same candidates in the same order (by cell, then by index) without
    // visiting the wall layers, most of a wall particle's candidates.
    let fluid_grid = grid.first_particles(fluid_count);
    let n = positions.len();
    Neighbours {
        fluid: build_neighbour_lists(&grid, positions, 0..fluid_count, |_| true, kernels),
        boundary: build_neighbour_lists(&fluid_grid, positions, fluid_count..n, |_| true, kernels),
    }
}
