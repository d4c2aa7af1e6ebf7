//! Rectangular CSR matrices and the sparse products the multigrid set-up needs: C = A B row by row
//! (Gustavson 1978, ACM TOMS 4:250, the row-wise sparse accumulator), and the transpose.
//!
//! Each row of C is accumulated in the order of A's row and B's rows, so its sums do not depend on how
//! the rows are shared among threads: the product is the same bits with any thread count.

use super::sparse_matrix::SparseMatrix;
use rayon::prelude::*;

/// Rows of C computed by one task: enough work to outweigh the scheduling of a task.
const ROWS_PER_TASK: usize = 256;

/// A matrix in compressed sparse rows, not necessarily square; columns sorted within each row.
#[derive(Clone, Debug, Default)]
pub struct CsrMatrix {
    pub row_start: Vec<usize>,
    pub column: Vec<u32>,
    pub value: Vec<f64>,
    pub column_count: usize,
}

impl CsrMatrix {
    pub fn rows(&self) -> usize {
        self.row_start.len().saturating_sub(1)
    }

    pub fn non_zeros(&self) -> usize {
        self.value.len()
    }

    /// The square matrix's entries as a CSR view (the diagonal is not needed by the products).
    pub fn of_square(a: &SparseMatrix) -> CsrView<'_> {
        CsrView {
            row_start: &a.row_start,
            column: &a.column,
            value: &a.value,
            column_count: a.rows(),
        }
    }

    pub fn view(&self) -> CsrView<'_> {
        CsrView {
            row_start: &self.row_start,
            column: &self.column,
            value: &self.value,
            column_count: self.column_count,
        }
    }

    /// y = M x (y has one entry per row), rows summed in stored order.
    pub fn multiply(&self, x: &[f64], y: &mut [f64]) {
        self.view().multiply(x, y);
    }

    /// y += M x.
    pub fn multiply_add(&self, x: &[f64], y: &mut [f64]) {
        let v = self.view();
        y.par_chunks_mut(ROWS_PER_TASK)
            .enumerate()
            .for_each(|(chunk, out)| {
                for (offset, yi) in out.iter_mut().enumerate() {
                    *yi += v.row_dot(chunk * ROWS_PER_TASK + offset, x);
                }
            });
    }

    /// The square matrix with these entries, its diagonal read off the rows (0 where a row has none).
    pub fn into_square(self) -> SparseMatrix {
        let n = self.rows();
        debug_assert_eq!(n, self.column_count);
        let diagonal = (0..n)
            .map(|i| {
                let (s, e) = (self.row_start[i], self.row_start[i + 1]);
                self.column[s..e]
                    .iter()
                    .position(|&c| c as usize == i)
                    .map_or(0.0, |k| self.value[s + k])
            })
            .collect();
        SparseMatrix {
            row_start: self.row_start,
            column: self.column,
            value: self.value,
            diagonal,
        }
    }

    /// The matrix whose row i is row `source[i]` of this one, or empty where `source[i]` is `none`.
    pub fn rows_of(&self, source: &[u32], none: u32) -> CsrMatrix {
        let mut m = CsrMatrix {
            row_start: Vec::with_capacity(source.len() + 1),
            column: Vec::with_capacity(self.non_zeros()),
            value: Vec::with_capacity(self.non_zeros()),
            column_count: self.column_count,
        };
        m.row_start.push(0);
        for &r in source {
            if r != none {
                let (s, e) = (self.row_start[r as usize], self.row_start[r as usize + 1]);
                m.column.extend_from_slice(&self.column[s..e]);
                m.value.extend_from_slice(&self.value[s..e]);
            }
            m.row_start.push(m.column.len());
        }
        m
    }

    /// Mᵀ, by a counting sort on the columns: row j of Mᵀ lists the rows of M in increasing order.
    pub fn transpose(&self) -> CsrMatrix {
        let mut row_start = vec![0usize; self.column_count + 1];
        for &c in &self.column {
            row_start[c as usize + 1] += 1;
        }
        for j in 0..self.column_count {
            row_start[j + 1] += row_start[j];
        }
        let mut next = row_start.clone();
        let mut column = vec![0u32; self.non_zeros()];
        let mut value = vec![0.0; self.non_zeros()];
        for i in 0..self.rows() {
            for k in self.row_start[i]..self.row_start[i + 1] {
                let j = self.column[k] as usize;
                column[next[j]] = i as u32;
                value[next[j]] = self.value[k];
                next[j] += 1;
            }
        }
        CsrMatrix {
            row_start,
            column,
            value,
            column_count: self.rows(),
        }
    }
}

