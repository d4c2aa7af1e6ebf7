//! Preconditioners for the pressure system: Jacobi (diagonal) and incomplete LU with no fill, ILU(0)
//! (Saad 2003, Iterative Methods for Sparse Linear Systems, §10.3, algorithm 10.4), on the whole matrix
//! in one piece or in the separator ordering of `block_ilu` that runs in parallel.

use super::block_ilu::SeparatedIncompleteLu;
use super::sparse_matrix::SparseMatrix;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// Which preconditioner the pressure solve uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum PreconditionerChoice {
    /// z = D⁻¹ r: cheap, parallel, many iterations.
    Jacobi,
    /// z = (LU)⁻¹ r with L, U on the matrix's own pattern: 3–4× fewer iterations; the factorisation and
    /// the triangular sweeps of each strip are sequential, the strips run in parallel.
    #[default]
    Ilu0,
}

/// A built preconditioner for one matrix.
pub enum Preconditioner {
    Jacobi(Vec<f64>),
    Ilu0(SeparatedIncompleteLu),
}

impl Preconditioner {
    /// The preconditioner of the matrix in its own order (ILU(0) in one piece).
    pub fn new(choice: PreconditionerChoice, matrix: &SparseMatrix) -> Self {
        Self::with_strips(choice, matrix, &vec![0; matrix.rows()], 1)
    }

    /// ILU(0) with the rows renumbered by class, as `block_ilu::class_of` numbers them for `strips`
    /// strips (interiors, then separators). Jacobi ignores the classes.
    pub fn with_strips(
        choice: PreconditionerChoice,
        matrix: &SparseMatrix,
        class_of_row: &[u32],
        strips: usize,
    ) -> Self {
        match choice {
            PreconditionerChoice::Jacobi => Self::Jacobi(
                matrix
                    .diagonal
                    .par_iter()
                    .map(|&d| if d != 0.0 { 1.0 / d } else { 1.0 })
                    .collect(),
            ),
            PreconditionerChoice::Ilu0 => {
                Self::Ilu0(SeparatedIncompleteLu::factor(matrix, class_of_row, strips))
            }
        }
    }

    /// z = M⁻¹ r.
    pub fn apply(&self, r: &[f64], z: &mut [f64]) {
        match self {
            Self::Jacobi(inverse) => z
                .par_iter_mut()
                .zip(r)
                .zip(inverse)
                .for_each(|((zi, ri), di)| *zi = ri * di),
            Self::Ilu0(lu) => lu.solve(r, z),
        }
    }
}
