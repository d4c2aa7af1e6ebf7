//! The master's time: where the last communication step ended, and how many steps were taken.

use crate::fmu_error::FmuError;
use serde::{Deserialize, Serialize};

/// Relative tolerance on a communication point: the master's t may differ from the FMU's time by
/// this fraction of max(1 s, |t|) (rounding of a summed time), no more.
pub const COMMUNICATION_POINT_TOLERANCE: f64 = 1e-9;

/// The master's clock as the FMU sees it.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct CommunicationClock {
    /// `startTime` of `fmi2SetupExperiment`, s (0 by default); the solver's own time starts at 0 there.
    pub start_time: f64,
    /// `stopTime`, if the master gave one.
    pub stop_time: Option<f64>,
    /// The end of the last completed step (the start time before the first), master time, s.
    pub time: f64,
    /// Completed communication steps.
    pub steps: u64,
    /// Length of the last completed step, s (0 before the first).
    pub last_step_size: f64,
}

impl Default for CommunicationClock {
    fn default() -> Self {
        CommunicationClock {
            start_time: 0.0,
            stop_time: None,
            time: 0.0,
            steps: 0,
            last_step_size: 0.0,
        }
    }
}

impl CommunicationClock {
    /// A clock at `start_time`.
    pub fn starting_at(start_time: f64, stop_time: Option<f64>) -> CommunicationClock {
        CommunicationClock {
            start_time,
            stop_time,
            time: start_time,
            ..CommunicationClock::default()
        }
    }

    /// Refuses a step that does not start where the last one ended, or has no positive finite length.
    pub fn check_step(&self, t: f64, h: f64) -> Result<(), FmuError> {
        if !t.is_finite() {
            return Err(FmuError::new(format!(
                "currentCommunicationPoint = {t} is not a finite time"
            )));
        }
        if !(h.is_finite() && h > 0.0) {
            return Err(FmuError::new(format!(
                "communicationStepSize = {h} s: the step size must be positive and finite"
            )));
        }
        let tolerance = COMMUNICATION_POINT_TOLERANCE * self.time.abs().max(1.0);
        if (t - self.time).abs() > tolerance {
            return Err(FmuError::new(format!(
                "currentCommunicationPoint = {t:.12} s does not match the FMU's time {:.12} s (the end of \
                 the last step); restore a state with fmi2SetFMUstate to go back in time",
                self.time
            )));
        }
        if let Some(stop) = self.stop_time {
            let end = t + h;
            if end > stop + COMMUNICATION_POINT_TOLERANCE * stop.abs().max(1.0) {
                return Err(FmuError::new(format!(
                    "the step from t = {t} s by h = {h} s ends at {end} s, after stopTime = {stop} s set \
                     in fmi2SetupExperiment (stopTimeDefined)"
                )));
            }
        }
        Ok(())
    }

    /// The solver time at the end of a step from `t` of length `h`.
    pub fn solver_time_at_end(&self, t: f64, h: f64) -> f64 {
        (t + h) - self.start_time
    }

    /// Records a completed step.
    pub fn complete(&mut self, t: f64, h: f64) {
        self.time = t + h;
        self.steps += 1;
        self.last_step_size = h;
    }

    /// Records a step from `t` that ended early at `end` (FMI 3's early return): the next one starts there.
    pub fn complete_at(&mut self, t: f64, end: f64) {
        self.time = end;
        self.steps += 1;
        self.last_step_size = end - t;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_step_must_start_where_the_last_ended() {
        let mut clock = CommunicationClock::starting_at(0.0, None);
        clock.check_step(0.0, 0.001).unwrap();
        clock.complete(0.0, 0.001);
        assert!(clock.check_step(0.002, 0.001).is_err());
        assert!(clock.check_step(0.0, 0.001).is_err());
        clock.check_step(0.001 + 1e-15, 0.001).unwrap();
    }

    #[test]
    fn zero_negative_and_nan_step_sizes_are_refused() {
        let clock = CommunicationClock::default();
        for h in [0.0, -0.001, f64::NAN, f64::INFINITY] {
            assert!(clock.check_step(0.0, h).is_err(), "{h}");
        }
        assert!(clock.check_step(f64::NAN, 0.001).is_err());
    }

    #[test]
    fn a_step_past_the_stop_time_is_refused() {
        let mut clock = CommunicationClock::starting_at(0.0, Some(0.002));
        clock.check_step(0.0, 0.001).unwrap();
        clock.complete(0.0, 0.001);
        clock.check_step(0.001, 0.001).unwrap();
        assert!(clock.check_step(0.001, 0.0011).is_err());
        assert!(CommunicationClock::starting_at(0.0, None)
            .check_step(0.0, 10.0)
            .is_ok());
    }

    #[test]
    fn solver_time_counts_from_the_start_time() {
        let clock = CommunicationClock::starting_at(10.0, Some(11.0));
        assert_eq!(clock.solver_time_at_end(10.0, 0.5), 0.5);
    }
}
