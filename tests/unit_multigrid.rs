//! The multigrid preconditioner and its parts: the sparse products and the transpose against dense ones,
//! the dense LU with pivoting, the aggregation by cells, and the iteration counts of multigrid-BiCGSTAB
//! on an SPH-like Poisson matrix as the grid is refined (flat, where ILU(0)'s grow), with the same bits
//! on one thread and on several.

use nalgebra::Vector2;
use plunge::solver::aggregation::aggregate_by_cells;
use plunge::solver::bicgstab;
use plunge::solver::dense_lu::DenseLu;
use plunge::solver::multigrid::MultigridSettings;
use plunge::solver::preconditioner::{Preconditioner, PreconditionerChoice, PreconditionerLayout};
use plunge::solver::sparse_matrix::SparseMatrix;
use plunge::solver::sparse_product::{self, CsrMatrix};

/// A deterministic value in [-1, 1) for index k.
fn scatter(k: usize) -> f64 {
    let x = (k as f64 * 0.618_033_988_749_895 + 0.1).fract();
    2.0 * x - 1.0
}

/// A rows × columns matrix with about a third of its entries non-zero, dense and in CSR.
fn random_csr(rows: usize, columns: usize, seed: usize) -> (Vec<Vec<f64>>, CsrMatrix) {
    let mut dense = vec![vec![0.0; columns]; rows];
    let mut m = CsrMatrix {
        row_start: vec![0],
        column: Vec::new(),
        value: Vec::new(),
        column_count: columns,
    };
    for (i, row) in dense.iter_mut().enumerate() {
        for (j, entry) in row.iter_mut().enumerate() {
            let k = seed * 7919 + i * columns + j;
            if (k * 2654435761) % 3 == 0 {
                *entry = scatter(k);
                m.column.push(j as u32);
                m.value.push(*entry);
            }
        }
        m.row_start.push(m.column.len());
    }
    (dense, m)
}

#[test]
fn the_sparse_product_and_transpose_match_the_dense_ones() {
    let (a, sa) = random_csr(17, 11, 1);
    let (b, sb) = random_csr(11, 13, 2);
    let c = sparse_product::multiply(sa.view(), sb.view());
    assert_eq!((c.rows(), c.column_count), (17, 13));
    for (i, a_row) in a.iter().enumerate() {
        let (s, e) = (c.row_start[i], c.row_start[i + 1]);
        assert!(
            c.column[s..e].windows(2).all(|w| w[0] < w[1]),
            "row {i} columns sorted"
        );
        let mut row = [0.0; 13];
        for k in s..e {
            row[c.column[k] as usize] = c.value[k];
        }
        for (j, got) in row.iter().enumerate() {
            let want: f64 = a_row.iter().zip(&b).map(|(x, b_row)| x * b_row[j]).sum();
            assert!(
                (got - want).abs() < 1e-12,
                "C[{i}][{j}] = {got}, want {want}"
            );
        }
    }
    let t = sa.transpose();
    assert_eq!((t.rows(), t.column_count), (11, 17));
    for j in 0..11 {
        for k in t.row_start[j]..t.row_start[j + 1] {
            assert_eq!(t.value[k], a[t.column[k] as usize][j]);
        }
        let stored = t.row_start[j + 1] - t.row_start[j];
        assert_eq!(stored, a.iter().filter(|row| row[j] != 0.0).count());
    }
}

#[test]
fn dense_lu_solves_a_system_that_needs_pivoting() {
    // A zero first pivot: without row exchanges the factorisation breaks down.
    let n = 6;
    let mut m = SparseMatrix::default();
    m.row_start.push(0);
    let mut dense = vec![vec![0.0; n]; n];
    for (i, row) in dense.iter_mut().enumerate() {
        for (j, entry) in row.iter_mut().enumerate() {
            *entry = if i == 0 && j == 0 {
                0.0
            } else {
                scatter(i * n + j) + if i == j { 3.0 } else { 0.0 }
            };
            m.column.push(j as u32);
            m.value.push(*entry);
        }
        m.row_start.push(m.column.len());
        m.diagonal.push(row[i]);
    }
    let b: Vec<f64> = (0..n).map(|i| scatter(100 + i)).collect();
    let mut x = vec![0.0; n];
    DenseLu::factor(&m).solve(&b, &mut x);
    for i in 0..n {
        let ax: f64 = (0..n).map(|j| dense[i][j] * x[j]).sum();
        assert!((ax - b[i]).abs() < 1e-12, "row {i}: {ax} against {}", b[i]);
    }
}

