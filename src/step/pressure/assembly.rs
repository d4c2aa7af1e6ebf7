//! Assembly of the pressure Poisson system of the projection step.
//!
//! Unknowns are the pressures of the fluid particles not on the free surface (p = 0 there, a Dirichlet
//! condition) and of the boundary particles that have fluid within reach.
//!
//! Fluid row i (Cummins & Rudman 1999 Laplacian with ρᵢ = ρⱼ = ρ₀, times ρ₀):
//!   Σⱼ aᵢⱼ (pᵢ − pⱼ) = −ρ₀ (∇·u*)ᵢ/Δt − γ (ρ₀ − ρᵢ)/Δt²,
//!   aᵢⱼ = −2 Vⱼ rᵢⱼ·∇Wᵢⱼ / (rᵢⱼ² + η²) ≥ 0,
//! the second source being the optional density-invariant term of Shao & Lo (2003).
//!
//! Boundary row w (the Neumann condition ∂p/∂n = ρ₀ (g − a_w)·n in the extrapolated form of
//! Adami, Hu & Adams 2012, J. Comput. Phys. 231:7057, eq. 27):
//!   p_w − Σ_f W_wf p_f / Σ_f W_wf = ρ₀ (g − a_w)·Σ_f W_wf (x_w − x_f) / Σ_f W_wf.

use crate::solver::neighbour_search::NeighbourLists;
use crate::solver::sparse_matrix::SparseMatrix;
use nalgebra::Vector2;
use rayon::prelude::*;

/// Marks a particle that is not an unknown of the system.
pub const NOT_AN_UNKNOWN: u32 = u32::MAX;

/// What the assembly reads.
#[derive(Clone, Copy)]
pub struct PoissonInputs<'a> {
    pub fluid_count: usize,
    pub particle_count: usize,
    /// Neighbours of each fluid particle among all particles.
    pub fluid_neighbours: &'a NeighbourLists,
    /// Neighbours of each boundary particle among the fluid particles.
    pub boundary_neighbours: &'a NeighbourLists,
    /// Fluid particles whose pressure is given (the free surface), not solved for.
    pub dirichlet: &'a [bool],
    /// ∇·u* of each fluid particle.
    pub divergence: &'a [f64],
    /// Summation density of each fluid particle, scaled so that the initial lattice gives ρ₀ (and set to ρ₀
    /// where the density-invariant source is not wanted).
    pub density: &'a [f64],
    pub rest_density: f64,
    /// Particle volume V = dx².
    pub volume: f64,
    /// η² of the Laplacian's regularisation.
    pub eta_squared: f64,
    pub dt: f64,
    /// γ of the density-invariant source.
    pub density_invariance: f64,
    /// The given pressure of each fluid particle where `dirichlet` is set.
    pub dirichlet_pressure: &'a [f64],
    /// ∇p of each fluid particle at the last step, for the linear-consistency correction of the
    /// Laplacian; `None` leaves the Laplacian uncorrected.
    pub previous_gradient: Option<&'a [Vector2<f64>]>,
    /// Boundary particles from this index on (the body's, with `numerics.body_separation`; else
    /// `particle_count`) whose fluid neighbours all have a given pressure are exposed: no water presses
    /// on them with a Neumann condition, so they take the given pressures' mean and no lever.
    pub exposed_from: usize,
}

/// The assembled system, with the map between particles and unknowns.
#[derive(Default)]
pub struct PressureSystem {
    pub matrix: SparseMatrix,
    pub rhs: Vec<f64>,
    /// Unknown index of each particle, or `NOT_AN_UNKNOWN`.
    pub unknown_of: Vec<u32>,
    /// Particle index of each unknown.
    pub particle_of: Vec<u32>,
    /// For each unknown that is a boundary particle: Σ_f W_wf (x_w − x_f)/Σ_f W_wf, which the right-hand side
    /// multiplies by ρ₀(g − a_w). Zero for fluid unknowns.
    pub neumann_lever: Vec<Vector2<f64>>,
}

