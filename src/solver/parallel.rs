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

/// Applies `update(i, &mut v[i])` to every entry of `v` and returns the sums of the `K` terms it
/// returns, each summed as [`ordered_sum`] sums (chunks of [`CHUNK`] in index order, the chunk sums in
/// chunk order), so the bits equal an update pass followed by `K` [`ordered_sum`]s of the updated
/// entries: one pass over memory and one join instead of `K + 1`.
pub fn update_with_sums<const K: usize, F>(v: &mut [f64], update: F) -> [f64; K]
where
    F: Fn(usize, &mut f64) -> [f64; K] + Sync,
{
    let partial: Vec<[f64; K]> = v
        .par_chunks_mut(CHUNK)
        .with_min_len(MIN_TASK_LEN / CHUNK)
        .enumerate()
        .map(|(c, chunk)| chunk_sums(c * CHUNK, chunk, |i, vi| update(i, vi)))
        .collect();
    ordered_total(&partial)
}

/// [`update_with_sums`] for two vectors updated together: `update(i, &mut a[i], &mut b[i])`.
pub fn update_pair_with_sums<const K: usize, F>(a: &mut [f64], b: &mut [f64], update: F) -> [f64; K]
where
    F: Fn(usize, &mut f64, &mut f64) -> [f64; K] + Sync,
{
    debug_assert_eq!(a.len(), b.len());
    let partial: Vec<[f64; K]> = a
        .par_chunks_mut(CHUNK)
        .zip(b.par_chunks_mut(CHUNK))
        .with_min_len(MIN_TASK_LEN / CHUNK)
        .enumerate()
        .map(|(c, (ca, cb))| {
            let start = c * CHUNK;
            let mut s = [0.0; K];
            for (k, (ai, bi)) in ca.iter_mut().zip(cb.iter_mut()).enumerate() {
                add_terms(&mut s, update(start + k, ai, bi));
            }
            s
        })
        .collect();
    ordered_total(&partial)
}

/// The `K` sums of one chunk starting at index `start`, in index order (as [`ordered_sum`]'s chunks).
#[inline]
pub fn chunk_sums<const K: usize>(
    start: usize,
    chunk: &mut [f64],
    update: impl Fn(usize, &mut f64) -> [f64; K],
) -> [f64; K] {
    let mut s = [0.0; K];
    for (k, vi) in chunk.iter_mut().enumerate() {
        add_terms(&mut s, update(start + k, vi));
    }
    s
}

/// sₖ += termₖ for each of the `K` running sums of a chunk.
#[inline(always)]
fn add_terms<const K: usize>(s: &mut [f64; K], terms: [f64; K]) {
    for (sum, term) in s.iter_mut().zip(terms) {
        *sum += term;
    }
}

/// The chunk sums added in chunk order, as [`ordered_sum`] adds them.
pub fn ordered_total<const K: usize>(partial: &[[f64; K]]) -> [f64; K] {
    std::array::from_fn(|k| partial.iter().map(|p| p[k]).sum::<f64>())
}
