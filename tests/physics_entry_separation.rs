//! The water leaving a body (`numerics.body_separation`): the Greenhow & Lin entry at dx = 10 mm.
//!
//! Without separation the sheets that run round the cylinder's flanks stay on it and pull it down by
//! suction, and how far they follow it depends on the step: the penetration at 0.12 s moved by 3.3 mm
//! from Courant 0.2 to 0.05 at dx 10 mm (and by 8.6 mm at dx 5 mm). With the water free to leave the
//! body where its pressure would fall below the atmosphere's it moved by 0.5 mm (docs/validation.md). The
//! rule is opt-in; these tests switch it on and off explicitly.

mod common;
use common::greenhow_lin_dx10;
use plunge::{Scene, Simulation};

/// Penetration of the Greenhow & Lin entry at 0.12 s, dx = 10 mm, free stepping at Courant `cfl`,
/// with the scene's settings changed by `overrides`.
fn penetration_at_0_12_s(cfl: f64, overrides: &[&str]) -> f64 {
    let cfl = format!("numerics.cfl={cfl}");
    let mut sets = vec![cfl.as_str()];
    sets.extend_from_slice(overrides);
    let mut sim = greenhow_lin_dx10(&sets);
    let depth = sim.scene().basin.water_depth;
    let bottom = |sim: &Simulation| {
        let b = sim.body().expect("a body");
        depth - b.bottom()
    };
    let (mut t0, mut h0) = (sim.time(), bottom(&sim));
    while sim.time() < 0.12 {
        let dt = sim.stable_dt();
        sim.step(dt).expect("step");
        (t0, h0) = if sim.time() >= 0.12 {
            let h1 = bottom(&sim);
            let s = (0.12 - t0) / (sim.time() - t0);
            return h0 + s * (h1 - h0);
        } else {
            (sim.time(), bottom(&sim))
        };
    }
    h0
}

#[test]
fn with_separation_the_entry_does_not_depend_on_the_time_step() {
    let separation = ["numerics.body_separation=true"];
    let coarse = penetration_at_0_12_s(0.2, &separation);
    let fine = penetration_at_0_12_s(0.05, &separation);
    println!("H(0.12 s) = {coarse:.4} m at Courant 0.2, {fine:.4} m at 0.05");
    assert!(
        (fine - coarse).abs() < 1.5e-3,
        "penetration moved by {:.2} mm when Δt was quartered",
        (fine - coarse) * 1e3
    );
}

#[test]
fn with_separation_the_entry_is_braked_harder_than_with_water_held_on_the_body() {
    let held = penetration_at_0_12_s(0.2, &["numerics.body_separation=false"]);
    let separating = penetration_at_0_12_s(0.2, &["numerics.body_separation=true"]);
    println!("H(0.12 s) = {held:.4} m held, {separating:.4} m separating");
    assert!(
        separating < held - 3e-3,
        "separation changed the penetration only from {held:.4} to {separating:.4} m"
    );
}

