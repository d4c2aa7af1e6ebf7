//! The fluid's load on the body: −∮ p n dΓ from the pressure field, the reactions of the viscous and
//! contact forces on the fluid, and Newton's law of a free body closed through its added mass.

use super::assembly::{PressureSystem, NOT_AN_UNKNOWN};
use super::boundary_rows::BodyFrame;
use crate::solver::neighbour_search::NeighbourLists;
use crate::solver::parallel::ordered_sum;
use nalgebra::{Matrix2, Vector2};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Hydrodynamic load on the body per metre of span: fluid on body, gravity excluded.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct BodyLoad {
    /// −∮ p n dΓ, N/m.
    pub pressure: Vector2<f64>,
    /// Viscous part (pairwise viscous forces of the fluid on the body particles), N/m.
    pub viscous: Vector2<f64>,
    /// Torque about the centre, N·m/m, counter-clockwise.
    pub torque: f64,
    /// The pressure part as the sum of the symmetric pair forces of the fluid on the body particles
    /// ([`PairwiseBodyForce`]), N/m: measured beside `pressure` with `probes.pairwise_force` (and the
    /// pressure part itself with `numerics.body_force = "pairwise"`), zero otherwise.
    #[serde(default)]
    pub pressure_pairwise: Vector2<f64>,
}

impl BodyLoad {
    pub fn total(&self) -> Vector2<f64> {
        self.pressure + self.viscous
    }
}

/// The body's surface as the outer ring of body particles (layer 0), each standing for an arc
/// ΔΓ = 2πr / (ring particles).
pub struct BodySurface {
    ring: Vec<usize>,
    arc: f64,
    radius: f64,
}

impl BodySurface {
    /// The ring of `layers` (layer 0 from `body_start` on); the ring particles marked in `dry` (one
    /// flag per body particle, or none) are in air and left out of the load: their arcs carry p = 0.
    pub fn new(layers: &[u8], body_start: usize, radius: f64, dry: &[bool]) -> Self {
        let ring: Vec<usize> = (body_start..layers.len())
            .filter(|&w| layers[w] == 0)
            .collect();
        let arc = 2.0 * PI * radius / ring.len().max(1) as f64;
        let ring = ring
            .into_iter()
            .filter(|&w| dry.get(w - body_start) != Some(&true))
            .collect();
        Self { ring, arc, radius }
    }

    /// F = −Σ p_s n ΔΓ over the ring, with the pressure of a ring particle (at r − dx/2 from the centre)
    /// carried to the surface by the Neumann gradient: p_s = p_w + ρ₀ (g − a_w)·n (r − |x_w − x_c|).
    /// `field` holds one value per unknown of `system`; `gma(w)` is the g − a_w the field was solved with.
    pub fn force(
        &self,
        system: &PressureSystem,
        field: &[f64],
        normals: &[Vector2<f64>],
        frame: &BodyFrame,
        rest_density: f64,
        gma: &dyn Fn(usize) -> Vector2<f64>,
    ) -> Vector2<f64> {
        let mut f = Vector2::zeros();
        for &w in &self.ring {
            let u = system.unknown_of[w];
            if u == NOT_AN_UNKNOWN {
                continue;
            }
            let normal = normals[w];
            // An exposed ring particle (dry: see `assembly::PoissonInputs::exposed_from`) has no
            // Neumann lever and no gradient to carry its given pressure along.
            let lever = if system.neumann_lever[u as usize] == Vector2::zeros() {
                0.0
            } else {
                self.radius - frame.offsets[w - frame.body_start].norm()
            };
            let p_surface = field[u as usize] + rest_density * gma(w).dot(&(normal * lever));
            f -= normal * (p_surface * self.arc);
        }
        f
    }
}

