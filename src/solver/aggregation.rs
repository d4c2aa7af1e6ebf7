//! Geometric aggregation for the multigrid hierarchy: the unknowns whose points fall in one square cell
//! of a grid form one aggregate, and the next level's points are the aggregates' centroids.
//!
//! Smoothed aggregation (Vaněk, Mandel & Brezina 1996, Computing 56:179) builds its aggregates from the
//! matrix graph, each a node with its strongly coupled neighbours. The pressure matrix of SPH couples
//! every particle to all of its ~30 neighbours within the kernel support with weights that fall smoothly
//! with distance, so the graph says little beyond "close in space": cells of a few particle spacings give
//! aggregates of the same kind, in O(n), with no strength threshold to tune, and their numbering (cells
//! row by row) keeps neighbouring aggregates close in memory.

use nalgebra::Vector2;

/// Unknowns grouped by cell.
pub struct Aggregates {
    /// Aggregate of each unknown.
    pub aggregate_of: Vec<u32>,
    /// Centroid of each aggregate's points.
    pub centroid: Vec<Vector2<f64>>,
}

impl Aggregates {
    pub fn count(&self) -> usize {
        self.centroid.len()
    }
}

/// The unknowns at `points` grouped by square cells of side `cell`; aggregates numbered in the order of
/// their cells, row by row from the bottom.
///
/// The cells are laid out from the vertical line halfway between the leftmost and the rightmost point,
/// to either side, so that a set of points symmetric about a vertical line gets aggregates symmetric
/// about it: the V-cycle then commutes with the mirror (Jacobi, the products and the Galerkin operator
/// are all equivariant under a renumbering), and a symmetric drop stays symmetric within round-off
/// rather than within the solver's tolerance.
pub fn aggregate_by_cells(points: &[Vector2<f64>], cell: f64) -> Aggregates {
    assert!(cell > 0.0, "cell size must be positive");
    if points.is_empty() {
        return Aggregates {
            aggregate_of: Vec::new(),
            centroid: Vec::new(),
        };
    }
    let (mut lo, mut hi) = (points[0], points[0]);
    for p in points {
        lo = lo.inf(p);
        hi = hi.sup(p);
    }
    let middle = 0.5 * (lo.x + hi.x);
    let first = ((lo.x - middle) / cell).floor();
    let columns = (((hi.x - middle) / cell).floor() - first) as u64 + 1;
    let key_of = |p: &Vector2<f64>| -> u64 {
        let i = (((p.x - middle) / cell).floor() - first).max(0.0) as u64;
        let j = ((p.y - lo.y) / cell).floor() as u64;
        j * columns + i.min(columns - 1)
    };
    let keys: Vec<u64> = points.iter().map(key_of).collect();
    let rows = ((hi.y - lo.y) / cell).floor() as u64 + 1;
    let (aggregate_of, aggregates) = number_occupied_cells(&keys, columns.saturating_mul(rows));
    let mut sum = vec![Vector2::zeros(); aggregates];
    let mut count = vec![0usize; aggregates];
    for (p, &a) in points.iter().zip(&aggregate_of) {
        sum[a as usize] += p;
        count[a as usize] += 1;
    }
    let centroid = sum.iter().zip(&count).map(|(s, &c)| s / c as f64).collect();
    Aggregates {
        aggregate_of,
        centroid,
    }
}

/// The aggregate of each point from its cell's key: the occupied cells numbered in increasing key order
/// (row by row from the bottom), and their count. Where the grid has at most `DENSE_CELLS_PER_POINT`
/// cells per point (`cells` of them), a table over the whole grid marks and numbers the occupied ones in
/// one pass each; a sort of the keys and a binary search for each point (the same numbering) cost 0.6 ms
/// of a 7 ms set-up at dx = 5 mm, all of it sequential. A grid stretched by a thrown particle falls back
/// to the sort.
fn number_occupied_cells(keys: &[u64], cells: u64) -> (Vec<u32>, usize) {
    if cells <= DENSE_CELLS_PER_POINT * keys.len() as u64 {
        let mut aggregate_of_cell = vec![u32::MAX; cells as usize];
        for &k in keys {
            aggregate_of_cell[k as usize] = 0;
        }
        let mut next = 0u32;
        for a in aggregate_of_cell.iter_mut().filter(|a| **a == 0) {
            *a = next;
            next += 1;
        }
        let aggregate_of = keys
            .iter()
            .map(|&k| aggregate_of_cell[k as usize])
            .collect();
        (aggregate_of, next as usize)
    } else {
        let mut occupied = keys.to_vec();
        occupied.sort_unstable();
        occupied.dedup();
        let aggregate_of = keys
            .iter()
            .map(|k| occupied.binary_search(k).expect("every key is a cell") as u32)
            .collect();
        (aggregate_of, occupied.len())
    }
}

/// See [`number_occupied_cells`].
const DENSE_CELLS_PER_POINT: u64 = 4;
