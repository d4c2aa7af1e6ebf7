//! BiCGSTAB with a Jacobi preconditioner (van der Vorst 1992), for the non-symmetric pressure system.

use super::parallel::{dot, tasks};
use super::preconditioner::Preconditioner;
use super::sparse_matrix::SparseMatrix;
use rayon::prelude::*;

/// How a solve ended.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SolveReport {
    pub iterations: usize,
    /// ‖b − Ax‖ / ‖b‖ at the end (‖b‖ replaced by 1 when b = 0).
    pub relative_residual: f64,
    pub converged: bool,
}

/// Solves A x = b from the initial guess in `x` (a warm start), to ‖r‖ ≤ tol ‖b‖, right-preconditioned
/// by M (so the residual tested is the true one, not a preconditioned one).
pub fn solve(
    a: &SparseMatrix,
    preconditioner: &Preconditioner,
    b: &[f64],
    x: &mut [f64],
    tolerance: f64,
    max_iterations: usize,
) -> SolveReport {
    solve_operator(
        &|v, out| a.multiply(v, out),
        &|r, z| preconditioner.apply(a, r, z),
        b,
        x,
        tolerance,
        max_iterations,
    )
}

/// y = A v, or z = M⁻¹ r: an operator given by what it does to a vector.
pub type Operator<'a> = dyn Fn(&[f64], &mut [f64]) + 'a;

/// [`solve`] for an operator and a preconditioner given as functions (a system with more unknowns than
/// a sparse matrix holds, such as the pressure bordered by the body's acceleration).
pub fn solve_operator(
    a: &Operator,
    preconditioner: &Operator,
    b: &[f64],
    x: &mut [f64],
    tolerance: f64,
    max_iterations: usize,
) -> SolveReport {
    let n = b.len();
    let b_norm = dot(b, b).sqrt();
    let scale = if b_norm > 0.0 { b_norm } else { 1.0 };
    let mut r = vec![0.0; n];
    a(x, &mut r);
    tasks(&mut r).zip(b).for_each(|(ri, bi)| *ri = bi - *ri);
    let residual = dot(&r, &r).sqrt() / scale;
    if residual <= tolerance || n == 0 {
        return SolveReport {
            iterations: 0,
            relative_residual: residual,
            converged: true,
        };
    }
    let mut r_hat = r.clone();
    let mut restarts = 0;
    let mut p = vec![0.0; n];
    let mut v = vec![0.0; n];
    let mut y = vec![0.0; n];
    let mut z = vec![0.0; n];
    let mut t = vec![0.0; n];
    let (mut rho, mut alpha, mut omega) = (1.0_f64, 1.0_f64, 1.0_f64);
    let mut done = 0;
    for iteration in 1..=max_iterations {
        done = iteration;
        let mut rho_new = dot(&r_hat, &r);
        if (rho_new.abs() < 1e-30 * dot(&r, &r) || omega == 0.0)
            && restarts < 20
            && rho_new.is_finite()
        {
            // Breakdown (r̂ ⟂ r, or ω = 0): restart the recurrence from the current residual.
            r_hat.copy_from_slice(&r);
            rho_new = dot(&r_hat, &r);
            rho = 1.0;
            alpha = 1.0;
            omega = 1.0;
            p.iter_mut().for_each(|v| *v = 0.0);
            v.iter_mut().for_each(|v| *v = 0.0);
            restarts += 1;
        }
        if rho_new == 0.0 || !rho_new.is_finite() {
            break;
        }
        let beta = (rho_new / rho) * (alpha / omega);
        rho = rho_new;
        tasks(&mut p)
            .zip(&r)
            .zip(&v)
            .for_each(|((pi, ri), vi)| *pi = ri + beta * (*pi - omega * vi));
        preconditioner(&p, &mut y);
        a(&y, &mut v);
        let denominator = dot(&r_hat, &v);
        if denominator == 0.0 || !denominator.is_finite() {
            if restarts < 20 {
                // r̂ ⟂ Ap: restart from the current residual rather than give up.
                r_hat.copy_from_slice(&r);
                omega = 0.0;
                restarts += 1;
                continue;
            }
            break;
        }
        alpha = rho / denominator;
        // s = r − αv, stored in r.
        tasks(&mut r).zip(&v).for_each(|(ri, vi)| *ri -= alpha * vi);
        let s_norm = dot(&r, &r).sqrt() / scale;
        if s_norm <= tolerance {
            tasks(x).zip(&y).for_each(|(xi, yi)| *xi += alpha * yi);
            return SolveReport {
                iterations: iteration,
                relative_residual: s_norm,
                converged: true,
            };
        }
        preconditioner(&r, &mut z);
        a(&z, &mut t);
        let tt = dot(&t, &t);
        omega = if tt > 0.0 { dot(&t, &r) / tt } else { 0.0 };
        tasks(x)
            .zip(&y)
            .zip(&z)
            .for_each(|((xi, yi), zi)| *xi += alpha * yi + omega * zi);
        tasks(&mut r).zip(&t).for_each(|(ri, ti)| *ri -= omega * ti);
        let residual = dot(&r, &r).sqrt() / scale;
        if residual <= tolerance {
            return SolveReport {
                iterations: iteration,
                relative_residual: residual,
                converged: true,
            };
        }
    }
    // Recompute the true residual: the recursive one can drift after a breakdown.
    a(x, &mut t);
    let true_residual = super::parallel::ordered_sum(n, |i| (b[i] - t[i]).powi(2)).sqrt() / scale;
    SolveReport {
        iterations: done,
        relative_residual: true_residual,
        converged: true_residual <= tolerance,
    }
}
