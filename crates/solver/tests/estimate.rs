//! The refinement's promises: at least three grids, the error budget tied to
//! `tol`, and a typed early failure for a `tol` out of reach.

use std::f64::consts::PI;
use wedgecontact_solver::{
    solve, EstimateRule, Face, ForceValue, Load, Scene, SolveOptions, SolverError,
};

fn tol_opts(t: f64) -> SolveOptions {
    tol(t)
}

fn tol(t: f64) -> SolveOptions {
    SolveOptions {
        tol: t,
        ..Default::default()
    }
}

#[test]
fn refinement_solves_three_grids_and_meets_its_estimate() {
    // Problem A at 90 degrees (mirror kernel), coated: smooth, order 2
    let scene = Scene::table1(Face::Sliding, 0.5);
    let sol = solve(&scene, &tol(1e-3)).unwrap();
    assert!(sol.levels.len() >= 3, "{:?}", sol.levels);
    assert!(sol.error_estimate < 1e-3);
    assert_eq!(sol.force_value, ForceValue::FinestGrid);
    assert_eq!(sol.levels.last().unwrap(), &(sol.h, sol.force));
    // the spacings halve
    for w in sol.levels.windows(2) {
        assert_eq!(w[1].0, w[0].0 / 2.0);
    }
    // the error budget follows tol
    assert_eq!(sol.kernel_tol, 1e-5);
    assert_eq!(sol.residual_tol, 1e-10);
    assert!(*sol.residuals.last().unwrap() <= sol.residual_tol);
}

#[test]
fn fixed_h_estimates_from_up_to_two_coarser_grids() {
    let scene = Scene::table1(Face::Sliding, 0.5);
    let opts = SolveOptions {
        h: Some(1.0 / 32.0),
        ..Default::default()
    };
    let sol = solve(&scene, &opts).unwrap();
    let hs: Vec<f64> = sol.levels.iter().map(|l| l.0).collect();
    assert_eq!(hs, [0.125, 0.0625, 0.03125]);
    assert_eq!(sol.h, 1.0 / 32.0);
    // same-sign differences falling at least like h^2 (observed 2.3 here):
    // extrapolated with theory's order, never faster: just below 2, the
    // coating's edge layer (A = 0.5) being several h = 1/8 wide
    assert_eq!(sol.estimate_rule, EstimateRule::Clipped, "{:?}", sol.levels);
    assert!(
        sol.estimate_order > 1.99 && sol.estimate_order < 2.0,
        "{}",
        sol.estimate_order
    );
    assert!(sol.error_estimate.is_finite() && sol.error_estimate > 0.0);
    // no grid coarser than 1/8 is used: one coarser grid for h = 1/16, none for 1/8
    let at = |h: f64| SolveOptions {
        h: Some(h),
        ..Default::default()
    };
    let sol = solve(&scene, &at(1.0 / 16.0)).unwrap();
    assert_eq!(sol.levels.len(), 2);
    assert_eq!(sol.estimate_rule, EstimateRule::OneDifference);
    let sol = solve(&scene, &at(0.125)).unwrap();
    assert_eq!(sol.levels.len(), 1);
    assert_eq!(sol.estimate_rule, EstimateRule::Unavailable);
    assert!(sol.error_estimate.is_nan());
}

#[test]
fn unreachable_tol_fails_early_with_the_best_solution() {
    let scene = Scene::table1(Face::Sliding, 0.5);
    match solve(&scene, &tol(1e-9)) {
        Err(SolverError::Unreachable { tol, reason, best }) => {
            assert_eq!(tol, 1e-9);
            // decided once three grids resolve the contact (1/16 ... 1/64: 9
            // cells across at 1/8), before any large one is built
            assert_eq!(best.levels.len(), 4, "{reason}");
            assert_eq!(best.h, 1.0 / 64.0);
            assert!(best.error_estimate > 1e-9 && best.error_estimate < 1e-2);
            assert!(reason.contains("memory budget"), "{reason}");
        }
        other => panic!("expected Unreachable, got {other:?}"),
    }
}

