//! The cell-list neighbour search finds exactly the pairs a brute-force search finds.

use nalgebra::Vector2;
use plunge::kernel::{KernelChoice, KernelPair};
use plunge::solver::neighbour_search::{build_neighbour_lists, CellGrid};

/// A small deterministic generator (xorshift), so the test needs no crate.
fn positions(count: usize, seed: u64) -> Vec<Vector2<f64>> {
    let mut state = seed;
    let mut next = || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    (0..count)
        .map(|_| Vector2::new(next() * 0.4 - 0.05, next() * 0.3 - 0.02))
        .collect()
}

#[test]
fn cell_list_neighbours_match_brute_force() {
    let h = 0.013;
    let kernels = KernelPair::new(KernelChoice::QuarticSpline, h);
    let radius = kernels.search_radius();
    for seed in [1, 7, 99] {
        let x = positions(3000, seed);
        let grid = CellGrid::build(&x, radius);
        let lists = build_neighbour_lists(&grid, &x, 0..x.len(), |_| true, &kernels);
        for i in 0..x.len() {
            let mut found: Vec<u32> = lists.of(i).iter().map(|n| n.j).collect();
            found.sort_unstable();
            let expected: Vec<u32> = (0..x.len())
                .filter(|&j| j != i && (x[i] - x[j]).norm_squared() < radius * radius)
                .map(|j| j as u32)
                .collect();
            assert_eq!(found, expected, "particle {i}, seed {seed}");
            for n in lists.of(i) {
                let r = x[i] - x[n.j as usize];
                // Stored in single precision.
                assert!(
                    (n.r_ij() - r).norm() <= 1e-7 * r.norm(),
                    "{} against {r}",
                    n.r_ij()
                );
                // The build's fused evaluation, stored in single precision: relative to W(0).
                let w = kernels.smoothing.value(r.norm());
                assert!(
                    (n.w() - w).abs() <= 1e-7 * kernels.smoothing.value(0.0),
                    "W {} against {w}",
                    n.w()
                );
            }
        }
    }
}

#[test]
fn neighbour_lists_of_a_subset_keep_only_accepted_candidates() {
    let kernels = KernelPair::new(KernelChoice::QuarticSpline, 0.01);
    let x = positions(800, 5);
    let grid = CellGrid::build(&x, kernels.search_radius());
    let lists = build_neighbour_lists(&grid, &x, 400..800, |j| j < 400, &kernels);
    assert_eq!(lists.len(), 400);
    let r = kernels.search_radius();
    for q in 0..400 {
        let i = 400 + q;
        let expected = (0..400)
            .filter(|&j| (x[i] - x[j]).norm_squared() < r * r)
            .count();
        assert_eq!(lists.of(q).len(), expected);
        assert!(lists.of(q).iter().all(|n| (n.j as usize) < 400));
    }
}
