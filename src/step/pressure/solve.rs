//! The linear solve of the pressure pass: BiCGSTAB with a multigrid, ILU(0) or Jacobi preconditioner.

use super::assembly::PressureSystem;
use crate::error::SimulationError;
use crate::scene::Numerics;
use crate::solver::bicgstab;
use crate::solver::block_ilu;
use crate::solver::multigrid::MultigridSettings;
use crate::solver::preconditioner::{Preconditioner, PreconditionerChoice, PreconditionerLayout};
use nalgebra::Vector2;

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

/// The system's matrix with its preconditioner, built once a step and used for every right-hand side
/// of it (the main solve and a body's two acceleration responses).
pub struct PressureSolver<'a> {
    system: &'a PressureSystem,
    preconditioner: Preconditioner,
    max_iterations: usize,
    /// Start of the step, for the error message.
    time: f64,
}

impl<'a> PressureSolver<'a> {
    /// Builds the preconditioner. ILU(0) is factored in `numerics.ilu_blocks` vertical strips: the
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
        let layout = PreconditionerLayout {
            class_of_row: &class_of_row,
            strips,
            points: &points,
            multigrid: multigrid_settings(numerics),
        };
        let preconditioner =
            Preconditioner::build(numerics.preconditioner, &system.matrix, &layout);
        Self {
            system,
            preconditioner,
            max_iterations: numerics.ppe_max_iterations,
            time,
        }
    }

    /// Solves A x = `rhs` to the relative residual `tolerance`, warm-started from `x`; returns the
    /// iterations. A solve that does not converge stops the step with its figures.
    pub fn solve(
        &self,
        rhs: &[f64],
        x: &mut [f64],
        tolerance: f64,
    ) -> Result<u64, SimulationError> {
        let report = bicgstab::solve(
            &self.system.matrix,
            &self.preconditioner,
            rhs,
            x,
            tolerance,
            self.max_iterations,
        );
        if report.converged {
            Ok(report.iterations as u64)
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
