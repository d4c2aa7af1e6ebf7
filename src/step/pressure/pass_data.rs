//! What the pressure pass reads and what it produces.

use super::body_load::BodyLoad;
use crate::rigid_body::RigidBody;
use crate::step::free_surface::SurfaceDetection;
use crate::step::neighbours::Neighbours;
use crate::step::prediction::Prediction;
use nalgebra::{Matrix2, Vector2};

/// What the pressure pass reads of the state at the start of the step.
#[derive(Clone, Copy)]
pub struct PreviousStep<'a> {
    /// Normals and boundary layers of all particles.
    pub normals: &'a [Vector2<f64>],
    pub layers: &'a [u8],
    /// Last step's pressure of every particle (the warm start, and the value a cut-off cluster keeps).
    pub pressure: &'a [f64],
    /// Last step's ∇p of each fluid particle (the Laplacian's linear-consistency correction).
    pub gradient: &'a [Vector2<f64>],
    pub body: Option<&'a RigidBody>,
    pub body_start: usize,
    /// Last pressure responses to unit body accelerations along x and y (per particle; empty if none).
    pub responses: [&'a [f64]; 2],
    /// Steps taken so far (a free body re-solves its responses every `added_mass_refresh` of them).
    pub steps: u64,
    /// Pressure-solver iterations of the last step, all its solves (the Jacobi trial is tried when
    /// they were few: [`super::solve::PressureSolver::new`]).
    pub last_iterations: u64,
    /// Fluid particles that separated from the body in the last step (empty: none, or not recorded).
    pub separated: &'a [bool],
}

/// What the pressure pass reads besides the step's constants.
pub struct PressureInputs<'a> {
    pub neighbours: &'a Neighbours,
    pub surface: &'a SurfaceDetection,
    /// ∇·u* of each fluid particle.
    pub divergence: &'a [f64],
    pub prediction: &'a Prediction,
    /// Start-of-step positions of all particles.
    pub positions: &'a [Vector2<f64>],
    pub previous: PreviousStep<'a>,
    pub basin_width: f64,
    /// A prescribed body estimates its added mass in this step.
    pub estimate_added_mass: bool,
    /// The free-surface repulsion is on (its reaction on the body counts with the pressure load).
    pub repulsion_on: bool,
    /// Measure the pairwise pressure load beside the one in use (`probes.pairwise_force`).
    pub measure_pairwise: bool,
}

/// What the pressure pass produces.
pub struct PressureOutcome {
    /// Pressure of every particle (fluid, then boundary), Pa.
    pub pressure: Vec<f64>,
    /// Solver iterations of all solves of the step.
    pub iterations: u64,
    pub body: Option<BodyOutcome>,
    /// Fluid particles separated from the body in this step (kept only with
    /// `numerics.separation_memory`; empty otherwise).
    pub separated: Vec<bool>,
}

/// The body's side of the pressure pass.
pub struct BodyOutcome {
    /// The fluid's load on the body (pressure with contact, viscous, torque).
    pub load: BodyLoad,
    /// The body's linear acceleration: for a free body from Newton's law, else the known one.
    pub linear_acceleration: Vector2<f64>,
    /// The added-mass matrix, when this step computed it (a free body, or an estimate).
    pub added_mass: Option<Matrix2<f64>>,
    /// New pressure responses (per particle) to unit accelerations along x and y, when re-solved.
    pub responses: Option<[Vec<f64>; 2]>,
}
