use nalgebra::Vector2;
use std::collections::HashSet;

/// Sub-cells per spacing and direction in the area sum of [`body_sites`].
const AREA_SUBDIVISIONS: i64 = 32;

/// The lattice sites (i, j), at ((i + ½)dx, (j + ½)dx), that a circular body takes from the water: as many
/// as the body's area inside the water holds spacings², nearest to the centre first.
///
/// Cutting the lattice at the circle alone (every site with |x − c| < r) leaves the water with the
/// lattice points' count of the disc, not its area: Gauss's circle problem, whose error does not shrink in
/// proportion. For r = 5.5 dx about a cell corner (the buoyancy scene at dx = 10 mm) 88 sites fall inside
/// against an area of 95.0 dx², so the water started with 7 particles (0.7 mm of level) too many, which a
/// density measured next to the body (`numerics.density_near_body = "disc_integral"`) then spread in the
/// first 0.1 s. Here the sites inside the circle are always taken (a fluid particle never starts in the
/// body), and then the nearest ones outside until the count is round(A/dx²), A the disc's area in the water
/// (`in_water`, summed on a 32 × 32 grid per cell). A site at the same distance as the last one taken and
/// its mirror image about the vertical through the centre is taken too, so that a body on a lattice line
/// of symmetry keeps the layout symmetric. When the disc holds more sites than its area (r = 11 dx: 384
/// sites, 380.1 dx²) the few missing particles are not made up.
pub fn body_sites(
    centre: Vector2<f64>,
    radius: f64,
    dx: f64,
    in_water: &dyn Fn(Vector2<f64>) -> bool,
) -> HashSet<(i64, i64)> {
    let lo_i = ((centre.x - radius) / dx).floor() as i64 - 2;
    let hi_i = ((centre.x + radius) / dx).ceil() as i64 + 2;
    let lo_j = ((centre.y - radius) / dx).floor() as i64 - 2;
    let hi_j = ((centre.y + radius) / dx).ceil() as i64 + 2;
    let site = |i: i64, j: i64| Vector2::new((i as f64 + 0.5) * dx, (j as f64 + 0.5) * dx);

    // The disc's area in the water, in spacings².
    let n = AREA_SUBDIVISIONS;
    let mut covered = 0_i64;
    for i in lo_i..=hi_i {
        for j in lo_j..=hi_j {
            for a in 0..n {
                for b in 0..n {
                    let p = Vector2::new(
                        (i as f64 + (a as f64 + 0.5) / n as f64) * dx,
                        (j as f64 + (b as f64 + 0.5) / n as f64) * dx,
                    );
                    if (p - centre).norm() < radius && in_water(p) {
                        covered += 1;
                    }
                }
            }
        }
    }
    let area_sites = (covered as f64 / (n * n) as f64).round() as usize;

    // Candidate sites in the water, nearest first; equal distances (to rounding) ordered by the distance
    // from the vertical through the centre, so that mirror pairs are adjacent.
    let key = |v: f64| (v * 1e9).round() as i64;
    let mut candidates: Vec<(i64, i64, i64, i64)> = Vec::new();
    for i in lo_i..=hi_i {
        for j in lo_j..=hi_j {
            let d = (site(i, j) - centre) / dx;
            if in_water(site(i, j)) && d.norm() < radius / dx + 2.0 {
                candidates.push((key(d.norm_squared()), key(d.x.abs()), j, i));
            }
        }
    }
    candidates.sort_unstable();
    let inside = candidates
        .iter()
        .take_while(|c| c.0 < key((radius / dx) * (radius / dx)))
        .count();
    let mut count = area_sites.max(inside).min(candidates.len());
    // Complete a mirror pair split by the cut.
    if count > 0 && count < candidates.len() {
        let (last, next) = (candidates[count - 1], candidates[count]);
        if last.0 == next.0 && last.1 == next.1 && last.2 == next.2 && last.1 != 0 {
            count += 1;
        }
    }
    candidates[..count].iter().map(|c| (c.3, c.2)).collect()
}
