//! Each pass of the step on a hand-made particle set with a known answer (src/step/).
#![allow(clippy::needless_range_loop)] // the tests index several arrays of a particle set in lockstep

use nalgebra::Vector2;
use plunge::kernel::{KernelChoice, KernelPair};
use plunge::rigid_body::RigidBody;
use plunge::scene::{Body, BodyMotion, DensityBand, FreeSurface, Numerics, PressureGradient};
use plunge::step::correction::correct_velocities;
use plunge::step::free_surface::detect_free_surface;
use plunge::step::neighbours::find_neighbours;
use plunge::step::prediction::{predict_velocities, Repulsion};
use plunge::step::safety::{push_out_of_body, reflect_at_walls};
use plunge::step::shifting::{shift_displacements, ShiftParameters};
use plunge::step::StepContext;

const DX: f64 = 0.01;

/// A `columns` × `rows` square lattice of spacing DX with its lowest-left point at (x0, y0).
fn lattice(columns: usize, rows: usize, x0: f64, y0: f64) -> Vec<Vector2<f64>> {
    let mut points = Vec::with_capacity(columns * rows);
    for r in 0..rows {
        for c in 0..columns {
            points.push(Vector2::new(x0 + c as f64 * DX, y0 + r as f64 * DX));
        }
    }
    points
}

/// The step's constants for the lattice: the scene's defaults with g, ν and Δt as given.
fn context<'a>(
    kernels: &'a KernelPair,
    numerics: &'a Numerics,
    gravity: f64,
    viscosity: f64,
    dt: f64,
) -> StepContext<'a> {
    let h = numerics.h_over_dx * DX;
    StepContext {
        kernels,
        numerics,
        rest_density: 1000.0,
        viscosity,
        fluid_viscosity: viscosity,
        gravity: Vector2::new(0.0, -gravity),
        dx: DX,
        h,
        volume: DX * DX,
        eta_squared: 0.01 * h * h,
        dt,
        time: 0.0,
        lattice_sum: kernels.smoothing.lattice_sum(DX),
    }
}

fn numerics() -> Numerics {
    Numerics {
        dx: DX,
        ..Numerics::default()
    }
}

fn kernels(numerics: &Numerics) -> KernelPair {
    KernelPair::new(KernelChoice::QuarticSpline, numerics.h_over_dx * DX)
}

/// Water 40 columns wide and 12 rows deep resting on three layers of floor particles, with three layers
/// of wall particles on either side: fluid first (row by row from the bottom), then the boundary.
fn basin_of_water() -> (Vec<Vector2<f64>>, usize, usize, usize) {
    let (columns, rows, layers) = (40, 12, 3);
    let mut positions = lattice(columns, rows, 0.5 * DX, 0.5 * DX);
    let fluid_count = positions.len();
    let full_width = columns + 2 * layers;
    for layer in 0..layers {
        for c in 0..full_width {
            let x = (c as f64 - layers as f64 + 0.5) * DX;
            positions.push(Vector2::new(x, -(layer as f64 + 0.5) * DX));
        }
    }
    for r in 0..rows + 6 {
        for layer in 0..layers {
            let y = (r as f64 + 0.5) * DX;
            positions.push(Vector2::new(-(layer as f64 + 0.5) * DX, y));
            positions.push(Vector2::new((columns + layer) as f64 * DX + 0.5 * DX, y));
        }
    }
    (positions, fluid_count, columns, rows)
}