#[test]
fn aggregation_groups_the_points_of_each_cell() {
    let points: Vec<Vector2<f64>> = (0..40)
        .map(|k| Vector2::new(0.1 * (k % 8) as f64, 0.1 * (k / 8) as f64))
        .collect();
    let aggregates = aggregate_by_cells(&points, 0.2);
    // 8 × 5 points (x from 0 to 0.7, middle 0.35), cells of 0.2 from the middle: 4 columns of 2 points,
    // rows of 2, 2, 1 points: 4 × 3 cells.
    assert_eq!(aggregates.count(), 12);
    for (a, p) in aggregates.aggregate_of.iter().zip(&points) {
        let c = aggregates.centroid[*a as usize];
        assert!(
            (c - p).abs().max() < 0.2,
            "point {p:?} far from its centroid {c:?}"
        );
    }
    let cell_of = |p: &Vector2<f64>| {
        (
            ((p.x - 0.35 + 1e-9) / 0.2).floor(),
            ((p.y + 1e-9) / 0.2).floor(),
        )
    };
    for (i, p) in points.iter().enumerate() {
        for (j, q) in points.iter().enumerate() {
            assert_eq!(
                aggregates.aggregate_of[i] == aggregates.aggregate_of[j],
                cell_of(p) == cell_of(q),
                "points {i} and {j}"
            );
        }
    }
    // Mirror images about x = 0.35 are in mirror-image aggregates of the same size.
    let size = |a: u32| aggregates.aggregate_of.iter().filter(|&&b| b == a).count();
    for (i, p) in points.iter().enumerate() {
        let mirror = points
            .iter()
            .position(|q| (q.x - (0.7 - p.x)).abs() < 1e-9 && (q.y - p.y).abs() < 1e-9)
            .expect("the lattice is symmetric");
        assert_eq!(
            size(aggregates.aggregate_of[i]),
            size(aggregates.aggregate_of[mirror])
        );
    }
}

/// Aggregates are numbered in the order of their cells, row by row from the bottom, whether the grid
/// is compact (numbered through a table over its cells) or stretched by one far point (numbered by a
/// sort of the occupied cells): the same points give the same numbering either way.
#[test]
fn aggregates_are_numbered_by_cell_row_by_row_on_a_compact_and_a_stretched_grid() {
    let lattice: Vec<Vector2<f64>> = (0..60)
        .map(|k| Vector2::new(0.05 * ((k * 7) % 12) as f64, 0.05 * (k / 12) as f64))
        .collect();
    let order_of = |points: &[Vector2<f64>], a: &[u32]| {
        // Cell (column, row) of each point as the aggregation lays them out, then the rank of each
        // occupied cell in (row, column) order.
        let (lo, hi) = points
            .iter()
            .fold((points[0], points[0]), |(l, h), p| (l.inf(p), h.sup(p)));
        let middle = 0.5 * (lo.x + hi.x);
        let cell = |p: &Vector2<f64>| {
            let column = ((p.x - middle) / 0.1).floor() - ((lo.x - middle) / 0.1).floor();
            (((p.y - lo.y) / 0.1).floor() as i64, column as i64)
        };
        let mut occupied: Vec<(i64, i64)> = points.iter().map(cell).collect();
        occupied.sort();
        occupied.dedup();
        for (p, &agg) in points.iter().zip(a) {
            let rank = occupied.binary_search(&cell(p)).expect("occupied");
            assert_eq!(agg as usize, rank, "point {p:?}");
        }
        occupied.len()
    };
    let compact = aggregate_by_cells(&lattice, 0.1);
    assert_eq!(compact.count(), order_of(&lattice, &compact.aggregate_of));
    // One point 50 m above the lattice: 500 rows of cells for 61 points, past the table's bound.
    let mut stretched = lattice.clone();
    stretched.push(Vector2::new(0.3, 50.0));
    let far = aggregate_by_cells(&stretched, 0.1);
    assert_eq!(far.count(), order_of(&stretched, &far.aggregate_of));
    assert_eq!(far.count(), compact.count() + 1);
    assert_eq!(&far.aggregate_of[..60], &compact.aggregate_of[..]);
}

