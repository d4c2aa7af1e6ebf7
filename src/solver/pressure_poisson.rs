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

use super::neighbour_search::NeighbourLists;
use super::sparse_matrix::SparseMatrix;
use nalgebra::Vector2;
use rayon::prelude::*;

/// Marks a particle that is not an unknown of the system.
pub const NOT_AN_UNKNOWN: u32 = u32::MAX;

/// What the assembly reads.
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
}

/// The assembled system, with the map between particles and unknowns.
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
pub fn assemble(inputs: &PoissonInputs) -> PressureSystem {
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
    let unknowns = particle_of.len();

    const ROW_CHUNK: usize = 256;
    type Chunk = (
        Vec<usize>,
        Vec<u32>,
        Vec<f64>,
        Vec<f64>,
        Vec<f64>,
        Vec<Vector2<f64>>,
    );
    let chunks: Vec<Chunk> = (0..unknowns.div_ceil(ROW_CHUNK))
        .into_par_iter()
        .map(|c| {
            let lo = c * ROW_CHUNK;
            let hi = (lo + ROW_CHUNK).min(unknowns);
            let mut lengths = Vec::with_capacity(hi - lo);
            let mut columns = Vec::with_capacity((hi - lo) * 40);
            let mut values = Vec::with_capacity((hi - lo) * 40);
            let mut diagonal = Vec::with_capacity(hi - lo);
            let mut rhs = Vec::with_capacity(hi - lo);
            let mut levers = Vec::with_capacity(hi - lo);
            for u in lo..hi {
                let p = particle_of[u] as usize;
                let before = columns.len();
                columns.push(u as u32);
                values.push(0.0);
                if p < nf {
                    let mut diag = 0.0;
                    let mut known = 0.0;
                    let mut linear_bias = Vector2::zeros();
                    for nb in inputs.fluid_neighbours.of(p) {
                        let r_sq = nb.r_ij.norm_squared();
                        let a = -2.0 * inputs.volume * r_sq * nb.dw / (r_sq + inputs.eta_squared);
                        diag += a;
                        linear_bias += nb.r_ij * a;
                        let j = nb.j as usize;
                        let col = unknown_of[j];
                        if col != NOT_AN_UNKNOWN {
                            columns.push(col);
                            values.push(-a);
                        } else if j < nf {
                            known += a * inputs.dirichlet_pressure[j];
                        }
                    }
                    values[before] = diag;
                    diagonal.push(diag);
                    let dt = inputs.dt;
                    let mut b = -inputs.rest_density * inputs.divergence[p] / dt + known;
                    if let Some(gradient) = inputs.previous_gradient {
                        // For a linear field the row gives Σⱼ aᵢⱼ (pᵢ − pⱼ) = ∇p·Σⱼ aᵢⱼ rᵢⱼ, not 0, where the
                        // support is cut (below the free surface): remove that bias with last step's ∇p.
                        b += gradient[p].dot(&linear_bias);
                    }
                    if inputs.density_invariance > 0.0 {
                        b -= inputs.density_invariance * (inputs.rest_density - inputs.density[p])
                            / (dt * dt);
                    }
                    rhs.push(b);
                    levers.push(Vector2::zeros());
                } else {
                    let list = inputs.boundary_neighbours.of(p - nf);
                    let total: f64 = list.iter().map(|nb| nb.w).sum();
                    let mut lever = Vector2::zeros();
                    let mut known_boundary = 0.0;
                    if total > 0.0 {
                        for nb in list {
                            let weight = nb.w / total;
                            lever += nb.r_ij * weight;
                            let col = unknown_of[nb.j as usize];
                            if col != NOT_AN_UNKNOWN && weight != 0.0 {
                                columns.push(col);
                                values.push(-weight);
                            } else {
                                known_boundary += weight * inputs.dirichlet_pressure[nb.j as usize];
                            }
                        }
                    }
                    values[before] = 1.0;
                    diagonal.push(1.0);
                    rhs.push(known_boundary);
                    levers.push(lever);
                }
                lengths.push(columns.len() - before);
            }
            (lengths, columns, values, diagonal, rhs, levers)
        })
        .collect();

    let mut matrix = SparseMatrix {
        row_start: Vec::with_capacity(unknowns + 1),
        column: Vec::new(),
        value: Vec::new(),
        diagonal: Vec::with_capacity(unknowns),
    };
    let mut rhs = Vec::with_capacity(unknowns);
    let mut neumann_lever = Vec::with_capacity(unknowns);
    matrix.row_start.push(0);
    for (lengths, columns, values, diagonal, b, levers) in chunks {
        let mut offset = *matrix.row_start.last().expect("row_start begins with 0");
        for l in lengths {
            offset += l;
            matrix.row_start.push(offset);
        }
        matrix.column.extend(columns);
        matrix.value.extend(values);
        matrix.diagonal.extend(diagonal);
        rhs.extend(b);
        neumann_lever.extend(levers);
    }
    PressureSystem {
        matrix,
        rhs,
        unknown_of,
        particle_of,
        neumann_lever,
    }
}

impl PressureSystem {
    /// Unknowns that no chain of couplings links to a given pressure: a cluster of fluid and boundary
    /// particles cut off from the free surface (a drop resting on the body, say), whose Neumann-only
    /// block is singular. Every row of a well-posed system reaches a row that sees a known pressure
    /// (strict diagonal dominance); the pattern is symmetric, so a search from those rows finds the rest.
    pub fn unanchored_particles(&self) -> Vec<usize> {
        let m = &self.matrix;
        let n = m.rows();
        let mut reached = vec![false; n];
        let mut queue = Vec::new();
        for u in 0..n {
            let mut off = 0.0;
            let mut diagonal = 0.0;
            for k in m.row_start[u]..m.row_start[u + 1] {
                if m.column[k] as usize == u {
                    diagonal = m.value[k];
                } else {
                    off += m.value[k].abs();
                }
            }
            if diagonal - off > 1e-9 * diagonal.abs() {
                reached[u] = true;
                queue.push(u);
            }
        }
        while let Some(u) = queue.pop() {
            for k in m.row_start[u]..m.row_start[u + 1] {
                let v = m.column[k] as usize;
                if !reached[v] {
                    reached[v] = true;
                    queue.push(v);
                }
            }
        }
        (0..n)
            .filter(|&u| !reached[u])
            .map(|u| self.particle_of[u] as usize)
            .collect()
    }
}
