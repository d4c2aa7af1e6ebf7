//! Cell-linked-list neighbour search, O(N) per build.

use crate::kernel::{Kernel, KernelPair};
use nalgebra::Vector2;
use rayon::prelude::*;

/// One neighbour j of a particle i, with what the sums need precomputed, stored in single precision:
/// 24 bytes a pair instead of 48. Every pass streams through the lists (about 470 000 pairs at
/// dx = 5 mm, 11 MB instead of 22 MB a pass); the passes compute in f64 from these values, whose
/// rounding (6e-8 of each) lies far below the kernel's own discretisation error. A pair's two
/// directions round to the same magnitudes, so the sums keep their symmetry.
#[derive(Clone, Copy, Debug)]
pub struct Neighbour {
    /// Index of the neighbour.
    pub j: u32,
    r_ij: [f32; 2],
    w: f32,
    dw: f32,
    dw_gradient: f32,
}

impl Neighbour {
    /// The entry of neighbour `j` at xᵢ − xⱼ = `r_ij` with the kernels' values there.
    pub fn new(j: u32, r_ij: Vector2<f64>, w: f64, dw: f64, dw_gradient: f64) -> Self {
        Self {
            j,
            r_ij: [r_ij.x as f32, r_ij.y as f32],
            w: w as f32,
            dw: dw as f32,
            dw_gradient: dw_gradient as f32,
        }
    }

    /// xᵢ − xⱼ.
    #[inline]
    pub fn r_ij(&self) -> Vector2<f64> {
        Vector2::new(self.r_ij[0] as f64, self.r_ij[1] as f64)
    }

    /// W(rᵢⱼ) of the smoothing kernel.
    #[inline]
    pub fn w(&self) -> f64 {
        self.w as f64
    }

    /// W'(r)/r of the smoothing kernel, so ∇ᵢWᵢⱼ = `dw` · rᵢⱼ.
    #[inline]
    pub fn dw(&self) -> f64 {
        self.dw as f64
    }

    /// W̃'(r)/r of the pressure-gradient kernel.
    #[inline]
    pub fn dw_gradient(&self) -> f64 {
        self.dw_gradient as f64
    }
}

/// Neighbour lists of a set of query particles, in blocks of `QUERY_BLOCK` consecutive queries, each
/// block in compressed rows as its task built it: the neighbours of query q are
/// `entries[offsets[q % B]..offsets[q % B + 1]]` of block q / B, in a fixed order (by cell, then by
/// index), so sums over them are the same for any thread count. The blocks are not joined into one
/// array: the join was a sequential copy of every pair each step (26 MB at dx = 5 mm).
#[derive(Clone, Debug, Default)]
pub struct NeighbourLists {
    blocks: Vec<NeighbourBlock>,
}

/// The lists of `QUERY_BLOCK` consecutive queries (fewer in the last block).
#[derive(Clone, Debug, Default)]
struct NeighbourBlock {
    /// Start of each query's run in `entries`, one more than the block's queries.
    offsets: Vec<u32>,
    entries: Vec<Neighbour>,
}

/// Cells across the search radius: a particle within the radius of a query lies at most this many
/// cells away in x and in y.
const CELLS_PER_RADIUS: usize = 2;

/// Queries per block (and per task of the build).
const QUERY_BLOCK: usize = 256;

impl NeighbourLists {
    /// The neighbours of query `q`.
    #[inline]
    pub fn of(&self, q: usize) -> &[Neighbour] {
        let block = &self.blocks[q / QUERY_BLOCK];
        let local = q % QUERY_BLOCK;
        &block.entries[block.offsets[local] as usize..block.offsets[local + 1] as usize]
    }

