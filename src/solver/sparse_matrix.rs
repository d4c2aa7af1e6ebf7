//! A compressed-sparse-row matrix with a parallel, deterministic product.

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

    /// y = A x. Each row is summed in its stored order, so the result does not depend on threads. Rows
    /// go to the threads in blocks of `ROWS_PER_TASK`: one task per row cost more in scheduling than the
    /// ~35 products of a row.
    pub fn multiply(&self, x: &[f64], y: &mut [f64]) {
        const ROWS_PER_TASK: usize = 512;
        y.par_chunks_mut(ROWS_PER_TASK)
            .enumerate()
            .for_each(|(chunk, out)| {
                let first = chunk * ROWS_PER_TASK;
                for (offset, y_row) in out.iter_mut().enumerate() {
                    let row = first + offset;
                    let (s, e) = (self.row_start[row], self.row_start[row + 1]);
                    let mut sum = 0.0;
                    for (&c, &v) in self.column[s..e].iter().zip(&self.value[s..e]) {
                        sum += v * x[c as usize];
                    }
                    *y_row = sum;
                }
            });
    }
}
