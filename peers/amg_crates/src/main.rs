//! nalgebra-sparse-linalg 0.1.10's AMG (classical coarsening, strength threshold θ, V-cycles as a
//! stationary solver) on the pressure systems dumped by plunge's `examples/pressure_solvers.rs`:
//! set-up time, V-cycles and solve time to the relative residual ‖b − Ax‖₂ / ‖b‖₂ ≤ 1e-5 (plunge's
//! tolerance), at most 200 cycles. Prints Markdown rows.
//!
//!     cargo run --release -- DIR [θ]
use nalgebra::DVector;
use nalgebra_sparse::{CooMatrix, CsrMatrix};
use nalgebra_sparse_linalg::iteratives::amg::Amg;
use nalgebra_sparse_linalg::iteratives::IterativeSolver;
use std::path::Path;
use std::time::Instant;

fn read_system(matrix: &Path, rhs: &Path) -> (CsrMatrix<f64>, DVector<f64>) {
    let text = std::fs::read_to_string(matrix).expect("matrix file");
    let mut lines = text.lines().filter(|l| !l.starts_with('%'));
    let size: Vec<usize> = lines
        .next()
        .expect("size line")
        .split_whitespace()
        .map(|v| v.parse().expect("a size"))
        .collect();
    let mut coo = CooMatrix::new(size[0], size[1]);
    for line in lines {
        let mut f = line.split_whitespace();
        let i: usize = f.next().unwrap().parse().unwrap();
        let j: usize = f.next().unwrap().parse().unwrap();
        let v: f64 = f.next().unwrap().parse().unwrap();
        coo.push(i - 1, j - 1, v);
    }
    let b: Vec<f64> = std::fs::read_to_string(rhs)
        .expect("rhs file")
        .lines()
        .map(|l| l.parse().expect("a value"))
        .collect();
    (CsrMatrix::from(&coo), DVector::from_vec(b))
}

/// D⁻¹A and D⁻¹b / max |D⁻¹b|.
fn unit_diagonal(a: CsrMatrix<f64>, b: DVector<f64>) -> (CsrMatrix<f64>, DVector<f64>) {
    let diagonal: Vec<f64> = (0..a.nrows())
        .map(|i| a.get_entry(i, i).map_or(1.0, |e| e.into_value()))
        .collect();
    let (offsets, columns, mut values) = a.disassemble();
    for i in 0..offsets.len() - 1 {
        for v in &mut values[offsets[i]..offsets[i + 1]] {
            *v /= diagonal[i];
        }
    }
    let n = offsets.len() - 1;
    let a = CsrMatrix::try_from_csr_data(n, n, offsets, columns, values).expect("same pattern");
    let mut b = DVector::from_iterator(n, b.iter().zip(&diagonal).map(|(x, d)| x / d));
    let scale = b.amax();
    if scale > 0.0 {
        b /= scale;
    }
    (a, b)
}

fn main() {
    let mut args = std::env::args().skip(1);
    let dir = args.next().expect("the dump folder");
    let theta: f64 = args.next().map_or(0.25, |t| t.parse().expect("θ"));
    let mut entries: Vec<_> = std::fs::read_dir(&dir)
        .expect("dump folder")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "mtx"))
        .collect();
    entries.sort();
    println!("system | unknowns | crate | set-up (ms) | V-cycles | solve (ms) | relative residual");
    println!("--- | --- | --- | --- | --- | --- | ---");
    for matrix in entries {
        let stem = matrix.file_stem().unwrap().to_string_lossy().to_string();
        let rhs = matrix.with_file_name(format!("{stem}_rhs.txt"));
        let (a, b) = read_system(&matrix, &rhs);
        // Its Gauss–Seidel smoother gives up on a row whose diagonal is below the current absolute
        // tolerance (max |r| × 1e-3), which our rows of diagonal 1 beside right-hand sides of 10⁴ trip on
        // every cycle (the residual never moves). Rows scaled to a unit diagonal and b to max |b| = 1:
        // the same solution up to a factor, the same relative residual criterion.
        let (a, b) = unit_diagonal(a, b);
        let b_norm = b.norm();
        // Its own stopping test is on max |r|; drive the cycles and test plunge's criterion here.
        let mut amg = Amg::new(0.0, theta, 1);
        let started = Instant::now();
        amg.init(&a, &b, None);
        let built = Instant::now();
        let mut cycles = 0;
        let mut residual = f64::INFINITY;
        while cycles < 200 {
            amg.step(&a, &b);
            cycles += 1;
            residual = (&b - &a * amg.solution()).norm() / b_norm;
            if residual <= 1e-5 || !residual.is_finite() {
                break;
            }
        }
        eprintln!("{stem}: {cycles} cycles, residual {residual:.2e}");
        println!(
            "{stem} | {} | nalgebra-sparse-linalg 0.1.10 AMG (θ = {theta}) | {:.1} | {cycles} | {:.1} | {residual:.1e}",
            a.nrows(),
            (built - started).as_secs_f64() * 1e3,
            built.elapsed().as_secs_f64() * 1e3,
        );
    }
}
