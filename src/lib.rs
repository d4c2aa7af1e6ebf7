//! # plunge
//!
//! A 2D incompressible SPH solver (projection method) for rigid bodies entering, sinking in and leaving
//! water in a basin. The library is the physics core: scenes, particles, kernels, the projection step,
//! the rigid body and the measurements. It has no FFI types and no `unsafe`; the FMI layer lives in the
//! `plunge-fmu` crate and the command-line program in `plunge-cli`.
#![forbid(unsafe_code)]
// Particle loops index several arrays of the struct of arrays in lockstep; iterator zips of four or five
// slices read worse than the index.
#![allow(clippy::needless_range_loop)]

pub mod boundary;
pub mod error;
pub mod fixtures;
pub mod kernel;
pub mod observables;
pub mod particles;
pub mod rigid_body;
pub mod scene;
pub mod simulation;
pub mod solver;
pub mod step;
pub mod sync_grid;
pub mod worker_pool;

pub use error::{SceneError, SimulationError};
pub use observables::{BodyObservables, Observables};
pub use scene::Scene;
pub use simulation::{
    AdvanceReport, BodyLoad, Simulation, SimulationState, StepLimit, StepLimitCounts,
};

/// The default scene (the reference cylinder drop, density 500), embedded in the library.
pub const DEFAULT_SCENE: &str = include_str!("../scenes/seed_rho500.toml");
