//! Smoothing kernels in 2D: the quartic (M5) spline, the Wendland C2 kernel, and a kernel with a
//! monotone first derivative used for the pressure gradient.

mod disc_integral;
mod monotone_cubic_kernel;
mod quartic_spline_kernel;
mod wendland_c2_kernel;

pub use monotone_cubic_kernel::MonotoneCubicKernel;
pub use quartic_spline_kernel::QuarticSplineKernel;
pub use wendland_c2_kernel::WendlandC2Kernel;

use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

/// A radially symmetric, compactly supported smoothing kernel W(r, h) in two dimensions.
pub trait Kernel: Send + Sync {
    /// Support radius in units of h: W = 0 for r ≥ `support_factor()`·h.
    fn support_factor(&self) -> f64;
    /// W(r) for the kernel's smoothing length.
    fn value(&self, r: f64) -> f64;
    /// dW/dr for the kernel's smoothing length (≤ 0 on the support).
    fn derivative(&self, r: f64) -> f64;
    /// Support radius κh in metres.
    fn support_radius(&self) -> f64;

    /// (W(r), W'(r)/r) for r > 0, given 1/r: what a pair's sums need, in one evaluation. The default
    /// calls [`Kernel::value`] and [`Kernel::derivative`]; the kernels override it with the shared
    /// powers and multiplications by 1/h instead of divisions (a neighbour build evaluates it for every
    /// pair of every step).
    #[inline]
    fn value_and_derivative_over_r(&self, r: f64, inverse_r: f64) -> (f64, f64) {
        (self.value(r), self.derivative(r) * inverse_r)
    }

    /// ∇ᵢW(xᵢ − xⱼ) = W'(r) (xᵢ − xⱼ)/r, with `r_ij = xᵢ − xⱼ`; zero at r = 0.
    fn gradient(&self, r_ij: Vector2<f64>) -> Vector2<f64> {
        let r = r_ij.norm();
        if r <= 0.0 {
            Vector2::zeros()
        } else {
            r_ij * (self.derivative(r) / r)
        }
    }
}

/// Which kernel the Laplacian, density and divergence sums use.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum KernelChoice {
    /// Quartic M5 B-spline, support 2.5h (the method's kernel).
    #[default]
    QuarticSpline,
    /// Wendland C2, support 2h (free of the pairing instability).
    WendlandC2,
}

/// The smoothing kernel for sums and the one for the pressure gradient, evaluated for one h.
///
/// Dispatch is a `match` on a two-variant enum rather than a trait object, so the hot loops inline it.
#[derive(Clone, Debug)]
pub struct KernelPair {
    /// Kernel for density, divergence, Laplacian and viscosity.
    pub smoothing: SmoothingKernel,
    /// Kernel for the pressure gradient (monotone derivative, same support as the quartic spline).
    pub gradient: MonotoneCubicKernel,
}

/// The kernel chosen for sums, as a concrete value.
#[derive(Clone, Debug)]
pub enum SmoothingKernel {
    QuarticSpline(QuarticSplineKernel),
    WendlandC2(WendlandC2Kernel),
}

impl SmoothingKernel {
    pub fn new(choice: KernelChoice, h: f64) -> Self {
        match choice {
            KernelChoice::QuarticSpline => Self::QuarticSpline(QuarticSplineKernel::new(h)),
            KernelChoice::WendlandC2 => Self::WendlandC2(WendlandC2Kernel::new(h)),
        }
    }
    #[inline]
    pub fn value(&self, r: f64) -> f64 {
        match self {
            Self::QuarticSpline(k) => k.value(r),
            Self::WendlandC2(k) => k.value(r),
        }
    }
    #[inline]
    pub fn derivative(&self, r: f64) -> f64 {
        match self {
            Self::QuarticSpline(k) => k.derivative(r),
            Self::WendlandC2(k) => k.derivative(r),
        }
    }
    /// See [`Kernel::value_and_derivative_over_r`].
    #[inline]
    pub fn value_and_derivative_over_r(&self, r: f64, inverse_r: f64) -> (f64, f64) {
        match self {
            Self::QuarticSpline(k) => k.value_and_derivative_over_r(r, inverse_r),
            Self::WendlandC2(k) => k.value_and_derivative_over_r(r, inverse_r),
        }
    }
    pub fn support_radius(&self) -> f64 {
        match self {
            Self::QuarticSpline(k) => k.support_radius(),
            Self::WendlandC2(k) => k.support_radius(),
        }
    }

    /// Σⱼ W(|xⱼ|) over the points xⱼ = (a, b) dx of a square lattice (the origin included): what the
    /// summation density Σⱼ Vⱼ Wᵢⱼ of a particle inside the initial lattice gives, divided by V = dx². It
    /// differs from 1/dx² by the sum's quadrature error (2e-4 relative for the quartic spline at h = 1.3 dx),
    /// so a density source measured against ρ₀ alone would compress a lattice at rest.
    pub fn lattice_sum(&self, dx: f64) -> f64 {
        let reach = (self.support_radius() / dx).ceil() as i64;
        let mut sum = 0.0;
        for a in -reach..=reach {
            for b in -reach..=reach {
                sum += self.value(dx * ((a * a + b * b) as f64).sqrt());
            }
        }
        sum
    }
}

impl KernelPair {
    /// Kernels for smoothing length `h`; the gradient kernel has support 2.5h.
    pub fn new(choice: KernelChoice, h: f64) -> Self {
        Self {
            smoothing: SmoothingKernel::new(choice, h),
            gradient: MonotoneCubicKernel::new(h, 2.5),
        }
    }
    /// The neighbour-search radius: the larger of the two supports.
    pub fn search_radius(&self) -> f64 {
        self.smoothing
            .support_radius()
            .max(self.gradient.support_radius())
    }
}
