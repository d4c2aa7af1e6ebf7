//! ILU(0) in a separator ordering, factored and swept in parallel.
//!
//! The basin is cut into vertical strips; the unknowns within half a kernel support of a cut form that
//! cut's separator, the others their strip's interior. Unknowns are renumbered interiors first (strip by
//! strip), separators last: two interiors never share a matrix entry (their particles are farther apart
//! than the kernel support), so every interior is factored and swept on its own thread, and then every
//! separator (they are a strip apart, so also independent). This is the one-level nested-dissection
//! ordering (George 1973; Saad 2003, Iterative Methods for Sparse Linear Systems, §3.3.3 and §12.4, on
//! multicolour and domain orderings for parallel ILU). Unlike block-Jacobi, no coupling is dropped: it is
//! ILU(0) of the same matrix in another order (measured on the Greenhow & Lin entry at dx = 5 mm: 38.8
//! iterations per step against 38.1 in the natural order; block-Jacobi with two strips took 47.7).
//!
//! The strips are set by the scene (`numerics.ilu_blocks`), never by the thread count, so the result is
//! the same bits with any number of threads. Should an entry couple two different interiors after all (a
//! caller's classes that do not separate), it is left out of the factors: the preconditioner stays valid,
//! only weaker.

use super::sparse_matrix::SparseMatrix;
use rayon::prelude::*;

/// Where an unknown goes: the interior of strip `s` is class `s`, the separator between strips `s` and
/// `s + 1` is class `strips + s`.
pub fn class_of(x: f64, width: f64, strips: usize, separator_half_width: f64) -> u32 {
    let strip_width = width / strips as f64;
    let strip = ((x / strip_width).floor().max(0.0) as usize).min(strips - 1);
    // The nearest interior cut, at k · strip_width for k in 1..strips.
    let k = ((x / strip_width).round().max(1.0) as usize).min(strips.max(2) - 1);
    if strips > 1 && (x - k as f64 * strip_width).abs() < separator_half_width {
        (strips + k - 1) as u32
    } else {
        strip as u32
    }
}

/// The factors of the rows of one class, in the renumbered matrix: strictly lower and strictly upper
/// parts (global renumbered columns) and the inverse diagonal.
struct ClassFactors {
    first: usize,
    lower_start: Vec<usize>,
    lower_column: Vec<u32>,
    lower_value: Vec<f64>,
    upper_start: Vec<usize>,
    upper_column: Vec<u32>,
    upper_value: Vec<f64>,
    inverse_diagonal: Vec<f64>,
}

impl ClassFactors {
    fn rows(&self) -> usize {
        self.inverse_diagonal.len()
    }
    fn contains(&self, row: usize) -> bool {
        (self.first..self.first + self.rows()).contains(&row)
    }
    /// y = L⁻¹ y on this class's rows (`piece`), reading the rows before the class, renumbered from 0,
    /// in `earlier`.
    fn forward(&self, piece: &mut [f64], earlier: &[f64]) {
        for local in 0..self.rows() {
            let (s, e) = (self.lower_start[local], self.lower_start[local + 1]);
            let mut sum = piece[local];
            for (&c, &v) in self.lower_column[s..e].iter().zip(&self.lower_value[s..e]) {
                let c = c as usize;
                sum -= v * if c >= self.first {
                    piece[c - self.first]
                } else {
                    earlier[c]
                };
            }
            piece[local] = sum;
        }
    }

    /// x = U⁻¹ y on this class's rows (`piece`), reading the rows after the class in `later`, whose
    /// first row is renumbered `later_start`.
    fn backward(&self, piece: &mut [f64], later: &[f64], later_start: usize) {
        let end = self.first + self.rows();
        for local in (0..self.rows()).rev() {
            let (s, e) = (self.upper_start[local], self.upper_start[local + 1]);
            let mut sum = piece[local];
            for (&c, &v) in self.upper_column[s..e].iter().zip(&self.upper_value[s..e]) {
                let c = c as usize;
                sum -= v * if c < end {
                    piece[c - self.first]
                } else {
                    later[c - later_start]
                };
            }
            piece[local] = sum * self.inverse_diagonal[local];
        }
    }

