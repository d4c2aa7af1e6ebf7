//! Smoothed-aggregation algebraic multigrid (Vaněk, Mandel & Brezina 1996, Computing 56:179), one
//! V-cycle per application, as the preconditioner of BiCGSTAB for the pressure system.
//!
//! Set-up, level by level until at most `coarsest_size` unknowns remain:
//! - aggregates: the unknowns in one square cell (`aggregation`), side `first_cell` on the finest level
//!   and `coarsening` times the last one's above it;
//! - tentative prolongator P₀: 1 where unknown i is in aggregate J (the constant, the near-null space of
//!   a Laplacian with Neumann walls);
//! - prolongator P = (I − ω D⁻¹ A) P₀, one damped-Jacobi smoothing of P₀, ω = 4 / (3 λ), λ the
//!   spectral radius of D⁻¹A (power iterations), its small entries dropped;
//! - restriction R = Pᵀ S and the Galerkin coarse operator A_c = R A P (`sparse_product`), S = 1 but
//!   on the finest level's rows whose diagonal is below a tenth of the mean, which S scales up to a
//!   tenth of the mean (`row_balance`). The pressure matrix's boundary rows (the Neumann condition, diagonal 1) and
//!   fluid rows (diagonal Σⱼ aᵢⱼ, about 10⁴ at dx = 2.5 mm, growing as 1/dx) differ by that factor;
//!   with R = Pᵀ a coarse row mixing both is a near-cancellation of fluid-sized entries: at dx = 2.5 mm
//!   coarse diagonals came out at 10⁻⁴ of their rows (Gershgorin ratio 840) and the solve diverged in the
//!   Greenhow & Lin entry at t = 7.8 ms. Scaling every row to a unit diagonal (R = Pᵀ D⁻¹ on every
//!   level) gave negative coarse diagonals two levels up. The smoother and P are the same for A and S A;
//! - on the coarsest level, a dense LU (`dense_lu`).
//!
//! The cycle smooths with damped Jacobi, x ← x + ω D⁻¹ (b − A x), before and after the coarse
//! correction: every update is row by row, so the cycle is parallel and gives the same bits with any
//! thread count, where Gauss–Seidel or ILU sweeps are sequential. The pressure matrix is an M-matrix
//! (positive diagonal, non-positive off-diagonals, weakly diagonally dominant, strictly so next to the
//! free surface), not symmetric because of the Neumann rows of the boundary particles: BiCGSTAB does not
//! need a symmetric preconditioner, so R need not be Pᵀ.
//!
//! The number of cycles the Krylov method needs is close to independent of the resolution, where ILU(0)
//! needs about twice the iterations for half the spacing (docs/benchmarks.md).

mod carry;

use super::aggregation::aggregate_by_cells;
use super::dense_lu::DenseLu;
use super::parallel::{dot, tasks};
use super::sparse_matrix::SparseMatrix;
use super::sparse_product::{self, CsrMatrix};
use nalgebra::Vector2;
use rayon::prelude::*;

/// How the hierarchy is built and cycled.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MultigridSettings {
    /// Side of the aggregation cells on the finest level (m).
    pub first_cell: f64,
    /// Growth of the cell side from one level to the next.
    pub coarsening: f64,
    /// A level with at most this many unknowns is solved directly.
    pub coarsest_size: usize,
    /// Damped-Jacobi sweeps before and after the coarse correction.
    pub sweeps: usize,
}

/// `Multigrid::carried_over`'s mark of an unknown that the hierarchy's matrix did not have.
pub const NOT_CARRIED: u32 = u32::MAX;

/// One level of the hierarchy above the finest: how to reach it from the level below.
#[derive(Clone)]
struct Level {
    /// ω of the level below's Jacobi smoother, and ω / aᵢᵢ of each of its rows.
    omega: f64,
    smoother_weight: Vec<f64>,
    /// P: level below × this level.
    prolongator: CsrMatrix,
    /// R = Pᵀ.
    restrictor: CsrMatrix,
    /// A_c = R A P, this level's operator.
    matrix: SparseMatrix,
}

