//! The rigid cylinder in the fluid, at coarse resolution: buoyancy, floating equilibrium, force
//! bookkeeping, the Greenhow & Lin entry, and the three reference drops.

use plunge::{Scene, Simulation, SimulationError};
use std::f64::consts::PI;

fn scene(text: &str, overrides: &[&str]) -> Scene {
    let overrides: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    Scene::from_toml_with_overrides(text, &overrides).unwrap()
}

const BUOYANCY: &str = include_str!("../scenes/buoyancy.toml");
const SEED_250: &str = include_str!("../scenes/seed_rho250.toml");
const SEED_500: &str = include_str!("../scenes/seed_rho500.toml");
const SEED_750: &str = include_str!("../scenes/seed_rho750.toml");

/// ρ g π r² for the reference cylinder.
fn buoyancy_exact() -> f64 {
    1000.0 * 9.81 * PI * 0.055 * 0.055
}

#[test]
fn fixed_submerged_cylinder_feels_its_buoyancy() {
    let mut sim = Simulation::new(scene(BUOYANCY, &["numerics.dx=0.01"])).unwrap();
    let mut samples = Vec::new();
    let mut t = 0.0;
    while t < 0.6 - 1e-9 {
        t += 0.01;
        sim.advance_to(t).unwrap();
        if t > 0.3 {
            samples.push(sim.observables().body.unwrap());
        }
    }
    let n = samples.len() as f64;
    let fy = samples.iter().map(|b| b.force_y).sum::<f64>() / n;
    let fx = samples.iter().map(|b| b.force_x).sum::<f64>() / n;
    let noise = (samples
        .iter()
        .map(|b| (b.force_y - fy).powi(2))
        .sum::<f64>()
        / n)
        .sqrt();
    let exact = buoyancy_exact();
    eprintln!(
        "buoyancy {fy:.3} N/m (exact {exact:.3}), F_x {fx:.2e}, noise {:.2e}",
        noise / fy
    );
    assert!((fy - exact).abs() < 0.03 * exact, "F_y = {fy}");
    assert!(fx.abs() < 0.01 * exact, "F_x = {fx}");
}

#[test]
fn floor_and_body_forces_add_up_to_the_weight_of_the_water() {
    let mut sim = Simulation::new(scene(
        BUOYANCY,
        &["numerics.dx=0.01", "probes.floor_force=true"],
    ))
    .unwrap();
    sim.advance_to(0.3).unwrap();
    let o = sim.observables();
    let dx = 0.01;
    let water_weight = sim.particles().fluid_count as f64 * dx * dx * 1000.0 * 9.81;
    // The floor pushes the water up with F_floor; the body pushes it down with its buoyancy.
    let balance = o.floor_force.unwrap() - o.body.unwrap().force_y;
    eprintln!(
        "floor {:.2} − body {:.2} = {balance:.2}, water weight {water_weight:.2}",
        o.floor_force.unwrap(),
        o.body.unwrap().force_y
    );
    assert!((balance - water_weight).abs() < 0.01 * water_weight);
}

/// ρ g π r²/2 of the reference cylinder held with its centre at the surface.
fn half_buoyancy() -> f64 {
    0.5 * buoyancy_exact()
}

/// Mean F_y over the second half of 0.6 s on the cylinder held with its centre at the still surface.
fn held_at_the_surface(overrides: &[&str]) -> f64 {
    let mut all = vec![
        "numerics.dx=0.01",
        "body.center=[0.5, 0.3]",
        "body.velocity=[0.0, 0.0]",
        "body.motion=\"fixed\"",
    ];
    all.extend_from_slice(overrides);
    let mut sim = Simulation::new(scene(SEED_500, &all)).unwrap();
    let (mut sum, mut n) = (0.0, 0);
    let mut t = 0.0;
    while t < 0.6 - 1e-9 {
        t += 0.01;
        sim.advance_to(t).unwrap();
        if t > 0.3 {
            sum += sim.observables().body.unwrap().force_y;
            n += 1;
        }
    }
    sum / n as f64
}