/// Borrowed rows of a CSR matrix.
#[derive(Clone, Copy)]
pub struct CsrView<'a> {
    pub row_start: &'a [usize],
    pub column: &'a [u32],
    pub value: &'a [f64],
    pub column_count: usize,
}

impl CsrView<'_> {
    pub fn rows(&self) -> usize {
        self.row_start.len().saturating_sub(1)
    }

    fn row_dot(&self, row: usize, x: &[f64]) -> f64 {
        let (s, e) = (self.row_start[row], self.row_start[row + 1]);
        super::sparse_matrix::row_dot(&self.column[s..e], &self.value[s..e], x)
    }

    /// y = M x.
    pub fn multiply(&self, x: &[f64], y: &mut [f64]) {
        y.par_chunks_mut(ROWS_PER_TASK)
            .enumerate()
            .for_each(|(chunk, out)| {
                for (offset, yi) in out.iter_mut().enumerate() {
                    *yi = self.row_dot(chunk * ROWS_PER_TASK + offset, x);
                }
            });
    }
}

/// Collects one row of a product: the value of each column met in a dense row, and the columns met.
///
/// Each column's sum is accumulated in the order its terms come, whatever the layout, so the bits are
/// those of a list of (column, value) slots sorted at the end. The dense row does an addition after
/// the first with one indexed load and store instead of two, and sorts the columns alone: on the
/// reference drop in the water at dx = 5 mm (one thread) A P 7.1 → 6.6 ms, R (A P) 1.2 → 0.9 ms.
struct RowAccumulator {
    /// The running sum of each column, valid where `met`.
    sum: Vec<f64>,
    met: Vec<bool>,
    columns: Vec<u32>,
}

impl RowAccumulator {
    fn new(column_count: usize) -> Self {
        Self {
            sum: vec![0.0; column_count],
            met: vec![false; column_count],
            columns: Vec::new(),
        }
    }

    #[inline(always)]
    fn add(&mut self, column: u32, value: f64) {
        let c = column as usize;
        if self.met[c] {
            self.sum[c] += value;
        } else {
            // The first term is stored, not added to zero (0 + (−0) would lose the sign).
            self.met[c] = true;
            self.sum[c] = value;
            self.columns.push(column);
        }
    }

    /// Appends the row, columns sorted, to `columns` / `values`, and clears the accumulator.
    fn drain_into(&mut self, columns: &mut Vec<u32>, values: &mut Vec<f64>) {
        self.columns.sort_unstable();
        for &c in &self.columns {
            columns.push(c);
            values.push(self.sum[c as usize]);
            self.met[c as usize] = false;
        }
        self.columns.clear();
    }
}

/// C = A B. Row i of C is Σₖ aᵢₖ (row k of B), accumulated over A's row in its stored order and over
/// each row of B in its stored order.
pub fn multiply(a: CsrView, b: CsrView) -> CsrMatrix {
    assert_eq!(a.column_count, b.rows(), "inner dimensions");
    build_rows(
        a.rows(),
        b.column_count,
        |i, accumulator, columns, values| {
            for k in a.row_start[i]..a.row_start[i + 1] {
                let (row, factor) = (a.column[k] as usize, a.value[k]);
                for l in b.row_start[row]..b.row_start[row + 1] {
                    accumulator.add(b.column[l], factor * b.value[l]);
                }
            }
            accumulator.drain_into(columns, values);
        },
    )
}