#[test]
fn kernel_tol_is_validated_and_used() {
    let mut scene = Scene::table1(Face::Clamped, 0.5);
    scene.alpha = 1.2; // a general wedge: K_* is computed
    for bad in [0.0, -1e-6, 2e-3, f64::NAN, f64::INFINITY] {
        let opts = SolveOptions {
            h: Some(0.25),
            kernel_tol: Some(bad),
            ..Default::default()
        };
        match solve(&scene, &opts) {
            Err(SolverError::InvalidInput { name, .. }) => assert_eq!(name, "kernel_tol"),
            other => panic!("kernel_tol = {bad}: {other:?}"),
        }
    }
    let loose = SolveOptions {
        h: Some(0.25),
        kernel_tol: Some(1e-3),
        ..Default::default()
    };
    let tight = SolveOptions {
        kernel_tol: Some(1e-10),
        ..loose.clone()
    };
    let (a, b) = (
        solve(&scene, &loose).unwrap(),
        solve(&scene, &tight).unwrap(),
    );
    assert_eq!((a.kernel_tol, b.kernel_tol), (1e-3, 1e-10));
    // a different kernel (not a cached table of the other tolerance) ...
    assert_ne!(a.force, b.force);
    // ... within the budget's promise: P moves by about the kernel tolerance
    assert!((a.force / b.force - 1.0).abs() < 1e-3);
}

/// The half-space paraboloid of issue 19 (`a0 = b0 = 0.3`, `E* = 1/pi`).
fn hertz_scene(compliance: f64, load: Load) -> Scene {
    let mut s = Scene::table1(Face::Sliding, compliance);
    s.lam = f64::INFINITY;
    s.a0 = 0.3;
    s.b0 = 0.3;
    s.load = load;
    s
}

/// Hertz: `P = 4/(3 pi) sqrt(R) delta^1.5`, `R = 1/(2 a0) = 1/0.6`.
fn hertz_force(delta: f64) -> f64 {
    4.0 / (3.0 * PI) * (1.0f64 / 0.6).sqrt() * delta.powf(1.5)
}

fn displaced(delta: f64) -> Load {
    Load::Displacement { delta, gamma: 0.0 }
}

/// Reference and relative uncertainty for a scene without closed form: the
/// fixed-`h` solve at `h`, with the last difference as uncertainty (the
/// limit lies within it for any order >= 1 with a monotone sequence; an
/// oscillating one gets the larger difference). No order is assumed.
fn finer_grid(scene: &Scene, h: f64) -> (f64, f64) {
    let s = solve(
        scene,
        &SolveOptions {
            h: Some(h),
            kernel_tol: Some(1e-10),
            ..Default::default()
        },
    )
    .unwrap();
    let v: Vec<f64> = s.levels.iter().map(|l| l.1).collect();
    let k = v.len();
    let (d1, d2) = (v[k - 2] - v[k - 3], v[k - 1] - v[k - 2]);
    if d1 * d2 > 0.0 && d2.abs() <= d1.abs() / 2.0 {
        (v[k - 1] + d2 / 2.0, (d2 / 2.0).abs() / v[k - 1])
    } else {
        (v[k - 1], d1.abs().max(d2.abs()) / v[k - 1])
    }
}

#[test]
fn estimate_brackets_the_error_from_a_zero_up() {
    // Issue 19: A = 1e-300 was "coated" (order 2) and under-reported 3x
    // (1.9e-4 against 5.6e-4); the order now follows the coating's boundary
    // layer against h, continuously from A = 0. References: Hertz where the
    // coating cannot matter (its displacement A q^beta is below 1e-8 of delta),
    // else a grid four times finer than the solve's with its own uncertainty.
    // The sweep over A = 1e-12 ... 10 at tol 3e-4 and 1e-3 is in
    // scripts/honesty.py (docs/study/honesty.md); here the cheap cases: bare,
    // the 1e-300, a layer of about h (1e-2) and a smooth edge (1).
    let tol = 1e-3;
    let delta = 0.08;
    let mut orders = Vec::new();
    for a in [0.0, 1e-300, 1e-2, 1.0] {
        let scene = hertz_scene(a, displaced(delta));
        let sol = solve(&scene, &tol_opts(tol)).unwrap();
        let (reference, unc) = if a <= 1e-12 {
            (hertz_force(delta), 0.0)
        } else {
            finer_grid(&scene, sol.h / 4.0)
        };
        let actual = (sol.force / reference - 1.0).abs();
        println!(
            "A = {a:e}: h = 1/{}, P = {:.10e}, actual {actual:.2e} +- {unc:.1e}, estimate {:.2e} \
             ({:?}, order {:.3}), levels {:?}",
            1.0 / sol.h,
            sol.force,
            sol.error_estimate,
            sol.estimate_rule,
            sol.estimate_order,
            sol.levels
        );
        // the reference is good to well below the error it measures
        assert!(
            unc <= actual / 5.0,
            "A = {a:e}: actual {actual:e} +- {unc:e}"
        );
        assert!(
            actual + unc <= tol,
            "A = {a:e}: actual {actual:e} +- {unc:e}"
        );
        assert!(
            sol.error_estimate >= actual - unc && sol.error_estimate < tol,
            "A = {a:e}: estimate {:e} vs actual {actual:e} +- {unc:e}",
            sol.error_estimate
        );
        orders.push(sol.estimate_order);
    }
    // no jump at A = 0: the stiffest coatings are bare to the estimate
    assert_eq!(orders[0].to_bits(), orders[1].to_bits(), "{orders:?}");
}