#[test]
fn a_cylinder_held_half_out_of_the_water_feels_the_buoyancy_of_half_its_disc() {
    // The ring particles above the water line carry the atmosphere's pressure in the load
    // (`numerics.dry_body_atmosphere`); the Neumann extrapolation continued the hydrostatic gradient
    // into the air there and sucked the body up by 3.6 % (48.30 against 46.61 N/m at dx = 10 mm).
    let exact = half_buoyancy();
    let dry = held_at_the_surface(&[]);
    let extrapolated = held_at_the_surface(&["numerics.dry_body_atmosphere=false"]);
    eprintln!(
        "F_y {dry:.3} N/m with the dry ring, {extrapolated:.3} with the extrapolation; exact {exact:.3}"
    );
    assert!((dry - exact).abs() < 0.005 * exact, "F_y = {dry}");
    assert!(
        extrapolated - exact > 0.02 * exact,
        "the rule is what removes the suction"
    );
}

#[test]
fn floating_cylinder_released_at_its_draft_stays_within_one_millimetre() {
    // Density 500: the draft is the radius, so the centre sits on the still surface. The lattice's surface
    // is a whole number of rows: at dx = 7.5 mm fitted to the 1 m width (7.519 mm), 40 rows reach
    // 0.30075 m, not 0.3 m, so the release height is the lattice's level (the cylinder's lattice points are
    // left out, not displaced, so the level does not rise).
    let floating_at = |y: f64| {
        let center = format!("body.center=[0.5, {y}]");
        scene(
            SEED_500,
            &["numerics.dx=0.0075", &center, "body.velocity=[0.0, 0.0]"],
        )
    };
    let probe = Simulation::new(floating_at(0.3)).unwrap();
    let dx = probe.scene().numerics.dx;
    let p = probe.particles();
    let level = p.position[..p.fluid_count]
        .iter()
        .map(|x| x.y)
        .fold(0.0, f64::max)
        + 0.5 * dx;
    let mut sim = Simulation::new(floating_at(level)).unwrap();
    let mut worst: f64 = 0.0;
    let mut t = 0.0;
    while t < 1.0 - 1e-9 {
        t += 0.02;
        sim.advance_to(t).unwrap();
        worst = worst.max((sim.body().unwrap().center.y - level).abs());
    }
    eprintln!(
        "largest excursion from the equilibrium draft: {:.2} mm",
        worst * 1e3
    );
    assert!(worst < 0.001, "excursion {worst} m");
}

#[test]
fn a_heavy_cylinder_reaching_the_floor_stops_the_run_cleanly() {
    let mut sim = Simulation::new(scene(
        SEED_500,
        &[
            "numerics.dx=0.02",
            "body.density=7800",
            "body.center=[0.5, 0.2]",
            "body.velocity=[0, -2]",
        ],
    ))
    .unwrap();
    let mut t = 0.0;
    let error = loop {
        t += 0.01;
        match sim.advance_to(t) {
            Ok(_) => assert!(t < 1.0, "never reached the floor"),
            Err(e) => break e,
        }
    };
    assert!(
        matches!(error, SimulationError::BodyLeftBasin { .. }),
        "{error}"
    );
    let message = error.to_string();
    assert!(
        message.contains("floor") && message.contains("t = "),
        "{message}"
    );
    // The state is the one before the failed advance: finite, usable.
    let o = sim.observables();
    assert!(o.body.unwrap().y.is_finite() && o.wall_left_force.is_finite());
}

struct Drop {
    max_penetration: f64,
    min_bottom_after_entry: f64,
    max_runup: f64,
    /// Largest run-up of the entry's first waves (until 0.6 s after contact at 0.319 s).
    first_wave_runup: f64,
    max_wall_load: f64,
    runup_peak_time: f64,
    load_peak_time: f64,
    /// When the cylinder reached the floor (the run stops there with `BodyLeftBasin`), if it did.
    floor_contact: Option<f64>,
}