    /// u_kk and the strictly upper entries of renumbered row k (which this class holds).
    fn upper_row(&self, k: usize) -> (f64, &[u32], &[f64]) {
        let local = k - self.first;
        let (s, e) = (self.upper_start[local], self.upper_start[local + 1]);
        (
            1.0 / self.inverse_diagonal[local],
            &self.upper_column[s..e],
            &self.upper_value[s..e],
        )
    }
}

/// ILU(0) of a matrix renumbered interiors-then-separators, with the renumbering.
pub struct SeparatedIncompleteLu {
    /// Original row at each renumbered position.
    order: Vec<u32>,
    /// Renumbered position of each original row.
    position_of: Vec<u32>,
    /// Renumbered position where the separators begin.
    separators_start: usize,
    interiors: Vec<ClassFactors>,
    separators: Vec<ClassFactors>,
}

impl SeparatedIncompleteLu {
    /// Factors `a` with row i in class `class_of_row[i]` as [`class_of`] numbers them for `strips` strips:
    /// classes below `strips` are interiors, the `strips − 1` after them separators.
    pub fn factor(a: &SparseMatrix, class_of_row: &[u32], strips: usize) -> Self {
        let n = a.rows();
        assert_eq!(class_of_row.len(), n, "one class per row");
        let interior_classes = strips.max(1);
        let class_count = 2 * interior_classes - 1;
        // Counting sort by class, stable within a class.
        let mut class_start = vec![0usize; class_count + 1];
        for &c in class_of_row {
            class_start[c as usize + 1] += 1;
        }
        for c in 0..class_count {
            class_start[c + 1] += class_start[c];
        }
        let mut next = class_start.clone();
        let mut order = vec![0u32; n];
        let mut position_of = vec![0u32; n];
        for (row, &c) in class_of_row.iter().enumerate() {
            let at = next[c as usize];
            next[c as usize] += 1;
            order[at] = row as u32;
            position_of[row] = at as u32;
        }
        let separators_start = class_start[interior_classes];
        let class_range = |c: usize| class_start[c]..class_start[c + 1];
        let context = FactorContext {
            a,
            order: &order,
            position_of: &position_of,
            separators_start,
        };
        let interiors: Vec<ClassFactors> = (0..interior_classes)
            .into_par_iter()
            .map(|c| context.factor_class(class_range(c), &[]))
            .collect();
        let separators: Vec<ClassFactors> = (interior_classes..class_count)
            .into_par_iter()
            .map(|c| context.factor_class(class_range(c), &interiors))
            .collect();
        Self {
            order,
            position_of,
            separators_start,
            interiors,
            separators,
        }
    }

    /// z = (LU)⁻¹ r: forward sweep over the interiors (in parallel), then the separators; backward
    /// sweep over the separators, then the interiors.
    pub fn solve(&self, r: &[f64], z: &mut [f64]) {
        let mut x: Vec<f64> = self.order.iter().map(|&row| r[row as usize]).collect();
        let (interior, separator) = x.split_at_mut(self.separators_start);
        // Forward: an interior row's lower entries lie in its own interior; a separator row's in the
        // interiors (swept before) or its own separator.
        sweep_classes(interior, &self.interiors, |piece, class| {
            class.forward(piece, &[])
        });
        let interior: &[f64] = interior;
        sweep_classes(separator, &self.separators, |piece, class| {
            class.forward(piece, interior)
        });
        // Backward: a separator row's upper entries lie in its own separator; an interior row's in its
        // own interior or the separators (swept before).
        let (interior, separator) = x.split_at_mut(self.separators_start);
        sweep_classes(separator, &self.separators, |piece, class| {
            class.backward(piece, &[], 0)
        });
        let separator: &[f64] = separator;
        let offset = self.separators_start;
        sweep_classes(interior, &self.interiors, |piece, class| {
            class.backward(piece, separator, offset)
        });
        z.par_iter_mut()
            .zip(&self.position_of)
            .for_each(|(zi, &at)| *zi = x[at as usize]);
    }
}

