//! The constants a step's passes share.

use crate::kernel::KernelPair;
use crate::scene::{Numerics, Scene};
use nalgebra::Vector2;

/// What every pass of one step may read: the fluid's constants, the discretisation and Δt.
#[derive(Clone, Copy)]
pub struct StepContext<'a> {
    pub kernels: &'a KernelPair,
    pub numerics: &'a Numerics,
    /// ρ₀, kg/m³.
    pub rest_density: f64,
    /// The fluid's kinematic viscosity ν (between fluid and boundary particles), m²/s.
    pub viscosity: f64,
    /// ν + ν_a, the viscosity between fluid particles (with the numerical viscosity), m²/s.
    pub fluid_viscosity: f64,
    /// g, m/s² (along −y).
    pub gravity: Vector2<f64>,
    /// Particle spacing, m.
    pub dx: f64,
    /// Smoothing length, m.
    pub h: f64,
    /// Particle volume V = dx², m².
    pub volume: f64,
    /// η² = 0.01 h², the regularisation of 1/r² in the Laplacians.
    pub eta_squared: f64,
    /// Δt of this step, s.
    pub dt: f64,
    /// Time at the start of the step, s (for error messages).
    pub time: f64,
    /// Σⱼ Wᵢⱼ over the initial square lattice, 1/m² ([`crate::kernel::SmoothingKernel::lattice_sum`]):
    /// the summation density is ρ₀ Σⱼ Wᵢⱼ / this, exactly ρ₀ inside the lattice at t = 0.
    pub lattice_sum: f64,
}

impl<'a> StepContext<'a> {
    /// The constants of a step of length `dt` from `time` in `scene` (its spacing already fitted to the
    /// basin), whose water stood `initial_fluid_height` high at t = 0; `lattice_sum` as the field.
    pub fn new(
        scene: &'a Scene,
        kernels: &'a KernelPair,
        initial_fluid_height: f64,
        lattice_sum: f64,
        dt: f64,
        time: f64,
    ) -> Self {
        let dx = scene.numerics.dx;
        let h = scene.numerics.h_over_dx * dx;
        let viscosity = scene.fluid.viscosity;
        Self {
            kernels,
            numerics: &scene.numerics,
            rest_density: scene.fluid.density,
            viscosity,
            fluid_viscosity: viscosity + numerical_viscosity(scene, h, initial_fluid_height),
            gravity: Vector2::new(0.0, -scene.fluid.gravity),
            dx,
            h,
            volume: dx * dx,
            eta_squared: 0.01 * h * h,
            dt,
            time,
            lattice_sum,
        }
    }
}

/// The numerical viscosity between fluid particles, ν_a = α h √(g H₀) (`numerics.artificial_viscosity`
/// α, the initial water height H₀): it damps grid-scale shear modes at the surface corners.
pub fn numerical_viscosity(scene: &Scene, h: f64, initial_fluid_height: f64) -> f64 {
    scene.numerics.artificial_viscosity * h * (scene.fluid.gravity * initial_fluid_height).sqrt()
}