/// The pressure matrix's kind on an n × n lattice of spacing 1/n: row i couples to every point within
/// three spacings with the weight (1 − r/R)², R = 3.2 spacings, Σⱼ aᵢⱼ (pᵢ − pⱼ) = bᵢ with p = 0 outside
/// the square on its top side (the free surface: those neighbours only add to the diagonal) and mirrored
/// on the other three (walls: no flux, the neighbour outside is the point itself). An M-matrix, weakly
/// diagonally dominant, strictly so below the top; ~30 entries per row like the SPH Laplacian.
fn sph_like_poisson(n: usize) -> (SparseMatrix, Vec<Vector2<f64>>) {
    let spacing = 1.0 / n as f64;
    let reach = 3i64;
    let radius = 3.2;
    let mut m = SparseMatrix::default();
    m.row_start.push(0);
    let mut points = Vec::with_capacity(n * n);
    for y in 0..n as i64 {
        for x in 0..n as i64 {
            points.push(Vector2::new(x as f64 * spacing, y as f64 * spacing));
            let i = (y * n as i64 + x) as u32;
            let diagonal_at = m.column.len();
            m.column.push(i);
            m.value.push(0.0);
            let mut diagonal = 0.0;
            for dy in -reach..=reach {
                for dx in -reach..=reach {
                    let r = ((dx * dx + dy * dy) as f64).sqrt();
                    if (dx, dy) == (0, 0) || r >= radius {
                        continue;
                    }
                    let w = (1.0 - r / radius).powi(2);
                    let (nx, ny) = (x + dx, y + dy);
                    if ny >= n as i64 {
                        diagonal += w; // a known zero pressure above the top
                        continue;
                    }
                    if nx < 0 || nx >= n as i64 || ny < 0 {
                        continue; // mirrored: p_j = p_i, no contribution
                    }
                    diagonal += w;
                    m.column.push((ny * n as i64 + nx) as u32);
                    m.value.push(-w);
                }
            }
            m.value[diagonal_at] = diagonal;
            m.diagonal.push(diagonal);
            m.row_start.push(m.column.len());
        }
    }
    (m, points)
}

fn solve_with(
    choice: PreconditionerChoice,
    a: &SparseMatrix,
    points: &[Vector2<f64>],
    threads: usize,
) -> (usize, Vec<f64>) {
    let n = (a.rows() as f64).sqrt().round() as usize;
    let b: Vec<f64> = (0..a.rows()).map(|i| scatter(i) * 1e3).collect();
    let classes = vec![0u32; a.rows()];
    let layout = PreconditionerLayout {
        class_of_row: &classes,
        strips: 1,
        points,
        multigrid: MultigridSettings {
            first_cell: 4.0 / n as f64,
            coarsening: 3.0,
            coarsest_size: 150,
            sweeps: 1,
        },
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        let preconditioner = Preconditioner::build(choice, a, &layout);
        let mut x = vec![0.0; a.rows()];
        let report = bicgstab::solve(a, &preconditioner, &b, &mut x, 1e-8, 2000);
        assert!(report.converged, "{choice:?}, n = {n}: {report:?}");
        let mut ax = vec![0.0; a.rows()];
        a.multiply(&x, &mut ax);
        let r: f64 = ax.iter().zip(&b).map(|(p, q)| (p - q).powi(2)).sum::<f64>();
        let bb: f64 = b.iter().map(|q| q * q).sum::<f64>();
        assert!((r / bb).sqrt() <= 1e-8, "true residual {}", (r / bb).sqrt());
        (report.iterations, x)
    })
}

