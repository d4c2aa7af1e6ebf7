//! The linear solve of the pressure pass: BiCGSTAB with a multigrid, ILU(0) or Jacobi preconditioner.

use super::assembly::{PressureSystem, NOT_AN_UNKNOWN};
use crate::error::SimulationError;
use crate::scene::Numerics;
use crate::solver::bicgstab;
use crate::solver::block_ilu;
use crate::solver::multigrid::{MultigridSettings, NOT_CARRIED};
use crate::solver::preconditioner::{Preconditioner, PreconditionerChoice, PreconditionerLayout};
use crate::solver::sparse_matrix::SparseMatrix;
use nalgebra::Vector2;
use std::sync::OnceLock;

/// Growth of the multigrid's aggregation cells from one level to the next: ×3 in side, about ×9 fewer
/// unknowns per level.
const MULTIGRID_COARSENING: f64 = 3.0;
/// The multigrid solves a level of at most this many unknowns directly (dense LU, ~n³/3 operations).
const MULTIGRID_COARSEST_SIZE: usize = 150;

/// The multigrid's settings for a scene's numerics.
pub fn multigrid_settings(numerics: &Numerics) -> MultigridSettings {
    MultigridSettings {
        first_cell: numerics.multigrid_cell * numerics.dx,
        coarsening: MULTIGRID_COARSENING,
        coarsest_size: MULTIGRID_COARSEST_SIZE,
        sweeps: numerics.multigrid_sweeps,
    }
}

/// A preconditioner built for one system of a step, kept for the next system of the same step.
pub struct CarriedPreconditioner {
    pub preconditioner: Preconditioner,
    /// The matrix of the system it was built for, and the unknown of each particle in it.
    pub matrix: SparseMatrix,
    pub unknown_of: Vec<u32>,
}

/// The system's matrix with its preconditioner, built at most once a step and used for every
/// right-hand side of it (the main solve and a body's two acceleration responses).
pub struct PressureSolver<'a> {
    system: &'a PressureSystem,
    choice: PreconditionerChoice,
    /// What the preconditioner is built from (the strip classes for ILU(0), the positions for the
    /// multigrid).
    class_of_row: Vec<u32>,
    points: Vec<Vector2<f64>>,
    strips: usize,
    multigrid: MultigridSettings,
    /// Built on the first solve that needs it.
    preconditioner: OnceLock<Preconditioner>,
    /// z = D⁻¹ r, for the trial before the multigrid's set-up, and its iterations.
    jacobi: Option<Preconditioner>,
    trial_iterations: usize,
    max_iterations: usize,
    /// Start of the step, for the error message.
    time: f64,
}

impl<'a> PressureSolver<'a> {
    /// Prepares the preconditioner (built on the first solve that needs it; with the multigrid, a
    /// Jacobi trial first when `last_iterations`, the last step's, were at most
    /// `numerics.jacobi_trial_iterations`). ILU(0) is factored in `numerics.ilu_blocks` vertical strips: the
    /// unknowns within half a kernel support of a cut between strips are that cut's separator
    /// (`solver::block_ilu`), so the strips' interiors are factored and swept in parallel, and the result
    /// is the same for any thread count.
    pub fn new(
        system: &'a PressureSystem,
        positions: &[Vector2<f64>],
        basin_width: f64,
        search_radius: f64,
        numerics: &Numerics,
        time: f64,
        last_iterations: u64,
    ) -> Self {
        // Each preconditioner gets only what it reads: the strip classes for ILU(0), the positions for
        // the multigrid.
        let strips = numerics.ilu_blocks;
        let class_of_row: Vec<u32> = if numerics.preconditioner == PreconditionerChoice::Ilu0 {
            system
                .particle_of
                .iter()
                .map(|&p| {
                    block_ilu::class_of(
                        positions[p as usize].x,
                        basin_width,
                        strips,
                        0.5 * search_radius,
                    )
                })
                .collect()
        } else {
            Vec::new()
        };
        let points: Vec<Vector2<f64>> =
            if numerics.preconditioner == PreconditionerChoice::Multigrid {
                system
                    .particle_of
                    .iter()
                    .map(|&p| positions[p as usize])
                    .collect()
            } else {
                Vec::new()
            };
        // The trial pays where the last step's solves were nearly converged from their warm start (a
        // step of still water takes one multigrid iteration); where they were not (an entry: 15–20
        // iterations in three or four solves) it would be forgotten every time.
        let trial_iterations = numerics.jacobi_trial_iterations;
        let trial = numerics.preconditioner == PreconditionerChoice::Multigrid
            && trial_iterations > 0
            && last_iterations <= trial_iterations as u64;
        let jacobi =
            trial.then(|| Preconditioner::new(PreconditionerChoice::Jacobi, &system.matrix));
        Self {
            system,
            choice: numerics.preconditioner,
            class_of_row,
            points,
            strips,
            multigrid: multigrid_settings(numerics),
            preconditioner: OnceLock::new(),
            jacobi,
            trial_iterations,
            max_iterations: numerics.ppe_max_iterations,
            time,
        }
    }

