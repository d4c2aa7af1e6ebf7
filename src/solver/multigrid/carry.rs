//! A hierarchy carried over to a matrix that differs from the one it was built on by a few unknowns: a
//! separation re-solve, whose system is the last one with ~10–20 of ~14 000 fluid unknowns given p = 0
//! (Greenhow & Lin at dx = 5 mm). A set-up afresh costs ~8 ms there (the sparse products of
//! [`Multigrid::build`]); carrying the hierarchy over costs a pass over the prolongator and a few
//! thousand updates of the first coarse operator.

use super::{grow, Level, Multigrid, NOT_CARRIED};
use crate::solver::dense_lu::DenseLu;
use crate::solver::sparse_matrix::SparseMatrix;
use crate::solver::sparse_product::CsrMatrix;
use rayon::prelude::*;

impl Multigrid {
    /// This hierarchy, built on `built_on`, carried over to `fine`: `old_of_new[i]` is the row of
    /// `built_on` that unknown i of `fine` was, or [`NOT_CARRIED`] for an unknown `built_on` did not
    /// have.
    ///
    /// - P keeps the rows of the unknowns carried; a new unknown's row is empty (its correction is the
    ///   smoother's alone). R = Pᵀ S with each carried row's balance S as built.
    /// - The first coarse operator R A P loses the terms of the Galerkin sum that involve an unknown
    ///   `fine` no longer has ([`remove_unknowns`]): when `fine` is `built_on` without those rows and
    ///   columns, which is what giving a fluid particle its pressure does to the Laplacian (the entries
    ///   of its column move to the right-hand side, the diagonals stay), it is the Galerkin operator of
    ///   `fine` with the carried P, up to rounding.
    /// - The finest smoother's weights ω / aᵢᵢ are `fine`'s; the levels above the first coarse one are
    ///   built afresh on the updated operator, as [`Multigrid::build`] would from it.
    ///
    /// What the preconditioner approximates changes how fast BiCGSTAB converges, never what it
    /// converges to; the result is a function of the two matrices alone, as a set-up is of one.
    pub fn carried_over(
        &self,
        built_on: &SparseMatrix,
        old_of_new: &[u32],
        fine: &SparseMatrix,
    ) -> Self {
        assert_eq!(old_of_new.len(), fine.rows(), "one entry per unknown");
        let Some(first) = self.levels.first() else {
            // No level above the finest: the direct solve is of the matrix itself.
            return Self {
                levels: Vec::new(),
                fine_balance: Vec::new(),
                first_coarse: self.first_coarse.clone(),
                coarsest: DenseLu::factor(fine),
                settings: self.settings,
            };
        };
        let mut kept = vec![false; built_on.rows()];
        for &o in old_of_new.iter().filter(|&&o| o != NOT_CARRIED) {
            kept[o as usize] = true;
        }
        let removed: Vec<usize> = (0..built_on.rows()).filter(|&o| !kept[o]).collect();
        let balance = &self.fine_balance;
        let mut coarse = first.matrix.clone();
        remove_unknowns(
            &mut coarse,
            built_on,
            (&first.prolongator, balance),
            &kept,
            &removed,
        );
        let prolongator = first.prolongator.rows_of(old_of_new, NOT_CARRIED);
        decouple_empty_columns(&mut coarse, &prolongator);
        let fine_balance: Vec<f64> = (old_of_new.iter())
            .map(|&o| match o {
                NOT_CARRIED => 1.0,
                o => balance[o as usize],
            })
            .collect();
        let mut restrictor = prolongator.transpose();
        for (v, &c) in restrictor.value.iter_mut().zip(&restrictor.column) {
            *v *= fine_balance[c as usize];
        }
        let omega = first.omega;
        let mut levels = vec![Level {
            omega,
            smoother_weight: weights(omega, fine),
            prolongator,
            restrictor,
            matrix: coarse,
        }];
        // The levels above are built afresh on the updated operator (from the same points and
        // cells): a few hundred unknowns, against the ~14 000 of the finest.
        // Coarsening from the first coarse level, not from `fine`: nothing of the finest is recorded.
        let _ = grow(fine, &mut levels, self.first_coarse.clone(), &self.settings);
        let coarsest = DenseLu::factor(&levels.last().expect("the first level").matrix);
        Self {
            levels,
            fine_balance,
            first_coarse: self.first_coarse.clone(),
            coarsest,
            settings: self.settings,
        }
    }
}

/// ω / aᵢᵢ of each row of `a` (0 for a zero diagonal), with the bits of [`super::jacobi_weights`]'s.
fn weights(omega: f64, a: &SparseMatrix) -> Vec<f64> {
    (a.diagonal.par_iter())
        .map(|&d| omega * if d != 0.0 { 1.0 / d } else { 0.0 })
        .collect()
}