/// The hierarchy of one pressure matrix.
pub struct Multigrid {
    levels: Vec<Level>,
    /// The row balance S of the finest level (one per row of the matrix it was built on; empty with
    /// no level above the finest).
    fine_balance: Vec<f64>,
    /// The points of the first coarse level's unknowns (the first aggregates' centroids) and the side
    /// of the cells that aggregate them.
    first_coarse: (Vec<Vector2<f64>>, f64),
    coarsest: DenseLu,
    settings: MultigridSettings,
}

/// Entries of a prolongator row below this fraction of its largest are dropped (the row rescaled to
/// keep its sum): on the Greenhow & Lin pressure system the set-up fell from 13.8 to 9.1 ms at dx 5 mm
/// and from 49.6 to 32.4 ms at 2.5 mm with the same iterations (6–7 and 7–8; 0.1 and 0.2 were no faster
/// and took up to 10), examples/pressure_solvers.rs.
const PROLONGATOR_TRUNCATION: f64 = 0.05;

/// The row scaling S of the finest level: rows whose diagonal is below `BALANCE_THRESHOLD` × the mean
/// diagonal are scaled up to that, the others left alone.
fn row_balance(a: &SparseMatrix) -> Vec<f64> {
    let mean =
        super::parallel::ordered_sum(a.rows(), |i| a.diagonal[i].abs()) / a.rows().max(1) as f64;
    a.diagonal
        .par_iter()
        .map(|&d| {
            if d.abs() > 0.0 && d.abs() < BALANCE_THRESHOLD * mean {
                BALANCE_THRESHOLD * mean / d.abs()
            } else {
                1.0
            }
        })
        .collect()
}

/// See [`row_balance`]. Greenhow & Lin to 0.04 s at dx = 5 mm, PPE iterations per step: 9.4 with no
/// scaling, 7.8 / 7.2 / 7.4 with the small rows raised to 0.3 / 0.1 / 0.03 × the mean, 17.6 with them
/// raised to the mean itself; the step at t = 7.8 ms that diverged unscaled at dx = 2.5 mm took 7.6.
const BALANCE_THRESHOLD: f64 = 0.1;

/// Power iterations for the spectral radius of D⁻¹A on the finest level, and on each level above it.
/// With four everywhere (the reference drop to 1.45 s), 32 iterations found a λ a median 1.28 times
/// (1.24–1.40) the four-iteration estimate on the finest level and up to 3.2 times on the coarse levels,
/// where a splash or a drop on the body gives a coarse row that dominates the spectrum: an ω too large
/// for that mode, a V-cycle that amplifies it, and solves of 1 400 BiCGSTAB iterations at t = 1.44 s.
/// The coarse levels (~1/16 of the unknowns and fewer) cost little more with 24.
const POWER_ITERATIONS: usize = 8;
const COARSE_POWER_ITERATIONS: usize = 24;

