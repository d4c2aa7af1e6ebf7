//! LU factorisation with partial pivoting of a small dense matrix (Golub & Van Loan 2013, Matrix
//! Computations, algorithm 3.4.1): the direct solve on the coarsest level of the multigrid.

use super::sparse_matrix::SparseMatrix;

/// P A = L U of an n × n matrix, L unit lower and U upper stored in one row-major array.
#[derive(Clone)]
pub struct DenseLu {
    n: usize,
    lu: Vec<f64>,
    /// Row of A in each row of the factors.
    pivot: Vec<usize>,
}

impl DenseLu {
    /// Factors the sparse matrix densely. A pivot that vanishes (a singular coarse operator, which a
    /// cut-off cluster could give) is replaced by the largest magnitude in the matrix times 1e-12, so the
    /// solve stays finite: the preconditioner then only loses strength on that null direction.
    pub fn factor(a: &SparseMatrix) -> Self {
        let n = a.rows();
        let mut lu = vec![0.0; n * n];
        for i in 0..n {
            for k in a.row_start[i]..a.row_start[i + 1] {
                lu[i * n + a.column[k] as usize] += a.value[k];
            }
        }
        let scale = lu.iter().fold(0.0_f64, |m, v| m.max(v.abs())).max(1e-300);
        let mut pivot: Vec<usize> = (0..n).collect();
        for k in 0..n {
            let best = (k..n)
                .max_by(|&x, &y| lu[x * n + k].abs().total_cmp(&lu[y * n + k].abs()))
                .expect("k < n");
            if best != k {
                for c in 0..n {
                    lu.swap(k * n + c, best * n + c);
                }
                pivot.swap(k, best);
            }
            if lu[k * n + k].abs() < 1e-12 * scale {
                lu[k * n + k] = 1e-12 * scale;
            }
            let inverse = 1.0 / lu[k * n + k];
            for r in k + 1..n {
                let factor = lu[r * n + k] * inverse;
                if factor == 0.0 {
                    continue;
                }
                lu[r * n + k] = factor;
                for c in k + 1..n {
                    lu[r * n + c] -= factor * lu[k * n + c];
                }
            }
        }
        Self { n, lu, pivot }
    }

    /// x = A⁻¹ b.
    pub fn solve(&self, b: &[f64], x: &mut [f64]) {
        let n = self.n;
        for i in 0..n {
            let mut sum = b[self.pivot[i]];
            for c in 0..i {
                sum -= self.lu[i * n + c] * x[c];
            }
            x[i] = sum;
        }
        for i in (0..n).rev() {
            let mut sum = x[i];
            for c in i + 1..n {
                sum -= self.lu[i * n + c] * x[c];
            }
            x[i] = sum / self.lu[i * n + i];
        }
    }
}
