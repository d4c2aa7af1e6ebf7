//! Wall time spent in each pass of the step, for the per-pass cost table of docs/benchmarks.md.
//!
//! Timings are measurements, not state: they are kept beside the simulation, never saved with its state,
//! and never change a result.

use std::time::{Duration, Instant};

/// The passes of a step, in the order they run (the pressure pass in its three parts).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Pass {
    Neighbours,
    FreeSurface,
    Prediction,
    Divergence,
    PressureAssembly,
    PressureSolve,
    BodyLoad,
    Correction,
    Body,
    Shifting,
    Safety,
}

impl Pass {
    pub const ALL: [Pass; 11] = [
        Pass::Neighbours,
        Pass::FreeSurface,
        Pass::Prediction,
        Pass::Divergence,
        Pass::PressureAssembly,
        Pass::PressureSolve,
        Pass::BodyLoad,
        Pass::Correction,
        Pass::Body,
        Pass::Shifting,
        Pass::Safety,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Pass::Neighbours => "neighbours",
            Pass::FreeSurface => "free surface",
            Pass::Prediction => "prediction",
            Pass::Divergence => "divergence",
            Pass::PressureAssembly => "pressure: assembly",
            Pass::PressureSolve => "pressure: solve",
            Pass::BodyLoad => "pressure: body load",
            Pass::Correction => "correction",
            Pass::Body => "body",
            Pass::Shifting => "shifting",
            Pass::Safety => "safety",
        }
    }
}

/// Accumulated wall time and number of runs of each pass.
#[derive(Clone, Debug, Default)]
pub struct PassTimings {
    total: [Duration; 11],
    runs: [u64; 11],
}

impl PassTimings {
    /// Runs `f` as pass `pass`, adding its wall time.
    pub fn time<R>(&mut self, pass: Pass, f: impl FnOnce() -> R) -> R {
        let start = Instant::now();
        let result = f();
        self.total[pass as usize] += start.elapsed();
        self.runs[pass as usize] += 1;
        result
    }

    /// Total wall time of `pass` so far.
    pub fn total(&self, pass: Pass) -> Duration {
        self.total[pass as usize]
    }

    /// How many times `pass` ran (0: the scene never needed it).
    pub fn runs(&self, pass: Pass) -> u64 {
        self.runs[pass as usize]
    }

    /// Forgets everything measured so far.
    pub fn clear(&mut self) {
        *self = Self::default();
    }
}