/// The Jacobi weights ω / aᵢᵢ with ω = 4 / (3 λ), λ the spectral radius of D⁻¹A estimated by
/// `iterations` power iterations ([`POWER_ITERATIONS`], [`COARSE_POWER_ITERATIONS`]) from a fixed
/// start (so the same bits on every run), and 1.1× that, the estimate coming from below. Gershgorin's bound maxᵢ Σⱼ |aᵢⱼ| / |aᵢᵢ| is 2 on the finest level
/// against λ ≈ 1.3 there (G&L at dx 5 mm), and on the Galerkin operators above, whose off-diagonals are
/// not all negative, several times λ (17 against 1.8): too small an ω, and coarse levels that hardly
/// smooth (18 BiCGSTAB iterations at dx 5 mm with Gershgorin's bound, 7 with this estimate).
fn jacobi_weights(a: &SparseMatrix, iterations: usize) -> (f64, Vec<f64>) {
    let n = a.rows();
    let inverse_diagonal: Vec<f64> = a
        .diagonal
        .par_iter()
        .map(|&d| if d != 0.0 { 1.0 / d } else { 0.0 })
        .collect();
    let mut v: Vec<f64> = (0..n)
        .map(|i| 1.0 + 0.5 * ((i as f64) * 0.618_033_988_75).fract())
        .collect();
    let mut v_norm_squared = dot(&v, &v);
    let mut av = vec![0.0; n];
    let mut lambda = 0.0;
    // v is normalised only when its norm strays far from 1 (it grows as λᵏ): an iteration is then
    // one pass over the rows, the product, its scaling and its norm together.
    for _ in 0..iterations {
        let norm_squared = a.scaled_multiply_with_norm(&v, &inverse_diagonal, &mut av);
        if norm_squared == 0.0 || v_norm_squared == 0.0 {
            break;
        }
        lambda = (norm_squared / v_norm_squared).sqrt();
        std::mem::swap(&mut v, &mut av);
        v_norm_squared = norm_squared;
        if !(1e-100..=1e100).contains(&v_norm_squared) {
            let norm = v_norm_squared.sqrt();
            tasks(&mut v).for_each(|x| *x /= norm);
            v_norm_squared = dot(&v, &v);
        }
    }
    let lambda = 1.1 * lambda;
    let omega = if lambda > 0.0 {
        4.0 / (3.0 * lambda)
    } else {
        1.0
    };
    let weights = inverse_diagonal.par_iter().map(|d| omega * d).collect();
    (omega, weights)
}

impl Multigrid {
    /// The hierarchy of `a`, whose row i is the unknown at `points[i]`.
    pub fn build(a: &SparseMatrix, points: &[Vector2<f64>], settings: &MultigridSettings) -> Self {
        assert_eq!(points.len(), a.rows(), "one point per unknown");
        let mut levels: Vec<Level> = Vec::new();
        let start = (points.to_vec(), settings.first_cell);
        let (fine_balance, first_coarse) = grow(a, &mut levels, start, settings)
            .unwrap_or((Vec::new(), (Vec::new(), settings.first_cell)));
        let coarsest = DenseLu::factor(levels.last().map_or(a, |l| &l.matrix));
        Self {
            levels,
            fine_balance,
            first_coarse,
            coarsest,
            settings: *settings,
        }
    }

    /// Unknowns of each level, finest first.
    pub fn level_sizes(&self, fine: &SparseMatrix) -> Vec<usize> {
        std::iter::once(fine.rows())
            .chain(self.levels.iter().map(|l| l.matrix.rows()))
            .collect()
    }

    /// Σ non-zeros of all levels / non-zeros of the finest: the memory and work of a cycle relative to
    /// a product with the finest matrix.
    pub fn operator_complexity(&self, fine: &SparseMatrix) -> f64 {
        let coarse: usize = self.levels.iter().map(|l| l.matrix.non_zeros()).sum();
        (fine.non_zeros() + coarse) as f64 / fine.non_zeros().max(1) as f64
    }

    /// z = M⁻¹ r: one V-cycle on A z = r from z = 0, `fine` being the matrix the hierarchy was built on.
    pub fn apply(&self, fine: &SparseMatrix, r: &[f64], z: &mut [f64]) {
        self.cycle(0, fine, r, z);
    }