impl PressureSystem {
    /// The right-hand side for the given (g − a) of each boundary particle: rows carry their sources
    /// and known free-surface pressures when `with_fluid_sources` (leave them out for the response to a
    /// unit body acceleration), boundary rows add ρ₀ (g − a_w)·lever.
    pub fn right_hand_side(
        &self,
        fluid_count: usize,
        rest_density: f64,
        with_fluid_sources: bool,
        g_minus_a: impl Fn(usize) -> Vector2<f64> + Sync,
    ) -> Vec<f64> {
        (0..self.rhs.len())
            .into_par_iter()
            .map(|u| {
                let particle = self.particle_of[u] as usize;
                if particle >= fluid_count {
                    let known = if with_fluid_sources { self.rhs[u] } else { 0.0 };
                    known + rest_density * g_minus_a(particle).dot(&self.neumann_lever[u])
                } else if with_fluid_sources {
                    self.rhs[u]
                } else {
                    0.0
                }
            })
            .collect()
    }
}

/// Assembles the system. Boundary rows' right-hand sides are left at zero: build the full one with
/// [`PressureSystem::right_hand_side`] for the accelerations of the step.
///
/// Two parallel passes over the rows: the first counts each row's entries, the second writes them
/// straight into the matrix's arrays, sized once. Rows built into per-task buffers and joined cost
/// 8.7 ms of which 6.5 ms was the join and the page faults of its fresh memory (dx = 5 mm, 415 k
/// entries, one thread); the assembly pass of a step (two assemblies) took 18.4 ms that way, 7.7 ms
/// with glibc's allocator told never to return memory, and takes 8.1 ms with the two passes.
pub fn assemble(inputs: &PoissonInputs) -> PressureSystem {
    let (unknown_of, particle_of) = number_unknowns(inputs);
    let unknowns = particle_of.len();
    // Pass 1: entries per row (the diagonal and the off-diagonals).
    let lengths: Vec<usize> = (0..unknowns)
        .into_par_iter()
        .with_min_len(ROW_CHUNK)
        .map(|u| {
            let mut count = 1;
            row(inputs, &unknown_of, particle_of[u] as usize, |_, _| {
                count += 1
            });
            count
        })
        .collect();
    let mut row_start = Vec::with_capacity(unknowns + 1);
    row_start.push(0);
    let mut total = 0;
    for &l in &lengths {
        total += l;
        row_start.push(total);
    }
    // Pass 2: each task writes its rows into its own stretch of the arrays.
    let mut column = vec![0u32; total];
    let mut value = vec![0.0; total];
    let mut diagonal = vec![0.0; unknowns];
    let mut rhs = vec![0.0; unknowns];
    let mut neumann_lever = vec![Vector2::zeros(); unknowns];
    let mut stretches = Vec::with_capacity(unknowns.div_ceil(ROW_CHUNK));
    {
        let (mut columns_left, mut values_left) = (column.as_mut_slice(), value.as_mut_slice());
        let mut rows_left = (
            diagonal.as_mut_slice(),
            rhs.as_mut_slice(),
            neumann_lever.as_mut_slice(),
        );
        for lo in (0..unknowns).step_by(ROW_CHUNK) {
            let hi = (lo + ROW_CHUNK).min(unknowns);
            let entries = row_start[hi] - row_start[lo];
            let (c, c_rest) = std::mem::take(&mut columns_left).split_at_mut(entries);
            let (v, v_rest) = std::mem::take(&mut values_left).split_at_mut(entries);
            let (d, d_rest) = std::mem::take(&mut rows_left.0).split_at_mut(hi - lo);
            let (b, b_rest) = std::mem::take(&mut rows_left.1).split_at_mut(hi - lo);
            let (l, l_rest) = std::mem::take(&mut rows_left.2).split_at_mut(hi - lo);
            stretches.push((lo, c, v, d, b, l));
            (columns_left, values_left) = (c_rest, v_rest);
            rows_left = (d_rest, b_rest, l_rest);
        }
    }
    stretches
        .into_par_iter()
        .for_each(|(lo, columns, values, diagonals, rhs, levers)| {
            let mut at = 0;
            for offset in 0..diagonals.len() {
                let u = lo + offset;
                let first = at;
                columns[at] = u as u32;
                at += 1;
                let (d, b, lever) = row(inputs, &unknown_of, particle_of[u] as usize, |c, v| {
                    columns[at] = c;
                    values[at] = v;
                    at += 1;
                });
                values[first] = d;
                diagonals[offset] = d;
                rhs[offset] = b;
                levers[offset] = lever;
                debug_assert_eq!(at - first, lengths[u], "pass 2 wrote what pass 1 counted");
            }
        });
    PressureSystem {
        matrix: SparseMatrix {
            row_start,
            column,
            value,
            diagonal,
        },
        rhs,
        unknown_of,
        particle_of,
        neumann_lever,
    }
}

