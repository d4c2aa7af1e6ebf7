//! Pass 2: the free surface, from the divergence of position, and what the surface particles carry.

use super::StepContext;
use crate::scene::{DensityBand, DensityNearBody};
use crate::solver::neighbour_search::NeighbourLists;
use nalgebra::Vector2;
use rayon::prelude::*;

/// How far above the free-surface threshold of ∇·r a particle still counts as near the surface (where
/// the support is cut, shifting keeps only its tangential part and the density source is left out).
pub const NEAR_SURFACE_MARGIN: f64 = 0.3;

/// What the surface detection found for each fluid particle.
pub struct SurfaceDetection {
    /// ∇·rᵢ = −Σⱼ Vⱼ rᵢⱼ·∇Wᵢⱼ: 2 inside the fluid in 2D, about 1 on a flat surface.
    pub divergence_r: Vec<f64>,
    /// ∇·r below the threshold: the free surface, where the pressure is given, not solved for.
    pub free_surface: Vec<bool>,
    /// ∇·r below the threshold plus [`NEAR_SURFACE_MARGIN`].
    pub near_surface: Vec<bool>,
    /// The summation density ρ₀ Σⱼ Wᵢⱼ / Σ_lattice W, or ρ₀ near the surface (the density-invariant source
    /// is left out where the support is cut); empty unless the density-invariant source is on.
    pub density: Vec<f64>,
    /// The given pressure of each free-surface particle (see [`surface_pressure`]; zero elsewhere, and
    /// everywhere without `numerics.surface_pressure_offset`).
    pub pressure: Vec<f64>,
}

/// The body's disc, for `numerics.density_near_body = "disc_integral"`.
pub struct BodyDisc<'a> {
    pub centre: Vector2<f64>,
    pub radius: f64,
    /// Start-of-step positions of all particles.
    pub positions: &'a [Vector2<f64>],
    /// [`crate::kernel::SmoothingKernel::half_lattice_factors`] of the scene's spacing.
    pub half_lattice_factors: &'a [f64],
}

impl BodyDisc<'_> {
    /// m(δ): the half-lattice factors, linear between their rows at (k + ½) dx, the first one nearer the
    /// surface, 1 beyond the last.
    fn factor_at(&self, depth: f64, dx: f64) -> f64 {
        let k = (depth / dx - 0.5).max(0.0);
        let (k0, frac) = (k.floor() as usize, k.fract());
        let at = |k: usize| self.half_lattice_factors.get(k).copied().unwrap_or(1.0);
        at(k0) * (1.0 - frac) + at(k0 + 1) * frac
    }
}

