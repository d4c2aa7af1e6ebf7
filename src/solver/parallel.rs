//! Deterministic parallel reductions: the same bits for any number of threads.
//!
//! A rayon `sum()` splits its range adaptively, so the order of floating-point additions depends on the
//! thread count. Here the range is cut into chunks of a fixed size, each summed in index order, and the
//! chunk sums are added in chunk order.

use rayon::prelude::*;

/// Chunk length of the ordered reductions.
pub const CHUNK: usize = 1024;

/// Fewest elements a task of an element-wise vector operation takes (rayon's `with_min_len`): a
/// vector of a few thousand entries (the FMU's system at dx = 10 mm, a multigrid's coarse levels) is
/// then updated on the calling thread, which takes ~2 µs, instead of being split into tasks whose
/// hand-over to a sleeping thread of the pool costs more. The arithmetic per element is the same.
pub const MIN_TASK_LEN: usize = 4096;

/// The entries of `v` for an element-wise update, in tasks of at least [`MIN_TASK_LEN`].
pub fn tasks(v: &mut [f64]) -> rayon::iter::MinLen<rayon::slice::IterMut<'_, f64>> {
    v.par_iter_mut().with_min_len(MIN_TASK_LEN)
}

/// Σᵢ f(i) for i in 0..n, bit-identical whatever the thread count.
pub fn ordered_sum<F>(n: usize, f: F) -> f64
where
    F: Fn(usize) -> f64 + Sync,
{
    let chunks = n.div_ceil(CHUNK);
    let partial: Vec<f64> = (0..chunks)
        .into_par_iter()
        .with_min_len(MIN_TASK_LEN / CHUNK)
        .map(|c| {
            let end = ((c + 1) * CHUNK).min(n);
            let mut s = 0.0;
            for i in c * CHUNK..end {
                s += f(i);
            }
            s
        })
        .collect();
    partial.iter().sum()
}

/// Dot product of two equal-length slices, deterministic.
pub fn dot(a: &[f64], b: &[f64]) -> f64 {
    debug_assert_eq!(a.len(), b.len());
    ordered_sum(a.len(), |i| a[i] * b[i])
}
