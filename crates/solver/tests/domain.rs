//! The computational rectangle: a contact is never returned cut off.
//! The scene of Table 1 pressed to delta = 0.2 (clamped face, bare) has a
//! contact of semi-axis about 1.5 along the edge: the paper's S (|y| <= 1)
//! truncates it.

use wedgecontact_solver::{solve, Domain, Face, Load, Rectangle, Scene, SolveOptions, SolverError};

fn deep() -> Scene {
    let mut s = Scene::table1(Face::Clamped, 0.0);
    s.load = Load::Displacement {
        delta: 0.2,
        gamma: 0.0,
    };
    s
}

fn at(h: f64, domain: Domain) -> SolveOptions {
    SolveOptions {
        h: Some(h),
        domain,
        ..Default::default()
    }
}

/// No node on the boundary of the solution's grid carries pressure.
fn strictly_inside(sol: &wedgecontact_solver::Solution) -> bool {
    let (nx, ny) = (sol.x.len(), sol.y.len());
    (0..nx * ny).all(|p| {
        let (i, j) = (p % nx, p / nx);
        let edge = i == 0 || j == 0 || i == nx - 1 || j == ny - 1;
        !edge || sol.pressure[p] == 0.0
    })
}

#[test]
fn fixed_rectangle_refuses_a_truncated_contact() {
    let err = solve(&deep(), &at(1.0 / 16.0, Domain::Fixed)).unwrap_err();
    let SolverError::Domain {
        rectangle,
        side,
        suggested_eps,
        ref detail,
    } = err
    else {
        panic!("expected a domain error, got {err}");
    };
    assert_eq!(rectangle, Rectangle::paper(0.5));
    assert_eq!(side, "y");
    // S0 reaches |y| = 2 and |x| = 0.816: b twice as large, eps = 0.816 / 2
    assert!(
        (suggested_eps - (0.2f64 / 0.3).sqrt() / 2.0).abs() < 1e-12,
        "{suggested_eps}"
    );
    assert!(
        detail.contains("y = +-1") && detail.contains("auto"),
        "{detail}"
    );
}

#[test]
fn auto_rectangle_holds_the_contact_and_agrees_with_a_larger_one() {
    let h = 1.0 / 16.0;
    let sol = solve(&deep(), &at(h, Domain::Auto)).unwrap();
    // S0 = {|x| < 0.816, |y| < 2}, rounded outward to multiples of h
    assert_eq!(
        sol.rectangle,
        Rectangle {
            x_lo: -0.875,
            x_hi: 0.875,
            y_half: 2.0
        }
    );
    assert!(strictly_inside(&sol));
    let size = wedgecontact_solver::units::contact_size(&sol);
    assert!(
        size[1] > 1.3,
        "contact semi-axis along the edge {}",
        size[1]
    );
    let big = Rectangle {
        x_lo: -0.9375,
        x_hi: 1.25,
        y_half: 2.75,
    };
    let wide = solve(&deep(), &at(h, Domain::Given(big))).unwrap();
    assert_eq!(wide.rectangle, big);
    let rel = sol.force / wide.force - 1.0;
    assert!(
        rel.abs() < 2e-3,
        "P {} vs {} on {big}",
        sol.force,
        wide.force
    );
}

#[test]
fn force_control_follows_s0_of_the_solved_indentation() {
    let h = 1.0 / 8.0;
    let disp = solve(&deep(), &at(h, Domain::Auto)).unwrap();
    let mut forced = deep();
    forced.load = Load::Force {
        force: disp.force,
        center: None,
    };
    // starts on the paper's S, which truncates: must grow and re-solve
    let sol = solve(&forced, &at(h, Domain::Auto)).unwrap();
    assert!(strictly_inside(&sol));
    assert!((sol.delta - 0.2).abs() < 1e-6, "delta {}", sol.delta);
    assert!(sol.rectangle.contains(&disp.rectangle), "{}", sol.rectangle);
    let err = solve(&forced, &at(h, Domain::Fixed)).unwrap_err();
    assert!(matches!(err, SolverError::Domain { .. }), "{err}");
}