/// P = (I − ω D⁻¹ A) P₀ for the piecewise-constant P₀ of `aggregate_of` (one 1 per row, in the column of
/// the row's aggregate): row i of P is e_{agg(i)} − (ω / aᵢᵢ) Σₖ aᵢₖ e_{agg(k)}, accumulated in A's row
/// order (Vaněk, Mandel & Brezina 1996, eq. 3.3), then truncated (`truncate_row`).
pub fn smoothed_prolongator(
    a: &SparseMatrix,
    aggregate_of: &[u32],
    aggregates: usize,
    omega: f64,
    truncation: f64,
) -> CsrMatrix {
    build_rows(a.rows(), aggregates, |i, accumulator, columns, values| {
        let before = columns.len();
        let d = a.diagonal[i];
        let scale = if d != 0.0 { omega / d } else { 0.0 };
        accumulator.add(aggregate_of[i], 1.0);
        for k in a.row_start[i]..a.row_start[i + 1] {
            accumulator.add(aggregate_of[a.column[k] as usize], -scale * a.value[k]);
        }
        accumulator.drain_into(columns, values);
        truncate_row(columns, values, before, truncation, aggregate_of[i]);
    })
}

/// A matrix of `rows` rows over `column_count` columns, row i appended to the columns and values by
/// `row(i, …)`, in tasks of `ROWS_PER_TASK` rows each with its own accumulator, concatenated in order.
fn build_rows(
    rows: usize,
    column_count: usize,
    row: impl Fn(usize, &mut RowAccumulator, &mut Vec<u32>, &mut Vec<f64>) + Sync,
) -> CsrMatrix {
    let chunks: Vec<(Vec<usize>, Vec<u32>, Vec<f64>)> = (0..rows.div_ceil(ROWS_PER_TASK))
        .into_par_iter()
        .map(|chunk| {
            let lo = chunk * ROWS_PER_TASK;
            let hi = (lo + ROWS_PER_TASK).min(rows);
            let mut accumulator = RowAccumulator::new(column_count);
            let mut lengths = Vec::with_capacity(hi - lo);
            let mut columns = Vec::new();
            let mut values = Vec::new();
            for i in lo..hi {
                let before = columns.len();
                row(i, &mut accumulator, &mut columns, &mut values);
                lengths.push(columns.len() - before);
            }
            (lengths, columns, values)
        })
        .collect();
    concatenate_rows(chunks, column_count)
}

/// Drops the entries of the row starting at `start` smaller than `truncation` × its largest, except the
/// one in the row's own aggregate `own` (an aggregate whose column lost every entry would give the coarse
/// operator a zero row), and rescales the rest to keep the row sum (so P still carries the constant).
fn truncate_row(
    columns: &mut Vec<u32>,
    values: &mut Vec<f64>,
    start: usize,
    truncation: f64,
    own: u32,
) {
    if truncation <= 0.0 {
        return;
    }
    let largest = values[start..].iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    let sum: f64 = values[start..].iter().sum();
    let mut kept = start;
    for k in start..values.len() {
        if columns[k] == own || values[k].abs() >= truncation * largest {
            columns[kept] = columns[k];
            values[kept] = values[k];
            kept += 1;
        }
    }
    columns.truncate(kept);
    values.truncate(kept);
    let kept_sum: f64 = values[start..].iter().sum();
    if kept_sum != 0.0 {
        let scale = sum / kept_sum;
        values[start..].iter_mut().for_each(|v| *v *= scale);
    }
}

/// The rows of consecutive chunks as one matrix.
fn concatenate_rows(
    chunks: Vec<(Vec<usize>, Vec<u32>, Vec<f64>)>,
    column_count: usize,
) -> CsrMatrix {
    let rows: usize = chunks.iter().map(|c| c.0.len()).sum();
    let non_zeros: usize = chunks.iter().map(|c| c.1.len()).sum();
    let mut m = CsrMatrix {
        row_start: Vec::with_capacity(rows + 1),
        column: Vec::with_capacity(non_zeros),
        value: Vec::with_capacity(non_zeros),
        column_count,
    };
    m.row_start.push(0);
    for (lengths, columns, values) in chunks {
        let mut offset = *m.row_start.last().expect("row_start begins with 0");
        for l in lengths {
            offset += l;
            m.row_start.push(offset);
        }
        m.column.extend(columns);
        m.value.extend(values);
    }
    m
}
