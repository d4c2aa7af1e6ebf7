//! The search for unknowns of the pressure system that no coupling links to a given pressure (a drop
//! resting on the body: a Neumann-only block, singular) against systems whose answer is known.

use nalgebra::Vector2;
use plunge::solver::sparse_matrix::SparseMatrix;
use plunge::step::pressure::assembly::PressureSystem;

/// A system from rows of (column, value) entries, the diagonal included; unknown u is particle 10 + u.
fn system(rows: &[Vec<(u32, f64)>]) -> PressureSystem {
    let mut matrix = SparseMatrix {
        row_start: vec![0],
        column: Vec::new(),
        value: Vec::new(),
        diagonal: Vec::new(),
    };
    for (u, row) in rows.iter().enumerate() {
        for &(c, v) in row {
            matrix.column.push(c);
            matrix.value.push(v);
        }
        matrix.row_start.push(matrix.column.len());
        let diagonal = row
            .iter()
            .find(|(c, _)| *c as usize == u)
            .map_or(0.0, |e| e.1);
        matrix.diagonal.push(diagonal);
    }
    let n = rows.len();
    PressureSystem {
        matrix,
        rhs: vec![0.0; n],
        unknown_of: Vec::new(),
        particle_of: (0..n as u32).map(|u| 10 + u).collect(),
        neumann_lever: vec![Vector2::zeros(); n],
    }
}

#[test]
fn a_neumann_only_cluster_is_found_and_a_chain_to_a_known_pressure_is_not() {
    // Row 0 sees a given pressure (diagonal 2 against off-diagonals summing to 1); rows 1 and 4 reach it
    // through a chain; rows 2 and 3 only see each other (a cut-off drop).
    let s = system(&[
        vec![(0, 2.0), (1, -1.0)],
        vec![(0, -0.5), (1, 1.0), (4, -0.5)],
        vec![(2, 1.0), (3, -1.0)],
        vec![(2, -1.0), (3, 1.0)],
        vec![(1, -1.0), (4, 1.0)],
    ]);
    assert_eq!(s.unanchored_particles(), vec![12, 13]);
}

#[test]
fn a_long_chain_from_one_known_pressure_is_reached_to_its_end() {
    // Row 0 alone sees a given pressure; each row couples to the next (a path of 200 rows), so the
    // search must follow it to the end, and a last row cut off from it is found.
    let n = 201;
    let rows: Vec<Vec<(u32, f64)>> = (0..n)
        .map(|u| {
            let c = u as u32;
            if u == 0 {
                vec![(0, 2.0), (1, -1.0)]
            } else if u == n - 1 {
                vec![(c, 1.0)]
            } else {
                vec![(c - 1, -0.5), (c, 1.0), (c + 1, -0.5)]
            }
        })
        .collect();
    // A last row with no off-diagonal would be dominant on its own: make it a Neumann row coupled back.
    let mut rows = rows;
    rows[n - 2] = vec![
        ((n - 3) as u32, -0.5),
        ((n - 2) as u32, 1.0),
        ((n - 1) as u32, -0.5),
    ];
    rows[n - 1] = vec![((n - 1) as u32, 1.0), ((n - 2) as u32, -1.0)];
    let s = system(&rows);
    assert!(s.unanchored_particles().is_empty());
    // Cut the chain before its last two rows: those two form a Neumann-only cluster.
    let mut cut = rows.clone();
    cut[n - 3] = vec![((n - 4) as u32, -1.0), ((n - 3) as u32, 1.0)];
    cut[n - 2] = vec![((n - 2) as u32, 1.0), ((n - 1) as u32, -1.0)];
    let s = system(&cut);
    assert_eq!(
        s.unanchored_particles(),
        vec![10 + n - 2, 10 + n - 1],
        "the cluster cut off at the end of the chain"
    );
}

/// The closure of the seeds by the plainest rule, to check the search against: repeat "a row is
/// anchored if it is a seed or one of its columns is" over every row until nothing changes.
fn closure_by_fixpoint(s: &PressureSystem) -> Vec<usize> {
    let m = &s.matrix;
    let n = m.rows();
    let mut anchored = vec![false; n];
    loop {
        let mut changed = false;
        for u in 0..n {
            let row = m.row_start[u]..m.row_start[u + 1];
            let (mut diagonal, mut off, mut linked) = (0.0, 0.0, false);
            for k in row {
                let v = m.column[k] as usize;
                if v == u {
                    diagonal = m.value[k];
                } else {
                    off += f64::abs(m.value[k]);
                    linked |= anchored[v];
                }
            }
            let now = diagonal - off > 1e-9 * f64::abs(diagonal) || linked;
            if now && !anchored[u] {
                anchored[u] = true;
                changed = true;
            }
        }
        if !changed {
            break;
        }
    }
    (0..n)
        .filter(|&u| !anchored[u])
        .map(|u| s.particle_of[u] as usize)
        .collect()
}

#[test]
fn a_chain_numbered_against_every_sweep_is_followed_to_its_end() {
    // A path whose rows are numbered in a scrambled order (a multiplicative permutation), so that
    // neither a sweep from the first row nor one from the last follows it far: the search needs many
    // sweeps, and must still find the whole path anchored from its one seed, and a cut-off pair at its
    // end, exactly as the plain fixpoint does.
    let n = 97usize;
    let label = |k: usize| (k * 37) % n; // row of the path's k-th node
    let mut rows: Vec<Vec<(u32, f64)>> = vec![Vec::new(); n];
    for k in 0..n {
        let u = label(k) as u32;
        let mut row = vec![(u, 1.0)];
        if k > 0 {
            row.push((label(k - 1) as u32, -0.5));
        }
        if k + 1 < n {
            row.push((label(k + 1) as u32, -0.5));
        }
        if k == 0 {
            // The seed: a known pressure beside it makes its row strictly dominant.
            row[0].1 = 2.0;
        }
        if k == n - 1 {
            row[1].1 = -1.0;
        }
        rows[u as usize] = row;
    }
    let s = system(&rows);
    assert!(s.unanchored_particles().is_empty());
    assert_eq!(s.unanchored_particles(), closure_by_fixpoint(&s));
    // Cut the path between its nodes n − 3 and n − 2: the last two form a Neumann-only cluster.
    let (a, b) = (label(n - 3), label(n - 2));
    rows[a].retain(|&(c, _)| c as usize != b);
    rows[a]
        .iter_mut()
        .for_each(|e| e.1 = if e.0 as usize == a { 1.0 } else { -1.0 });
    rows[b].retain(|&(c, _)| c as usize != a);
    rows[b]
        .iter_mut()
        .for_each(|e| e.1 = if e.0 as usize == b { 1.0 } else { -1.0 });
    let s = system(&rows);
    let mut expected = vec![10 + label(n - 2), 10 + label(n - 1)];
    expected.sort();
    assert_eq!(s.unanchored_particles(), expected);
    assert_eq!(s.unanchored_particles(), closure_by_fixpoint(&s));
}
