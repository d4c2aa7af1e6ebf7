//! Dam break: the surge front of a collapsing 1:2 column against Martin & Moyce (1952) and
//! Koshizuka & Oka (1996).
//!
//! The target is 10 % over the covered range; the solver is not there yet: its front runs ahead of both
//! experiments by 3–10 % up to T ≈ 1 and by up to about 21 % later (dx = 5 mm and 2.5 mm alike; kernel,
//! gradient form, shifting, CFL and free-surface options do not change it). This test pins the present
//! behaviour (worst error under 22 %, early points under 14 %) so that a regression shows; the gap is
//! recorded in docs/validation.md and the issue. (Shifting A = 4, taken for the energy budget of sloshing
//! water, moved the earliest Martin & Moyce point from 11.8 % to 13.2 %; the bound went from 12 to 14 %.)

use plunge::{Scene, Simulation};

/// (T, Z) points of a reference file: T = t√(2g/L), Z = front/L. Martin & Moyce has a leading column.
fn reference(text: &str, skip_columns: usize) -> Vec<(f64, f64)> {
    text.lines()
        .filter(|l| !l.starts_with('#'))
        .skip(1)
        .filter_map(|l| {
            let cols: Vec<f64> = l.split(',').filter_map(|c| c.trim().parse().ok()).collect();
            (cols.len() >= skip_columns + 2).then(|| (cols[skip_columns], cols[skip_columns + 1]))
        })
        .collect()
}

#[test]
fn dam_break_surge_front_stays_within_22_percent_of_the_experiments() {
    let scene = Scene::from_toml_with_overrides(
        include_str!("../scenes/dam_break.toml"),
        &["numerics.dx=0.005".to_string()],
    )
    .unwrap();
    let column = 0.1;
    let far_wall = scene.basin.width;
    let time_scale = (2.0 * scene.fluid.gravity / column).sqrt();
    let mut sim = Simulation::new(scene).unwrap();
    let mut history = vec![(0.0, column)];
    let mut t = 0.0;
    while t < 0.3 {
        t += 0.0025;
        sim.advance_to(t).unwrap();
        history.push((t * time_scale, sim.observables().surge_front.unwrap()));
    }
    let front_at = |big_t: f64| {
        let k = history.iter().position(|&(tt, _)| tt >= big_t).unwrap();
        let (t0, z0) = history[k - 1];
        let (t1, z1) = history[k];
        (z0 + (z1 - z0) * (big_t - t0) / (t1 - t0)) / column
    };
    let covered = history
        .iter()
        .find(|&&(_, z)| z > far_wall - 0.02)
        .map_or(history.last().unwrap().0, |&(tt, _)| tt);
    let mut compared = 0;
    let mut worst: f64 = 0.0;
    let mut worst_early: f64 = 0.0;
    for (name, points) in [
        (
            "Martin & Moyce",
            reference(include_str!("../data/martin_moyce_1952_dambreak.csv"), 1),
        ),
        (
            "Koshizuka & Oka",
            reference(include_str!("../data/koshizuka_oka_1996_dambreak.csv"), 0),
        ),
    ] {
        for (big_t, z_ref) in points {
            if big_t <= 0.0 || big_t > covered {
                continue;
            }
            let z = front_at(big_t);
            let error = (z - z_ref).abs() / z_ref;
            eprintln!(
                "{name}: T = {big_t:.3} Z = {z:.3} reference {z_ref:.3} error {:.1}%",
                100.0 * error
            );
            worst = worst.max(error);
            if big_t < 1.0 {
                worst_early = worst_early.max(error);
            }
            compared += 1;
        }
    }
    assert!(compared >= 10, "only {compared} reference points compared");
    assert!(
        worst < 0.22,
        "worst surge-front error {:.1}%",
        100.0 * worst
    );
    assert!(
        worst_early < 0.14,
        "worst early surge-front error {:.1}%",
        100.0 * worst_early
    );
}