    fn cycle(&self, level: usize, a: &SparseMatrix, b: &[f64], x: &mut [f64]) {
        let Some(next) = self.levels.get(level) else {
            self.coarsest.solve(b, x);
            return;
        };
        let n = b.len();
        let w = &next.smoother_weight;
        // First sweep from x = 0: x = ω D⁻¹ b.
        tasks(x)
            .zip(b)
            .zip(w)
            .for_each(|((xi, bi), wi)| *xi = wi * bi);
        // Each sweep x ← x + ω D⁻¹ (b − A x) and each residual is one pass over the rows
        // (`SparseMatrix::jacobi_sweep`, `SparseMatrix::residual`): the bits of a product, a
        // subtraction and an update, in a third of the passes.
        let mut scratch = vec![0.0; n];
        for _ in 1..self.settings.sweeps {
            smooth(a, b, w, x, &mut scratch);
        }
        a.residual(b, x, &mut scratch);
        let mut coarse_b = vec![0.0; next.matrix.rows()];
        next.restrictor.multiply(&scratch, &mut coarse_b);
        let mut coarse_x = vec![0.0; next.matrix.rows()];
        self.cycle(level + 1, &next.matrix, &coarse_b, &mut coarse_x);
        next.prolongator.multiply_add(&coarse_x, x);
        for _ in 0..self.settings.sweeps {
            smooth(a, b, w, x, &mut scratch);
        }
    }
}

/// Coarsens from the last of `levels` (from `a` while there is none) until at most
/// `settings.coarsest_size` unknowns remain, the unknowns of the level to coarsen at `points` and the
/// aggregation cells of side `cell` there (×`settings.coarsening` per level). When it coarsens `a`
/// itself, it returns the finest level's row balance and the first coarse level's points and cell.
fn grow(
    a: &SparseMatrix,
    levels: &mut Vec<Level>,
    (mut points, mut cell): (Vec<Vector2<f64>>, f64),
    settings: &MultigridSettings,
) -> Option<FinestLevel> {
    let mut finest_level = None;
    loop {
        let current = levels.last().map_or(a, |l| &l.matrix);
        let n = current.rows();
        if n <= settings.coarsest_size || levels.len() >= 16 {
            break;
        }
        let aggregates = aggregate_by_cells(&points, cell);
        cell *= settings.coarsening;
        let coarse = aggregates.count();
        if coarse as f64 > 0.8 * n as f64 {
            // Too few unknowns per cell to coarsen here (a thin film): grow the cells and retry.
            continue;
        }
        let finest = levels.is_empty();
        let iterations = if finest {
            POWER_ITERATIONS
        } else {
            COARSE_POWER_ITERATIONS
        };
        let (omega, smoother_weight) = jacobi_weights(current, iterations);
        let prolongator = sparse_product::smoothed_prolongator(
            current,
            &aggregates.aggregate_of,
            coarse,
            omega,
            PROLONGATOR_TRUNCATION,
        );
        // R = Pᵀ S: the Galerkin operator of S A, the rows balanced (see the module doc).
        let mut restrictor = prolongator.transpose();
        let mut balance = Vec::new();
        if finest {
            balance = row_balance(current);
            for (v, &c) in restrictor.value.iter_mut().zip(&restrictor.column) {
                *v *= balance[c as usize];
            }
        }
        let ap = sparse_product::multiply(CsrMatrix::of_square(current), prolongator.view());
        let matrix = sparse_product::multiply(restrictor.view(), ap.view()).into_square();
        levels.push(Level {
            omega,
            smoother_weight,
            prolongator,
            restrictor,
            matrix,
        });
        points = aggregates.centroid;
        if finest {
            finest_level = Some((balance, (points.clone(), cell)));
        }
    }
    finest_level
}

/// What [`grow`] records of the finest level: its row balance S, and the points and cell side of the
/// first coarse level's unknowns.
type FinestLevel = (Vec<f64>, (Vec<Vector2<f64>>, f64));

/// One damped-Jacobi sweep of `x` in place, through `scratch` (Jacobi reads the old x in every row).
fn smooth(a: &SparseMatrix, b: &[f64], w: &[f64], x: &mut [f64], scratch: &mut [f64]) {
    a.jacobi_sweep(b, x, w, scratch);
    tasks(x).zip(&*scratch).for_each(|(xi, si)| *xi = *si);
}
