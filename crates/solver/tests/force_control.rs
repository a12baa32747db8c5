//! Force control (`equilibrium.rs`): the outer solve for `delta` (and
//! `gamma`) reproduces displacement control, reaches `P` to 1e-9, costs few
//! inner iterations beyond one displacement-controlled solve, survives a soft
//! coating whose warm starts fail, and gives bit-identical results on one and
//! two threads. Curves (`curve`): warm-started points equal cold ones to
//! within the tolerances.

use wedgecontact_solver::{
    cache::KernelCache, curve, solve, Domain, Face, Load, Par, Scene, Solution, SolveOptions,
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
        // A bare scene is solved with the force as a constraint, one solve
        // (before: a secant on delta, 19 inner iterations in 4 solves, and
        // before that 61 in 6, against 12 under displacement control; now 9).
        assert!(
            f.solves == 1 && f.iterations <= d.iterations + 2,
            "A {compliance}: {} inner iterations in {} solves, displacement control {}",
            f.iterations,
            f.solves,
            d.iterations
        );
    }
}

#[test]
fn bare_wedges_under_force_control_take_one_solve_per_grid() {
    // The force-controlled active set on each face of the Table 1 wedge,
    // under force and under force-and-centre control.
    for face in [Face::Sliding, Face::Clamped, Face::Free] {
        let scene = Scene::table1(face, 0.0);
        let opts = at(1.0 / 32.0);
        let d = solve(&scene, &opts).unwrap();
        let f = solve(&forced(&scene, d.force, None), &opts).unwrap();
        assert!((f.force / d.force - 1.0).abs() <= 1e-9, "{face:?}: P");
        assert!(
            (f.delta - 0.05).abs() <= 2e-10,
            "{face:?}: delta {}",
            f.delta
        );
        let dq = f
            .pressure
            .iter()
            .zip(&d.pressure)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        let qmax = d.pressure.iter().cloned().fold(0.0, f64::max);
        assert!(dq <= 1e-8 * qmax, "{face:?}: pressures differ by {dq:e}");
        assert!(
            f.solves == 1 && f.iterations <= d.iterations + 2,
            "{face:?}: {} inner iterations in {} solves, displacement control {}",
            f.iterations,
            f.solves,
            d.iterations
        );
        let c = solve(&forced(&scene, d.force, Some(d.center)), &opts).unwrap();
        assert!(
            (c.force / d.force - 1.0).abs() <= 1e-9,
            "{face:?}: P (centre)"
        );
        assert!((c.gamma).abs() <= 1e-6, "{face:?}: gamma {}", c.gamma);
        assert!(
            (c.delta - 0.05).abs() <= 1e-7,
            "{face:?}: delta (centre) {}",
            c.delta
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

#[test]
fn a_soft_coating_under_force_control_converges() {
    // The no_panic seed that stopped a Hertz-stepped, warm-started outer loop
    // (coated Newton stagnated at residual 1.8e4 from its warm start).
    let mut s = Scene::table1(Face::Sliding, 1.4486805490258743);
    (s.lam, s.beta) = (f64::INFINITY, 0.2);
    s.load = Load::Force {
        force: 1e-4,
        center: None,
    };
    let opts = SolveOptions {
        h: Some(0.25),
        ..Default::default()
    };
    let sol = solve(&s, &opts).unwrap();
    assert!((sol.force / 1e-4 - 1.0).abs() <= 1e-9, "P {}", sol.force);
    assert!(*sol.residuals.last().unwrap() <= 1e-10);
    // The answer is the displacement-controlled solution at the delta found.
    let mut d = s.clone();
    d.load = Load::Displacement {
        delta: sol.delta,
        gamma: 0.0,
    };
    let back = solve(&d, &opts).unwrap();
    assert!((back.force / 1e-4 - 1.0).abs() <= 1e-8, "P {}", back.force);
}

/// Largest relative difference of `P` and largest difference of `delta`.
fn largest_differences(a: &[Solution], b: &[Solution]) -> (f64, f64) {
    a.iter().zip(b).fold((0.0, 0.0), |(p, d), (x, y)| {
        (
            f64::max(p, (x.force / y.force - 1.0).abs()),
            f64::max(d, (x.delta - y.delta).abs()),
        )
    })
}

#[test]
fn warm_curves_equal_cold_curves() {
    let opts = SolveOptions {
        h: Some(1.0 / 16.0),
        ..Default::default()
    };
    for compliance in [0.0, 0.5] {
        let base = Scene::table1(Face::Sliding, compliance);
        let with = |load| Scene {
            load,
            ..base.clone()
        };
        let deltas: Vec<Scene> = [0.02, 0.04, 0.06, 0.08]
            .iter()
            .map(|&delta| with(Load::Displacement { delta, gamma: 0.0 }))
            .collect();
        let (cold, err) = curve(&deltas, &opts, false);
        assert!(err.is_none());
        let forces: Vec<Scene> = cold
            .iter()
            .map(|s| {
                with(Load::Force {
                    force: s.force,
                    center: None,
                })
            })
            .collect();
        for scenes in [&deltas, &forces] {
            let (c, e1) = curve(scenes, &opts, false);
            let (w, e2) = curve(scenes, &opts, true);
            assert!(e1.is_none() && e2.is_none());
            // Cold points are the single solves.
            for (sol, scene) in c.iter().zip(scenes.iter()) {
                assert_eq!(sol.force, solve(scene, &opts).unwrap().force);
            }
            // Residuals <= 1e-10 and P to 1e-9 under force control.
            let (dp, dd) = largest_differences(&c, &w);
            assert!(dp <= 1e-9 && dd <= 1e-9, "A {compliance}: {dp:e}, {dd:e}");
            // The saving is measured by `examples/warm_curve.rs`; here only
            // that the warm points take no more outer solves.
            let solves = |s: &[Solution]| s.iter().map(|x| x.solves).sum::<usize>();
            assert!(
                solves(&w) <= solves(&c),
                "A {compliance}: warm {} vs cold {} solves",
                solves(&w),
                solves(&c)
            );
        }
    }
}
