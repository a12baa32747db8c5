//! Time the operator's build and one product on the bare clamped Table 1
//! scene at `h = 1/k` (paper's rectangle): `cargo run --release --example
//! apply_time -- 1024`.

use std::time::Instant;
use wedgecontact_solver::cache::KernelCache;
use wedgecontact_solver::grid::Grid;
use wedgecontact_solver::operator::Operator;
use wedgecontact_solver::{Face, Par, Scene};

fn main() {
    let k: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(512);
    let scene = Scene::table1(Face::Clamped, 0.0);
    let grid = Grid::new(0.5, 1.0 / k as f64).unwrap();
    let cache = KernelCache::new();
    let t = Instant::now();
    let op = Operator::with_kernel_tol(&scene, &grid, Par::Rayon, 1e-6, &cache).unwrap();
    println!(
        "N {} build {:.2} s (kernel {:.2}, assembly {:.2})",
        grid.len(),
        t.elapsed().as_secs_f64(),
        op.kernel_seconds,
        op.assembly_seconds
    );
    let q: Vec<f64> = (0..grid.len()).map(|p| (p % 7) as f64 / 7.0).collect();
    let mut out = vec![0.0; q.len()];
    let mut times = Vec::new();
    for _ in 0..5 {
        let t = Instant::now();
        op.apply(&q, &mut out, Par::Rayon);
        times.push(t.elapsed().as_secs_f64());
    }
    times.sort_by(f64::total_cmp);
    println!("apply median {:.3} s (min {:.3})", times[2], times[0]);
    let opts = wedgecontact_solver::SolveOptions {
        cache,
        ..Default::default()
    };
    let t = Instant::now();
    let sol = wedgecontact_solver::equilibrium::solve_grid(&scene, &grid, &opts, None).unwrap();
    println!(
        "solve_grid {:.2} s, {} iterations, timings {:?}",
        t.elapsed().as_secs_f64(),
        sol.iterations,
        sol.timings
    );
}
