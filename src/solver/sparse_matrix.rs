//! A compressed-sparse-row matrix with a parallel, deterministic product.

use super::parallel::{chunk_sums, ordered_total, CHUNK};
use rayon::prelude::*;

/// Square sparse matrix in CSR form.
#[derive(Clone, Debug, Default)]
pub struct SparseMatrix {
    pub row_start: Vec<usize>,
    pub column: Vec<u32>,
    pub value: Vec<f64>,
    /// The diagonal entry of each row (for the Jacobi preconditioner).
    pub diagonal: Vec<f64>,
}

impl SparseMatrix {
    pub fn rows(&self) -> usize {
        self.diagonal.len()
    }

    pub fn non_zeros(&self) -> usize {
        self.value.len()
    }

    /// y = A x. Each row is summed in its stored order, so the result does not depend on threads.
    pub fn multiply(&self, x: &[f64], y: &mut [f64]) {
        self.rows_into(x, y, |_, ax| ax);
    }

    /// r = b − A x in one pass (the bits of [`Self::multiply`] followed by the subtraction).
    pub fn residual(&self, b: &[f64], x: &[f64], r: &mut [f64]) {
        self.rows_into(x, r, |row, ax| b[row] - ax);
    }

    /// One damped-Jacobi sweep into `out`: outᵢ = xᵢ + wᵢ (bᵢ − (A x)ᵢ), in one pass (the bits of the
    /// residual followed by xᵢ += wᵢ rᵢ).
    pub fn jacobi_sweep(&self, b: &[f64], x: &[f64], w: &[f64], out: &mut [f64]) {
        self.rows_into(x, out, |row, ax| x[row] + w[row] * (b[row] - ax));
    }

    /// yᵢ = sᵢ (A x)ᵢ and Σᵢ yᵢ² in one pass (the sum with the bits of [`super::parallel::dot`]): a
    /// power iteration's step with D⁻¹A, `s` holding 1/aᵢᵢ.
    pub fn scaled_multiply_with_norm(&self, x: &[f64], s: &[f64], y: &mut [f64]) -> f64 {
        let partial: Vec<[f64; 1]> = y
            .par_chunks_mut(CHUNK)
            .enumerate()
            .map(|(c, out)| {
                chunk_sums(c * CHUNK, out, |row, y_row| {
                    *y_row = s[row] * self.row_times(row, x);
                    [*y_row * *y_row]
                })
            })
            .collect();
        ordered_total(&partial)[0]
    }

    /// y = A x and [Σᵢ yᵢ uᵢ, Σᵢ yᵢ²] in one pass, each sum with the bits of
    /// [`super::parallel::dot`]: BiCGSTAB needs the product's dot products right after it.
    pub fn multiply_with_dots(&self, x: &[f64], y: &mut [f64], u: &[f64]) -> [f64; 2] {
        let partial: Vec<[f64; 2]> = y
            .par_chunks_mut(CHUNK)
            .enumerate()
            .map(|(c, out)| {
                chunk_sums(c * CHUNK, out, |row, y_row| {
                    *y_row = self.row_times(row, x);
                    [*y_row * u[row], *y_row * *y_row]
                })
            })
            .collect();
        ordered_total(&partial)
    }

    /// Row `row` of A times x.
    #[inline]
    fn row_times(&self, row: usize, x: &[f64]) -> f64 {
        let (s, e) = (self.row_start[row], self.row_start[row + 1]);
        row_dot(&self.column[s..e], &self.value[s..e], x)
    }

    /// outᵢ = f(i, (A x)ᵢ) for every row, rows to the threads in blocks of `ROWS_PER_TASK`: one task
    /// per row cost more in scheduling than the ~35 products of a row.
    fn rows_into(&self, x: &[f64], out: &mut [f64], f: impl Fn(usize, f64) -> f64 + Sync) {
        const ROWS_PER_TASK: usize = 512;
        out.par_chunks_mut(ROWS_PER_TASK)
            .enumerate()
            .for_each(|(chunk, out)| {
                let first = chunk * ROWS_PER_TASK;
                for (offset, y_row) in out.iter_mut().enumerate() {
                    let row = first + offset;
                    *y_row = f(row, self.row_times(row, x));
                }
            });
    }
}

/// Σₖ vₖ x[cₖ] of one row, in four interleaved partial sums ((s₀ + s₁) + (s₂ + s₃)) + the tail: one
/// running sum is a chain of dependent additions (~35 per row, each waiting for the last), four let the
/// core overlap them. The order is fixed by the row alone, so the bits do not depend on threads.
#[inline(always)]
pub fn row_dot(columns: &[u32], values: &[f64], x: &[f64]) -> f64 {
    let mut partial = [0.0; 4];
    let mut column_quads = columns.chunks_exact(4);
    let mut value_quads = values.chunks_exact(4);
    for (c, v) in (&mut column_quads).zip(&mut value_quads) {
        partial[0] += v[0] * x[c[0] as usize];
        partial[1] += v[1] * x[c[1] as usize];
        partial[2] += v[2] * x[c[2] as usize];
        partial[3] += v[3] * x[c[3] as usize];
    }
    let mut sum = (partial[0] + partial[1]) + (partial[2] + partial[3]);
    for (&c, &v) in column_quads.remainder().iter().zip(value_quads.remainder()) {
        sum += v * x[c as usize];
    }
    sum
}