#[test]
fn multigrid_iterations_stay_flat_as_the_lattice_is_refined() {
    let mut multigrid = Vec::new();
    let mut ilu = Vec::new();
    for n in [32, 64, 128] {
        let (a, points) = sph_like_poisson(n);
        multigrid.push(solve_with(PreconditionerChoice::Multigrid, &a, &points, 2).0);
        ilu.push(solve_with(PreconditionerChoice::Ilu0, &a, &points, 2).0);
    }
    println!("iterations at n = 32 / 64 / 128: multigrid {multigrid:?}, ILU(0) {ilu:?}");
    assert!(
        multigrid[2] as f64 <= 1.5 * multigrid[0] as f64,
        "multigrid iterations grow: {multigrid:?}"
    );
    assert!(
        multigrid[2] < ilu[2] / 2,
        "multigrid {multigrid:?} not well below ILU(0) {ilu:?}"
    );
}

#[test]
fn the_multigrid_solution_is_the_same_bits_with_one_and_three_threads() {
    let (a, points) = sph_like_poisson(48);
    let (i1, x1) = solve_with(PreconditionerChoice::Multigrid, &a, &points, 1);
    let (i3, x3) = solve_with(PreconditionerChoice::Multigrid, &a, &points, 3);
    assert_eq!(i1, i3);
    assert!(x1.iter().zip(&x3).all(|(p, q)| p.to_bits() == q.to_bits()));
}

/// `sph_like_poisson` with the pressure matrix's two row scales: the interior rows times 10⁴ (a fluid
/// row's diagonal Σⱼ aᵢⱼ at dx = 2.5 mm) and the bottom three rows replaced by the boundary particles'
/// extrapolation, pᵢ − Σ_f w_f p_f / Σ_f w_f = 0 over the interior points within reach (diagonal 1).
fn two_scale_poisson(n: usize) -> (SparseMatrix, Vec<Vector2<f64>>) {
    let (base, points) = sph_like_poisson(n);
    let mut m = SparseMatrix::default();
    m.row_start.push(0);
    for i in 0..base.rows() {
        let (x, y) = (i % n, i / n);
        if y < 3 {
            // A virtual particle: the kernel-weighted mean of the fluid points within reach above it.
            m.column.push(i as u32);
            m.value.push(1.0);
            let mut weights = Vec::new();
            for fy in 3..6usize {
                for dx in -2i64..=2 {
                    let nx = x as i64 + dx;
                    let r = (((fy - y) * (fy - y)) as f64 + (dx * dx) as f64).sqrt();
                    if nx < 0 || nx >= n as i64 || r >= 3.2 {
                        continue;
                    }
                    weights.push(((fy * n + nx as usize) as u32, (1.0 - r / 3.2).powi(2)));
                }
            }
            let total: f64 = weights.iter().map(|w| w.1).sum();
            for (c, w) in weights {
                m.column.push(c);
                m.value.push(-w / total);
            }
            m.diagonal.push(1.0);
        } else {
            for k in base.row_start[i]..base.row_start[i + 1] {
                m.column.push(base.column[k]);
                m.value.push(1e4 * base.value[k]);
            }
            m.diagonal.push(1e4 * base.diagonal[i]);
        }
        m.row_start.push(m.column.len());
    }
    (m, points)
}

#[test]
fn multigrid_converges_with_rows_of_two_scales() {
    // Converges with or without the finest level's row balance (10–11 iterations without): the step of
    // the Greenhow & Lin entry where the unbalanced cycle diverged is tested on the real case in
    // tests/physics_multigrid_fine_entry.rs.
    for n in [32, 96] {
        let (a, points) = two_scale_poisson(n);
        let (multigrid, _) = solve_with(PreconditionerChoice::Multigrid, &a, &points, 2);
        let (ilu, _) = solve_with(PreconditionerChoice::Ilu0, &a, &points, 2);
        println!("n = {n}: multigrid {multigrid}, ILU(0) {ilu} iterations");
        assert!(
            multigrid <= 12,
            "n = {n}: multigrid took {multigrid} iterations"
        );
    }
}
