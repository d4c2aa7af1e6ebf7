//! Pass 3: the prediction u* = uⁿ + Δt (g + ν∇²u + f_rep), everything but the pressure.

use super::StepContext;
use crate::scene::{FreeSurface, RepulsionPairs};
use crate::solver::neighbour_search::{Neighbour, NeighbourLists};
use nalgebra::Vector2;
use rayon::prelude::*;

/// The free-surface repulsion: the potential ½K(r₀ − r)² for r < r₀ on every pair with a free-surface
/// particle, with a dashpot on the pair's normal relative velocity.
#[derive(Clone, Copy, Debug)]
pub struct Repulsion {
    /// K, 1/s² (0: off).
    pub stiffness: f64,
    /// r₀, m.
    pub range: f64,
    /// c = ζ √(2K) between two fluid particles (both move: the relative oscillator has ω² = 2K).
    pub damping_fluid: f64,
    /// c = ζ 2√K against a boundary particle.
    pub damping_boundary: f64,
    /// It acts on every close pair, not only on pairs with a free-surface particle.
    pub all_pairs: bool,
    /// Index of the first body particle (the particle count without a body): pairs with a body
    /// particle act only with a free-surface particle in them, whatever `all_pairs` says.
    pub body_start: usize,
    /// r₀² (1 + 10⁻⁹): a pair with r² above it has r > r₀ however r rounds.
    range_squared_bound: f64,
}

impl Repulsion {
    pub fn new(settings: &FreeSurface, dx: f64, body_start: usize) -> Self {
        let k = settings.repulsion_stiffness;
        let zeta = settings.repulsion_damping;
        let range = settings.repulsion_range * dx;
        Self {
            stiffness: k,
            range,
            range_squared_bound: range * range * (1.0 + 1e-9),
            damping_fluid: zeta * (2.0 * k).sqrt(),
            damping_boundary: zeta * 2.0 * k.sqrt(),
            all_pairs: settings.repulsion_pairs == RepulsionPairs::All,
            body_start,
        }
    }

    pub fn is_on(&self) -> bool {
        self.stiffness > 0.0
    }

    /// The repulsion on fluid particle `i` from its neighbour `nb`: (K(r₀ − r) − c (uᵢ − uⱼ)·e) e with
    /// e = rᵢⱼ/r, on a pair closer than r₀ with a free-surface particle (or any, with `all_pairs`)
    /// (`free_surface` has one flag per fluid particle; `velocity` covers all particles); `None` when it
    /// does not act.
    #[inline]
    pub fn push(
        &self,
        nb: &Neighbour,
        velocity: &[Vector2<f64>],
        free_surface: &[bool],
        i: usize,
    ) -> Option<Vector2<f64>> {
        if !self.is_on() {
            return None;
        }
        let r_ij = nb.r_ij();
        let j = nb.j as usize;
        self.push_on_pair(r_ij, r_ij.norm_squared(), j, free_surface, i, || {
            velocity[i] - velocity[j]
        })
    }

    /// [`Self::push`] of a pair at rᵢⱼ = `r_ij` (|rᵢⱼ|² = `r_sq`) with uᵢ − uⱼ from `relative_velocity`,
    /// for a repulsion that is on. Most pairs lie beyond r₀: they are turned away on r² alone, before
    /// the square root, by a bound just above r₀² (so no pair with r < r₀ after rounding is lost, and
    /// the pairs it keeps take exactly the test and arithmetic of r itself).
    #[inline(always)]
    pub fn push_on_pair(
        &self,
        r_ij: Vector2<f64>,
        r_sq: f64,
        j: usize,
        free_surface: &[bool],
        i: usize,
        relative_velocity: impl FnOnce() -> Vector2<f64>,
    ) -> Option<Vector2<f64>> {
        if r_sq > self.range_squared_bound {
            return None;
        }
        let nf = free_surface.len();
        let surface_pair = free_surface[i] || (j < nf && free_surface[j]);
        if !(surface_pair || (self.all_pairs && j < self.body_start)) {
            return None;
        }
        let r = r_sq.sqrt();
        if !(r < self.range && r > 0.0) {
            return None;
        }
        let e = r_ij / r;
        let c = if j < nf {
            self.damping_fluid
        } else {
            self.damping_boundary
        };
        let closing = relative_velocity().dot(&e);
        Some(e * (self.stiffness * (self.range - r) - c * closing))
    }
}

