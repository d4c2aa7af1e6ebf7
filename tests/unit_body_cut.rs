//! The lattice sites a body takes from the water (`plunge::boundary::body_sites`): as many as its area,
//! every site inside the circle among them, symmetric about the vertical through a centred body.

use nalgebra::Vector2;
use plunge::boundary::body_sites;
use std::f64::consts::PI;

fn site(i: i64, j: i64, dx: f64) -> Vector2<f64> {
    Vector2::new((i as f64 + 0.5) * dx, (j as f64 + 0.5) * dx)
}

#[test]
fn a_submerged_body_takes_its_area_in_sites_and_every_site_inside_it() {
    let open_water = |p: Vector2<f64>| p.y < 0.3 && p.x > 0.0 && p.x < 1.0;
    for (dx, centre) in [
        (0.01, Vector2::new(0.5, 0.15)),
        (0.005, Vector2::new(0.5, 0.15)),
        (0.0025, Vector2::new(0.5, 0.15)),
        (0.01, Vector2::new(0.4137, 0.1623)),
        (0.007, Vector2::new(0.5, 0.15)),
    ] {
        let r = 0.055;
        let taken = body_sites(centre, r, dx, &open_water);
        let area = PI * r * r / (dx * dx);
        let mut inside = 0;
        for i in 0..(1.0 / dx).round() as i64 {
            for j in 0..(0.3 / dx).round() as i64 {
                if (site(i, j, dx) - centre).norm() < r {
                    inside += 1;
                    assert!(
                        taken.contains(&(i, j)),
                        "site ({i}, {j}) inside the body left to the water"
                    );
                }
            }
        }
        let expected = (area.round() as usize).max(inside);
        // One more when a mirror pair is completed.
        assert!(
            taken.len() == expected || taken.len() == expected + 1,
            "dx {dx}: {} sites taken, area {area:.2} dx², {inside} inside",
            taken.len()
        );
        if inside < area.round() as usize {
            // The extra sites are the nearest ones outside.
            let farthest = taken
                .iter()
                .map(|&(i, j)| (site(i, j, dx) - centre).norm())
                .fold(0.0, f64::max);
            assert!(
                farthest < r + 1.5 * dx,
                "dx {dx}: a site {farthest} m from the centre taken"
            );
        }
    }
}

#[test]
fn a_body_on_the_centre_line_takes_a_mirror_symmetric_set() {
    let open_water = |p: Vector2<f64>| p.y < 0.3 && p.x > 0.0 && p.x < 1.0;
    for dx in [0.01, 0.005, 0.0025, 0.02] {
        let taken = body_sites(Vector2::new(0.5, 0.15), 0.055, dx, &open_water);
        let columns = (1.0 / dx).round() as i64;
        for &(i, j) in &taken {
            assert!(
                taken.contains(&(columns - 1 - i, j)),
                "dx {dx}: ({i}, {j}) has no mirror image"
            );
        }
    }
}

#[test]
fn a_floating_body_takes_the_area_of_its_submerged_segment() {
    // Centre on the water line: half the disc is in the water.
    let (r, depth) = (0.055, 0.3);
    let water = |p: Vector2<f64>| p.y < depth && p.x > 0.0 && p.x < 1.0;
    for dx in [0.01, 0.005] {
        let centre = Vector2::new(0.5, depth);
        let taken = body_sites(centre, r, dx, &water);
        let half_area = (0.5 * PI * r * r / (dx * dx)).round() as usize;
        let inside = (0..(1.0 / dx).round() as i64)
            .flat_map(|i| (0..(depth / dx).round() as i64).map(move |j| (i, j)))
            .filter(|&(i, j)| (site(i, j, dx) - centre).norm() < r)
            .count();
        let expected = half_area.max(inside);
        assert!(
            taken.len() == expected || taken.len() == expected + 1,
            "dx {dx}: {} sites for a half disc of {half_area} dx² with {inside} sites inside",
            taken.len()
        );
        assert!(taken.iter().all(|&(_, j)| site(0, j, dx).y < depth));
    }
}
