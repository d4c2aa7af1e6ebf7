//! The pressure system's linear algebra: the CSR product against a dense one, ILU(0) against the exact LU
//! where ILU(0) has no fill to drop, and BiCGSTAB on a non-symmetric system with both preconditioners.

use plunge::solver::bicgstab;
use plunge::solver::preconditioner::{Preconditioner, PreconditionerChoice};
use plunge::solver::sparse_matrix::SparseMatrix;

/// CSR from dense rows (entries that are exactly zero left out, the diagonal always stored).
fn csr(dense: &[Vec<f64>]) -> SparseMatrix {
    let mut m = SparseMatrix::default();
    m.row_start.push(0);
    for (i, row) in dense.iter().enumerate() {
        for (j, &v) in row.iter().enumerate() {
            if v != 0.0 || i == j {
                m.column.push(j as u32);
                m.value.push(v);
            }
        }
        m.row_start.push(m.column.len());
        m.diagonal.push(row[i]);
    }
    m
}

/// The 5-point operator of −Δu + c·∇u on an n × n grid (upwind convection: not symmetric), with a
/// deterministic scatter of weights so that no two rows are alike.
fn convection_diffusion(n: usize, c: f64) -> Vec<Vec<f64>> {
    let size = n * n;
    let mut a = vec![vec![0.0; size]; size];
    for y in 0..n {
        for x in 0..n {
            let i = y * n + x;
            let weight = 1.0 + 0.1 * ((i * 7) % 5) as f64;
            a[i][i] = 4.0 * weight + c;
            if x > 0 {
                a[i][i - 1] = -weight - c;
            }
            if x + 1 < n {
                a[i][i + 1] = -weight;
            }
            if y > 0 {
                a[i][i - n] = -weight;
            }
            if y + 1 < n {
                a[i][i + n] = -weight;
            }
        }
    }
    a
}

fn dense_product(a: &[Vec<f64>], x: &[f64]) -> Vec<f64> {
    a.iter()
        .map(|row| row.iter().zip(x).map(|(a, x)| a * x).sum())
        .collect()
}

fn pool(threads: usize) -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
}

#[test]
fn the_sparse_product_matches_the_dense_one() {
    let dense = convection_diffusion(40, 0.7); // 1600 rows: several blocks of rows per thread
    let a = csr(&dense);
    let x: Vec<f64> = (0..a.rows())
        .map(|i| ((i * 37) % 11) as f64 - 5.0)
        .collect();
    let mut y = vec![0.0; a.rows()];
    pool(2).install(|| a.multiply(&x, &mut y));
    let expected = dense_product(&dense, &x);
    for (got, want) in y.iter().zip(&expected) {
        assert!(
            (got - want).abs() <= 1e-12 * want.abs().max(1.0),
            "{got} vs {want}"
        );
    }
}

#[test]
fn ilu0_of_a_tridiagonal_matrix_is_its_exact_lu() {
    // A tridiagonal pattern fills nothing, so ILU(0) = LU and applying it solves the system.
    let n = 300;
    let mut dense = vec![vec![0.0; n]; n];
    for i in 0..n {
        dense[i][i] = 3.0 + (i % 4) as f64;
        if i > 0 {
            dense[i][i - 1] = -1.0 - 0.01 * (i % 3) as f64;
        }
        if i + 1 < n {
            dense[i][i + 1] = -1.5;
        }
    }
    let a = csr(&dense);
    let preconditioner = Preconditioner::new(PreconditionerChoice::Ilu0, &a);
    let r: Vec<f64> = (0..n).map(|i| (i as f64 * 0.37).sin()).collect();
    let mut z = vec![0.0; n];
    preconditioner.apply(&a, &r, &mut z);
    let back = dense_product(&dense, &z);
    for (got, want) in back.iter().zip(&r) {
        assert!((got - want).abs() < 1e-12, "A (LU)⁻¹ r = {got}, r = {want}");
    }
}

#[test]
fn bicgstab_solves_a_non_symmetric_system_to_its_tolerance_with_either_preconditioner() {
    let dense = convection_diffusion(30, 2.0);
    let a = csr(&dense);
    let exact: Vec<f64> = (0..a.rows()).map(|i| ((i * 13) % 7) as f64 - 3.0).collect();
    let b = dense_product(&dense, &exact);
    let b_norm = b.iter().map(|v| v * v).sum::<f64>().sqrt();
    let mut iterations = Vec::new();
    for choice in [PreconditionerChoice::Jacobi, PreconditionerChoice::Ilu0] {
        let preconditioner = Preconditioner::new(choice, &a);
        let mut x = vec![0.0; a.rows()];
        let report =
            pool(2).install(|| bicgstab::solve(&a, &preconditioner, &b, &mut x, 1e-10, 1000));
        assert!(report.converged, "{choice:?}: {report:?}");
        let residual = dense_product(&dense, &x)
            .iter()
            .zip(&b)
            .map(|(ax, b)| (ax - b).powi(2))
            .sum::<f64>()
            .sqrt();
        assert!(
            residual <= 1e-10 * b_norm * 1.0001,
            "{choice:?}: true residual {residual}"
        );
        let error = x
            .iter()
            .zip(&exact)
            .map(|(x, e)| (x - e).abs())
            .fold(0.0, f64::max);
        assert!(error < 1e-7, "{choice:?}: max error {error}");
        iterations.push(report.iterations);
    }
    // The point of the incomplete factorisation: fewer iterations than the diagonal.
    assert!(
        iterations[1] < iterations[0],
        "Jacobi {} vs ILU(0) {}",
        iterations[0],
        iterations[1]
    );
}

