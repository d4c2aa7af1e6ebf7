//! BiCGSTAB with a Jacobi preconditioner (van der Vorst 1992), for the non-symmetric pressure system.

use super::parallel::{dot, tasks, update_pair_with_sums, update_with_sums};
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
        a,
        &|r, z| preconditioner.apply(a, r, z),
        b,
        x,
        tolerance,
        max_iterations,
    )
}

/// y = A v, or z = M⁻¹ r: an operator given by what it does to a vector.
pub type Operator<'a> = dyn Fn(&[f64], &mut [f64]) + 'a;

/// The system's operator A, which BiCGSTAB applies twice an iteration, each time followed by dot
/// products of the result.
pub trait LinearOperator {
    /// out = A v.
    fn apply(&self, v: &[f64], out: &mut [f64]);

    /// out = A v and [out·u, out·out], the sums with the bits of [`dot`]. A sparse matrix does it in one
    /// pass ([`SparseMatrix::multiply_with_dots`]).
    fn apply_with_dots(&self, v: &[f64], out: &mut [f64], u: &[f64]) -> [f64; 2] {
        self.apply(v, out);
        [dot(out, u), dot(out, out)]
    }
}

impl LinearOperator for SparseMatrix {
    fn apply(&self, v: &[f64], out: &mut [f64]) {
        self.multiply(v, out);
    }

    fn apply_with_dots(&self, v: &[f64], out: &mut [f64], u: &[f64]) -> [f64; 2] {
        self.multiply_with_dots(v, out, u)
    }
}

/// An operator given as a function (a system with more unknowns than a sparse matrix holds, such as the
/// pressure bordered by the body's acceleration).
pub struct FnOperator<'a>(pub &'a Operator<'a>);

impl LinearOperator for FnOperator<'_> {
    fn apply(&self, v: &[f64], out: &mut [f64]) {
        (self.0)(v, out);
    }
}

/// [`solve`] for any operator and a preconditioner given as a function.
///
/// Each vector update is fused with the dot products that follow it (one pass and one join instead of
/// two or three: [`update_with_sums`]), every sum with the bits of [`dot`], so the iterates are those
/// of the unfused recurrence.
pub fn solve_operator(
    a: &dyn LinearOperator,
    preconditioner: &Operator,
    b: &[f64],
    x: &mut [f64],
    tolerance: f64,
    max_iterations: usize,
) -> SolveReport {
    solve_operator_until(
        a,
        preconditioner,
        b,
        x,
        tolerance,
        max_iterations,
        &mut |_| false,
    )
}

/// [`solve_operator`] that also stops, converged, when `enough(x)` says so after an iteration: for a
/// solve whose use is one functional of x (the force of a body's response), met long before the
/// residual's tolerance.
pub fn solve_operator_until(
    a: &dyn LinearOperator,
    preconditioner: &Operator,
    b: &[f64],
    x: &mut [f64],
    tolerance: f64,
    max_iterations: usize,
    enough: &mut dyn FnMut(&[f64]) -> bool,
) -> SolveReport {
    let n = b.len();
    let b_norm = dot(b, b).sqrt();
    let scale = if b_norm > 0.0 { b_norm } else { 1.0 };
    let mut r = vec![0.0; n];
    a.apply(x, &mut r);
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
    // r̂·r of the current r when the last update computed it (None after r̂ changes).
    let mut rho_next: Option<f64> = None;
    for iteration in 1..=max_iterations {
        done = iteration;
        let mut rho_new = rho_next.take().unwrap_or_else(|| dot(&r_hat, &r));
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
        let [denominator, _] = a.apply_with_dots(&y, &mut v, &r_hat);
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
        let [s_squared] = update_with_sums(&mut r, |i, ri| {
            *ri -= alpha * v[i];
            [*ri * *ri]
        });
        let s_norm = s_squared.sqrt() / scale;
        if s_norm <= tolerance {
            tasks(x).zip(&y).for_each(|(xi, yi)| *xi += alpha * yi);
            return SolveReport {
                iterations: iteration,
                relative_residual: s_norm,
                converged: true,
            };
        }
        preconditioner(&r, &mut z);
        let [tr, tt] = a.apply_with_dots(&z, &mut t, &r);
        omega = if tt > 0.0 { tr / tt } else { 0.0 };
        let [r_squared, r_hat_r] = update_pair_with_sums(x, &mut r, |i, xi, ri| {
            *xi += alpha * y[i] + omega * z[i];
            *ri -= omega * t[i];
            [*ri * *ri, r_hat[i] * *ri]
        });
        rho_next = Some(r_hat_r);
        let residual = r_squared.sqrt() / scale;
        if residual <= tolerance || enough(x) {
            return SolveReport {
                iterations: iteration,
                relative_residual: residual,
                converged: true,
            };
        }
    }
    // Recompute the true residual: the recursive one can drift after a breakdown.
    a.apply(x, &mut t);
    let true_residual = super::parallel::ordered_sum(n, |i| (b[i] - t[i]).powi(2)).sqrt() / scale;
    SolveReport {
        iterations: done,
        relative_residual: true_residual,
        converged: true_residual <= tolerance,
    }
}
