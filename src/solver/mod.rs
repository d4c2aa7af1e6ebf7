//! The incompressible SPH projection step and its parts.

pub mod bicgstab;
pub mod block_ilu;
pub mod neighbour_search;
pub mod parallel;
pub mod preconditioner;
pub mod sparse_matrix;
