//! The kernel's integral over a disc: how much of a particle's support a circular body takes.

use super::SmoothingKernel;
use std::f64::consts::PI;

/// Nodes and weights of the 8-point Gauss–Legendre rule on [−1, 1].
const GAUSS_8: [(f64, f64); 8] = [
    (-0.960_289_856_497_536_3, 0.101_228_536_290_376_26),
    (-0.796_666_477_413_626_7, 0.222_381_034_453_374_47),
    (-0.525_532_409_916_329, 0.313_706_645_877_887_3),
    (-0.183_434_642_495_649_8, 0.362_683_783_378_362),
    (0.183_434_642_495_649_8, 0.362_683_783_378_362),
    (0.525_532_409_916_329, 0.313_706_645_877_887_3),
    (0.796_666_477_413_626_7, 0.222_381_034_453_374_47),
    (0.960_289_856_497_536_3, 0.101_228_536_290_376_26),
];

/// Pieces each smooth stretch of the radial integral is cut into.
const PIECES: usize = 4;

/// Length of the circle of radius s about a point at distance d from the centre of a disc of radius R
/// that lies inside the disc: 2πs when it is wholly inside, 0 when wholly outside, else 2s·acos c with
/// c = (s² + d² − R²)/(2sd) (the law of cosines at the two intersections).
fn arc_inside_disc(s: f64, distance: f64, radius: f64) -> f64 {
    if s <= 0.0 {
        return 0.0;
    }
    if distance <= 0.0 {
        return if s < radius { 2.0 * PI * s } else { 0.0 };
    }
    let c = (s * s + distance * distance - radius * radius) / (2.0 * s * distance);
    if c <= -1.0 {
        2.0 * PI * s
    } else if c >= 1.0 {
        0.0
    } else {
        2.0 * s * c.acos()
    }
}

impl SmoothingKernel {
    /// ∫ W(|x − y|) dy over the disc |y − c| < R, for a point x at `distance` |x − c| from its centre:
    /// in polar coordinates about x, ∫₀^{r_s} W(s) L(s) ds with L(s) the part of the circle of radius s
    /// that lies in the disc ([`arc_inside_disc`]). L has kinks at s = |R − d| and R + d, so the integral
    /// is taken by Gauss–Legendre between them (8 points on each of 4 pieces of every stretch). Zero
    /// when the disc is out of reach, the kernel's full integral (1) when the support lies inside it.
    pub fn integral_over_disc(&self, distance: f64, radius: f64) -> f64 {
        let support = self.support_radius();
        let mut knots = [0.0, (radius - distance).abs(), radius + distance, support];
        knots.iter_mut().for_each(|k| *k = k.min(support));
        knots.sort_by(f64::total_cmp);
        let mut total = 0.0;
        for stretch in knots.windows(2) {
            let piece = (stretch[1] - stretch[0]) / PIECES as f64;
            if piece <= 0.0 {
                continue;
            }
            for k in 0..PIECES {
                let middle = stretch[0] + (k as f64 + 0.5) * piece;
                for &(node, weight) in &GAUSS_8 {
                    let s = middle + 0.5 * piece * node;
                    total +=
                        0.5 * piece * weight * self.value(s) * arc_inside_disc(s, distance, radius);
                }
            }
        }
        total
    }

    /// The one-sided kernel sums' quadrature factor m(δ) next to a flat boundary, for δ = (k + ½) dx,
    /// k = 0, 1, …: Σⱼ W over a half-lattice of spacing dx whose first row is at δ from the boundary,
    /// over the same sum's continuous counterpart Σ_lattice W − ∫_beyond W / dx². 1 far from it.
    pub fn half_lattice_factors(&self, dx: f64) -> Vec<f64> {
        let reach = (self.support_radius() / dx).ceil() as i64 + 1;
        let lattice = self.lattice_sum(dx);
        let far = 1e3 * self.support_radius();
        (0..reach)
            .map(|row| {
                let depth = (row as f64 + 0.5) * dx;
                let mut sum = 0.0;
                for a in -reach..=reach {
                    for b in 0..(row + reach + 1) {
                        let y = (b as f64 + 0.5) * dx - depth;
                        sum += self.value((a as f64 * dx).hypot(y));
                    }
                }
                let beyond = self.integral_over_disc(far + depth, far) / (dx * dx);
                sum / (lattice - beyond)
            })
            .collect()
    }
}
