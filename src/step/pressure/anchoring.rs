//! Anchoring of the pressure system: every unknown must be linked, through the couplings of its row, to
//! a given pressure. A cluster of fluid and boundary particles cut off from the free surface (a drop
//! resting on the body, say) has a Neumann-only block, which is singular; its particles are given their
//! last pressure instead.

use super::assembly::{assemble, PoissonInputs, PressureSystem};

/// Assembles the system with the free surface given by `dirichlet` / `dirichlet_pressure` (inside
/// `inputs`), then gives every cluster cut off from the free surface its `previous_pressure` as known
/// values and assembles again, so the system stays non-singular. Returns the system and the given
/// pressure of each fluid particle.
pub fn assemble_anchored(
    inputs: &PoissonInputs,
    previous_pressure: &[f64],
) -> (PressureSystem, Vec<bool>, Vec<f64>) {
    let system = assemble(inputs);
    let cut_off: Vec<usize> = system
        .unanchored_particles()
        .into_iter()
        .filter(|&p| p < inputs.fluid_count)
        .collect();
    let mut dirichlet = inputs.dirichlet.to_vec();
    let mut dirichlet_pressure = inputs.dirichlet_pressure.to_vec();
    if cut_off.is_empty() {
        return (system, dirichlet, dirichlet_pressure);
    }
    for &p in &cut_off {
        dirichlet[p] = true;
        dirichlet_pressure[p] = previous_pressure[p];
    }
    let system = assemble(&PoissonInputs {
        dirichlet: &dirichlet,
        dirichlet_pressure: &dirichlet_pressure,
        ..*inputs
    });
    (system, dirichlet, dirichlet_pressure)
}

impl PressureSystem {
    /// The particles of the unknowns that no chain of couplings links to a given pressure. A row that
    /// sees a known pressure is strictly diagonally dominant (a seed); a row is anchored when its own
    /// couplings reach an anchored row: the closure of the seeds under "row u is anchored if some column
    /// of row u is", which does not assume the pattern symmetric.
    ///
    /// The closure is found by sweeps over the rows, alternately from the last and from the first, each
    /// row tested only until its first anchored column, until a sweep anchors nothing new; the seed test
    /// (a pass over the row's values) is made in the first sweep on the rows not already anchored by a
    /// column. The fluid particles are numbered from the bottom of the basin up and each row's entries
    /// by cell from the bottom, so a sweep from the last row, each row read from its end, meets the
    /// surface's seeds first and anchors most rows at their first few entries: at dx = 5 mm in still
    /// water two sweeps (the second for the wall rows, numbered after the fluid), seed tests included,
    /// cost 0.1 ms, where a depth-first search from the seeds read every entry (1.1 ms, sequential, and
    /// 0.4 ms more for its parallel seed pass). Any order gives the same closure.
    pub fn unanchored_particles(&self) -> Vec<usize> {
        let m = &self.matrix;
        let n = m.rows();
        let row = |u: usize| m.row_start[u]..m.row_start[u + 1];
        let sees_known = |u: usize| {
            let (mut diagonal, mut off) = (0.0, 0.0);
            for k in row(u) {
                if m.column[k] as usize == u {
                    diagonal = m.value[k];
                } else {
                    off += m.value[k].abs();
                }
            }
            diagonal - off > 1e-9 * f64::abs(diagonal)
        };
        let mut anchored = vec![false; n];
        let mut unanchored = n;
        let mut sweep = 0;
        loop {
            let before = unanchored;
            let mut visit = |u: usize| {
                if anchored[u] {
                    return;
                }
                let columns = &m.column[row(u)];
                if columns.iter().rev().any(|&v| anchored[v as usize])
                    || (sweep == 0 && sees_known(u))
                {
                    anchored[u] = true;
                    unanchored -= 1;
                }
            };
            if sweep % 2 == 0 {
                (0..n).rev().for_each(&mut visit);
            } else {
                (0..n).for_each(&mut visit);
            }
            sweep += 1;
            if unanchored == 0 || (sweep > 1 && unanchored == before) {
                break;
            }
        }
        (0..n)
            .filter(|&u| !anchored[u])
            .map(|u| self.particle_of[u] as usize)
            .collect()
    }
}