    /// Takes `carried`, the preconditioner of an earlier system of this step (the solve before a
    /// separation re-solve), carried over to this system where it can be
    /// ([`Preconditioner::carried_over`]) instead of a set-up afresh. A deterministic function of the
    /// step's inputs, as the set-up is.
    pub fn adopt(&mut self, carried: &CarriedPreconditioner) {
        // Both systems number the same particles.
        let old_of_new: Vec<u32> = (self.system.particle_of.iter())
            .map(|&p| match carried.unknown_of[p as usize] {
                NOT_AN_UNKNOWN => NOT_CARRIED,
                old => old,
            })
            .collect();
        let (built_on, fine) = (&carried.matrix, &self.system.matrix);
        if let Some(p) = (carried.preconditioner).carried_over(built_on, &old_of_new, fine) {
            let _ = self.preconditioner.set(p);
        }
    }

    /// The preconditioner built by this solver's solves (none if none needed it).
    pub fn into_preconditioner(self) -> Option<Preconditioner> {
        self.preconditioner.into_inner()
    }

    /// The system's matrix.
    pub fn matrix(&self) -> &SparseMatrix {
        &self.system.matrix
    }

    /// The iterations a solve may take before it counts as not converged.
    pub fn max_iterations(&self) -> usize {
        self.max_iterations
    }

    /// The preconditioner of the scene's choice (the multigrid by default), built on first use. Two
    /// solves may need it at once (the body's two responses run side by side): each builds it if it is
    /// not there yet and the first stored is kept. Both builds are the same bits, and neither waits on the other, so a
    /// thread of the pool that runs the other solve while it builds (rayon lets a waiting thread take
    /// queued work) cannot re-enter a build in progress.
    pub fn preconditioner(&self) -> &Preconditioner {
        if let Some(built) = self.preconditioner.get() {
            return built;
        }
        let layout = PreconditionerLayout {
            class_of_row: &self.class_of_row,
            strips: self.strips,
            points: &self.points,
            multigrid: self.multigrid,
        };
        let built = Preconditioner::build(self.choice, &self.system.matrix, &layout);
        // Another solve may have stored its identical copy meanwhile: then this one is dropped.
        let _ = self.preconditioner.set(built);
        self.preconditioner.get().expect("stored above")
    }

    /// Solves A x = `rhs` to the relative residual `tolerance`, warm-started from `x`; returns the
    /// iterations. A solve that does not converge stops the step with its figures.
    ///
    /// With the multigrid, a trial of `numerics.jacobi_trial_iterations` Jacobi-preconditioned iterations
    /// comes first: where the warm start is nearly the solution (still water, a body's responses to
    /// its acceleration one step on) it converges and the step pays no multigrid set-up, which costs
    /// as much as a whole solve (G&L at dx 5 mm: 11.5 ms against 10.4 ms for 6 iterations). A trial that
    /// does not converge is forgotten: the multigrid's solve starts from the warm start, as without it.
    pub fn solve(
        &self,
        rhs: &[f64],
        x: &mut [f64],
        tolerance: f64,
    ) -> Result<u64, SimulationError> {
        self.solve_with(rhs, x, tolerance, true)
    }

    /// Whether the preconditioner has been built (by an earlier solve of this system).
    pub fn has_preconditioner(&self) -> bool {
        self.preconditioner.get().is_some()
    }

    /// [`Self::solve`], with the Jacobi trial only if `trial` (and the scene's settings allow it). A
    /// caller decides `trial` before solves that run side by side, so that no solve's arithmetic
    /// depends on which of them built the preconditioner first.
    pub fn solve_with(
        &self,
        rhs: &[f64],
        x: &mut [f64],
        tolerance: f64,
        trial: bool,
    ) -> Result<u64, SimulationError> {
        self.solve_until(rhs, x, tolerance, trial, &mut |_| false)
    }

    /// [`Self::solve_with`], the multigrid's BiCGSTAB also stopping when `enough(x)` says so after an
    /// iteration ([`bicgstab::solve_operator_until`]).
    pub fn solve_until(
        &self,
        rhs: &[f64],
        x: &mut [f64],
        tolerance: f64,
        trial: bool,
        enough: &mut dyn FnMut(&[f64]) -> bool,
    ) -> Result<u64, SimulationError> {
        let mut trial_iterations = 0;
        if let Some(jacobi) = self.jacobi.as_ref().filter(|_| trial) {
            let mut trial = x.to_vec();
            let matrix = &self.system.matrix;
            let report = bicgstab::solve(
                matrix,
                jacobi,
                rhs,
                &mut trial,
                tolerance,
                self.trial_iterations,
            );
            if report.converged {
                x.copy_from_slice(&trial);
                return Ok(report.iterations as u64);
            }
            trial_iterations = report.iterations as u64;
        }
        // The preconditioner is built at its first application, not before the solve: a warm start
        // that already meets the tolerance (still water's main solve, a held body's responses) returns
        // after the residual check and pays no set-up. The arithmetic is that of `bicgstab::solve`.
        let matrix = &self.system.matrix;
        let report = bicgstab::solve_operator_until(
            matrix,
            &|r, z| self.preconditioner().apply(matrix, r, z),
            rhs,
            x,
            tolerance,
            self.max_iterations,
            enough,
        );

        if report.converged {
            // Every iteration is counted, the forgotten trial's too: they are the solve's cost.
            Ok(trial_iterations + report.iterations as u64)
        } else {
            Err(SimulationError::PressureNotConverged {
                time: self.time,
                iterations: report.iterations,
                residual: report.relative_residual,
                tolerance,
            })
        }
    }
}
