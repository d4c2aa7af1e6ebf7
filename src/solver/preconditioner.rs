//! Preconditioners for the pressure system: Jacobi (diagonal), incomplete LU with no fill, ILU(0)
//! (Saad 2003, Iterative Methods for Sparse Linear Systems, §10.3, algorithm 10.4), on the whole matrix
//! in one piece or in the separator ordering of `block_ilu` that runs in parallel, and a smoothed-
//! aggregation multigrid V-cycle (`multigrid`).

use super::block_ilu::SeparatedIncompleteLu;
use super::multigrid::{Multigrid, MultigridSettings};
use super::sparse_matrix::SparseMatrix;
use nalgebra::Vector2;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// Which preconditioner the pressure solve uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum PreconditionerChoice {
    /// z = D⁻¹ r: cheap, parallel, many iterations.
    Jacobi,
    /// z = (LU)⁻¹ r with L, U on the matrix's own pattern: 3–4× fewer iterations than Jacobi; the
    /// factorisation and the triangular sweeps of each strip are sequential, the strips run in parallel.
    /// Its iterations double when the spacing halves (24 / 37 / 59 at dx 10 / 5 / 2.5 mm).
    Ilu0,
    /// One V-cycle of smoothed-aggregation multigrid: iterations independent of the spacing (6 / 7 / 7),
    /// every part parallel (the default).
    #[default]
    Multigrid,
}

/// What the preconditioners other than Jacobi need to know of the unknowns.
pub struct PreconditionerLayout<'a> {
    /// ILU(0): the class of each row as `block_ilu::class_of` numbers them for `strips` strips.
    pub class_of_row: &'a [u32],
    pub strips: usize,
    /// Multigrid: the position of each unknown, and how to aggregate them.
    pub points: &'a [Vector2<f64>],
    pub multigrid: MultigridSettings,
}

/// A built preconditioner for one matrix.
pub enum Preconditioner {
    Jacobi(Vec<f64>),
    Ilu0(SeparatedIncompleteLu),
    Multigrid(Box<Multigrid>),
}

impl Preconditioner {
    /// The preconditioner of a matrix whose unknowns have no positions, ILU(0) in one piece.
    pub fn new(choice: PreconditionerChoice, matrix: &SparseMatrix) -> Self {
        Self::with_strips(choice, matrix, &vec![0; matrix.rows()], 1)
    }

    /// ILU(0) with the rows renumbered by class, as `block_ilu::class_of` numbers them for `strips`
    /// strips (interiors, then separators). Jacobi ignores the classes; the multigrid, with no positions
    /// given, aggregates consecutive rows (positions 1, 2, 3, … along a line), which suits a banded test
    /// matrix, not the pressure system.
    pub fn with_strips(
        choice: PreconditionerChoice,
        matrix: &SparseMatrix,
        class_of_row: &[u32],
        strips: usize,
    ) -> Self {
        let points: Vec<Vector2<f64>> = (0..matrix.rows())
            .map(|i| Vector2::new(i as f64, 0.0))
            .collect();
        let layout = PreconditionerLayout {
            class_of_row,
            strips,
            points: &points,
            multigrid: MultigridSettings {
                first_cell: 3.0,
                coarsening: 3.0,
                coarsest_size: 64,
                sweeps: 1,
            },
        };
        Self::build(choice, matrix, &layout)
    }

    /// The preconditioner of `matrix` with what the layout tells of its unknowns.
    pub fn build(
        choice: PreconditionerChoice,
        matrix: &SparseMatrix,
        layout: &PreconditionerLayout,
    ) -> Self {
        match choice {
            PreconditionerChoice::Jacobi => Self::Jacobi(
                matrix
                    .diagonal
                    .par_iter()
                    .map(|&d| if d != 0.0 { 1.0 / d } else { 1.0 })
                    .collect(),
            ),
            PreconditionerChoice::Ilu0 => Self::Ilu0(SeparatedIncompleteLu::factor(
                matrix,
                layout.class_of_row,
                layout.strips,
            )),
            PreconditionerChoice::Multigrid => Self::Multigrid(Box::new(Multigrid::build(
                matrix,
                layout.points,
                &layout.multigrid,
            ))),
        }
    }

    /// This preconditioner of `built_on` for `fine`, a matrix of mostly the same unknowns
    /// (`old_of_new`, see [`Multigrid::carried_over`]), where it can be carried over: the multigrid's
    /// hierarchy. Jacobi and ILU(0) are the matrix's own diagonal and factors: none (build them afresh).
    pub fn carried_over(
        &self,
        built_on: &SparseMatrix,
        old_of_new: &[u32],
        fine: &SparseMatrix,
    ) -> Option<Self> {
        match self {
            Self::Multigrid(mg) => Some(Self::Multigrid(Box::new(
                mg.carried_over(built_on, old_of_new, fine),
            ))),
            Self::Jacobi(_) | Self::Ilu0(_) => None,
        }
    }

    /// z = M⁻¹ r for the matrix `a` it was built on.
    pub fn apply(&self, a: &SparseMatrix, r: &[f64], z: &mut [f64]) {
        match self {
            Self::Jacobi(inverse) => z
                .par_iter_mut()
                .zip(r)
                .zip(inverse)
                .for_each(|((zi, ri), di)| *zi = ri * di),
            Self::Ilu0(lu) => lu.solve(r, z),
            Self::Multigrid(mg) => mg.apply(a, r, z),
        }
    }
}