/// A_c −= the terms of A_c = R A P (R = Pᵀ S) that involve a removed unknown r of A: r's row,
/// Σⱼ R(:, r) a_rj P(j, :), and r's column in the kept rows, Σᵢ R(:, i) a_ir P(r, :). The column is read
/// in the rows of the columns of r's row: the pressure matrix's pattern is symmetric (a particle's
/// row lists its neighbours, fluid and boundary, and each of those rows lists it), so those are
/// every row with an entry in column r.
fn remove_unknowns(
    coarse: &mut SparseMatrix,
    a: &SparseMatrix,
    (p, balance): (&CsrMatrix, &[f64]),
    kept: &[bool],
    removed: &[usize],
) {
    let p_row = |i: usize| {
        let (s, e) = (p.row_start[i], p.row_start[i + 1]);
        p.column[s..e].iter().zip(&p.value[s..e])
    };
    for &r in removed {
        for k in a.row_start[r]..a.row_start[r + 1] {
            let (j, a_rj) = (a.column[k] as usize, a.value[k]);
            for (&big_i, &p_ri) in p_row(r) {
                let r_ir = p_ri * balance[r];
                for (&big_j, &p_jj) in p_row(j) {
                    subtract(coarse, big_i, big_j, r_ir * a_rj * p_jj);
                }
            }
            // A removed j's whole row is taken in its own turn.
            if j == r || !kept[j] {
                continue;
            }
            let Some(a_jr) = entry(a, j, r) else {
                continue;
            };
            for (&big_i, &p_ji) in p_row(j) {
                let r_ij = p_ji * balance[j];
                for (&big_j, &p_rj) in p_row(r) {
                    subtract(coarse, big_i, big_j, r_ij * a_jr * p_rj);
                }
            }
        }
    }
}

/// The entry of `a` in row `i`, column `j`.
fn entry(a: &SparseMatrix, i: usize, j: usize) -> Option<f64> {
    let (s, e) = (a.row_start[i], a.row_start[i + 1]);
    (a.column[s..e].iter())
        .position(|&c| c as usize == j)
        .map(|k| a.value[s + k])
}

/// A_c[I, J] −= v (and its diagonal copy), where the entry is in the pattern.
fn subtract(coarse: &mut SparseMatrix, big_i: u32, big_j: u32, v: f64) {
    let i = big_i as usize;
    let (s, e) = (coarse.row_start[i], coarse.row_start[i + 1]);
    if let Ok(k) = coarse.column[s..e].binary_search(&big_j) {
        coarse.value[s + k] -= v;
        if big_i == big_j {
            coarse.diagonal[i] -= v;
        }
    }
}