/// Detects the free surface as ∇·rᵢ < `numerics.free_surface_threshold` (Lee et al. 2008, J. Comput.
/// Phys. 227:8417) and, when the density-invariant source is on, measures the summation density
/// ρᵢ = ρ₀ Σⱼ Wᵢⱼ / Σ_lattice W (Σⱼ including j = i), scaled so that the initial lattice gives ρ₀
/// exactly. The surface particles' pressure comes from `previous_gradient`, last step's ∇p.
///
/// Within a kernel support of the free surface (`numerics.density_band`) the density is taken as ρ₀
/// (see [`surface_band_at_rest_density`]). Where the support holds a body particle (index ≥
/// `body_start`), with `numerics.density_near_body = "rest"` also: the body's rings are not on the
/// fluid's lattice, so the plain sum there is biased (a fixed cylinder in still water with γ = 0.02 and
/// the density measured up to the body: the water rose by 0.88 J/m of potential energy within 0.3 s, dx
/// = 10 mm, while the still tank stayed within 0.04 J/m). With `"disc_integral"` (the default) the body
/// particles are left out of the sum and their share replaced by the kernel's integral over the body's disc,
/// ρᵢ = ρ₀ Σ_{fluid, walls} Wᵢⱼ / ((Σ_lattice W − ∫_disc W / dx²) m(δᵢ)), with m(δ) the quadrature factor
/// of one-sided lattice sums at δ from the surface
/// ([`crate::kernel::SmoothingKernel::half_lattice_factors`]: 1.017 / 1.009 / 1.0004 in the first three
/// rows): a row of fluid dx/2 off a flat surface then reads ρ₀.
pub fn detect_free_surface(
    ctx: &StepContext,
    neighbours: &NeighbourLists,
    previous_gradient: &[Vector2<f64>],
    body_start: usize,
    body_disc: Option<BodyDisc>,
) -> SurfaceDetection {
    let lattice_sum = ctx.lattice_sum;
    let fluid_count = previous_gradient.len();
    let threshold = ctx.numerics.free_surface_threshold;
    let near_threshold = threshold + NEAR_SURFACE_MARGIN;
    let self_weight = ctx.kernels.smoothing.value(0.0);
    let (volume, rest_density) = (ctx.volume, ctx.rest_density);
    let with_density = ctx.numerics.density_invariance > 0.0;
    let disc = body_disc.filter(|_| {
        with_density && ctx.numerics.density_near_body == DensityNearBody::DiscIntegral
    });
    let kernel = &ctx.kernels.smoothing;
    let dx = ctx.dx;
    let (density, divergence_r): (Vec<Option<f64>>, Vec<f64>) = (0..fluid_count)
        .into_par_iter()
        .map(|i| {
            let mut sum_w = self_weight;
            let mut div_r = 0.0;
            let mut near_body = false;
            let mut sum_w_body = 0.0;
            for nb in neighbours.of(i) {
                sum_w += nb.w();
                div_r -= volume * nb.r_ij().norm_squared() * nb.dw();
                if nb.j as usize >= body_start {
                    near_body = true;
                    sum_w_body += nb.w();
                }
            }
            let rho = match &disc {
                // The body's share of the support is the kernel's integral over its disc; a particle
                // with more than half its support in the disc (at or inside the surface, which the
                // safety net is about to undo) has no density worth measuring.
                Some(d) if near_body => {
                    let (centre, radius) = (d.centre, d.radius);
                    let distance = (d.positions[i] - centre).norm();
                    let taken = kernel.integral_over_disc(distance, radius) / volume;
                    let m = d.factor_at(distance - radius, dx);
                    (distance > radius && taken < 0.5 * lattice_sum)
                        .then(|| rest_density * (sum_w - sum_w_body) / ((lattice_sum - taken) * m))
                }
                Some(_) => Some(rest_density * sum_w / lattice_sum),
                // Where the support holds a body particle there is no density to measure (ρ₀ is set
                // below, with the surface band).
                None => (!near_body).then(|| rest_density * sum_w / lattice_sum),
            };
            (rho, div_r)
        })
        .unzip();
    let free_surface: Vec<bool> = divergence_r.iter().map(|&d| d < threshold).collect();
    let near_surface: Vec<bool> = divergence_r.iter().map(|&d| d < near_threshold).collect();
    let density = if with_density {
        let band_of = match ctx.numerics.density_band {
            DensityBand::Surface => &free_surface,
            DensityBand::NearSurface => &near_surface,
        };
        surface_band_at_rest_density(neighbours, density, band_of, rest_density)
    } else {
        Vec::new()
    };
    let pressure = if ctx.numerics.surface_pressure_offset {
        let half_dx = 0.5 * ctx.dx;
        surface_pressure(
            neighbours,
            &free_surface,
            previous_gradient,
            volume,
            half_dx,
        )
    } else {
        vec![0.0; fluid_count]
    };
    SurfaceDetection {
        near_surface,
        free_surface,
        density,
        divergence_r,
        pressure,
    }
}

/// Sets ρ₀ as the density of every fluid particle with a particle of `band_of` (the free-surface
/// particles, or those near the surface: `numerics.density_band`) in its support or itself one, and of
/// those with no measured density (a body particle in reach). Everywhere there the kernel support
/// is cut or biased, and the density-invariant source would squeeze the particles together: at the top of
/// the still tank the third row below the surface (∇·r ≈ 1.9, over the near-surface threshold) has a cut
/// support, and measuring its density drove single particles to 0.25 m/s within 0.15 s (dx 10 mm).
fn surface_band_at_rest_density(
    neighbours: &NeighbourLists,
    density: Vec<Option<f64>>,
    band_of: &[bool],
    rest_density: f64,
) -> Vec<f64> {
    let nf = band_of.len();
    (0..nf)
        .into_par_iter()
        .map(|i| {
            let in_band = band_of[i]
                || neighbours
                    .of(i)
                    .iter()
                    .any(|nb| (nb.j as usize) < nf && band_of[nb.j as usize]);
            match density[i] {
                Some(rho) if !in_band => rho,
                _ => rest_density,
            }
        })
        .collect()
}

/// The pressure a free-surface particle carries. It lies about dx/2 inside the surface, so its pressure
/// is what last step's gradient gives over that distance along the outward normal
/// n = −Σⱼ Vⱼ∇Wᵢⱼ / |Σⱼ Vⱼ∇Wᵢⱼ|: pᵢ = max(0, −∇pᵢⁿ⁻¹·n dx/2); zero in a splash (no neighbours) and for
/// every particle off the surface.
pub fn surface_pressure(
    neighbours: &NeighbourLists,
    free_surface: &[bool],
    previous_gradient: &[Vector2<f64>],
    volume: f64,
    half_dx: f64,
) -> Vec<f64> {
    (0..free_surface.len())
        .into_par_iter()
        .map(|i| {
            if !free_surface[i] {
                return 0.0;
            }
            let mut inward = Vector2::zeros();
            for nb in neighbours.of(i) {
                inward += nb.r_ij() * (nb.dw() * volume);
            }
            let norm = inward.norm();
            if norm == 0.0 {
                return 0.0;
            }
            let outward = -inward / norm;
            (-previous_gradient[i].dot(&outward) * half_dx).max(0.0)
        })
        .collect()
}
