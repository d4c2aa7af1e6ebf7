//! The constants a step's passes share.

use crate::kernel::KernelPair;
use crate::scene::Numerics;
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
}
