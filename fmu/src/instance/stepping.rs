//! One communication step of an instance (FMI 2's `fmi2DoStep`; FMI 3's `fmi3DoStep` uses the same
//! parts around its sub-steps, `fmi3_step`): the checks of the inputs, the advance, the outputs.

use super::{Instance, Status};
use crate::fmu_error::FmuError;
use crate::variables::{LogCategory, Var};
use nalgebra::Vector2;
use plunge_core::{AdvanceReport, Observables, Simulation};

impl Instance {
    /// A master that sets the body's inputs only after initialization (libcosim applies start values
    /// then) has not moved the body: it has told the FMU where it starts. Before the first step, a
    /// position input away from where the fluid was laid out lays the initial state out again there
    /// (no particle inside the body, the same bits as an initialization at that position); after the
    /// first step a jump is a jump (`do_step`'s warning).
    pub(super) fn lay_out_again_if_moved_before_the_first_step(&mut self) -> Result<(), FmuError> {
        if self.clock.steps != 0 {
            return Ok(());
        }
        let position = self.input_position();
        let laid_out = self
            .running
            .as_ref()
            .and_then(|r| r.simulation.body())
            .map(|b| b.center);
        if laid_out.is_none_or(|c| c == position) {
            return Ok(());
        }
        let from = laid_out.expect("checked");
        self.logger.event(&format!(
            "body position input ({}, {}) m set after initialization, before the first step: the initial \
             state is laid out again around it (it was laid out at ({}, {}) m)",
            position.x, position.y, from.x, from.y
        ));
        self.exit_initialization_mode()
    }

    pub(super) fn input_position(&self) -> Vector2<f64> {
        Vector2::new(self.store.real(Var::BodyX), self.store.real(Var::BodyY))
    }
    pub(super) fn input_velocity(&self) -> Vector2<f64> {
        Vector2::new(self.store.real(Var::BodyVx), self.store.real(Var::BodyVy))
    }
    pub(super) fn input_acceleration(&self) -> Vector2<f64> {
        Vector2::new(self.store.real(Var::BodyAx), self.store.real(Var::BodyAy))
    }

    /// One communication step from `t` to `t + h`. Returns `Warning` (after logging it) if the position
    /// input jumped away from where the body's trajectory ended.
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<Status, FmuError> {
        let (status, target) = self.prepare_step(t, h)?;
        let running = self
            .running
            .as_mut()
            .expect("step complete implies a simulation");
        let report = running.simulation.advance_to(target)?;
        self.finish_step(t, h, report, None);
        Ok(status)
    }

    /// The checks and the inputs of a step from `t` to `t + h`: its status so far (`Warning` after a
    /// jump) and the solver time it ends at.
    pub(super) fn prepare_step(&mut self, t: f64, h: f64) -> Result<(Status, f64), FmuError> {
        self.clock.check_step(t, h)?;
        let position = self.input_position();
        let velocity = self.input_velocity();
        let acceleration = self.input_acceleration();
        {
            let simulation = &self
                .running
                .as_ref()
                .expect("step complete implies a simulation")
                .simulation;
            let scene = simulation.scene();
            let (dx, width) = (scene.numerics.dx, scene.basin.width);
            let highest = plunge_core::scene::highest_body_centre(&scene.basin, dx);
            let radius = simulation
                .body()
                .expect("the FMU's scenes have a body")
                .radius;
            check_inside_basin(position, radius, width, highest)?;
            check_trajectory_height(position.y, velocity.y, acceleration.y, h, highest)?;
        }
        self.lay_out_again_if_moved_before_the_first_step()?;
        let tolerance = self.store.real(Var::JumpTolerance);
        let target = self.clock.solver_time_at_end(t, h);
        let do_step = if self.fmi3.is_some() {
            "fmi3DoStep"
        } else {
            "fmi2DoStep"
        };
        let running = self
            .running
            .as_mut()
            .expect("step complete implies a simulation");
        let simulation = &mut running.simulation;
        let dx = simulation.scene().numerics.dx;
        let body = simulation.body().expect("the FMU's scenes have a body");
        let mut status = Status::Ok;
        let jump = (position - body.center).norm();
        if jump > tolerance * dx {
            self.logger.warning(&format!(
                "{do_step} at t = {t} s: body position input ({}, {}) m is {jump:.3e} m away from where its \
                 trajectory ended ({}, {}) m, more than {tolerance} dx = {:.3e} m; the body jumps there",
                position.x,
                position.y,
                body.center.x,
                body.center.y,
                tolerance * dx
            ));
            status = Status::Warning;
        }
        simulation.set_prescribed_kinematics(position, velocity, acceleration)?;
        check_substep_budget(simulation, target, h)?;
        Ok((status, target))
    }

    /// Publishes the outputs of a completed step from `t` (of length `h`, or ended early at master time
    /// `early_end`) and advances the clock.
    pub(super) fn finish_step(
        &mut self,
        t: f64,
        h: f64,
        report: AdvanceReport,
        early_end: Option<f64>,
    ) {
        let force_before = Vector2::new(self.store.real(Var::ForceX), self.store.real(Var::ForceY));
        let length = early_end.map_or(h, |end| end - t);
        let observables = self
            .running
            .as_ref()
            .expect("step complete implies a simulation")
            .simulation
            .observables();
        self.publish_outputs(&observables, report, Some((force_before, length)));
        match early_end {
            None => self.clock.complete(t, h),
            Some(end) => self.clock.complete_at(t, end),
        }
        if self.logger.is_enabled(LogCategory::Step) {
            self.logger.log(
                Status::Ok,
                LogCategory::Step,
                &format!(
                    "step {} to t = {} s: {} sub-steps, {} pressure iterations, force ({:.4}, {:.4}) N/m",
                    self.clock.steps,
                    self.clock.time,
                    report.substeps,
                    report.ppe_iterations,
                    self.store.real(Var::ForceX),
                    self.store.real(Var::ForceY)
                ),
            );
        }
    }