/// An aggregate that no carried unknown interpolates from (its column of P empty) keeps, after
/// [`remove_unknowns`], only the rounding of its cancelled terms: its row and column become those of an
/// identity, which R never feeds and P never reads.
fn decouple_empty_columns(coarse: &mut SparseMatrix, p: &CsrMatrix) {
    let mut used = vec![false; coarse.rows()];
    for &c in &p.column {
        used[c as usize] = true;
    }
    if used.iter().all(|&u| u) {
        return;
    }
    for i in 0..coarse.rows() {
        for k in coarse.row_start[i]..coarse.row_start[i + 1] {
            let j = coarse.column[k] as usize;
            if !used[i] || !used[j] {
                coarse.value[k] = if i == j { 1.0 } else { 0.0 };
            }
        }
        if !used[i] {
            coarse.diagonal[i] = 1.0;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solver::multigrid::MultigridSettings;
    use crate::solver::sparse_product;
    use nalgebra::Vector2;

    /// The 5-point Laplacian on an n × n lattice (spacing 1), p = 0 above the top row (its neighbour
    /// there only adds to the diagonal), no flux through the other sides; `given` marks the points of
    /// known pressure p = 0, which are no unknowns: their entries leave the rows of their neighbours,
    /// whose diagonals stay, as the pressure matrix's do when a fluid particle separates. Returns the
    /// matrix, each unknown's point and each unknown's lattice index.
    fn lattice(n: usize, given: &[usize]) -> (SparseMatrix, Vec<Vector2<f64>>, Vec<u32>) {
        let index_of: Vec<Option<u32>> = {
            let mut next = 0;
            (0..n * n)
                .map(|k| {
                    (!given.contains(&k)).then(|| {
                        next += 1;
                        next - 1
                    })
                })
                .collect()
        };
        let mut m = SparseMatrix::default();
        m.row_start.push(0);
        let (mut points, mut lattice_of) = (Vec::new(), Vec::new());
        for k in (0..n * n).filter(|k| index_of[*k].is_some()) {
            let (x, y) = ((k % n) as i64, (k / n) as i64);
            let mut entries = vec![(index_of[k].unwrap(), 0.0)];
            let mut diagonal = 0.0;
            for (dx, dy) in [(-1, 0), (1, 0), (0, -1), (0, 1)] {
                let (nx, ny) = (x + dx, y + dy);
                if ny == n as i64 {
                    diagonal += 1.0;
                } else if nx >= 0 && nx < n as i64 && ny >= 0 {
                    diagonal += 1.0;
                    if let Some(j) = index_of[(ny * n as i64 + nx) as usize] {
                        entries.push((j, -1.0));
                    }
                }
            }
            entries[0].1 = diagonal;
            entries.sort_by_key(|e| e.0);
            for (j, v) in entries {
                m.column.push(j);
                m.value.push(v);
            }
            m.diagonal.push(diagonal);
            m.row_start.push(m.column.len());
            points.push(Vector2::new(x as f64, y as f64));
            lattice_of.push(k as u32);
        }
        (m, points, lattice_of)
    }

    const SETTINGS: MultigridSettings = MultigridSettings {
        first_cell: 3.0,
        coarsening: 3.0,
        coarsest_size: 20,
        sweeps: 1,
    };

    /// A hierarchy built on `lattice(n, &[])`, carried to `lattice(n, given)`.
    fn carried(n: usize, given: &[usize]) -> (Multigrid, SparseMatrix, Multigrid) {
        let (a, points, _) = lattice(n, &[]);
        let built = Multigrid::build(&a, &points, &SETTINGS);
        let (fine, _, lattice_of) = lattice(n, given);
        // The unknowns of `a` are the lattice points in order.
        let carried = built.carried_over(&a, &lattice_of, &fine);
        (built, fine, carried)
    }

    #[test]
    fn carried_to_its_own_matrix_it_is_the_same_preconditioner_bit_for_bit() {
        let (built, fine, carried) = carried(24, &[]);
        assert!(built.levels.len() >= 2, "two levels at least");
        let r: Vec<f64> = (0..fine.rows())
            .map(|i| ((i * 7) % 11) as f64 - 5.0)
            .collect();
        let (mut z1, mut z2) = (vec![0.0; r.len()], vec![0.0; r.len()]);
        built.apply(&fine, &r, &mut z1);
        carried.apply(&fine, &r, &mut z2);
        assert!(z1.iter().zip(&z2).all(|(p, q)| p.to_bits() == q.to_bits()));
    }

    #[test]
    fn the_first_coarse_operator_is_the_galerkin_operator_of_the_carried_prolongator() {
        // A cluster of given points below the surface, and a corner wider than an aggregate and the
        // reach of its smoothed prolongator.
        let n = 24;
        let mut given: Vec<usize> = vec![20 * n + 10, 20 * n + 11, 21 * n + 10, 19 * n + 11];
        given.extend((0..5).flat_map(|y| (0..5).map(move |x| y * n + x)));
        let (built, fine, carried) = carried(n, &given);
        let first = &carried.levels[0];
        let ap = sparse_product::multiply(CsrMatrix::of_square(&fine), first.prolongator.view());
        let galerkin = sparse_product::multiply(first.restrictor.view(), ap.view()).into_square();
        let coarse = &first.matrix;
        let scale = built.levels[0]
            .matrix
            .diagonal
            .iter()
            .fold(0.0_f64, |m, d| m.max(d.abs()));
        let entry_of = |m: &SparseMatrix, i: usize, j: usize| {
            (m.row_start[i]..m.row_start[i + 1])
                .find(|&k| m.column[k] as usize == j)
                .map_or(0.0, |k| m.value[k])
        };
        let used: Vec<bool> = (0..coarse.rows())
            .map(|c| first.prolongator.column.contains(&(c as u32)))
            .collect();
        assert!(
            used.iter().any(|u| !u),
            "the corner's aggregate lost every point"
        );
        for i in 0..coarse.rows() {
            for k in coarse.row_start[i]..coarse.row_start[i + 1] {
                let j = coarse.column[k] as usize;
                let want = match (used[i], used[j]) {
                    (true, true) => entry_of(&galerkin, i, j),
                    _ if i == j => 1.0,
                    _ => 0.0,
                };
                assert!(
                    (coarse.value[k] - want).abs() <= 1e-12 * scale,
                    "A_c[{i}][{j}] = {}, Galerkin {want}",
                    coarse.value[k]
                );
            }
            assert_eq!(coarse.diagonal[i], entry_of(coarse, i, i));
        }
    }
}
