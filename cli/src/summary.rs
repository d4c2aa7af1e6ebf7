//! `summary.json`: what the run cost and what it measured.

use serde::Serialize;
use std::collections::BTreeMap;

#[derive(Serialize, Debug, Default)]
pub struct Summary {
    pub scene: String,
    pub wall_time_s: f64,
    pub steps: u64,
    pub fluid_particles: usize,
    pub total_particles: usize,
    pub dx: f64,
    pub t_end: f64,
    /// Time reached (less than t_end if the run stopped on an error).
    pub t_reached: f64,
    pub ppe_iterations_mean: f64,
    /// Wall time per particle and step, ns.
    pub ns_per_particle_step: f64,
    pub threads: usize,
    pub particles_reflected: u64,
    /// Steps whose Δt each limit set (courant_flow, courant_body, courant_wave_speed, acceleration,
    /// viscosity, body_travel, body_approach, repulsion, dt_max, sync_grid, caller).
    pub step_limits: plunge::StepLimitCounts,
    /// Why the run stopped early, if it did.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
    /// Errors against reference data, by name.
    pub metrics: BTreeMap<String, f64>,
    /// Frames of animation.gif, when one was written.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub animation_frames: Option<usize>,
}