    /// Writes every output from the measurements; `step` is the force at the step's start and its length.
    pub(super) fn publish_outputs(
        &mut self,
        o: &Observables,
        report: AdvanceReport,
        step: Option<(Vector2<f64>, f64)>,
    ) {
        let b = o.body.unwrap_or_default();
        let force = Vector2::new(b.force_x, b.force_y);
        // The impulse of the sub-steps over the step's length; before the first step, the force itself.
        let mean = match step {
            Some((_, h)) if h > 0.0 => report.impulse / h,
            _ => force,
        };
        let s = &mut self.store;
        for (var, value) in [
            (Var::ForceX, b.force_x),
            (Var::ForceY, b.force_y),
            (Var::Torque, b.torque),
            (Var::ForcePressureX, b.force_pressure_x),
            (Var::ForcePressureY, b.force_pressure_y),
            (Var::ForceViscousX, b.force_viscous_x),
            (Var::ForceViscousY, b.force_viscous_y),
            (Var::ForceMeanX, mean.x),
            (Var::ForceMeanY, mean.y),
            (Var::AddedMass, b.added_mass),
            (Var::Penetration, b.penetration),
            (Var::WallLeftForce, o.wall_left_force),
            (Var::WallRightForce, o.wall_right_force),
            (Var::RunupLeft, o.runup_left),
            (Var::RunupRight, o.runup_right),
            (Var::SolverDt, o.dt),
        ] {
            s.publish_real(var, value);
        }
        s.publish_integer(
            Var::SolverSubsteps,
            i32::try_from(report.substeps).unwrap_or(i32::MAX),
        );
        s.publish_integer(
            Var::SolverPpeIterations,
            i32::try_from(report.ppe_iterations).unwrap_or(i32::MAX),
        );
    }
}

/// The most sub-steps one communication step may need (at the stable step of its start). A step of
/// h = 1e300 s, or a scene whose stable step is 1e-300 s (gravity 1e300, numerics.dt_max 1e-300), would
/// otherwise run for ever; 100 000 sub-steps are minutes of simulated time at dx = 5 mm.
pub const MAX_SUBSTEPS_PER_STEP: f64 = 1e5;

/// Refuses a communication step that would need more than [`MAX_SUBSTEPS_PER_STEP`] sub-steps.
fn check_substep_budget(simulation: &Simulation, target: f64, h: f64) -> Result<(), FmuError> {
    let stable = simulation.stable_dt();
    let needed = (target - simulation.time()) / stable;
    if needed.is_nan() || needed > MAX_SUBSTEPS_PER_STEP {
        return Err(FmuError::new(format!(
            "a step of h = {h} s needs about {needed:.3e} sub-steps of the stable {stable:.3e} s, more than \
             the {MAX_SUBSTEPS_PER_STEP:.0e} one fmi2DoStep may take; take shorter communication steps (or \
             check numerics.dt_max and the fluid parameters)"
        )));
    }
    Ok(())
}

/// Refuses a step whose trajectory y + v s + a s²/2 (0 ≤ s ≤ h) climbs above `highest` or overflows.
fn check_trajectory_height(y: f64, v: f64, a: f64, h: f64, highest: f64) -> Result<(), FmuError> {
    let at = |s: f64| y + v * s + 0.5 * a * s * s;
    let peak_time = if a < 0.0 { (-v / a).clamp(0.0, h) } else { h };
    let top = at(peak_time).max(at(h));
    if top.is_nan() || top > highest {
        return Err(FmuError::new(format!(
            "the inputs body.y = {y} m, body.vy = {v} m/s, body.ay = {a} m/s2 take the cylinder to y = {top:.4e} m \
             within the step of {h} s, higher than {highest:.4e} m, the most the neighbour search's cell grid \
             can span at this spacing"
        )));
    }
    Ok(())
}

/// Refuses a cylinder that the position input puts through the floor or a wall.
fn check_inside_basin(
    position: Vector2<f64>,
    radius: f64,
    width: f64,
    highest: f64,
) -> Result<(), FmuError> {
    let (x, y) = (position.x, position.y);
    if !(x.is_finite() && y.is_finite()) {
        return Err(FmuError::new(format!(
            "body position ({x}, {y}) m is not finite"
        )));
    }
    if y - radius <= 0.0 {
        return Err(FmuError::new(format!(
            "body.y = {y} m puts the cylinder (radius {radius} m) through the floor: its bottom would be at {:.4} m",
            y - radius
        )));
    }
    if y > highest {
        return Err(FmuError::new(format!(
            "body.y = {y} m is higher than {highest:.4e} m, the most the neighbour search's cell grid can \
             span at this spacing"
        )));
    }
    if x - radius <= 0.0 || x + radius >= width {
        return Err(FmuError::new(format!(
            "body.x = {x} m puts the cylinder (radius {radius} m) through a wall of the basin (0 to {width} m)"
        )));
    }
    Ok(())
}
