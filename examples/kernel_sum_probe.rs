//! Diagnostic: how complete the kernel supports are next to the body and next to the floor.
//!
//!     cargo run --release --example kernel_sum_probe -- [--scene FILE] [--until T] [numerics.dx=0.01 ...]
//!
//! For the fluid particles of `scenes/buoyancy.toml` (or FILE) at t = 0 (or after running to T s: the
//! arrangement the flow and shifting have made next to a moving body), the
//! mean |Σⱼ Vⱼ ∇W̃ᵢⱼ| · dx (pressure-gradient kernel) and |Σⱼ Vⱼ ∇Wᵢⱼ| · dx (smoothing kernel) over all
//! neighbours, binned by distance to the body's surface (particles at least 6 dx from the walls and the
//! floor) and to the floor (at least 6 dx from the body and the side walls). Zero for a complete
//! support. Where it is not, the symmetric gradient Σⱼ Vⱼ (pᵢ + pⱼ) ∇W̃ᵢⱼ is off by 2 pᵢ Σⱼ Vⱼ ∇W̃ᵢⱼ, and the
//! corrected gradient, exact for linear p, is no longer the negative adjoint of the difference
//! divergence: the two differ by 2 uᵢ·Σⱼ Vⱼ ∇W̃ᵢⱼ, an energy exchange of the projection that physics
//! does not have (docs/validation.md, "Water moving past a fixed body gains energy").
use nalgebra::Vector2;
use plunge::{Scene, Simulation};

fn main() {
    let mut overrides: Vec<String> = Vec::new();
    let mut scene_file = None;
    let mut until = 0.0;
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--scene" => scene_file = args.next(),
            "--until" => until = args.next().and_then(|t| t.parse().ok()).expect("--until T"),
            _ => overrides.push(a),
        }
    }
    let text = match &scene_file {
        Some(f) => std::fs::read_to_string(f).expect("scene file"),
        None => include_str!("../scenes/buoyancy.toml").to_string(),
    };
    let scene = Scene::from_toml_with_overrides(&text, &overrides).unwrap();
    let mut sim = Simulation::new(scene).unwrap();
    if until > 0.0 {
        sim.advance_to(until).unwrap();
    }
    let lists = sim.neighbour_lists();
    let p = sim.particles();
    let s = sim.scene();
    let dx = s.numerics.dx;
    let v = dx * dx;
    println!("dx = {dx} m, {} fluid particles", p.fluid_count);
    let b = sim.body().unwrap();
    let (c, r) = (b.center, b.radius);
    // Per bin of distance (in dx): Σ |Σ V∇W̃|·dx, Σ |Σ V∇W|·dx, count.
    let mut body_bins = [(0.0, 0.0, 0usize); 6];
    let mut floor_bins = [(0.0, 0.0, 0usize); 6];
    let add = |bins: &mut [(f64, f64, usize); 6], distance: f64, g: f64, gs: f64| {
        let k = distance.floor().max(0.0) as usize;
        if k < bins.len() {
            bins[k].0 += g * dx;
            bins[k].1 += gs * dx;
            bins[k].2 += 1;
        }
    };
    for i in 0..p.fluid_count {
        let mut g = Vector2::zeros();
        let mut gs = Vector2::zeros();
        for nb in lists.of(i) {
            g += nb.r_ij() * (nb.dw_gradient() * v);
            gs += nb.r_ij() * (nb.dw() * v);
        }
        let x = p.position[i];
        let to_body = ((x - c).norm() - r) / dx;
        let to_floor = x.y / dx;
        let to_side = x.x.min(s.basin.width - x.x) / dx;
        if to_floor > 6.0 && to_side > 6.0 && x.y < 0.25 {
            add(&mut body_bins, to_body, g.norm(), gs.norm());
        }
        if to_body > 6.0 && to_side > 6.0 {
            add(&mut floor_bins, to_floor, g.norm(), gs.norm());
        }
    }
    println!("distance [dx] | body: |Σ V∇W̃|·dx, |Σ V∇W|·dx (particles) | floor: the same");
    for (k, (body, floor)) in body_bins.iter().zip(&floor_bins).enumerate() {
        let mean = |b: &(f64, f64, usize)| (b.0 / b.2.max(1) as f64, b.1 / b.2.max(1) as f64);
        let (bg, bs) = mean(body);
        let (fg, fs) = mean(floor);
        println!(
            "{k}–{} | {bg:.2e} {bs:.2e} ({}) | {fg:.2e} {fs:.2e} ({})",
            k + 1,
            body.2,
            floor.2
        );
    }
}