#[test]
fn free_surface_of_water_at_rest_in_a_basin_is_exactly_its_top_row() {
    let numerics = numerics();
    let kernels = kernels(&numerics);
    let ctx = context(&kernels, &numerics, 9.81, 1e-6, 1e-3);
    let (positions, nf, columns, rows) = basin_of_water();
    let nl = find_neighbours(&kernels, &positions, nf);
    // At rest ∇p = ρ₀ g, pointing down.
    let hydrostatic = vec![Vector2::new(0.0, -1000.0 * 9.81); nf];
    let surface = detect_free_surface(&ctx, &nl.fluid, &hydrostatic, positions.len(), None);
    for i in 0..nf {
        let top = i / columns == rows - 1;
        assert_eq!(
            surface.free_surface[i],
            top,
            "particle {i} (row {}, column {}): ∇·r = {:.3}",
            i / columns,
            i % columns,
            surface.divergence_r[i]
        );
        let column = i % columns;
        if top && (3..columns - 3).contains(&column) {
            // dx/2 of hydrostatic pressure: ρ₀ g dx/2 (away from the walls, where the normal tilts).
            let expected = 1000.0 * 9.81 * 0.5 * DX;
            assert!(
                (surface.pressure[i] - expected).abs() < 0.02 * expected,
                "surface pressure of {i}: {} against {expected}",
                surface.pressure[i]
            );
        } else if !top {
            assert_eq!(surface.pressure[i], 0.0);
        }
    }
}

/// The viscous acceleration ν∇²u of the prediction (g = 0, no repulsion, Δt = 1, ν = 1) of the lattice
/// particles at least a kernel support away from the lattice's edge.
fn viscous_term(
    velocity: impl Fn(Vector2<f64>) -> Vector2<f64>,
) -> Vec<(Vector2<f64>, Vector2<f64>)> {
    let numerics = numerics();
    let kernels = kernels(&numerics);
    let ctx = context(&kernels, &numerics, 0.0, 1.0, 1.0);
    let positions = lattice(24, 24, 0.0, 0.0);
    let n = positions.len();
    let nl = find_neighbours(&kernels, &positions, n);
    let u: Vec<Vector2<f64>> = positions.iter().map(|&x| velocity(x)).collect();
    let off = Repulsion::new(
        &FreeSurface {
            repulsion_stiffness: 0.0,
            ..FreeSurface::default()
        },
        DX,
        n,
    );
    let prediction = predict_velocities(&ctx, &nl.fluid, &u, &vec![false; n], &off, n);
    let margin = kernels.search_radius() + 1e-9;
    let inside = |x: Vector2<f64>| {
        x.x > margin && x.y > margin && x.x < 23.0 * DX - margin && x.y < 23.0 * DX - margin
    };
    (0..n)
        .filter(|&i| inside(positions[i]))
        .map(|i| (positions[i], prediction.velocity[i] - u[i]))
        .collect()
}

#[test]
fn viscous_term_of_a_linear_shear_is_zero() {
    let interior = viscous_term(|x| Vector2::new(3.0 * x.y, -2.0 * x.x));
    assert!(interior.len() > 50);
    for (x, a) in interior {
        assert!(a.norm() < 1e-9, "ν∇²u at {x:?}: {a:?}");
    }
}

#[test]
fn viscous_term_of_a_parabolic_profile_is_its_laplacian() {
    // u = (y², x²): ∇²u = (2, 2) everywhere; the Morris, Fox & Zhu sum is second-order accurate on a
    // uniform lattice, up to its η² regularisation and the kernel's lattice quadrature.
    let interior = viscous_term(|x| Vector2::new(x.y * x.y, x.x * x.x));
    for (x, a) in interior {
        for k in 0..2 {
            assert!(
                (a[k] - 2.0).abs() < 0.03 * 2.0,
                "ν∇²u at {x:?}: {a:?}, expected (2, 2)"
            );
        }
    }
}

