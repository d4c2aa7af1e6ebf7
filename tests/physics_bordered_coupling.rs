//! A free body's Newton's law solved with the pressure in one bordered system
//! (`numerics.body_coupling = "bordered"`, src/step/pressure/bordered_system.rs) against the responses'
//! closure (the default): the Greenhow & Lin entry at dx = 10 mm to 0.12 s.

mod common;
use common::entry_curve as entry;

fn at(curve: &[(f64, f64)], t: f64) -> f64 {
    let k = curve.partition_point(|p| p.0 < t).clamp(1, curve.len() - 1);
    let ((t0, h0), (t1, h1)) = (curve[k - 1], curve[k]);
    h0 + (h1 - h0) * (t - t0) / (t1 - t0)
}

/// The two closures solve the same equations (the bordered one exactly, the responses' to their
/// tolerance): the penetration agrees within 0.2 mm over the entry, and the bordered system, with the
/// responses only every fourth step, takes fewer pressure iterations.
#[test]
fn the_bordered_system_follows_the_responses_closure_with_fewer_iterations() {
    let (responses, iterations_responses) = entry(&[]);
    let (bordered, iterations_bordered) = entry(&[
        "numerics.body_coupling=\"bordered\"",
        "numerics.added_mass_refresh=4",
    ]);
    let largest = (1..=12)
        .map(|k| (at(&responses, 0.01 * k as f64) - at(&bordered, 0.01 * k as f64)).abs())
        .fold(0.0, f64::max);
    println!(
        "largest penetration difference {:.3} mm; iterations {iterations_responses} (responses) against \
         {iterations_bordered} (bordered)",
        largest * 1e3
    );
    assert!(largest < 2e-4, "{largest}");
    assert!(
        iterations_bordered < iterations_responses,
        "{iterations_bordered} ≥ {iterations_responses}"
    );
}

/// The bordered solve is the same arithmetic on any thread count.
#[test]
fn the_bordered_system_gives_the_same_bits_on_one_and_two_threads() {
    let run = |threads: &str| {
        entry(&[
            "numerics.body_coupling=\"bordered\"",
            "numerics.added_mass_refresh=4",
            threads,
        ])
    };
    let (one, _) = run("numerics.threads=1");
    let (two, _) = run("numerics.threads=2");
    let bits = |c: &[(f64, f64)]| c.iter().map(|p| p.1.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&one), bits(&two));
}
