//! Force control against displacement control on the same grid:
//! `cargo run --release -p wedgecontact-solver --example warm_force [auto] [1/h ...]`.
//!
//! Half-space Hertz (`lam = inf`, `A = 0`, `a0 = b0 = 0.3`) on the paper's
//! rectangle (`auto`: the automatic one) at fixed `h` (which also solves `2 h`, `4 h`): first at
//! `delta = 0.05`, then under force control at the force found. Prints the
//! inner iterations, inner solves and median wall time of five runs of each.
use std::time::Instant;

use wedgecontact_solver::{solve, Domain, Face, Load, Scene, Solution, SolveOptions};

fn timed(scene: &Scene, opts: &SolveOptions) -> (Solution, f64) {
    let mut times = Vec::new();
    let mut last = None;
    for _ in 0..5 {
        let t = Instant::now();
        let sol = solve(scene, opts).expect("solves");
        times.push(t.elapsed().as_secs_f64());
        last = Some(sol);
    }
    times.sort_by(f64::total_cmp);
    (last.expect("five runs"), times[2])
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let domain = if args.iter().any(|a| a == "auto") {
        Domain::Auto
    } else {
        Domain::Fixed
    };
    let inv: Vec<f64> = args
        .iter()
        .filter(|a| *a != "auto")
        .map(|a| a.parse().expect("1/h"))
        .collect();
    let inv = if inv.is_empty() { vec![64.0] } else { inv };
    let mut scene = Scene::table1(Face::Clamped, 0.0);
    scene.lam = f64::INFINITY;
    (scene.a0, scene.b0) = (0.3, 0.3);
    scene.load = Load::Displacement {
        delta: 0.05,
        gamma: 0.0,
    };
    println!("| 1/h | delta: iters, solves, s | force: iters, solves, s | time ratio | rel. P diff | delta diff |");
    println!("|---|---|---|---|---|---|");
    for n in inv {
        let opts = SolveOptions {
            h: Some(1.0 / n),
            domain,
            ..Default::default()
        };
        let (d, td) = timed(&scene, &opts);
        let mut forced = scene.clone();
        forced.load = Load::Force {
            force: d.force,
            center: None,
        };
        let (f, tf) = timed(&forced, &opts);
        println!(
            "| {n} | {}, {}, {td:.3} | {}, {}, {tf:.3} | {:.2} | {:.1e} | {:.1e} |",
            d.iterations,
            d.solves,
            f.iterations,
            f.solves,
            tf / td,
            (f.force / d.force - 1.0).abs(),
            (f.delta - d.delta).abs()
        );
    }
}
