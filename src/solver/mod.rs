//! Numerical building blocks of the step: neighbour search, sparse matrices, the pressure solver and its
//! preconditioners, deterministic parallel reductions. The passes that use them are in `crate::step`.

pub mod aggregation;
pub mod bicgstab;
pub mod block_ilu;
pub mod dense_lu;
pub mod multigrid;
pub mod neighbour_search;
pub mod parallel;
pub mod preconditioner;
pub mod sparse_matrix;
pub mod sparse_product;
