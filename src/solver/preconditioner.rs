//! Preconditioners for the pressure system: Jacobi (diagonal) and incomplete LU with no fill, ILU(0)
//! (Saad 2003, Iterative Methods for Sparse Linear Systems, §10.3, algorithm 10.4).

use super::sparse_matrix::SparseMatrix;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// Which preconditioner the pressure solve uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum PreconditionerChoice {
    /// z = D⁻¹ r: cheap, parallel, many iterations.
    Jacobi,
    /// z = (LU)⁻¹ r with L, U on the matrix's own pattern: 3–4× fewer iterations; factorisation and the
    /// triangular solves are sequential (and so deterministic).
    #[default]
    Ilu0,
}

/// A built preconditioner for one matrix.
pub enum Preconditioner {
    Jacobi(Vec<f64>),
    Ilu0(IncompleteLu),
}

impl Preconditioner {
    pub fn new(choice: PreconditionerChoice, matrix: &SparseMatrix) -> Self {
        match choice {
            PreconditionerChoice::Jacobi => Self::Jacobi(
                matrix
                    .diagonal
                    .par_iter()
                    .map(|&d| if d != 0.0 { 1.0 / d } else { 1.0 })
                    .collect(),
            ),
            PreconditionerChoice::Ilu0 => Self::Ilu0(IncompleteLu::factor(matrix)),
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

/// L (unit lower) and U factors of ILU(0), stored apart for the two triangular sweeps: the strictly lower
/// part of L, the strictly upper part of U and the inverse of U's diagonal, so that each sweep streams
/// through its own contiguous entries and multiplies instead of dividing (measured: the two sweeps 0.38–0.44
/// ms against 0.51–0.53 ms on one pattern of 441 k entries at dx = 5 mm; f32 entries were no faster).
pub struct IncompleteLu {
    lower_start: Vec<u32>,
    lower_column: Vec<u32>,
    lower_value: Vec<f64>,
    upper_start: Vec<u32>,
    upper_column: Vec<u32>,
    upper_value: Vec<f64>,
    inverse_diagonal: Vec<f64>,
}

impl IncompleteLu {
    /// Factors A ≈ LU on A's pattern. A zero pivot (a row without coupling) is replaced by 1.
    pub fn factor(a: &SparseMatrix) -> Self {
        let n = a.rows();
        // Sort each row by column (the assembly stores the diagonal first, then neighbours).
        let mut column = a.column.clone();
        let mut value = a.value.clone();
        let mut order: Vec<(u32, f64)> = Vec::new();
        for row in 0..n {
            let (s, e) = (a.row_start[row], a.row_start[row + 1]);
            order.clear();
            order.extend((s..e).map(|k| (a.column[k], a.value[k])));
            order.sort_unstable_by_key(|&(c, _)| c);
            for (k, &(c, v)) in order.iter().enumerate() {
                column[s + k] = c;
                value[s + k] = v;
            }
        }
        let row_start = &a.row_start;
        let mut diagonal_at = vec![0; n];
        for row in 0..n {
            let (s, e) = (row_start[row], row_start[row + 1]);
            diagonal_at[row] = (s..e)
                .find(|&k| column[k] as usize == row)
                .expect("every row of the pressure system stores its diagonal");
        }
        // Row i: for each k < i in the row, lᵢₖ = aᵢₖ/uₖₖ, then aᵢⱼ −= lᵢₖ uₖⱼ for j > k in both patterns.
        let mut position = vec![usize::MAX; n];
        for i in 0..n {
            let (s, e) = (row_start[i], row_start[i + 1]);
            for k in s..e {
                position[column[k] as usize] = k;
            }
            for k in s..diagonal_at[i] {
                let kc = column[k] as usize;
                let pivot = value[diagonal_at[kc]];
                let l = value[k] / pivot;
                value[k] = l;
                for m in diagonal_at[kc] + 1..row_start[kc + 1] {
                    let p = position[column[m] as usize];
                    if p != usize::MAX {
                        value[p] -= l * value[m];
                    }
                }
            }
            if value[diagonal_at[i]] == 0.0 {
                value[diagonal_at[i]] = 1.0;
            }
            for k in s..e {
                position[column[k] as usize] = usize::MAX;
            }
        }
        let mut lu = Self {
            lower_start: Vec::with_capacity(n + 1),
            lower_column: Vec::new(),
            lower_value: Vec::new(),
            upper_start: Vec::with_capacity(n + 1),
            upper_column: Vec::new(),
            upper_value: Vec::new(),
            inverse_diagonal: Vec::with_capacity(n),
        };
        lu.lower_start.push(0);
        lu.upper_start.push(0);
        for i in 0..n {
            for k in row_start[i]..diagonal_at[i] {
                lu.lower_column.push(column[k]);
                lu.lower_value.push(value[k]);
            }
            for k in diagonal_at[i] + 1..row_start[i + 1] {
                lu.upper_column.push(column[k]);
                lu.upper_value.push(value[k]);
            }
            lu.lower_start.push(lu.lower_column.len() as u32);
            lu.upper_start.push(lu.upper_column.len() as u32);
            lu.inverse_diagonal.push(1.0 / value[diagonal_at[i]]);
        }
        lu
    }

    /// z = U⁻¹ L⁻¹ r.
    pub fn solve(&self, r: &[f64], z: &mut [f64]) {
        let n = r.len();
        for i in 0..n {
            let (s, e) = (
                self.lower_start[i] as usize,
                self.lower_start[i + 1] as usize,
            );
            let mut sum = r[i];
            for (&c, &v) in self.lower_column[s..e].iter().zip(&self.lower_value[s..e]) {
                sum -= v * z[c as usize];
            }
            z[i] = sum;
        }
        for i in (0..n).rev() {
            let (s, e) = (
                self.upper_start[i] as usize,
                self.upper_start[i + 1] as usize,
            );
            let mut sum = z[i];
            for (&c, &v) in self.upper_column[s..e].iter().zip(&self.upper_value[s..e]) {
                sum -= v * z[c as usize];
            }
            z[i] = sum * self.inverse_diagonal[i];
        }
    }
}
