//! A free body's solves stop at what is used of them (`numerics.response_force_tolerance`: a response
//! once its force on the body stops moving; `numerics.separation_test_tolerance`: a provisional solve at
//! a loose tolerance, tightened when nothing separates; docs/notes/solve_stopping_rules.md). The
//! Greenhow & Lin entry at dx = 10 mm to 0.12 s: the same trajectory as the residual's tolerances alone,
//! with fewer iterations, and the same bits on one and two threads.

mod common;

/// The penetration at every step of the entry, and the pressure iterations, with `overrides`.
fn entry(overrides: &[&str]) -> (Vec<f64>, u64) {
    let (curve, iterations) = common::entry_curve(overrides);
    (curve.into_iter().map(|(_, h)| h).collect(), iterations)
}

#[test]
fn the_stopping_rules_keep_the_trajectory_with_fewer_iterations() {
    let (rules, iterations_rules) = entry(&[]);
    let (residual, iterations_residual) = entry(&[
        "numerics.response_force_tolerance=0",
        "numerics.separation_test_tolerance=1e-5",
    ]);
    assert_eq!(rules.len(), residual.len(), "the same steps");
    let largest = (rules.iter().zip(&residual))
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    println!(
        "largest penetration difference {largest:.2e} m; iterations {iterations_rules} against \
         {iterations_residual}"
    );
    // Measured 1e-8 m (docs/notes/solve_stopping_rules.md); the bound for a tolerance is 1e-4 m.
    assert!(largest < 1e-5, "{largest}");
    assert!(
        (iterations_rules as f64) < 0.9 * iterations_residual as f64,
        "{iterations_rules} against {iterations_residual}"
    );
}

#[test]
fn the_stopping_rules_give_the_same_bits_on_one_and_two_threads() {
    let (one, _) = entry(&["numerics.threads=1"]);
    let (two, _) = entry(&["numerics.threads=2"]);
    let bits = |c: &[f64]| c.iter().map(|h| h.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&one), bits(&two));
}