/// A small force-controlled contact: the coarse grids' `delta` is several
/// times the limit's (the contact is a cell or two wide there), so the
/// finest grid's rectangle must follow the last solve's `S0`, not the union
/// of every grid's. Before, the refinement to `tol = 0.1` ended on a
/// 2519 x 2592 grid (0.077 wide) around a contact 0.0016 wide, and a fixed
/// `h = 1/2048` started on the paper's `S` (2 million nodes, 13 s).
#[test]
fn a_small_forced_contact_gets_a_small_rectangle() {
    let mut s = Scene::table1(Face::Sliding, 0.3);
    s.lam = f64::INFINITY;
    s.load = Load::Force {
        force: 1e-12,
        center: None,
    };
    // The scene the fuzzing found (tests/test_fuzz_solver.py), rounded.
    s.punch = Some(wedgecontact_solver::Profile::Cone {
        slope: 0.1708,
        x0: -0.2873,
        y0: 0.0,
    });
    (s.nu, s.compliance, s.beta) = (-0.999, 0.0794, 0.5005);
    let tol = SolveOptions {
        tol: 0.1,
        domain: Domain::Auto,
        ..Default::default()
    };
    for opts in [tol, at(1.0 / 2048.0, Domain::Auto)] {
        let sol = solve(&s, &opts).unwrap();
        assert!(strictly_inside(&sol));
        let (nx, ny) = (sol.x.len(), sol.y.len());
        let contact = sol.pressure.iter().filter(|&&q| q > 0.0).count();
        // A disc of `contact` cells is sqrt(4 contact / pi) cells across;
        // the rectangle holds S0 with a margin, not many times more.
        let across = (4.0 * contact as f64 / std::f64::consts::PI).sqrt();
        assert!(contact > 4, "{contact}");
        assert!(
            (nx.max(ny) as f64) < 3.0 * across + 8.0,
            "{nx} x {ny} nodes around a contact {across:.1} cells across"
        );
    }
}

#[test]
fn a_contact_reaching_the_edge_is_an_error_naming_it() {
    // the punch centre 0.6 from the edge, pressed deep: S0 reaches x = -1.15
    let mut s = deep();
    s.lam = 0.6;
    s.load = Load::Displacement {
        delta: 0.4,
        gamma: 0.0,
    };
    let err = solve(&s, &at(1.0 / 8.0, Domain::Auto)).unwrap_err();
    let SolverError::Domain {
        side,
        ref detail,
        rectangle,
        ..
    } = err
    else {
        panic!("expected a domain error, got {err}");
    };
    assert_eq!(side, "edge");
    assert!(rectangle.x_lo > -0.6, "{rectangle}");
    assert!(
        detail.contains("edge") && detail.contains("-0.6"),
        "{detail}"
    );
}

#[test]
fn table1_rectangle_is_smaller_than_s_and_gives_the_same_discrete_solution() {
    // Problem A (exact mirror kernel) at h = 1/16: S0 = |x| < 0.41 -> |x| <= 0.4375
    let scene = Scene::table1(Face::Sliding, 0.3);
    let auto = solve(&scene, &at(1.0 / 16.0, Domain::Auto)).unwrap();
    let fixed = solve(&scene, &at(1.0 / 16.0, Domain::Fixed)).unwrap();
    assert_eq!(auto.rectangle.x_hi, 0.4375);
    assert_eq!(fixed.rectangle, Rectangle::paper(0.5));
    assert!(auto.x.len() < fixed.x.len());
    // the nodes |x| = 0.5 carry no pressure, so both solve the same problem
    assert!((auto.force / fixed.force - 1.0).abs() < 1e-9);
    for x in [-0.375, -0.25, 0.0, 0.25, 0.375] {
        let (a, f) = (auto.pressure_at(x, 0.0), fixed.pressure_at(x, 0.0));
        assert!(
            (a - f).abs() <= 1e-9 * f.abs().max(1e-12),
            "x = {x}: {a} vs {f}"
        );
    }
}

#[test]
fn bad_given_rectangles_are_refused() {
    let scene = Scene::table1(Face::Sliding, 0.3);
    for r in [
        Rectangle {
            x_lo: -1.5,
            x_hi: 0.5,
            y_half: 1.0,
        },
        Rectangle {
            x_lo: 0.5,
            x_hi: -0.5,
            y_half: 1.0,
        },
        Rectangle {
            x_lo: -0.5,
            x_hi: 0.5,
            y_half: f64::NAN,
        },
    ] {
        let err = solve(&scene, &at(0.125, Domain::Given(r))).unwrap_err();
        assert!(
            matches!(err, SolverError::InvalidInput { name: "domain", .. }),
            "{err}"
        );
    }
}
