//! Determinism: the same scene gives bit-identical results on a rayon pool of
//! one thread and of two threads (kernel tables, FFT matvecs, CG reductions).
//! Each solve gets a fresh kernel cache, so that both build their tables
//! themselves.

use wedgecontact_solver::{cache::KernelCache, solve, Face, Par, Scene, Solution, SolveOptions};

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