/// A light cylinder (density 100, a tenth of the water's) entering Greenhow & Lin's basin at 2.955 m/s,
/// dx = 18 mm (r/3), as a free body with the water free to leave it. Where the water had left the body
/// the Neumann extrapolation used to press on the dry surface with ρ₀ |g − a| dx, a load proportional to
/// the body's own acceleration: the body (0.95 kg/m) was thrown back out at 1.7 m/s by 0.04 s under loads
/// of 1 000 N/m. Such a surface now takes the given pressure (p = 0) and the body keeps sinking, braked
/// by buoyancy. One load peak is left, over a few steps at 33 ms: 154 N/m with the density source off next
/// to the body (`density_near_body = "rest"`), 219 N/m with it (the default since 2026-12-17); the bound
/// of 300 N/m keeps it well apart from the 1 000 N/m of a body thrown out.
#[test]
fn with_separation_a_light_body_is_not_thrown_out_of_the_water() {
    let text = include_str!("../scenes/greenhow_lin_rho500.toml");
    let sets = [
        "numerics.dx=0.018",
        "body.density=100",
        "numerics.body_separation=true",
    ]
    .map(String::from);
    let scene = Scene::from_toml_with_overrides(text, &sets).expect("scene");
    let mut sim = Simulation::new(scene).expect("simulation");
    let gravity = sim.scene().fluid.gravity;
    let mut largest_load: f64 = 0.0;
    while sim.time() < 0.06 {
        let dt = sim.stable_dt();
        sim.step(dt).expect("step");
        let b = sim.body().expect("a body");
        if sim.time() > 0.01 {
            // The fluid's load from Newton's law: m a − m g.
            let load = b.mass * (b.acceleration.y + gravity);
            largest_load = largest_load.max(load.abs());
        }
    }
    let b = sim.body().expect("a body");
    println!(
        "at {:.3} s: vy = {:+.3} m/s, largest load after 10 ms {largest_load:.0} N/m",
        sim.time(),
        b.velocity.y
    );
    assert!(
        b.velocity.y < 0.0 && b.velocity.y > -1.0,
        "the light body moves at {:+.3} m/s at 0.06 s (it should still sink, braked)",
        b.velocity.y
    );
    assert!(
        largest_load < 300.0,
        "a load of {largest_load:.0} N/m on a body of {:.2} kg/m",
        b.mass
    );
}

/// The Greenhow & Lin entry at dx = 10 mm, Courant 0.2, to 0.12 s: the body's vertical load after each
/// step (from 10 ms on), the penetration at the end and the PPE iterations of all steps.
fn entry_loads(overrides: &[&str]) -> (Vec<f64>, f64, u64) {
    let mut sim = greenhow_lin_dx10(overrides);
    let depth = sim.scene().basin.water_depth;
    let mut loads = Vec::new();
    while sim.time() < 0.12 {
        let dt = sim.stable_dt().min(0.12 - sim.time()).max(1e-6);
        sim.step(dt).expect("step");
        if sim.time() > 0.01 {
            loads.push(sim.state().body_load.total().y);
        }
    }
    let b = sim.body().expect("a body");
    (loads, depth - b.bottom(), sim.state().ppe_iterations_total)
}

/// Step-to-step roughness of a series: the standard deviation of its second differences over its own.
fn roughness(values: &[f64]) -> f64 {
    let std = |v: &[f64]| {
        let mean = v.iter().sum::<f64>() / v.len() as f64;
        (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / v.len() as f64).sqrt()
    };
    let second: Vec<f64> = values
        .windows(3)
        .map(|w| w[2] - 2.0 * w[1] + w[0])
        .collect();
    std(&second) / std(values)
}

/// Grown afresh every step from the free surface, the separated set beside the entering cylinder gains
/// and loses about 40 % of its particles from one step to the next, and the added mass with it: the
/// load flickers step to step. Started from the last step's set, with water let back where its row
/// says it would be pressed (`numerics.separation_memory`), the load is smoother, the penetration the
/// same within a millimetre and the re-solves rarer (docs/validation.md, "Separation with memory").
#[test]
fn separation_with_memory_gives_a_smoother_load_and_the_same_entry() {
    let (fresh, h_fresh, it_fresh) = entry_loads(&["numerics.separation_memory=false"]);
    let (kept, h_kept, it_kept) = entry_loads(&["numerics.separation_memory=true"]);
    let (r_fresh, r_kept) = (roughness(&fresh), roughness(&kept));
    println!(
        "roughness {r_fresh:.3} -> {r_kept:.3}; H(0.12 s) {h_fresh:.4} -> {h_kept:.4} m; \
         PPE iterations {it_fresh} -> {it_kept}"
    );
    assert!(
        r_kept < 0.6 * r_fresh,
        "the load's step-to-step roughness only went from {r_fresh:.3} to {r_kept:.3}"
    );
    assert!(
        (h_kept - h_fresh).abs() < 1.5e-3,
        "the penetration moved from {h_fresh:.4} to {h_kept:.4} m"
    );
    assert!(
        it_kept < it_fresh,
        "{it_kept} PPE iterations with memory against {it_fresh} without"
    );
}
