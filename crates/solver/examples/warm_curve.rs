//! A 10-point curve solved cold (each point from scratch) and warm (each
//! point from the previous one, [`wedgecontact_solver::curve`]):
//! `cargo run --release -p wedgecontact-solver --example warm_curve [1/h]`.
//!
//! Bare and coated Table 1 sliding scenes (`A = 0, 0.5`), displacement
//! control at `delta = 0.01 ... 0.1` and force control at the forces found.
//! Prints inner iterations, inner solves, the median wall time of three runs,
//! and the largest relative difference of `P` and of `delta`, warm against cold.
use std::time::Instant;

use wedgecontact_solver::{curve, Face, Load, Scene, Solution, SolveOptions};

fn timed(scenes: &[Scene], opts: &SolveOptions, warm: bool) -> (Vec<Solution>, f64) {
    let mut times = Vec::new();
    let mut last = None;
    for _ in 0..3 {
        let t = Instant::now();
        let (sols, err) = curve(scenes, opts, warm);
        assert!(err.is_none(), "{err:?}");
        times.push(t.elapsed().as_secs_f64());
        last = Some(sols);
    }
    times.sort_by(f64::total_cmp);
    (last.expect("three runs"), times[1])
}

fn totals(sols: &[Solution]) -> (usize, usize) {
    (
        sols.iter().map(|s| s.iterations).sum(),
        sols.iter().map(|s| s.solves).sum(),
    )
}

fn main() {
    let n: f64 = std::env::args()
        .nth(1)
        .map_or(32.0, |a| a.parse().expect("1/h"));
    let opts = SolveOptions {
        h: Some(1.0 / n),
        ..Default::default()
    };
    println!("| scene | control | cold: iters, solves, s | warm: iters, solves, s | time ratio | max rel. P diff | max delta diff |");
    println!("|---|---|---|---|---|---|---|");
    for compliance in [0.0, 0.5] {
        let base = Scene::table1(Face::Sliding, compliance);
        let scenes: Vec<Scene> = (1..=10)
            .map(|k| Scene {
                load: Load::Displacement {
                    delta: 0.01 * k as f64,
                    gamma: 0.0,
                },
                ..base.clone()
            })
            .collect();
        let (cold, _) = timed(&scenes, &opts, false);
        let forced: Vec<Scene> = cold
            .iter()
            .map(|s| Scene {
                load: Load::Force {
                    force: s.force,
                    center: None,
                },
                ..base.clone()
            })
            .collect();
        for (name, scenes) in [("delta", &scenes), ("force", &forced)] {
            let (c, tc) = timed(scenes, &opts, false);
            let (w, tw) = timed(scenes, &opts, true);
            let dp = c
                .iter()
                .zip(&w)
                .map(|(a, b)| (a.force / b.force - 1.0).abs())
                .fold(0.0, f64::max);
            let dd = c
                .iter()
                .zip(&w)
                .map(|(a, b)| (a.delta - b.delta).abs())
                .fold(0.0, f64::max);
            let ((ic, sc), (iw, sw)) = (totals(&c), totals(&w));
            println!(
                "| A = {compliance} | {name} | {ic}, {sc}, {tc:.3} | {iw}, {sw}, {tw:.3} | {:.2} | {dp:.1e} | {dd:.1e} |",
                tw / tc
            );
        }
    }
}
