//! Determinism: the same scene gives bit-identical results on a rayon pool of
//! one thread and of two threads (kernel tables, FFT matvecs, CG reductions).
//! Each solve gets a fresh kernel cache, so that both build their tables
//! themselves.

use wedgecontact_solver::{
    cache::KernelCache, solve, table1, Face, Par, Scene, Solution, SolveOptions,
};

fn on_pool(threads: usize, scene: &Scene, opts: &SolveOptions) -> Solution {
    let opts = SolveOptions {
        cache: KernelCache::new(),
        ..opts.clone()
    };
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
        .install(|| solve(scene, &opts).unwrap())
}

#[test]
fn one_and_two_threads_give_identical_results() {
    // A general-route wedge (not the closed-form mirror), coated and bare.
    for compliance in [0.3, 0.0] {
        let mut scene = Scene::table1(Face::Clamped, compliance);
        scene.alpha = 1.4;
        let opts = SolveOptions {
            h: Some(0.0625),
            par: Par::Rayon,
            ..Default::default()
        };
        let (a, b) = (on_pool(1, &scene, &opts), on_pool(2, &scene, &opts));
        assert_eq!(a.pressure, b.pressure, "compliance {compliance}");
        assert_eq!(a.force.to_bits(), b.force.to_bits());
        assert_eq!(a.residuals, b.residuals);
    }
}

#[test]
fn table1_rows_in_parallel_match_the_serial_rows() {
    // The three faces run concurrently under `Par::Rayon` and share one cache
    // (each face's coated rows reuse its bare row's parts); `Par::Seq` runs
    // the nine rows one by one on one thread. h = 1/16: the products of the
    // h = 1/8 level run below the work threshold, those at 1/16 above it.
    let run = |threads: usize, par: Par| {
        let opts = SolveOptions {
            h: Some(0.0625),
            par,
            cache: KernelCache::new(),
            ..Default::default()
        };
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| table1::compute(&opts))
    };
    let (seq, par) = (run(1, Par::Seq), run(2, Par::Rayon));
    assert_eq!(seq.len(), 9);
    for ((p, a), (q, b)) in seq.iter().zip(&par) {
        assert_eq!(p, q, "rows in the paper's order");
        let (a, b) = (a.as_ref().unwrap(), b.as_ref().unwrap());
        let what = format!("{:?} A = {}", p.face, p.compliance);
        assert_eq!(a.solution.pressure, b.solution.pressure, "{what}");
        assert_eq!(a.force.to_bits(), b.force.to_bits(), "{what}");
        assert_eq!(a.solution.residuals, b.solution.residuals, "{what}");
        assert_eq!(a.solution.levels, b.solution.levels, "{what}");
    }
}