#[test]
fn corrected_gradient_of_a_linear_pressure_is_exact_everywhere() {
    let numerics = Numerics {
        pressure_gradient: PressureGradient::Corrected,
        ..numerics()
    };
    let kernels = kernels(&numerics);
    // ρ₀ = 1000 and Δt = 1000 so that u = u* − Δt ∇p/ρ₀ = −∇p.
    let ctx = context(&kernels, &numerics, 9.81, 1e-6, 1000.0);
    let positions = lattice(16, 10, 0.0, 0.0);
    let n = positions.len();
    let nl = find_neighbours(&kernels, &positions, n);
    let gradient = Vector2::new(-350.0, 9810.0);
    let pressure: Vec<f64> = positions.iter().map(|x| 20.0 + gradient.dot(x)).collect();
    let zero = vec![Vector2::zeros(); n];
    let corrected = correct_velocities(&ctx, &nl.fluid, &pressure, &zero, &zero);
    for i in 0..n {
        // Also on the lattice's edges and corners, where the support is cut. Exact to the rounding of
        // the neighbour entries' rᵢⱼ, stored in single precision (the pressure differences come from
        // the particles' f64 positions): 2e-8 here, far below the solve's tolerance of 1e-5.
        let error = (corrected.gradient[i] - gradient).norm() / gradient.norm();
        assert!(
            error < 1e-7,
            "∇p at {:?}: {:?}",
            positions[i],
            corrected.gradient[i]
        );
        assert!((corrected.velocity[i] + gradient).norm() < 1e-7 * gradient.norm());
    }
    // maxᵢ |uⁿ⁺¹ − uⁿ| / Δt with uⁿ = 0.
    let expected = gradient.norm() / ctx.dt;
    assert!((corrected.max_acceleration - expected).abs() < 1e-7 * expected);
}

#[test]
fn shifting_leaves_a_uniform_lattice_where_it_is() {
    let numerics = numerics();
    let kernels = kernels(&numerics);
    let positions = lattice(20, 20, 0.0, 0.0);
    let n = positions.len();
    let nl = find_neighbours(&kernels, &positions, n);
    let velocity = vec![Vector2::new(1.5, -0.7); n];
    let params = ShiftParameters {
        coefficient: 4.0,
        h: numerics.h_over_dx * DX,
        dt: 1e-3,
        volume: DX * DX,
        max_fraction_of_travel: 0.5,
        w_dx: kernels.smoothing.value(DX),
    };
    let shifts = shift_displacements(
        &params,
        &kernels.smoothing,
        &nl.fluid,
        &positions,
        &velocity,
        &vec![false; n],
        n,
    );
    let margin = kernels.search_radius() + 1e-9;
    let mut interior = 0;
    for i in 0..n {
        let x = positions[i];
        if x.x > margin && x.y > margin && x.x < 19.0 * DX - margin && x.y < 19.0 * DX - margin {
            assert!(
                shifts[i].norm() < 1e-12 * DX,
                "shift at {x:?}: {:?}",
                shifts[i]
            );
            interior += 1;
        }
    }
    assert!(interior > 100);
    // At the lattice's edge the concentration gradient is not zero: the shift points outward.
    assert!(
        shifts[0].x < 0.0 && shifts[0].y < 0.0,
        "corner shift {:?}",
        shifts[0]
    );
}

#[test]
fn safety_net_puts_a_particle_inside_the_body_outside_with_no_inward_velocity() {
    let mut body = RigidBody::new(&Body {
        radius: 0.05,
        density: 500.0,
        center: [0.5, 0.3],
        velocity: [0.0, -2.0],
        motion: BodyMotion::Prescribed,
        ..Body::default()
    });
    body.angular_velocity = 3.0;
    let mut positions = vec![
        Vector2::new(0.51, 0.27), // inside, moving down into the body
        Vector2::new(0.5, 0.361), // outside: untouched
        Vector2::new(0.47, 0.32), // inside, moving out faster than the surface
    ];
    let mut velocities = vec![
        Vector2::new(0.0, 1.0),
        Vector2::new(0.3, -0.4),
        Vector2::new(-4.0, 3.0),
    ];
    let (x1, u1) = (positions[1], velocities[1]);
    let u2 = velocities[2];
    let clearance = body.radius + 0.25 * DX;
    let count = push_out_of_body(&body, &mut positions, &mut velocities, clearance);
    assert_eq!(count, 2);
    for i in [0, 2] {
        let offset = positions[i] - body.center;
        assert!(
            (offset.norm() - clearance).abs() < 1e-12,
            "particle {i} at {offset:?}"
        );
        let n = offset / offset.norm();
        let surface = body.point_velocity(n * body.radius);
        let inward = (velocities[i] - surface).dot(&n);
        assert!(
            inward >= -1e-12,
            "particle {i}: relative normal velocity {inward}"
        );
    }
    assert_eq!((positions[1], velocities[1]), (x1, u1));
    assert_eq!(velocities[2], u2, "an outward velocity is kept");
}

