//! The synchronisation grid of the time stepping: multiples kT of `numerics.sync_interval` that no
//! sub-step crosses, so a run's sub-steps do not depend on where its caller stops it.

/// Multiples kT of an interval T > 0; T = 0 is no grid.
#[derive(Clone, Copy, Debug)]
pub struct SyncGrid {
    interval: f64,
}

/// Relative distance (to max(1 s, |t|)) within which a time is taken as the grid point near it.
const SNAP_TOLERANCE: f64 = 1e-9;

impl SyncGrid {
    /// A grid of spacing `interval` s (0: none).
    pub fn new(interval: f64) -> SyncGrid {
        SyncGrid { interval }
    }

    fn tolerance(t: f64) -> f64 {
        SNAP_TOLERANCE * t.abs().max(1.0)
    }

    /// `t`, or the grid point kT if `t` is within rounding of it. The grid point is computed as k·T with k
    /// an integer, so every caller that lands there holds the same bits.
    pub fn snap(&self, t: f64) -> f64 {
        if self.interval <= 0.0 {
            return t;
        }
        let k = (t / self.interval).round();
        let point = k * self.interval;
        if (t - point).abs() <= Self::tolerance(t) {
            point
        } else {
            t
        }
    }

    /// The first grid point after `t` by more than rounding (infinity without a grid).
    pub fn next_after(&self, t: f64) -> f64 {
        if self.interval <= 0.0 {
            return f64::INFINITY;
        }
        let mut k = (t / self.interval).floor() + 1.0;
        // t just below a grid point (rounding) belongs to it: the next one is one further.
        if k * self.interval - t <= Self::tolerance(t) {
            k += 1.0;
        }
        k * self.interval
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn summed_times_snap_to_the_grid_point_they_mean() {
        let grid = SyncGrid::new(1e-3);
        let mut t = 0.0;
        for _ in 0..10 {
            t += 1e-3;
        }
        assert_ne!(
            t, 0.01,
            "the sum is not exact, which is why snapping is needed"
        );
        assert_eq!(grid.snap(t), 10.0 * 1e-3);
        assert_eq!(grid.snap(0.0052), 0.0052);
    }

    #[test]
    fn the_next_point_is_strictly_after_and_skips_rounding_neighbours() {
        let grid = SyncGrid::new(1e-3);
        assert_eq!(grid.next_after(0.0), 1e-3);
        assert_eq!(grid.next_after(0.00042), 1e-3);
        assert_eq!(grid.next_after(1e-3), 2.0 * 1e-3);
        assert_eq!(grid.next_after(2.0 * 1e-3 - 1e-15), 3.0 * 1e-3);
        assert_eq!(SyncGrid::new(0.0).next_after(0.5), f64::INFINITY);
        assert_eq!(SyncGrid::new(0.0).snap(0.123), 0.123);
    }
}