#[test]
fn a_warm_start_at_the_solution_takes_no_iteration() {
    let dense = convection_diffusion(10, 1.0);
    let a = csr(&dense);
    let exact: Vec<f64> = (0..a.rows()).map(|i| i as f64).collect();
    let b = dense_product(&dense, &exact);
    let preconditioner = Preconditioner::new(PreconditionerChoice::Ilu0, &a);
    let mut x = exact.clone();
    let report = bicgstab::solve(&a, &preconditioner, &b, &mut x, 1e-12, 10);
    assert_eq!(report.iterations, 0);
    assert!(report.converged);
}

/// Classes of the unknowns of an n × n grid (x = column) for `strips` strips, separators of half-width
/// `half` around the cuts, numbered for `Preconditioner::with_strips`.
fn grid_classes(n: usize, strips: usize, half: f64) -> Vec<u32> {
    (0..n * n)
        .map(|i| plunge::solver::block_ilu::class_of((i % n) as f64 + 0.5, n as f64, strips, half))
        .collect()
}

#[test]
fn ilu0_in_the_separator_ordering_is_ilu0_of_the_renumbered_matrix() {
    let n = 24;
    let dense = convection_diffusion(n, 1.5);
    let a = csr(&dense);
    // The 5-point stencil couples columns one apart: separators half a column wide and more cut it.
    let classes = grid_classes(n, 3, 0.6);
    assert!(
        classes.iter().any(|&c| c >= 3),
        "there are separator unknowns"
    );
    let separated = Preconditioner::with_strips(PreconditionerChoice::Ilu0, &a, &classes, 3);
    // The same renumbering by hand: rows sorted by class, stable.
    let mut order: Vec<usize> = (0..n * n).collect();
    order.sort_by_key(|&i| classes[i]);
    let renumbered: Vec<Vec<f64>> = order
        .iter()
        .map(|&i| order.iter().map(|&j| dense[i][j]).collect())
        .collect();
    let renumbered = csr(&renumbered);
    let whole = Preconditioner::new(PreconditionerChoice::Ilu0, &renumbered);
    let r: Vec<f64> = (0..n * n).map(|i| ((i * 17) % 13) as f64 - 6.0).collect();
    let r_renumbered: Vec<f64> = order.iter().map(|&i| r[i]).collect();
    let mut z = vec![0.0; n * n];
    let mut z_renumbered = vec![0.0; n * n];
    pool(2).install(|| separated.apply(&a, &r, &mut z));
    whole.apply(&renumbered, &r_renumbered, &mut z_renumbered);
    for (k, &i) in order.iter().enumerate() {
        assert!(
            (z[i] - z_renumbered[k]).abs() <= 1e-13 * z_renumbered[k].abs().max(1.0),
            "row {i}: {} vs {}",
            z[i],
            z_renumbered[k]
        );
    }
}

#[test]
fn the_separator_ordering_gives_the_same_bits_with_one_and_two_threads_and_converges() {
    let n = 30;
    let dense = convection_diffusion(n, 2.0);
    let a = csr(&dense);
    let exact: Vec<f64> = (0..n * n).map(|i| ((i * 13) % 7) as f64 - 3.0).collect();
    let b = dense_product(&dense, &exact);
    let solve_with = |threads: usize| {
        pool(threads).install(|| {
            let classes = grid_classes(n, 4, 0.6);
            let m = Preconditioner::with_strips(PreconditionerChoice::Ilu0, &a, &classes, 4);
            let mut x = vec![0.0; n * n];
            let report = bicgstab::solve(&a, &m, &b, &mut x, 1e-10, 1000);
            (report, x)
        })
    };
    let (one, x1) = solve_with(1);
    let (two, x2) = solve_with(2);
    assert!(one.converged, "{one:?}");
    assert_eq!(one.iterations, two.iterations);
    assert!(x1.iter().zip(&x2).all(|(a, b)| a.to_bits() == b.to_bits()));
    let error = x1
        .iter()
        .zip(&exact)
        .map(|(x, e)| (x - e).abs())
        .fold(0.0, f64::max);
    assert!(error < 1e-7, "max error {error}");
}

#[test]
fn classes_that_do_not_separate_still_give_a_valid_preconditioner() {
    // Separators too thin for the stencil: the entries between interiors are left out (block-Jacobi on
    // those couplings), and the solve still converges.
    let n = 20;
    let dense = convection_diffusion(n, 1.0);
    let a = csr(&dense);
    let classes = grid_classes(n, 2, 0.0);
    let m = Preconditioner::with_strips(PreconditionerChoice::Ilu0, &a, &classes, 2);
    let exact: Vec<f64> = (0..n * n).map(|i| (i % 5) as f64).collect();
    let b = dense_product(&dense, &exact);
    let mut x = vec![0.0; n * n];
    let report = pool(2).install(|| bicgstab::solve(&a, &m, &b, &mut x, 1e-10, 1000));
    assert!(report.converged, "{report:?}");
}