/// Row of particle `p` (fluid or boundary), its entries given to `entry`.
#[inline(always)]
fn row<F: FnMut(u32, f64)>(
    inputs: &PoissonInputs,
    unknown_of: &[u32],
    p: usize,
    entry: F,
) -> (f64, f64, Vector2<f64>) {
    if p < inputs.fluid_count {
        fluid_row(inputs, unknown_of, p, entry)
    } else {
        boundary_row(inputs, unknown_of, p, entry)
    }
}

/// Rows per task of the assembly.
const ROW_CHUNK: usize = 256;

/// Unknowns: the fluid particles not on the free surface, then the boundary particles with fluid in
/// reach. Returns the unknown of each particle and the particle of each unknown.
fn number_unknowns(inputs: &PoissonInputs) -> (Vec<u32>, Vec<u32>) {
    let nf = inputs.fluid_count;
    let n = inputs.particle_count;
    let mut unknown_of = vec![NOT_AN_UNKNOWN; n];
    let mut particle_of = Vec::with_capacity(n);
    for i in 0..nf {
        if !inputs.dirichlet[i] {
            unknown_of[i] = particle_of.len() as u32;
            particle_of.push(i as u32);
        }
    }
    for w in nf..n {
        if !inputs.boundary_neighbours.of(w - nf).is_empty() {
            unknown_of[w] = particle_of.len() as u32;
            particle_of.push(w as u32);
        }
    }
    (unknown_of, particle_of)
}

/// The off-diagonal entries of fluid row `p` (given to `entry` as column and value, in the order of
/// the row), and its diagonal, right-hand side and (zero) lever: Σⱼ aᵢⱼ (pᵢ − pⱼ) = −ρ₀ (∇·u*)ᵢ/Δt +
/// Σ_known aᵢⱼ pⱼ [+ ∇pⁿ⁻¹·Σⱼ aᵢⱼ rᵢⱼ] [− γ (ρ₀ − ρᵢ)/Δt²].
fn fluid_row(
    inputs: &PoissonInputs,
    unknown_of: &[u32],
    p: usize,
    entry: impl FnMut(u32, f64),
) -> (f64, f64, Vector2<f64>) {
    let unknown = |j: usize| unknown_of[j];
    fluid_row_with(inputs, &unknown, p, inputs.dirichlet_pressure, entry)
}

/// [`fluid_row`] with the unknown of each particle from `unknown_of` and the known pressures from
/// `known_pressure` (of the fluid particles that are not unknowns).
#[inline(always)]
fn fluid_row_with(
    inputs: &PoissonInputs,
    unknown_of: &impl Fn(usize) -> u32,
    p: usize,
    known_pressure: &[f64],
    mut entry: impl FnMut(u32, f64),
) -> (f64, f64, Vector2<f64>) {
    let nf = inputs.fluid_count;
    let mut diag = 0.0;
    let mut known = 0.0;
    let mut linear_bias = Vector2::zeros();
    for nb in inputs.fluid_neighbours.of(p) {
        let a = laplacian_weight(inputs, nb);
        diag += a;
        linear_bias += nb.r_ij() * a;
        let j = nb.j as usize;
        let col = unknown_of(j);
        if col != NOT_AN_UNKNOWN {
            entry(col, -a);
        } else if j < nf {
            known += a * known_pressure[j];
        }
    }
    let dt = inputs.dt;
    let mut b = -inputs.rest_density * inputs.divergence[p] / dt + known;
    if let Some(gradient) = inputs.previous_gradient {
        // For a linear field the row gives Σⱼ aᵢⱼ (pᵢ − pⱼ) = ∇p·Σⱼ aᵢⱼ rᵢⱼ, not 0, where the support is
        // cut (below the free surface): remove that bias with last step's ∇p.
        b += gradient[p].dot(&linear_bias);
    }
    if inputs.density_invariance > 0.0 {
        b -= inputs.density_invariance * (inputs.rest_density - inputs.density[p]) / (dt * dt);
    }
    (diag, b, Vector2::zeros())
}

