//! The multigrid pressure solve on the finest spacing of the studies: the Greenhow & Lin entry at
//! dx = 2.5 mm through its first 8 ms. Before the finest level's rows were balanced
//! (`solver::multigrid::row_balance`), the V-cycle diverged at t = 7.77 ms (residual 8.7e2 after 2000
//! iterations) where ILU(0) converged in 54; the run must reach 8 ms with the default solver settings
//! in a handful of iterations per step. The count is of every solve of a step: the pressure, its
//! separation re-solves, and the free body's two responses to its acceleration, re-solved every step
//! since 2026-12-18 (18.5 per step then, under 15 with the responses every fourth step; ILU(0) needs
//! about 67 for the pressure alone at this spacing).

use plunge::{Scene, Simulation};

#[test]
fn the_entry_at_dx_2_5_mm_runs_through_its_first_8_ms_with_the_multigrid() {
    let text = include_str!("../scenes/greenhow_lin_rho500.toml");
    let overrides = [
        "numerics.dx=0.0025".to_string(),
        "numerics.preconditioner=\"multigrid\"".to_string(),
    ];
    let scene = Scene::from_toml_with_overrides(text, &overrides).expect("scene");
    let mut sim = Simulation::new(scene).expect("simulation");
    let report = sim
        .advance_to(0.008)
        .expect("the multigrid solves every step");
    let per_step = report.ppe_iterations as f64 / report.substeps.max(1) as f64;
    println!(
        "{} steps, {per_step:.1} PPE iterations per step",
        report.substeps
    );
    assert!(per_step < 25.0, "{per_step:.1} iterations per step");
}
