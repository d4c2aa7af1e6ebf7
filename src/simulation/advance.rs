//! Advancing on the sync grid: `advance_to` in sub-steps that never cross a multiple of
//! `numerics.sync_interval`, `advance_by` one free step, both restoring the state on error.

use super::{AdvanceReport, Simulation, StepLimit};
use crate::error::SimulationError;
use crate::sync_grid::SyncGrid;

impl Simulation {
    /// Advances to exactly `t_target` in as many sub-steps as the stability limits need. On error the state
    /// is what it was before the call.
    ///
    /// Sub-steps never cross a multiple of `numerics.sync_interval` T: the solver lands on every kT, and
    /// within each stretch takes n equal steps, n = ⌈remaining / Δt_stable⌉. The sequence of sub-steps so
    /// depends on the state alone, not on where the caller asks to stop, as long as those targets are
    /// multiples of T: advancing to 5 ms in one call or in five calls of 1 ms gives bit-identical states.
    /// A target within rounding (1e-9 relative) of a multiple of T is taken as that multiple.
    pub fn advance_to(&mut self, t_target: f64) -> Result<AdvanceReport, SimulationError> {
        self.advance_to_observed(t_target, |_| false)
    }

    /// [`Self::advance_to`], calling `stop_after` after each sub-step with the state it reached (the FMI 3
    /// FMU's intermediate updates and early return). When it returns true the advance ends there, short
    /// of `t_target`, with that sub-step's state kept; with a closure that never stops, the sub-steps are
    /// `advance_to`'s, bit for bit. On error the state is what it was before the call.
    pub fn advance_to_observed(
        &mut self,
        t_target: f64,
        mut stop_after: impl FnMut(&Simulation) -> bool,
    ) -> Result<AdvanceReport, SimulationError> {
        if !t_target.is_finite() || t_target < self.state.time {
            return Err(SimulationError::InvalidInput(format!(
                "cannot advance from t = {} s to t = {t_target} s",
                self.state.time
            )));
        }
        let sync = SyncGrid::new(self.scene.numerics.sync_interval);
        let t_target = sync.snap(t_target);
        let backup = self.state.clone();
        let mut report = AdvanceReport::default();
        // Recorded once the advance succeeds (an error forgets its sub-steps).
        let mut limits = Vec::new();
        let eps = 1e-12 * t_target.abs().max(1.0);
        while self.state.time < t_target - eps {
            let stretch_end = sync.next_after(self.state.time).min(t_target);
            let remaining = stretch_end - self.state.time;
            let (stable, limit) = self.step_limit();
            // A relative margin, so that a remainder that differs from the stable step by rounding alone
            // is taken in one step rather than two.
            let count = (remaining / (stable * (1.0 + 1e-9))).ceil().max(1.0);
            let lands = count == 1.0;
            let dt = if lands { remaining } else { remaining / count };
            let last = lands && stretch_end == t_target;
            // A landing step shorter than the stable one is the grid's (or the target's).
            let shorter = lands && remaining < stable * (1.0 - 1e-9);
            let limit = if shorter { StepLimit::SyncGrid } else { limit };
            self.estimate_added_mass_now = self.added_mass_estimation && last;
            let result = self.step(dt);
            self.estimate_added_mass_now = false;
            if let Err(e) = result {
                self.state = backup;
                return Err(e);
            }
            if lands {
                self.state.time = stretch_end;
            }
            limits.push(limit);
            report.substeps += 1;
            report.ppe_iterations += self.state.last_ppe_iterations;
            report.impulse += self.state.body_load.total() * dt;
            if stop_after(self) {
                limits.into_iter().for_each(|l| self.step_limits.record(l));
                return Ok(report);
            }
        }
        self.state.time = self.state.time.max(t_target);
        limits.into_iter().for_each(|l| self.step_limits.record(l));
        Ok(report)
    }

    /// One sub-step of length `dt` outside the sync grid (for a caller that picks its own steps, as
    /// `plunge run` does with [`Self::stable_dt`]). On error the state is what it was before the call.
    pub fn advance_by(&mut self, dt: f64) -> Result<(), SimulationError> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(SimulationError::InvalidInput(format!(
                "cannot take a step of {dt} s"
            )));
        }
        let (stable, limit) = self.step_limit();
        let backup = self.state.clone();
        let result = self.step(dt);
        match result {
            Ok(()) if dt < stable * (1.0 - 1e-9) => self.step_limits.record(StepLimit::Caller),
            Ok(()) => self.step_limits.record(limit),
            Err(_) => self.state = backup,
        }
        result
    }

    /// One projection step of length `dt`.
    pub fn step(&mut self, dt: f64) -> Result<(), SimulationError> {
        self.follow_forced_oscillation()?;
        let pool = self.pool.handle();
        pool.install(|| self.step_in_pool(dt))
    }
}
