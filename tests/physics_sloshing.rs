//! Sloshing tank: with no body and no input of work, the fluid's mechanical energy (kinetic + potential)
//! can only fall. Its rise measures the energy the numerics create.

use plunge::{Scene, Simulation};

fn mechanical_energy(sim: &Simulation) -> f64 {
    let o = sim.observables();
    o.kinetic_energy + o.potential_energy
}

/// Sloshes scenes/sloshing.toml (dx = 10 mm) for 1 s with the given overrides: (energy change, peak kinetic
/// energy), J/m.
fn slosh_for_one_second(overrides: &[&str]) -> (f64, f64) {
    let mut all = vec!["numerics.threads=2".to_string()];
    all.extend(overrides.iter().map(|o| o.to_string()));
    let scene =
        Scene::from_toml_with_overrides(include_str!("../scenes/sloshing.toml"), &all).unwrap();
    let mut sim = Simulation::new(scene).unwrap();
    let start = mechanical_energy(&sim);
    let mut peak_kinetic: f64 = 0.0;
    let mut t = 0.0;
    while t < 1.0 - 1e-9 {
        t += 0.05;
        sim.advance_to(t).unwrap();
        peak_kinetic = peak_kinetic.max(sim.observables().kinetic_energy);
    }
    let gain = mechanical_energy(&sim) - start;
    eprintln!("sloshing {overrides:?}, dx = 10 mm, 1 s: mechanical energy {gain:+.2} J/m, peak kinetic energy {peak_kinetic:.2} J/m");
    assert!(
        peak_kinetic > 5.0,
        "the block must slosh for the test to mean something"
    );
    (gain, peak_kinetic)
}

#[test]
fn sloshing_water_gains_no_more_than_a_little_energy_in_its_first_second() {
    let (gain, _) = slosh_for_one_second(&[]);
    // Measured +0.64 J with the numerical viscosity α = 0.005 (+3.95 J after 3 s); +1.9 J without it
    // (+17 J after 3 s); +3.9 J with A = 2 shifting; the bare spring gave +35 J. The block's potential
    // energy above the level it settles to is about 15 J. Most of what is left is the particles' volume
    // drifting (the water expands and its centre of mass rises): see the test below.
    assert!(
        gain < 1.5,
        "the scheme created {gain:.2} J/m in 1 s of sloshing"
    );
}

#[test]
fn with_the_density_invariant_source_sloshing_water_loses_energy() {
    // γ = 0.02 holds the particles' volume, and with it the energy the expanding water gained: measured
    // −0.99 / −1.50 / −1.68 J/m at 1 / 2 / 3 s, against +0.43 / +1.81 / +4.67 J/m with γ = 0.
    let (gain, _) = slosh_for_one_second(&["numerics.density_invariance=0.02"]);
    assert!(
        gain < 0.0,
        "with the density-invariant source the scheme still created {gain:.2} J/m in 1 s"
    );
}
