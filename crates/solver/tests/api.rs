//! The public API: validation, force control, method agreement, determinism,
//! cancellation, memory refusal, serde.

use std::sync::atomic::AtomicBool;
use std::sync::Arc;
use wedgecontact_solver::{
    solve, Face, Load, Method, Par, Scene, Scheme, SolveOptions, SolverError, Termination,
};

fn at(h: f64) -> SolveOptions {
    SolveOptions {
        h: Some(h),
        ..Default::default()
    }
}

fn invalid_name(r: Result<impl std::fmt::Debug, SolverError>) -> &'static str {
    match r {
        Err(SolverError::InvalidInput { name, .. }) => name,
        other => panic!("expected InvalidInput, got {other:?}"),
    }
}

/// A parameter name and a change that makes the scene invalid in it.
type Case = (&'static str, Box<dyn Fn(&mut Scene)>);

#[test]
fn every_bad_input_names_its_parameter() {
    let base = Scene::table1(Face::Sliding, 0.3);
    let cases: Vec<Case> = vec![
        ("alpha", Box::new(|s| s.alpha = f64::NAN)),
        ("alpha", Box::new(|s| s.alpha = 0.0)),
        ("alpha", Box::new(|s| s.alpha = 3.5)), // > pi for A
        ("nu", Box::new(|s| s.nu = 0.6)),
        ("nu", Box::new(|s| s.nu = -1.0)),
        ("nu", Box::new(|s| s.nu = f64::INFINITY)),
        ("beta", Box::new(|s| s.beta = 1.0)),
        ("beta", Box::new(|s| s.beta = 0.0)),
        ("compliance", Box::new(|s| s.compliance = -0.1)),
        ("compliance", Box::new(|s| s.compliance = f64::NAN)),
        ("eps", Box::new(|s| s.eps = 0.0)),
        ("lam", Box::new(|s| s.lam = 0.5)), // = eps: reaches the edge
        ("lam", Box::new(|s| s.lam = f64::NAN)),
        ("a0", Box::new(|s| s.a0 = f64::NAN)),
        ("b0", Box::new(|s| s.b0 = f64::NEG_INFINITY)),
        (
            "delta",
            Box::new(|s| {
                s.load = Load::Displacement {
                    delta: f64::NAN,
                    gamma: 0.0,
                }
            }),
        ),
        (
            "gamma",
            Box::new(|s| {
                s.load = Load::Displacement {
                    delta: 0.05,
                    gamma: f64::INFINITY,
                }
            }),
        ),
        (
            "force",
            Box::new(|s| {
                s.load = Load::Force {
                    force: 0.0,
                    center: None,
                }
            }),
        ),
        (
            "force",
            Box::new(|s| {
                s.load = Load::Force {
                    force: -1.0,
                    center: None,
                }
            }),
        ),
        (
            "center",
            Box::new(|s| {
                s.load = Load::Force {
                    force: 1e-3,
                    center: Some(2.0),
                }
            }),
        ),
    ];
    for (name, change) in cases {
        let mut s = base.clone();
        change(&mut s);
        assert_eq!(invalid_name(s.validate()), name);
        assert_eq!(invalid_name(solve(&s, &at(0.125))), name);
    }
    // free face: alpha up to (not including) 2 pi
    let mut s = Scene::table1(Face::Free, 0.3);
    s.alpha = 3.5;
    assert!(s.validate().is_ok());
    s.alpha = 2.0 * std::f64::consts::PI;
    assert_eq!(invalid_name(s.validate()), "alpha");
    // grid and options
    assert_eq!(invalid_name(solve(&base, &at(0.3))), "h");
    assert_eq!(invalid_name(solve(&base, &at(-1.0))), "h");
    let bad_tol = SolveOptions {
        tol: 0.0,
        ..Default::default()
    };
    assert_eq!(invalid_name(solve(&base, &bad_tol)), "tol");
    let picard_bare = SolveOptions {
        h: Some(0.125),
        method: Method::Picard,
        ..Default::default()
    };
    assert_eq!(
        invalid_name(solve(&Scene::table1(Face::Sliding, 0.0), &picard_bare)),
        "compliance"
    );
}

#[test]
fn force_control_returns_the_indentation() {
    for compliance in [0.0, 0.3] {
        let scene = Scene::table1(Face::Sliding, compliance);
        let direct = solve(&scene, &at(0.125)).unwrap();
        let mut fc = scene.clone();
        fc.load = Load::Force {
            force: direct.force,
            center: None,
        };
        let back = solve(&fc, &at(0.125)).unwrap();
        assert!(
            (back.delta - 0.05).abs() < 1e-7,
            "A = {compliance}: delta {}",
            back.delta
        );
        assert!((back.force / direct.force - 1.0).abs() < 1e-8);
        assert_eq!(back.gamma, 0.0);
    }
}

#[test]
fn force_and_centre_control_return_delta_and_gamma() {
    let mut scene = Scene::table1(Face::Sliding, 0.5);
    scene.load = Load::Displacement {
        delta: 0.04,
        gamma: 0.01,
    };
    let direct = solve(&scene, &at(0.125)).unwrap();
    assert!(
        direct.center > 1.0,
        "rotation moves the centre away from the edge"
    );
    scene.load = Load::Force {
        force: direct.force,
        center: Some(direct.center),
    };
    let back = solve(&scene, &at(0.125)).unwrap();
    assert!((back.delta - 0.04).abs() < 1e-6, "delta {}", back.delta);
    assert!((back.gamma - 0.01).abs() < 1e-6, "gamma {}", back.gamma);
    assert!((back.center - direct.center).abs() < 1e-8);
}

#[test]
fn picard_and_newton_agree() {
    let scene = Scene::table1(Face::Sliding, 0.5);
    let run = |method| {
        solve(
            &scene,
            &SolveOptions {
                h: Some(0.0625),
                method,
                ..Default::default()
            },
        )
        .unwrap()
    };
    let (p, n) = (run(Method::Picard), run(Method::Newton));
    assert_eq!(p.method, Method::Picard);
    assert_eq!(n.method, Method::Newton);
    let qmax = n.pressure.iter().cloned().fold(0.0, f64::max);
    for (a, b) in p.pressure.iter().zip(&n.pressure) {
        assert!((a - b).abs() <= 1e-8 * qmax, "{a} vs {b}");
    }
    assert!(p.iterations > n.iterations);
}

#[test]
fn picard_failure_is_reported_not_returned() {
    // A small compliance makes the undamped Picard map expand.
    let scene = Scene::table1(Face::Sliding, 0.05);
    let r = solve(
        &scene,
        &SolveOptions {
            h: Some(0.125),
            method: Method::Picard,
            ..Default::default()
        },
    );
    // the failed run travels with the error as data
    let Err(SolverError::Convergence { attempts, .. }) = &r else {
        panic!("{r:?}");
    };
    assert_eq!(attempts.len(), 1);
    assert_eq!(attempts[0].method, Scheme::Picard);
    assert_ne!(attempts[0].termination, Termination::Converged);
    assert!(attempts[0].contraction.unwrap() > 1.0, "{attempts:?}");
    // auto recovers and says what it tried
    let auto = solve(&scene, &at(0.125)).unwrap();
    assert_eq!(auto.method, Method::Newton);
    let last = auto.attempts.last().unwrap();
    assert_eq!(
        (last.method, last.termination),
        (Scheme::Newton, Termination::Converged)
    );
}

#[test]
fn sequential_and_parallel_are_identical() {
    // A general-route wedge (K_* tables, not the closed-form mirror), each
    // solve building its tables afresh.
    for compliance in [0.0, 0.3] {
        let mut scene = Scene::table1(Face::Free, compliance);
        scene.alpha = 2.0;
        // Default options: a fresh kernel cache for each solve.
        let run = |par| {
            solve(
                &scene,
                &SolveOptions {
                    h: Some(0.0625),
                    par,
                    ..Default::default()
                },
            )
            .unwrap()
        };
        let (s, r) = (run(Par::Seq), run(Par::Rayon));
        assert_eq!(s.pressure, r.pressure);
        assert_eq!(s.force, r.force);
    }
}

#[test]
fn cancellation_and_memory_refusal() {
    let scene = Scene::table1(Face::Sliding, 0.3);
    let flag = Arc::new(AtomicBool::new(true));
    let r = solve(
        &scene,
        &SolveOptions {
            h: Some(0.125),
            cancel: Some(flag),
            ..Default::default()
        },
    );
    assert_eq!(r.unwrap_err(), SolverError::Interrupted);
    // absurd sizes are refused before anything is allocated
    assert!(matches!(
        solve(&scene, &at(1e-12)),
        Err(SolverError::TooLarge { .. })
    ));
    let mut wide = scene.clone();
    (wide.eps, wide.lam) = (1e300, f64::INFINITY);
    // ... and a rectangle too large even on the coarsest grid names eps
    assert!(matches!(
        solve(&wide, &SolveOptions::default()),
        Err(SolverError::InvalidInput { name: "eps", .. })
    ));
    // (h = 1/2048 fits now that the factored K_* part is counted, not the
    // dense bound: 1/8192 needs more than the budget even as a half-space.)
    let r = solve(&scene, &at(1.0 / 8192.0));
    assert!(
        matches!(r, Err(SolverError::TooLarge { bytes, .. }) if bytes > 4 << 30),
        "{r:?}"
    );
}

#[test]
fn scene_serde_round_trip_rejects_unknown_fields() {
    let s = Scene::table1(Face::Clamped, 0.3);
    let json = serde_json::to_string(&s).unwrap();
    let back: Scene = serde_json::from_str(&json).unwrap();
    assert_eq!(back, s);
    let extra = json.replacen('{', "{\"colour\": 1, ", 1);
    assert!(serde_json::from_str::<Scene>(&extra).is_err());
    let sol = solve(&Scene::table1(Face::Sliding, 0.5), &at(0.25)).unwrap();
    let v: serde_json::Value = serde_json::to_value(&sol).unwrap();
    assert!(v["timings"]["total"].as_f64().unwrap() >= 0.0);
}

#[test]
fn half_space_scene_round_trips_through_serde() {
    let mut s = Scene::table1(Face::Sliding, 0.3);
    s.lam = f64::INFINITY;
    s.load = Load::Force {
        force: 0.002,
        center: Some(0.1),
    };
    let json = serde_json::to_string(&s).unwrap();
    assert!(json.contains(r#""lam":"inf""#), "{json}");
    let back: Scene = serde_json::from_str(&json).unwrap();
    assert_eq!(back, s);
    assert!(back.is_half_space() && back.validate().is_ok());
    // null (serde_json's own form of a non-finite f64) reads as the half-space too
    let null = json.replace(r#""lam":"inf""#, r#""lam":null"#);
    assert_eq!(serde_json::from_str::<Scene>(&null).unwrap(), s);
    let bad = json.replace(r#""lam":"inf""#, r#""lam":"far""#);
    let err = serde_json::from_str::<Scene>(&bad).unwrap_err().to_string();
    assert!(err.contains("\"far\""), "{err}");
}

#[test]
fn coated_newton_stops_by_the_shared_rule() {
    // With no patience at all, the shared judge calls the first residual
    // above the tolerance stagnant: coated Newton runs under it too.
    let scene = Scene::table1(Face::Sliding, 0.3);
    let mut opts = at(0.125);
    opts.method = Method::Newton;
    opts.params.newton.patience = 0;
    let Err(SolverError::Convergence { attempts, .. }) = solve(&scene, &opts) else {
        panic!("a run without patience converged");
    };
    assert_eq!(attempts.len(), 1);
    assert_eq!(
        (
            attempts[0].method,
            attempts[0].termination,
            attempts[0].iterations
        ),
        (Scheme::Newton, Termination::Stagnated, 0)
    );
    assert_eq!(attempts[0].h, 0.125);
    // the defaults converge
    opts.params = Default::default();
    let sol = solve(&scene, &opts).unwrap();
    assert_eq!(
        sol.attempts.last().unwrap().termination,
        Termination::Converged
    );
}

#[test]
fn preconditioned_active_set_agrees_with_plain_polonsky_keer() {
    // Same bare solution to the stopping residual, in fewer iterations.
    let scene = Scene::table1(Face::Clamped, 0.0);
    let mut opts = at(1.0 / 32.0);
    let pre = solve(&scene, &opts).unwrap();
    opts.params.active_set_precond = false;
    let plain = solve(&scene, &opts).unwrap();
    assert_eq!(pre.attempts.last().unwrap().method, Scheme::ActiveSet);
    let qmax = plain.pressure.iter().cloned().fold(0.0, f64::max);
    for (a, b) in pre.pressure.iter().zip(&plain.pressure) {
        assert!((a - b).abs() <= 1e-8 * qmax, "{a} vs {b}");
    }
    assert!((pre.force / plain.force - 1.0).abs() < 1e-9);
    assert!(
        2 * pre.iterations < plain.iterations,
        "{} vs {}",
        pre.iterations,
        plain.iterations
    );
}
