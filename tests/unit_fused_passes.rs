//! The solver's fused passes give the bits of the unfused ones: an update with its dot products
//! (`parallel::update_with_sums`, `update_pair_with_sums`), a product with its dot products
//! (`SparseMatrix::multiply_with_dots`), a residual and a Jacobi sweep in one pass each.

use plunge::solver::parallel::{dot, ordered_sum, update_pair_with_sums, update_with_sums};
use plunge::solver::sparse_matrix::SparseMatrix;

/// A banded matrix of `n` rows with irregular entries (rows of 3 to 9 entries).
fn banded(n: usize) -> SparseMatrix {
    let mut m = SparseMatrix::default();
    m.row_start.push(0);
    for i in 0..n {
        let half = 1 + i % 4;
        for j in i.saturating_sub(half)..(i + half + 1).min(n) {
            let v = if i == j {
                10.0 + (i % 7) as f64 * 0.37
            } else {
                -(((i * 31 + j * 17) % 13) as f64 + 0.5) / 7.0
            };
            m.column.push(j as u32);
            m.value.push(v);
            if i == j {
                m.diagonal.push(v);
            }
        }
        m.row_start.push(m.column.len());
    }
    m
}

/// Irregular values, so that any change of summation order would show in the last bits.
fn vector(n: usize, seed: f64) -> Vec<f64> {
    (0..n)
        .map(|i| ((i as f64 * 0.618_033_988_75 + seed).fract() - 0.5) * 1e3 / (1.0 + i as f64))
        .collect()
}

/// Sizes below, at and above a chunk and a task, and not multiples of either.
const SIZES: [usize; 5] = [1, 1000, 1024, 5000, 20_011];

#[test]
fn an_update_with_its_sums_has_the_bits_of_the_update_then_the_sums() {
    for n in SIZES {
        let (v, w) = (vector(n, 0.1), vector(n, 0.7));
        let alpha = 0.417_321_9;
        let mut plain = v.clone();
        plain.iter_mut().zip(&w).for_each(|(a, b)| *a -= alpha * b);
        let expected = [dot(&plain, &plain), dot(&w, &plain)];
        let mut fused = v.clone();
        let sums = update_with_sums(&mut fused, |i, vi| {
            *vi -= alpha * w[i];
            [*vi * *vi, w[i] * *vi]
        });
        assert_eq!(fused, plain, "n = {n}");
        assert_eq!(
            sums.map(f64::to_bits),
            expected.map(f64::to_bits),
            "n = {n}"
        );
    }
}

#[test]
fn a_pair_update_with_its_sums_has_the_bits_of_the_updates_then_the_sums() {
    for n in SIZES {
        let (x0, r0, y) = (vector(n, 0.2), vector(n, 0.4), vector(n, 0.9));
        let (alpha, omega) = (0.7, -1.3);
        let (mut x, mut r) = (x0.clone(), r0.clone());
        x.iter_mut().zip(&y).for_each(|(a, b)| *a += alpha * b);
        r.iter_mut().zip(&y).for_each(|(a, b)| *a -= omega * b);
        let expected = ordered_sum(n, |i| r[i] * r[i]);
        let (mut xf, mut rf) = (x0.clone(), r0.clone());
        let [sum] = update_pair_with_sums(&mut xf, &mut rf, |i, xi, ri| {
            *xi += alpha * y[i];
            *ri -= omega * y[i];
            [*ri * *ri]
        });
        assert_eq!((xf, rf), (x, r), "n = {n}");
        assert_eq!(sum.to_bits(), expected.to_bits(), "n = {n}");
    }
}

#[test]
fn the_fused_products_have_the_bits_of_the_product_and_the_vector_operations() {
    for n in SIZES {
        let a = banded(n);
        let (x, u, b, w) = (
            vector(n, 0.3),
            vector(n, 0.5),
            vector(n, 0.8),
            vector(n, 0.6),
        );
        let mut ax = vec![0.0; n];
        a.multiply(&x, &mut ax);
        let mut y = vec![0.0; n];
        let sums = a.multiply_with_dots(&x, &mut y, &u);
        assert_eq!(y, ax, "n = {n}");
        let expected = [dot(&u, &ax), dot(&ax, &ax)];
        assert_eq!(
            sums.map(f64::to_bits),
            expected.map(f64::to_bits),
            "n = {n}"
        );
        let residual: Vec<f64> = b.iter().zip(&ax).map(|(bi, ai)| bi - ai).collect();
        let mut r = vec![0.0; n];
        a.residual(&b, &x, &mut r);
        assert_eq!(r, residual, "n = {n}");
        let mut swept = x.clone();
        swept
            .iter_mut()
            .zip(w.iter().zip(&residual))
            .for_each(|(xi, (wi, ri))| *xi += wi * ri);
        let mut out = vec![0.0; n];
        a.jacobi_sweep(&b, &x, &w, &mut out);
        assert_eq!(out, swept, "n = {n}");
    }
}
