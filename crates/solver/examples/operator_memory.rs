//! Build one operator and time its product, for peak-RSS runs under
//! `/usr/bin/time -v`:
//! `cargo run --profile test --example operator_memory -- half|clamped K [reps]`
//! (`half`: the half-space, `clamped`: the bare clamped Table 1 scene; h = 1/K).
//! Prints the nodes, the assembly seconds and the median seconds of one product.

use std::time::Instant;
use wedgecontact_solver::grid::Grid;
use wedgecontact_solver::operator::Operator;
use wedgecontact_solver::{Face, Par, Scene};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let which = args.get(1).map_or("half", |s| s.as_str());
    let k: f64 = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(64.0);
    let reps: usize = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(11);
    let scene = match which {
        "half" => {
            let mut s = Scene::table1(Face::Sliding, 0.0);
            s.lam = f64::INFINITY;
            s
        }
        _ => Scene::table1(Face::Clamped, 0.0),
    };
    let grid = Grid::new(0.5, 1.0 / k).expect("grid");
    let t = Instant::now();
    let op = Operator::new(&scene, &grid, Par::Rayon).expect("operator");
    let build = t.elapsed().as_secs_f64();
    let q: Vec<f64> = (0..grid.len()).map(|p| (p % 7) as f64 / 7.0).collect();
    let mut out = vec![0.0; q.len()];
    let mut times: Vec<f64> = (0..reps)
        .map(|_| {
            let t = Instant::now();
            op.apply(&q, &mut out, Par::Rayon);
            t.elapsed().as_secs_f64()
        })
        .collect();
    times.sort_by(f64::total_cmp);
    let sum: f64 = out.iter().sum();
    println!(
        "{which} h=1/{k} nodes={} build_s={build:.3} kernel_s={:.3} matvec_median_s={:.5} checksum={sum:.12e}",
        grid.len(),
        op.kernel_seconds,
        times[reps / 2]
    );
}