/// The repulsion's part of each fluid particle's acceleration, Σⱼ [`Repulsion::push`] (for the energy
/// budget; the prediction sums it with the other terms).
pub fn repulsion_accelerations(
    neighbours: &NeighbourLists,
    velocity: &[Vector2<f64>],
    free_surface: &[bool],
    repulsion: &Repulsion,
) -> Vec<Vector2<f64>> {
    (0..free_surface.len())
        .into_par_iter()
        .map(|i| {
            let mut a = Vector2::zeros();
            for nb in neighbours.of(i) {
                if let Some(push) = repulsion.push(nb, velocity, free_surface, i) {
                    a += push;
                }
            }
            a
        })
        .collect()
}

/// The predicted velocities and the parts of the fluid's acceleration that body particles cause.
pub struct Prediction {
    /// u* of every particle: fluid particles as above; boundary particles take u + g Δt, which the
    /// Neumann condition's g − a_w then removes, leaving them at their own velocity (see
    /// `pressure::assembly`).
    pub velocity: Vec<Vector2<f64>>,
    /// Per fluid particle, the viscous acceleration from body particles (its reaction loads the body);
    /// empty without a body.
    pub viscous_from_body: Vec<Vector2<f64>>,
    /// Per fluid particle, the repulsion from body particles (counted with the pressure load); empty
    /// without a body.
    pub contact_from_body: Vec<Vector2<f64>>,
}

/// u*ᵢ = uᵢ + Δt [g + Σⱼ 2νᵢⱼ Vⱼ rᵢⱼ·∇Wᵢⱼ/(rᵢⱼ² + η²) (uᵢ − uⱼ) + Σⱼ (K(r₀ − r) − c (uᵢ − uⱼ)·e) e].
///
/// The viscous term is that of Morris, Fox & Zhu (1997, J. Comput. Phys. 136:214, eq. 30), with
/// νᵢⱼ = ν + ν_a between fluid particles and ν against boundary particles. The repulsion acts on pairs
/// with a free-surface particle; against a boundary particle it keeps splashes and sheets (whose pressure
/// is given, not solved) from passing through walls and the body. With no viscosity and no repulsion
/// the loop over neighbours is not run.
pub fn predict_velocities(
    ctx: &StepContext,
    neighbours: &NeighbourLists,
    velocity: &[Vector2<f64>],
    free_surface: &[bool],
    repulsion: &Repulsion,
    body_start: usize,
) -> Prediction {
    let nf = free_surface.len();
    let n = velocity.len();
    let with_body = body_start < n;
    let viscous_on = ctx.fluid_viscosity > 0.0;
    let g = ctx.gravity;
    let repulsion_on = repulsion.is_on();
    // 2 ν V, against a fluid and against a boundary particle: the leading factors of the viscous term,
    // in the order the term multiplies them.
    let viscous_factor_fluid = 2.0 * ctx.fluid_viscosity * ctx.volume;
    let viscous_factor_boundary = 2.0 * ctx.viscosity * ctx.volume;
    let parts: Vec<(Vector2<f64>, Vector2<f64>, Vector2<f64>)> = (0..nf)
        .into_par_iter()
        .map(|i| {
            let mut a = g;
            let mut viscous_body = Vector2::zeros();
            let mut contact_body = Vector2::zeros();
            if viscous_on || repulsion_on {
                let velocity_i = velocity[i];
                for nb in neighbours.of(i) {
                    let j = nb.j as usize;
                    let r_ij = nb.r_ij();
                    let r_sq = r_ij.norm_squared();
                    let relative = velocity_i - velocity[j];
                    if viscous_on {
                        let factor = if j < nf {
                            viscous_factor_fluid
                        } else {
                            viscous_factor_boundary
                        };
                        let f = factor * r_sq * nb.dw() / (r_sq + ctx.eta_squared);
                        let term = relative * f;
                        a += term;
                        if j >= body_start {
                            viscous_body += term;
                        }
                    }
                    if !repulsion_on {
                        continue;
                    }
                    let push = repulsion.push_on_pair(r_ij, r_sq, j, free_surface, i, || relative);
                    if let Some(push) = push {
                        a += push;
                        if j >= body_start {
                            contact_body += push;
                        }
                    }
                }
            }
            (a, viscous_body, contact_body)
        })
        .collect();
    let dt = ctx.dt;
    let mut predicted: Vec<Vector2<f64>> = Vec::with_capacity(n);
    predicted.extend((0..nf).map(|i| velocity[i] + parts[i].0 * dt));
    predicted.extend((nf..n).map(|w| velocity[w] + g * dt));
    let (viscous_from_body, contact_from_body) = if with_body {
        (
            parts.iter().map(|p| p.1).collect(),
            parts.iter().map(|p| p.2).collect(),
        )
    } else {
        (Vec::new(), Vec::new())
    };
    Prediction {
        velocity: predicted,
        viscous_from_body,
        contact_from_body,
    }
}