#[test]
fn safety_net_mirrors_a_particle_that_crossed_a_wall_line() {
    let mut positions = vec![
        Vector2::new(-0.002, 0.1),
        Vector2::new(0.5, -0.001),
        Vector2::new(1.003, 0.2),
    ];
    let mut velocities = vec![
        Vector2::new(-1.0, 0.0),
        Vector2::new(0.2, -0.5),
        Vector2::new(2.0, 1.0),
    ];
    let count = reflect_at_walls(&mut positions, &mut velocities, 1.0, 0.0).expect("finite");
    assert_eq!(count, 3);
    assert_eq!(positions[0], Vector2::new(0.002, 0.1));
    assert_eq!(velocities[0], Vector2::new(1.0, 0.0));
    assert_eq!(positions[1], Vector2::new(0.5, 0.001));
    assert_eq!(velocities[1], Vector2::new(0.2, 0.5));
    assert!((positions[2].x - 0.997).abs() < 1e-12 && velocities[2].x == -2.0);
    let mut bad = vec![Vector2::new(f64::NAN, 0.0)];
    let mut bad_u = vec![Vector2::zeros()];
    assert!(reflect_at_walls(&mut bad, &mut bad_u, 1.0, 0.0).is_err());
}

/// The rows (from the top) of the basin's water whose every particle reads ρ₀ exactly: the density
/// band of `band`, the water stretched by 3 % in height so that every row below the band reads less
/// (its second row then lies near the surface: ∇·r 1.77 against the near-surface bound 1.8; 1.802
/// unstretched, where the two bands are the same).
fn rows_at_rest_density(band: DensityBand) -> (usize, Vec<f64>) {
    let numerics = Numerics {
        density_band: band,
        ..numerics()
    };
    let kernels = kernels(&numerics);
    let ctx = context(&kernels, &numerics, 9.81, 1e-6, 1e-3);
    let (mut positions, nf, columns, rows) = basin_of_water();
    for x in &mut positions[..nf] {
        x.y *= 1.03;
    }
    let nl = find_neighbours(&kernels, &positions, nf);
    let hydrostatic = vec![Vector2::new(0.0, -1000.0 * 9.81); nf];
    let surface = detect_free_surface(&ctx, &nl.fluid, &hydrostatic, positions.len(), None);
    let row_density = |r: usize| -> Vec<f64> {
        (r * columns..(r + 1) * columns)
            .map(|i| surface.density[i])
            .collect()
    };
    let depth = (0..rows)
        .rev()
        .take_while(|&r| row_density(r).iter().all(|&rho| rho == 1000.0))
        .count();
    // A row below the band: every particle of it measures the expansion.
    let below = row_density(rows - 1 - depth);
    (depth, below)
}

#[test]
fn the_near_surface_density_band_reaches_a_row_deeper_than_the_surface_band() {
    let (surface_depth, below_surface) = rows_at_rest_density(DensityBand::Surface);
    let (near_depth, below_near) = rows_at_rest_density(DensityBand::NearSurface);
    assert!(
        (1..6).contains(&surface_depth),
        "band of the surface: {surface_depth} rows"
    );
    assert_eq!(
        near_depth,
        surface_depth + 1,
        "band of the particles near the surface: {near_depth} rows against {surface_depth}"
    );
    for rho in below_surface.iter().chain(&below_near) {
        assert!(*rho < 1000.0, "a row below the band reads {rho}");
    }
}
