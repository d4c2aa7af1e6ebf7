//! The kernel's integral over a disc (the body's share of a support, `density_near_body =
//! "disc_integral"`) against a brute-force area sum, and the one-sided lattice sums' quadrature factors.

use nalgebra::Vector2;
use plunge::kernel::{KernelChoice, SmoothingKernel};

/// ∫ W(|x − y|) dy over the disc |y| < R for x = (d, 0), by the midpoint rule on an n × n grid over the
/// support's bounding square.
fn brute_force(kernel: &SmoothingKernel, d: f64, radius: f64, n: usize) -> f64 {
    let s = kernel.support_radius();
    let step = 2.0 * s / n as f64;
    let x = Vector2::new(d, 0.0);
    let mut sum = 0.0;
    for a in 0..n {
        for b in 0..n {
            let y = Vector2::new(
                d - s + (a as f64 + 0.5) * step,
                -s + (b as f64 + 0.5) * step,
            );
            if y.norm() < radius {
                sum += kernel.value((y - x).norm());
            }
        }
    }
    sum * step * step
}

#[test]
fn the_disc_integral_matches_an_area_sum_at_every_distance_and_for_both_kernels() {
    let dx = 0.01;
    for choice in [KernelChoice::QuarticSpline, KernelChoice::WendlandC2] {
        let kernel = SmoothingKernel::new(choice, 1.3 * dx);
        let reach = kernel.support_radius();
        let radius = 0.055;
        // Inside the disc, across its surface, and out of reach.
        for k in 0..=24 {
            let d = radius - reach + k as f64 * (2.0 * reach / 20.0);
            let gauss = kernel.integral_over_disc(d, radius);
            let area = brute_force(&kernel, d, radius, 1600);
            assert!(
                (gauss - area).abs() < 2e-4,
                "{choice:?}, d = {d}: Gauss {gauss}, area sum {area}"
            );
        }
        // The full kernel inside a large disc, nothing past its reach, half of it on a flat surface.
        assert!((kernel.integral_over_disc(0.0, 1.0) - 1.0).abs() < 1e-6);
        assert_eq!(
            kernel.integral_over_disc(radius + reach + 1e-9, radius),
            0.0
        );
        let flat = kernel.integral_over_disc(1e3, 1e3);
        assert!(
            (flat - 0.5).abs() < 1e-4,
            "{choice:?}: on a flat surface {flat}"
        );
    }
}

#[test]
fn one_sided_lattice_sums_exceed_their_continuous_share_near_the_surface_and_match_it_beyond() {
    let dx = 0.01;
    let kernel = SmoothingKernel::new(KernelChoice::QuarticSpline, 1.3 * dx);
    let factors = kernel.half_lattice_factors(dx);
    assert!(factors.len() >= 3, "{factors:?}");
    // Rows dx/2, 3dx/2: a few per cent above; beyond the support, 1 to round-off.
    assert!(factors[0] > 1.005 && factors[0] < 1.05, "{factors:?}");
    assert!(factors[1] > 1.0 && factors[1] < factors[0], "{factors:?}");
    let last = *factors.last().unwrap();
    assert!((last - 1.0).abs() < 1e-9, "{factors:?}");
}