#[test]
fn a_small_contact_is_not_refused_on_a_rate_it_beats() {
    // Issue 19: delta = 0.02 (contact radius 0.18) raised Unreachable at
    // h = 1/32 predicting 1/2048 at h^1.5, while its estimates fell much
    // faster (tol 3e-4 reached 8.3e-5 at h = 1/256).
    let scene = hertz_scene(0.0, displaced(0.02));
    let sol = solve(&scene, &tol_opts(1e-4)).unwrap();
    let actual = (sol.force / hertz_force(0.02) - 1.0).abs();
    println!(
        "delta 0.02, tol 1e-4: h = 1/{}, actual {actual:.2e}, estimate {:.2e}, levels {:?}",
        1.0 / sol.h,
        sol.error_estimate,
        sol.levels
    );
    assert!(actual <= 1e-4 && sol.error_estimate >= actual && sol.error_estimate < 1e-4);
}

#[test]
fn force_control_estimates_the_error_of_delta() {
    // Under force control P is given (returned exactly) and the estimate is
    // of delta: Hertz's delta = (3 pi P / (4 sqrt R))^(2/3).
    let force = 0.01;
    let scene = hertz_scene(
        0.0,
        Load::Force {
            force,
            center: None,
        },
    );
    let sol = solve(&scene, &tol_opts(3e-4)).unwrap();
    let exact = (3.0 * PI * force / (4.0 * (1.0f64 / 0.6).sqrt())).powf(2.0 / 3.0);
    let actual = (sol.delta / exact - 1.0).abs();
    println!(
        "force control: h = 1/{}, delta {:.8e} vs {exact:.8e}, actual {actual:.2e}, estimate {:.2e}",
        1.0 / sol.h,
        sol.delta,
        sol.error_estimate
    );
    assert!((sol.force / force - 1.0).abs() < 1e-12);
    assert_eq!(sol.levels.last().unwrap().1, sol.delta);
    assert!(actual <= 3e-4 && sol.error_estimate >= actual && sol.error_estimate < 3e-4);
}

/// The grids a `tol` is predicted to need are checked against the memory
/// budget without being built: after a solve the options' cache holds the
/// `K_*` part of every grid solved and of none finer. (Building them took
/// 95 of the 101 s of Table 1's bare sliding row at `tol = 1e-5`.)
#[test]
fn predicted_grids_are_not_built() {
    use wedgecontact_solver::{grid::Grid, operator::Operator, Domain};
    let scene = Scene::table1(Face::Sliding, 0.0);
    let opts = SolveOptions {
        tol: 1e-4,
        domain: Domain::Fixed,
        ..Default::default()
    };
    let sol = solve(&scene, &opts).unwrap();
    let held = |h: f64| {
        let grid = Grid::new(scene.eps, h).unwrap();
        Operator::cached_part_bytes(&scene, &grid, sol.kernel_tol, &opts.cache).unwrap()
    };
    for &(h, _) in &sol.levels {
        assert!(
            held(h) > 0,
            "the part of h = {h}, solved, is not in the cache"
        );
    }
    // Built in the memory check, before the grid's solve: still the kernel's time.
    assert!(sol.timings.kernel > 0.0, "{:?}", sol.timings);
    for k in 1..=3 {
        let finer = sol.h / f64::from(1 << k);
        assert_eq!(
            held(finer),
            0,
            "the part of h = {finer}, never solved, was built"
        );
    }
}

/// The phases account for the solve's time: the factored `K_*` part, built
/// in the memory check before the grid's solve (which takes it from the
/// cache), is the kernel's time (it read 0).
#[test]
fn the_phases_account_for_the_time() {
    use wedgecontact_solver::Domain;
    let scene = Scene::table1(Face::Clamped, 0.0);
    let opts = SolveOptions {
        h: Some(1.0 / 128.0),
        domain: Domain::Fixed,
        ..Default::default()
    };
    let t = solve(&scene, &opts).unwrap().timings;
    let phases = t.kernel + t.assembly + t.iteration;
    assert!(t.kernel > 0.0 && phases > 0.8 * t.total, "{t:?}");
}
