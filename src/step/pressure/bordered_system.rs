//! A free body's pressure and acceleration from one bordered system (`numerics.body_coupling =
//! "bordered"`; docs/notes/bordered_body_system.md).
//!
//! The boundary rows carry g − a_w, so the pressure system is A p = b₀ + R a, with R's columns the
//! right-hand sides of unit accelerations (non-zero on the body's Neumann rows); the load is affine,
//! F(p, a) = C p + D a + F₀. With Newton's law m a = F(p, a) + F_viscous + F_contact + m g:
//!
//!   [ A   −R     ] [p]   [b₀]
//!   [ −C  m I − D] [a] = [f ],   f = F₀ + F_viscous + F_contact + m g.
//!
//! Its Schur complement on a is m I − D − C A⁻¹ R = m I + M, M the added-mass matrix. Right-
//! preconditioned by the block lower-triangular P = [A, 0; −C, S] with A⁻¹ by a V-cycle and S = m I + M
//! from the stored responses, P⁻¹K is block upper-triangular with identity blocks when both are exact
//! (all eigenvalues 1): BiCGSTAB then needs about the iterations of the pressure alone.

use super::body_coupling::BodyCoupling;
use crate::error::SimulationError;
use crate::solver::bicgstab::{solve_operator, FnOperator};
use nalgebra::{Matrix2, Vector2};

/// Solves the bordered system from the warm start `solution` (pressure unknowns) and `a0` (the
/// acceleration), with `added` (the stored added mass) in the preconditioner's Schur complement and
/// `other_force` = F_viscous + F_contact + m g; returns the acceleration, leaves p in `solution` and adds
/// the iterations.
pub fn solve_bordered(
    coupling: &BodyCoupling,
    solution: &mut [f64],
    a0: Vector2<f64>,
    added: Matrix2<f64>,
    other_force: Vector2<f64>,
    iterations: &mut u64,
) -> Result<Vector2<f64>, SimulationError> {
    let (ctx, inputs, frame, system) = (
        coupling.ctx,
        coupling.inputs,
        coupling.frame,
        coupling.system,
    );
    let n = solution.len();
    let nf = inputs.divergence.len();
    let rho0 = ctx.rest_density;
    let body_start = inputs.previous.body_start;
    let mass = frame.body.mass;
    let gma0 = |w: usize| frame.g_minus_a(w, Vector2::zeros());
    let unit = |axis: usize| {
        move |w: usize| {
            let mut e = Vector2::zeros();
            if w >= body_start {
                e[axis] = -1.0;
            }
            e
        }
    };
    let b0 = system.right_hand_side(nf, rho0, true, gma0);
    let columns = [0, 1].map(|k| system.right_hand_side(nf, rho0, false, unit(k)));
    let zeros = vec![0.0; n];
    let f0 = coupling.force(&zeros, true, &gma0);
    // D's columns: the load of a unit acceleration with p = 0 (the ring's lever term).
    let d = [0, 1].map(|k| coupling.force(&zeros, false, &unit(k)));
    let d = Matrix2::from_columns(&d);
    let none = |_: usize| Vector2::zeros();
    let load_of = |p: &[f64]| coupling.force(p, false, &none);
    let f = f0 + other_force;
    // Newton's rows scaled so that their right-hand side weighs as much as the pressure rows' in the
    // residual BiCGSTAB tests.
    let b_norm = b0.iter().map(|v| v * v).sum::<f64>().sqrt();
    let f_norm = f.norm().max(mass * ctx.gravity.norm());
    let sigma = if b_norm > 0.0 && f_norm > 0.0 {
        b_norm / f_norm
    } else {
        1.0
    };
    let newton = Matrix2::identity() * mass - d;
    let schur_inverse = (Matrix2::identity() * mass + added)
        .try_inverse()
        .unwrap_or_else(|| Matrix2::identity() / mass);
    let mut rhs = b0;
    rhs.extend([sigma * f.x, sigma * f.y]);
    let mut x: Vec<f64> = solution.to_vec();
    x.extend([a0.x, a0.y]);
    let matrix = coupling.solver.matrix();
    let apply = |v: &[f64], out: &mut [f64]| {
        let (vp, va) = v.split_at(n);
        let (op, oa) = out.split_at_mut(n);
        matrix.multiply(vp, op);
        let (ax, ay) = (va[0], va[1]);
        let (rx, ry) = (&columns[0], &columns[1]);
        op.iter_mut()
            .zip(rx.iter().zip(ry))
            .for_each(|(o, (cx, cy))| *o -= ax * cx + ay * cy);
        let row = newton * Vector2::new(ax, ay) - load_of(vp);
        oa[0] = sigma * row.x;
        oa[1] = sigma * row.y;
    };
    let multigrid = coupling.solver.preconditioner();
    let precondition = |r: &[f64], z: &mut [f64]| {
        let (rp, ra) = r.split_at(n);
        let (zp, za) = z.split_at_mut(n);
        multigrid.apply(matrix, rp, zp);
        let a = schur_inverse * (Vector2::new(ra[0], ra[1]) / sigma + load_of(zp));
        za[0] = a.x;
        za[1] = a.y;
    };
    let tolerance = ctx.numerics.ppe_tolerance;
    let report = solve_operator(
        &FnOperator(&apply),
        &precondition,
        &rhs,
        &mut x,
        tolerance,
        coupling.solver.max_iterations(),
    );
    *iterations += report.iterations as u64;
    if !report.converged {
        return Err(SimulationError::PressureNotConverged {
            time: ctx.time,
            iterations: report.iterations,
            residual: report.relative_residual,
            tolerance,
        });
    }
    solution.copy_from_slice(&x[..n]);
    Ok(Vector2::new(x[n], x[n + 1]))
}