    /// The number of query particles.
    pub fn len(&self) -> usize {
        self.blocks.iter().map(|b| b.offsets.len() - 1).sum()
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// A uniform grid of square cells of half the search radius, with particle indices sorted by cell.
///
/// Half-radius cells: a query's candidates are the 5 × 5 cells around its own, an area of (2.5 r)²
/// against (3 r)² for cells of the radius, so 31 % fewer candidates to test for the ~π r² that
/// are in reach.
#[derive(Clone, Debug, Default)]
pub struct CellGrid {
    origin: Vector2<f64>,
    cell_size: f64,
    columns: usize,
    rows: usize,
    /// Start of each cell's run in `sorted`, length cells + 1.
    cell_start: Vec<usize>,
    /// Particle indices sorted by cell (stable: by index within a cell).
    sorted: Vec<u32>,
    /// The particles' positions in the order of `sorted`: a query's candidates are then three
    /// contiguous runs of memory instead of one gather per candidate.
    sorted_positions: Vec<Vector2<f64>>,
}

impl CellGrid {
    /// Bins `positions` into cells of half the search radius `radius` (counting sort; stable, so
    /// deterministic).
    pub fn build(positions: &[Vector2<f64>], radius: f64) -> Self {
        let cell_size = radius / CELLS_PER_RADIUS as f64;
        let mut lo = Vector2::new(f64::INFINITY, f64::INFINITY);
        let mut hi = Vector2::new(f64::NEG_INFINITY, f64::NEG_INFINITY);
        for p in positions {
            lo = lo.inf(p);
            hi = hi.sup(p);
        }
        if positions.is_empty() {
            lo = Vector2::zeros();
            hi = Vector2::zeros();
        }
        let columns = (((hi.x - lo.x) / cell_size).floor() as usize) + 1;
        let rows = (((hi.y - lo.y) / cell_size).floor() as usize) + 1;
        let mut grid = Self {
            origin: lo,
            cell_size,
            columns,
            rows,
            cell_start: vec![0; columns * rows + 1],
            sorted: vec![0; positions.len()],
            sorted_positions: Vec::new(),
        };
        let cells: Vec<usize> = positions.par_iter().map(|p| grid.cell_of(p)).collect();
        for &c in &cells {
            grid.cell_start[c + 1] += 1;
        }
        for c in 0..columns * rows {
            grid.cell_start[c + 1] += grid.cell_start[c];
        }
        let mut fill = grid.cell_start.clone();
        for (i, &c) in cells.iter().enumerate() {
            grid.sorted[fill[c]] = i as u32;
            fill[c] += 1;
        }
        grid.sorted_positions = grid.sorted.iter().map(|&i| positions[i as usize]).collect();
        grid
    }

    /// The same cells holding only the particles with index below `count`, in the same order (by cell,
    /// then by index).
    pub fn first_particles(&self, count: usize) -> Self {
        let cells = self.columns * self.rows;
        let mut cell_start = Vec::with_capacity(cells + 1);
        let mut sorted = Vec::with_capacity(count);
        let mut sorted_positions = Vec::with_capacity(count);
        cell_start.push(0);
        for c in 0..cells {
            for k in self.cell_start[c]..self.cell_start[c + 1] {
                if (self.sorted[k] as usize) < count {
                    sorted.push(self.sorted[k]);
                    sorted_positions.push(self.sorted_positions[k]);
                }
            }
            cell_start.push(sorted.len());
        }
        Self {
            origin: self.origin,
            cell_size: self.cell_size,
            columns: self.columns,
            rows: self.rows,
            cell_start,
            sorted,
            sorted_positions,
        }
    }

    #[inline]
    fn cell_coords(&self, p: &Vector2<f64>) -> (usize, usize) {
        let cx = ((p.x - self.origin.x) / self.cell_size).floor().max(0.0) as usize;
        let cy = ((p.y - self.origin.y) / self.cell_size).floor().max(0.0) as usize;
        (cx.min(self.columns - 1), cy.min(self.rows - 1))
    }

    #[inline]
    fn cell_of(&self, p: &Vector2<f64>) -> usize {
        let (cx, cy) = self.cell_coords(p);
        cy * self.columns + cx
    }

    /// Calls `visit(j, xⱼ)` for every particle j in the 5 × 5 cells around `p`, in a fixed order (by
    /// cell row, then cell, then index).
    #[inline]
    pub fn for_each_candidate(
        &self,
        p: &Vector2<f64>,
        mut visit: impl FnMut(usize, &Vector2<f64>),
    ) {
        let (cx, cy) = self.cell_coords(p);
        let reach = CELLS_PER_RADIUS;
        let y0 = cy.saturating_sub(reach);
        let y1 = (cy + reach).min(self.rows - 1);
        let x0 = cx.saturating_sub(reach);
        let x1 = (cx + reach).min(self.columns - 1);
        for y in y0..=y1 {
            let row = y * self.columns;
            let start = self.cell_start[row + x0];
            let end = self.cell_start[row + x1 + 1];
            let run = self.sorted[start..end].iter();
            for (&j, x_j) in run.zip(&self.sorted_positions[start..end]) {
                visit(j as usize, x_j);
            }
        }
    }
}

/// Builds the neighbour lists of the particles `queries` among `candidates(j)`-accepted particles within
/// the kernels' search radius (the query itself excluded).
pub fn build_neighbour_lists(
    grid: &CellGrid,
    positions: &[Vector2<f64>],
    queries: std::ops::Range<usize>,
    accept: impl Fn(usize) -> bool + Sync,
    kernels: &KernelPair,
) -> NeighbourLists {
    let radius = kernels.search_radius();
    let radius_sq = radius * radius;
    let start = queries.start;
    let count = queries.len();
    let blocks: Vec<NeighbourBlock> = (0..count.div_ceil(QUERY_BLOCK))
        .into_par_iter()
        .map(|c| {
            let lo = start + c * QUERY_BLOCK;
            let hi = (lo + QUERY_BLOCK).min(start + count);
            let mut offsets = Vec::with_capacity(hi - lo + 1);
            let mut entries = Vec::with_capacity((hi - lo) * 40);
            offsets.push(0);
            for i in lo..hi {
                let xi = positions[i];
                grid.for_each_candidate(&xi, |j, x_j| {
                    if j == i || !accept(j) {
                        return;
                    }
                    let r_ij = xi - x_j;
                    let r_sq = r_ij.norm_squared();
                    if r_sq >= radius_sq {
                        return;
                    }
                    let r = r_sq.sqrt();
                    let (w, dw, dw_gradient) = if r > 0.0 {
                        let inverse_r = 1.0 / r;
                        let (w, dw) = kernels.smoothing.value_and_derivative_over_r(r, inverse_r);
                        let (_, dw_gradient) =
                            kernels.gradient.value_and_derivative_over_r(r, inverse_r);
                        (w, dw, dw_gradient)
                    } else {
                        (kernels.smoothing.value(0.0), 0.0, 0.0)
                    };
                    entries.push(Neighbour::new(j as u32, r_ij, w, dw, dw_gradient));
                });
                offsets.push(entries.len() as u32);
            }
            NeighbourBlock { offsets, entries }
        })
        .collect();
    NeighbourLists { blocks }
}