/// The pressure fluid row `p`'s equation would give particle `p` with every neighbour at `pressure`
/// (one value per particle): pᵢ = (bᵢ + Σⱼ aᵢⱼ pⱼ) / Σⱼ aᵢⱼ, one Jacobi update of the row. For a
/// particle whose pressure is given (separated water at p = 0) its sign is the sign of the row's
/// multiplier: positive, the water there would be pressed, not pulled, were it left free.
pub fn row_pressure(inputs: &PoissonInputs, p: usize, pressure: &[f64]) -> f64 {
    let all_known = |_: usize| NOT_AN_UNKNOWN;
    let mut pulled = 0.0;
    let (diagonal, b, _) = fluid_row_with(inputs, &all_known, p, pressure, |_, _| {});
    for nb in inputs.fluid_neighbours.of(p) {
        if nb.j as usize >= inputs.fluid_count {
            // Boundary neighbours are not in `fluid_row`'s known sum (their rows are unknowns).
            pulled += laplacian_weight(inputs, nb) * pressure[nb.j as usize];
        }
    }
    if diagonal > 0.0 {
        (b + pulled) / diagonal
    } else {
        0.0
    }
}

/// aᵢⱼ = −2 Vⱼ rᵢⱼ·∇Wᵢⱼ / (rᵢⱼ² + η²) of one pair.
#[inline(always)]
fn laplacian_weight(
    inputs: &PoissonInputs,
    nb: &crate::solver::neighbour_search::Neighbour,
) -> f64 {
    let r_sq = nb.r_ij().norm_squared();
    -2.0 * inputs.volume * r_sq * nb.dw() / (r_sq + inputs.eta_squared)
}

/// The entries of boundary row `p` (given to `entry`), its unit diagonal, the known part of its
/// right-hand side (Dirichlet neighbours) and its lever Σ_f W_wf (x_w − x_f) / Σ_f W_wf.
fn boundary_row(
    inputs: &PoissonInputs,
    unknown_of: &[u32],
    p: usize,
    mut entry: impl FnMut(u32, f64),
) -> (f64, f64, Vector2<f64>) {
    let list = inputs.boundary_neighbours.of(p - inputs.fluid_count);
    let total: f64 = list.iter().map(|nb| nb.w()).sum();
    let mut lever = Vector2::zeros();
    let mut known_boundary = 0.0;
    // Where the water has left the body (every fluid neighbour given, p = 0 where it separated), the
    // extrapolation p_w = p_f + ρ₀ (g − a_w)·(x_w − x_f) would press with ρ₀ |g − a| dx on a dry surface:
    // a load proportional to the body's own acceleration, a spurious added mass of ±ρ₀ dx/2 per unit arc
    // that a light body (m comparable to it) cannot carry.
    let exposed = p >= inputs.exposed_from
        && list
            .iter()
            .all(|nb| unknown_of[nb.j as usize] == NOT_AN_UNKNOWN);
    if exposed && total > 0.0 {
        let known = list
            .iter()
            .map(|nb| nb.w() * inputs.dirichlet_pressure[nb.j as usize]);
        return (1.0, known.sum::<f64>() / total, Vector2::zeros());
    }
    if total > 0.0 {
        for nb in list {
            let weight = nb.w() / total;
            lever += nb.r_ij() * weight;
            let col = unknown_of[nb.j as usize];
            if col != NOT_AN_UNKNOWN && weight != 0.0 {
                entry(col, -weight);
            } else {
                known_boundary += weight * inputs.dirichlet_pressure[nb.j as usize];
            }
        }
    }
    (1.0, known_boundary, lever)
}