fn drop(text: &str, dx: &str, t_end: f64) -> Drop {
    let mut sim = Simulation::new(scene(text, &[dx, "numerics.threads=1"])).unwrap();
    let mut d = Drop {
        max_penetration: f64::NEG_INFINITY,
        min_bottom_after_entry: f64::INFINITY,
        max_runup: 0.0,
        first_wave_runup: 0.0,
        max_wall_load: 0.0,
        runup_peak_time: 0.0,
        load_peak_time: 0.0,
        floor_contact: None,
    };
    let mut t = 0.0;
    while t < t_end - 1e-9 {
        t += 0.01;
        match sim.advance_to(t) {
            Ok(_) => {}
            Err(SimulationError::BodyLeftBasin { time, reason, .. })
                if reason.contains("floor") =>
            {
                d.floor_contact = Some(time);
                break;
            }
            Err(e) => panic!("drop stopped at {t} s: {e}"),
        }
        let o = sim.observables();
        let b = o.body.unwrap();
        assert!(
            b.force_y.is_finite() && o.wall_right_force.is_finite(),
            "non-finite output at {t}"
        );
        d.max_penetration = d.max_penetration.max(b.penetration);
        let runup = o.runup_left.max(o.runup_right);
        if t <= 0.92 {
            d.first_wave_runup = d.first_wave_runup.max(runup);
        }
        if runup > d.max_runup {
            d.max_runup = runup;
            d.runup_peak_time = t;
        }
        let load = o.wall_left_force.max(o.wall_right_force);
        if load > d.max_wall_load {
            d.max_wall_load = load;
            d.load_peak_time = t;
        }
        if b.penetration > 0.0 {
            d.min_bottom_after_entry = d.min_bottom_after_entry.min(b.y - 0.055);
        }
    }
    d
}

#[test]
fn the_three_reference_drops_tell_the_reference_story() {
    let dx = "numerics.dx=0.01";
    // The three runs side by side, one solver thread each: the pressure solve's triangular sweeps are
    // sequential, so three runs fill two cores better than one run after another.
    let (light, medium, heavy) = std::thread::scope(|scope| {
        let runs =
            [SEED_250, SEED_500, SEED_750].map(|text| scope.spawn(move || drop(text, dx, 1.5)));
        let [a, b, c] = runs.map(|r| r.join().expect("a drop run panicked"));
        (a, b, c)
    });
    for (name, d) in [("250", &light), ("500", &medium), ("750", &heavy)] {
        eprintln!(
            "density {name}: max penetration {:.3} m, max run-up {:.4} m at {:.2} s (first waves {:.4} m), max wall load {:.1} N/m at {:.2} s",
            d.max_penetration, d.max_runup, d.runup_peak_time, d.first_wave_runup, d.max_wall_load, d.load_peak_time
        );
    }
    let diameter = 0.11;
    // The surface is resolved to within half a spacing, so "submerged" means deeper than D + dx/2 and
    // "not submerged" shallower than that.
    let resolution = 0.5 * 0.01;
    assert!(
        light.max_penetration < diameter + resolution,
        "density 250 submerged fully"
    );
    assert!(
        medium.max_penetration > diameter + resolution,
        "density 500 did not submerge"
    );
    assert!(
        heavy.max_penetration > diameter + resolution,
        "density 750 did not submerge"
    );
    assert!(
        heavy.max_penetration > medium.max_penetration
            && medium.max_penetration > light.max_penetration
    );
    // Only the heaviest may reach the floor of the 0.3 m basin (it does at dx = 10 mm, t = 0.677 s, and at
    // 5 mm: docs/validation.md); the run stops there, so its first waves are compared only if it stopped
    // after they passed the walls.
    assert!(light.floor_contact.is_none() && medium.floor_contact.is_none());
    // The run-up of the waves the entry makes (they reach the walls about 0.3 s after contact; later maxima
    // come from sloshing): a heavier cylinder displaces more water, so its first wave runs no lower, to
    // within the resolution of the surface (dx/2). With the volume held (`numerics.density_invariance`) the
    // three first waves are within 5 mm of each other at dx = 10 mm (0.3250 / 0.3223 / 0.3268 m for
    // 250 / 500 / 750): the entry at the same 3.13 m/s sets them, and their order below dx/2 is not resolved.
    let heavy_waves_complete = heavy.floor_contact.is_none_or(|t| t > 0.92);
    for (lighter, heavier, names) in [
        (&light, &medium, "250 / 500"),
        (&medium, &heavy, "500 / 750"),
        (&light, &heavy, "250 / 750"),
    ] {
        if !heavy_waves_complete && names.ends_with("750") {
            continue;
        }
        assert!(
            heavier.first_wave_runup > lighter.first_wave_runup - resolution,
            "first-wave run-up of {names}: {:.4} / {:.4} m, not ordered by density within dx/2",
            lighter.first_wave_runup,
            heavier.first_wave_runup
        );
    }
    for d in [&light, &medium] {
        assert!(
            d.first_wave_runup > 0.3 + resolution,
            "no entry wave reached the wall"
        );
    }
}
