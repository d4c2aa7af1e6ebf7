//! A submerged cylinder forced to oscillate (scenes/driven_cylinder.toml) at coarse resolution: its force
//! follows added mass and damping period after period, and the fluid gains no more energy than the body
//! gives it. The fine-resolution figures are in docs/validation.md (scripts/driven_cylinder.py).

use plunge::{Scene, Simulation};
use std::f64::consts::PI;

const DRIVEN: &str = include_str!("../scenes/driven_cylinder.toml");

/// One output row: t, force, velocity and acceleration along the forcing axis, fluid energy, body work.
struct Sample {
    t: f64,
    force: f64,
    velocity: f64,
    acceleration: f64,
    energy: f64,
    body_work: f64,
}

fn run(overrides: &[&str], periods: f64, axis: usize) -> Vec<Sample> {
    let overrides: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    let scene = Scene::from_toml_with_overrides(DRIVEN, &overrides).unwrap();
    let frequency = scene.body.as_ref().unwrap().oscillation_frequency;
    let mut sim = Simulation::new(scene).unwrap();
    let mut samples = Vec::new();
    let (mut k, interval) = (0, 0.002);
    while (k as f64) * interval < periods / frequency - 1e-9 {
        k += 1;
        sim.advance_to(k as f64 * interval).unwrap();
        let o = sim.observables();
        let b = o.body.unwrap();
        let budget = o.energy_budget.unwrap();
        samples.push(Sample {
            t: o.t,
            force: [b.force_x, b.force_y][axis],
            velocity: [b.vx, b.vy][axis],
            acceleration: [b.ax, b.ay][axis],
            energy: o.kinetic_energy + o.potential_energy,
            body_work: budget.body_work,
        });
    }
    samples
}

/// Least-squares fit F = −Ca ρπr² a + B v + c over the samples: (Ca, unexplained fraction).
fn fit(samples: &[&Sample]) -> (f64, f64) {
    let reference_mass = 1000.0 * PI * 0.055 * 0.055;
    let rows: Vec<[f64; 3]> = samples
        .iter()
        .map(|s| [-reference_mass * s.acceleration, s.velocity, 1.0])
        .collect();
    // Normal equations, 3 × 3.
    let mut a = nalgebra::Matrix3::zeros();
    let mut b = nalgebra::Vector3::zeros();
    for (r, s) in rows.iter().zip(samples) {
        let r = nalgebra::Vector3::from(*r);
        a += r * r.transpose();
        b += r * s.force;
    }
    let c = a.try_inverse().unwrap() * b;
    let n = samples.len() as f64;
    let mean = samples.iter().map(|s| s.force).sum::<f64>() / n;
    let spread = (samples
        .iter()
        .map(|s| (s.force - mean).powi(2))
        .sum::<f64>()
        / n)
        .sqrt();
    let residuals: Vec<f64> = rows
        .iter()
        .zip(samples)
        .map(|(r, s)| s.force - (c[0] * r[0] + c[1] * r[1] + c[2]))
        .collect();
    let rmean = residuals.iter().sum::<f64>() / n;
    let rspread = (residuals.iter().map(|r| (r - rmean).powi(2)).sum::<f64>() / n).sqrt();
    (c[0], rspread / spread)
}

fn check(overrides: &[&str], axis: usize, label: &str) {
    let periods = 4.0;
    let samples = run(overrides, periods, axis);
    let period = 1.0 / 3.0;
    for k in 1..periods as usize {
        let window: Vec<&Sample> = samples
            .iter()
            .filter(|s| s.t >= k as f64 * period - 1e-9 && s.t <= (k + 1) as f64 * period + 1e-9)
            .collect();
        let (ca, unexplained) = fit(&window);
        eprintln!(
            "{label}, period {}: Ca = {ca:.3}, unexplained {unexplained:.3}",
            k + 1
        );
        // Potential flow (scripts/potential_flow_added_mass.py): 0.935 along x and 1.003 along y with the
        // linearised free surface at 3 Hz in this basin (dx = 20 mm, 2.75 spacings per radius, was too coarse
        // to hold these bounds).
        assert!(
            (0.75..1.2).contains(&ca),
            "{label}, period {}: Ca = {ca}",
            k + 1
        );
        assert!(
            unexplained < 0.25,
            "{label}, period {}: unexplained {unexplained}",
            k + 1
        );
    }
    // The fluid holds no more energy than the body gave it, beyond the settling of the band around the
    // body where the density source is left out (about 1.5 J/m at dx = 10 mm within 0.6 s; the seed's
    // surface-pair repulsion and γ = 0 gave 6 J/m more by the fourth period, docs/validation.md).
    let e0 = samples[0].energy;
    for s in &samples {
        let excess = s.energy - e0 - s.body_work;
        assert!(
            excess < 2.0,
            "{label}: at t = {:.3} s the fluid gained {excess:.3} J/m more than the body's work",
            s.t
        );
    }
}

#[test]
fn a_cylinder_driven_horizontally_feels_added_mass_and_gives_the_fluid_no_spurious_energy() {
    check(&["numerics.dx=0.01"], 0, "horizontal");
}

#[test]
fn a_cylinder_driven_vertically_feels_added_mass_and_gives_the_fluid_no_spurious_energy() {
    check(
        &["numerics.dx=0.01", "body.oscillation_amplitude=[0.0, 0.01]"],
        1,
        "vertical",
    );
}