/// Runs `sweep` on each class's piece of `part` (consecutive, the classes' row counts), in parallel.
fn sweep_classes(
    part: &mut [f64],
    classes: &[ClassFactors],
    sweep: impl Fn(&mut [f64], &ClassFactors) + Sync,
) {
    split_by_class(part, classes)
        .into_par_iter()
        .zip(classes)
        .for_each(|(piece, class)| sweep(piece, class));
}

/// Cuts `part` into consecutive pieces of the classes' row counts.
fn split_by_class<'a>(part: &'a mut [f64], classes: &[ClassFactors]) -> Vec<&'a mut [f64]> {
    let mut pieces = Vec::with_capacity(classes.len());
    let mut rest = part;
    for class in classes {
        let (piece, tail) = rest.split_at_mut(class.rows());
        pieces.push(piece);
        rest = tail;
    }
    pieces
}

/// What the factorisation of one class reads.
struct FactorContext<'a> {
    a: &'a SparseMatrix,
    order: &'a [u32],
    position_of: &'a [u32],
    /// Renumbered rows below this are interiors.
    separators_start: usize,
}

impl FactorContext<'_> {
    /// ILU(0) of the rows `rows` (renumbered), row by row (the IKJ form of Saad's algorithm 10.4):
    /// lᵢₖ = aᵢₖ/uₖₖ for each k < i in the row, then aᵢⱼ −= lᵢₖ uₖⱼ for j > k in both patterns. Pivot
    /// rows k come from this class (factored above) or from `finished` classes. A zero pivot is replaced
    /// by 1.
    fn factor_class(
        &self,
        rows: std::ops::Range<usize>,
        finished: &[ClassFactors],
    ) -> ClassFactors {
        let is_interior = |row: usize| row < self.separators_start;
        let first = rows.start;
        let mut own = ClassFactors {
            first,
            lower_start: vec![0],
            lower_column: Vec::new(),
            lower_value: Vec::new(),
            upper_start: vec![0],
            upper_column: Vec::new(),
            upper_value: Vec::new(),
            inverse_diagonal: Vec::with_capacity(rows.len()),
        };
        let own_range = rows.clone();
        let own_interior = is_interior(first);
        let mut entries: Vec<(u32, f64)> = Vec::new();
        for i in rows {
            let row = self.order[i] as usize;
            entries.clear();
            for k in self.a.row_start[row]..self.a.row_start[row + 1] {
                let j = self.position_of[self.a.column[k] as usize] as usize;
                // Keep the row's own class and the couplings between an interior and a separator; two
                // interiors or two separators share no entry, should one appear it is left out (module
                // notes), so that the classes stay independent in the sweeps.
                if own_range.contains(&j) || own_interior != is_interior(j) {
                    entries.push((j as u32, self.a.value[k]));
                }
            }
            entries.sort_unstable_by_key(|&(c, _)| c);
            let diagonal = entries
                .iter()
                .position(|&(c, _)| c as usize == i)
                .expect("every row of the pressure system stores its diagonal");
            for d in 0..diagonal {
                let k = entries[d].0 as usize;
                let (pivot, upper_columns, upper_values) = if own.contains(k) {
                    own.upper_row(k)
                } else {
                    match finished.iter().find(|c| c.contains(k)) {
                        Some(class) => class.upper_row(k),
                        None => continue, // not reachable with consistent classes
                    }
                };
                let l = entries[d].1 / pivot;
                entries[d].1 = l;
                // Both lists are sorted by column: merge.
                let mut p = d + 1;
                for (&c, &u) in upper_columns.iter().zip(upper_values) {
                    while p < entries.len() && entries[p].0 < c {
                        p += 1;
                    }
                    if p < entries.len() && entries[p].0 == c {
                        entries[p].1 -= l * u;
                    }
                }
            }
            let mut pivot = entries[diagonal].1;
            if pivot == 0.0 {
                pivot = 1.0;
            }
            for &(c, v) in &entries[..diagonal] {
                own.lower_column.push(c);
                own.lower_value.push(v);
            }
            for &(c, v) in &entries[diagonal + 1..] {
                own.upper_column.push(c);
                own.upper_value.push(v);
            }
            own.lower_start.push(own.lower_column.len());
            own.upper_start.push(own.upper_column.len());
            own.inverse_diagonal.push(1.0 / pivot);
        }
        own
    }
}
