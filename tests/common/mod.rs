//! What several physics tests share: the Greenhow & Lin entry at dx = 10 mm.

use plunge::{Scene, Simulation};

/// The Greenhow & Lin entry (scenes/greenhow_lin_rho500.toml) at dx = 10 mm with `overrides`.
pub fn greenhow_lin_dx10(overrides: &[&str]) -> Simulation {
    let text = include_str!("../../scenes/greenhow_lin_rho500.toml");
    let mut sets = vec!["numerics.dx=0.01".to_string()];
    sets.extend(overrides.iter().map(|s| s.to_string()));
    let scene = Scene::from_toml_with_overrides(text, &sets).expect("scene");
    Simulation::new(scene).expect("simulation")
}

/// (t, penetration) at every step of that entry to 0.12 s at its own Δt, and the pressure iterations.
#[allow(dead_code)] // not every test file that includes the module uses it
pub fn entry_curve(overrides: &[&str]) -> (Vec<(f64, f64)>, u64) {
    let mut sim = greenhow_lin_dx10(overrides);
    let depth = sim.scene().basin.water_depth;
    let mut curve = vec![(0.0, depth - sim.body().unwrap().bottom())];
    while sim.time() < 0.12 {
        let dt = sim.stable_dt();
        sim.step(dt).expect("step");
        curve.push((sim.time(), depth - sim.body().unwrap().bottom()));
    }
    (curve, sim.state().ppe_iterations_total)
}
