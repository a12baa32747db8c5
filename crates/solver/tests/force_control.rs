//! Force control (`equilibrium.rs`): the outer solve for `delta` (and
//! `gamma`) reproduces displacement control, reaches `P` to 1e-9, costs few
//! inner iterations beyond one displacement-controlled solve, and gives
//! bit-identical results on one and two threads.

use wedgecontact_solver::{
    cache::KernelCache, solve, Domain, Face, Load, Par, Scene, Solution, SolveOptions,
};

fn hertz_half_space() -> Scene {
    let mut scene = Scene::table1(Face::Clamped, 0.0);
    scene.lam = f64::INFINITY;
    (scene.a0, scene.b0) = (0.3, 0.3);
    scene.load = Load::Displacement {
        delta: 0.05,
        gamma: 0.0,
    };
    scene
}

fn at(h: f64) -> SolveOptions {
    SolveOptions {
        h: Some(h),
        domain: Domain::Fixed,
        ..Default::default()
    }
}

fn forced(scene: &Scene, force: f64, center: Option<f64>) -> Scene {
    let mut s = scene.clone();
    s.load = Load::Force { force, center };
    s
}

#[test]
fn force_control_inverts_displacement_control_in_few_inner_iterations() {
    for compliance in [0.0, 0.3] {
        let mut scene = hertz_half_space();
        scene.compliance = compliance;
        let opts = at(1.0 / 32.0);
        let d = solve(&scene, &opts).unwrap();
        let f = solve(&forced(&scene, d.force, None), &opts).unwrap();
        assert!(
            (f.force / d.force - 1.0).abs() <= 1e-9,
            "A {compliance}: P {} vs {}",
            f.force,
            d.force
        );
        // P ~ delta^1.5: a relative error 1e-9 in P is 7e-10 in delta, plus
        // the inner residual (1e-10 of max g).
        assert!(
            (f.delta - 0.05).abs() <= 2e-10,
            "A {compliance}: delta {}",
            f.delta
        );
        if compliance > 0.0 {
            // Newton needs about two steps either way (measured: 5 in 4 solves
            // against 2); the bound below is for the bare active set.
            continue;
        }
        // Before the secant and the extrapolated warm start: 61 inner
        // iterations in 6 solves against 12 (now 19 in 4).
        assert!(
            f.iterations <= 2 * d.iterations,
            "A {compliance}: {} inner iterations in {} solves, displacement control {}",
            f.iterations,
            f.solves,
            d.iterations
        );
    }
}

fn on_pool(threads: usize, scene: &Scene, opts: &SolveOptions) -> Solution {
    let opts = SolveOptions {
        cache: KernelCache::new(),
        par: Par::Rayon,
        ..opts.clone()
    };
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
        .install(|| solve(scene, &opts).unwrap())
}

#[test]
fn force_and_centre_control_are_identical_on_one_and_two_threads() {
    let scene = hertz_half_space();
    let opts = at(1.0 / 16.0);
    let p = solve(&scene, &opts).unwrap().force;
    let s = forced(&scene, p, Some(0.02));
    let (a, b) = (on_pool(1, &s, &opts), on_pool(2, &s, &opts));
    assert!((a.force / p - 1.0).abs() <= 1e-9);
    assert!((a.center - 0.02).abs() <= 1e-9);
    assert_eq!(a.pressure, b.pressure);
    assert_eq!(a.delta.to_bits(), b.delta.to_bits());
    assert_eq!(a.gamma.to_bits(), b.gamma.to_bits());
    assert_eq!(a.iterations, b.iterations);
}
