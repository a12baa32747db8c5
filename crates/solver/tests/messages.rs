//! Issue 19, item 6: every error names its cause - the parameter that is
//! wrong, not the one the failure was noticed in - and reads as a sentence.

use wedgecontact_solver::{
    solve, Domain, Face, Load, Method, Profile, Scene, SolveOptions, SolverError,
};

fn at(h: f64) -> SolveOptions {
    SolveOptions {
        h: Some(h),
        ..Default::default()
    }
}

fn force(f: f64) -> Scene {
    Scene {
        load: Load::Force {
            force: f,
            center: None,
        },
        ..Scene::table1(Face::Sliding, 0.3)
    }
}

/// The name and message of an `InvalidInput`, or a panic naming what came instead.
fn invalid(
    r: wedgecontact_solver::Result<wedgecontact_solver::Solution>,
) -> (&'static str, String) {
    match r {
        Err(e @ SolverError::InvalidInput { name, .. }) => (name, e.to_string()),
        other => panic!("expected InvalidInput, got {other:?}"),
    }
}

#[test]
fn a_load_too_large_for_the_budget_names_the_load() {
    // Was "grid of 2562661786 nodes needs 443423.2 GiB" under the name h/tol.
    // The budget counts the operator's real form (a factored K_*, 16 doubles
    // a node), so the load must make S0 far larger than the paper's for the
    // grid to overflow it.
    for (scene, opts) in [
        (force(1e12), SolveOptions::default()),
        (force(1e12), at(0.125)),
        (
            Scene {
                lam: f64::INFINITY,
                ..force(1e12)
            },
            SolveOptions::default(),
        ),
    ] {
        let (name, m) = invalid(solve(&scene, &opts));
        assert_eq!(name, "force", "{m}");
        assert!(
            m.contains("invalid force = 1000000000000") && m.contains("memory budget"),
            "{m}"
        );
        assert!(!m.contains("h/tol"), "{m}");
    }
    let mut s = Scene::table1(Face::Sliding, 0.3);
    (s.lam, s.load) = (
        f64::INFINITY,
        Load::Displacement {
            delta: 1e8,
            gamma: 0.0,
        },
    );
    let (name, m) = invalid(solve(&s, &SolveOptions::default()));
    assert_eq!(name, "delta", "{m}");
    // A flat curvature is what makes S0 long: the message shows it.
    let mut s = Scene::table1(Face::Sliding, 0.3);
    (s.lam, s.b0) = (f64::INFINITY, 1e-12);
    let (_, m) = invalid(solve(&s, &SolveOptions::default()));
    assert!(m.contains("b0 = 0.000000000001"), "{m}");
}

#[test]
fn too_large_a_grid_names_h_or_eps() {
    let s = Scene::table1(Face::Sliding, 0.3);
    // h's fault: the paper's S on a coarser grid fits.
    assert!(matches!(
        solve(&s, &at(1.0 / 4096.0)),
        Err(SolverError::TooLarge { .. })
    ));
    // eps's fault: not even the coarsest grid fits.
    let mut wide = s.clone();
    (wide.eps, wide.lam) = (1e6, f64::INFINITY);
    for opts in [SolveOptions::default(), at(0.125)] {
        let (name, m) = invalid(solve(&wide, &opts));
        assert_eq!(name, "eps", "{m}");
        assert!(m.contains("memory budget"), "{m}");
    }
}

#[test]
fn a_coated_flat_punch_with_tol_says_why_and_what_to_pass() {
    let mut s = Scene::table1(Face::Sliding, 0.3);
    s.punch = Some(Profile::FlatCircle {
        radius: 0.2,
        x0: 0.0,
        y0: 0.0,
    });
    let e = solve(&s, &SolveOptions::default()).unwrap_err();
    let m = e.to_string();
    assert!(matches!(e, SolverError::Unsupported { .. }), "{e:?}");
    // Was "invalid tol = 0.0001: must be not available for this flat punch".
    assert!(!m.contains("must be not"), "{m}");
    assert!(
        m.contains("coated") && m.contains("pass a fixed node spacing h"),
        "{m}"
    );
    // With h it solves.
    assert!(solve(&s, &at(0.125)).is_ok());
}

#[test]
fn unknown_words_are_quoted_not_nan() {
    let e = "gauss".parse::<Method>().unwrap_err();
    assert!(matches!(e, SolverError::InvalidName { name: "method", .. }));
    let m = e.to_string();
    assert!(m.contains("\"gauss\"") && !m.contains("NaN"), "{m}");
    let m = "Fixed".parse::<Domain>().unwrap_err().to_string();
    assert!(
        m.contains("domain = \"Fixed\"") && !m.contains("NaN"),
        "{m}"
    );
    let m = "glued".parse::<Face>().unwrap_err().to_string();
    assert!(m.contains("face = \"glued\"") && !m.contains("NaN"), "{m}");
}

/// No message of an `InvalidInput` reads "must be not" or shows a NaN for a word.
#[test]
fn invalid_input_messages_read_as_sentences() {
    let mut cases: Vec<SolverError> = Vec::new();
    let base = Scene::table1(Face::Sliding, 0.3);
    let mut push = |s: Scene, o: SolveOptions| {
        if let Err(e) = solve(&s, &o) {
            cases.push(e);
        }
    };
    push(
        Scene {
            beta: 1.0,
            ..base.clone()
        },
        at(0.125),
    );
    push(
        Scene {
            lam: 0.4,
            ..base.clone()
        },
        at(0.125),
    );
    push(
        Scene {
            compliance: -1.0,
            ..base.clone()
        },
        at(0.125),
    );
    push(base.clone(), at(0.3));
    push(
        base.clone(),
        SolveOptions {
            tol: 0.0,
            ..Default::default()
        },
    );
    push(
        base.clone(),
        SolveOptions {
            max_iter: 0,
            h: Some(0.125),
            ..Default::default()
        },
    );
    push(force(0.0), at(0.125));
    assert_eq!(cases.len(), 7);
    for e in cases {
        let m = e.to_string();
        assert!(m.starts_with("invalid "), "{m}");
        assert!(!m.contains("must be not") && !m.contains("= NaN"), "{m}");
    }
}