/// The body's pressure load as the reaction of the momentum-conserving pair forces between fluid and
/// body particles: the pressure force of body particle w on fluid particle i is −Vᵢ V_w (pᵢ + p_w) ∇ᵢW̃ᵢw
/// (Monaghan 1992's symmetric form, with the pressure-gradient kernel), so the body feels
/// F = Σᵢ Σ_w Vᵢ V_w (pᵢ + p_w) ∇ᵢW̃ᵢw. Every pair acts equally and oppositely on fluid and body, so the
/// fluid's momentum and the body's change together, whatever the discretisation error of either.
pub struct PairwiseBodyForce {
    /// (fluid i, body particle w, Vᵢ V_w ∇ᵢW̃ᵢw).
    pairs: Vec<(u32, u32, Vector2<f64>)>,
}

impl PairwiseBodyForce {
    /// The pairs of `neighbours` (of each fluid particle among all) with a body particle (index ≥ `body_start`).
    pub fn new(
        neighbours: &NeighbourLists,
        fluid_count: usize,
        body_start: usize,
        volume: f64,
    ) -> Self {
        let mut pairs = Vec::new();
        for i in 0..fluid_count {
            for nb in neighbours.of(i) {
                if nb.j as usize >= body_start {
                    let weight = nb.r_ij() * (nb.dw_gradient() * volume * volume);
                    pairs.push((i as u32, nb.j, weight));
                }
            }
        }
        Self { pairs }
    }

    /// F for the pressure `pressure(k)` of each particle k (summed in a fixed order).
    pub fn force(&self, pressure: impl Fn(usize) -> f64) -> Vector2<f64> {
        let mut f = Vector2::zeros();
        for &(i, w, weight) in &self.pairs {
            f += weight * (pressure(i as usize) + pressure(w as usize));
        }
        f
    }
}

/// −Σᵢ ρ₀ Vᵢ aᵢ over the fluid particles: the reaction on the body of the part `part` of the fluid's
/// acceleration that the body particles cause (summed in a fixed order).
pub fn reaction_on_body(part: &[Vector2<f64>], rest_density: f64, volume: f64) -> Vector2<f64> {
    let nf = part.len();
    let fx = ordered_sum(nf, |i| -rest_density * volume * part[i].x);
    let fy = ordered_sum(nf, |i| -rest_density * volume * part[i].y);
    Vector2::new(fx, fy)
}

/// The torque of the viscous reaction about the centre, Σᵢ rᵢ × (−ρ₀ Vᵢ aᵢ^visc), N·m/m.
pub fn viscous_torque(
    viscous_from_body: &[Vector2<f64>],
    positions: &[Vector2<f64>],
    center: Vector2<f64>,
    rest_density: f64,
    volume: f64,
) -> f64 {
    ordered_sum(viscous_from_body.len(), |i| {
        let r = positions[i] - center;
        let f = -viscous_from_body[i] * (rest_density * volume);
        r.x * f.y - r.y * f.x
    })
}

/// The added-mass matrix from the forces of the pressure responses to unit accelerations along x and y,
/// M = −[F(pₓ) F(p_y)], made physical (see [`physical_added_mass`]).
pub fn added_mass_from_responses(response_forces: [Vector2<f64>; 2]) -> Matrix2<f64> {
    let added = Matrix2::new(
        -response_forces[0].x,
        -response_forces[1].x,
        -response_forces[0].y,
        -response_forces[1].y,
    );
    // The added mass of a body is symmetric positive semi-definite. With only a few ring particles wet
    // (a light cylinder at the surface) the discrete response can lose that (the carry of the ring
    // pressure to the surface dominates), and a negative eigenvalue near −m would make the coupling blow
    // up: use the symmetric part with its negative eigenvalues set to zero.
    physical_added_mass(added)
}

/// The nearest symmetric positive semi-definite matrix (in the Frobenius norm) to `m`.
pub fn physical_added_mass(m: Matrix2<f64>) -> Matrix2<f64> {
    let symmetric = (m + m.transpose()) * 0.5;
    let eigen = symmetric.symmetric_eigen();
    let clipped = eigen.eigenvalues.map(|l| l.max(0.0));
    eigen.eigenvectors * Matrix2::from_diagonal(&clipped) * eigen.eigenvectors.transpose()
}
