//! The solver on thin wedges: force control meets its force at the free-face
//! limit region, and just below each face's limit `solve` refuses with
//! `InvalidInput` naming `alpha` and its range (the kernel's constants).

use wedgecontact_kernel::wedge::{ALPHA_MIN, FREE_ALPHA_MIN};
use wedgecontact_solver::{solve, Face, Load, Scene, SolveOptions, SolverError};

fn at(h: f64) -> SolveOptions {
    SolveOptions {
        h: Some(h),
        ..Default::default()
    }
}

fn thin(face: Face, alpha: f64, compliance: f64) -> Scene {
    let mut s = Scene::table1(face, compliance);
    s.alpha = alpha;
    s.load = Load::Displacement {
        delta: 0.02,
        gamma: 0.0,
    };
    s
}

#[test]
fn below_each_limit_solve_names_alpha_and_its_range() {
    for (face, lo, hi) in [
        (Face::Sliding, ALPHA_MIN, "pi]"),
        (Face::Clamped, ALPHA_MIN, "pi]"),
        (Face::Free, FREE_ALPHA_MIN, "2 pi)"),
    ] {
        let scene = thin(face, 0.99 * lo, 0.3);
        let e = scene.validate().unwrap_err();
        let msg = e.to_string();
        assert!(msg.contains(&format!("[{lo}, {hi}")), "{face:?}: {msg}");
        match solve(&scene, &at(0.125)) {
            Err(SolverError::InvalidInput { name, range, .. }) => {
                assert_eq!(name, "alpha", "{face:?}");
                assert!(range.contains(&lo.to_string()), "{face:?}: {range}");
            }
            other => panic!("{face:?}: expected InvalidInput, got {other:?}"),
        }
        // The limit itself is accepted.
        thin(face, lo, 0.3).validate().unwrap();
    }
}

#[test]
fn force_control_on_a_thin_free_wedge_meets_force_and_centre() {
    let scene = thin(Face::Free, 0.2, 0.3);
    let reference = solve(&scene, &at(0.125)).unwrap();
    assert!(reference.force > 0.0);
    let center = reference.center + 0.05 * scene.eps;
    let mut fc = scene.clone();
    fc.load = Load::Force {
        force: reference.force,
        center: Some(center),
    };
    let sol = solve(&fc, &at(0.125)).unwrap();
    // FORCE_TOL of equilibrium.rs: 1e-9 relative in P, 1e-9 eps in the centre.
    assert!((sol.force / reference.force - 1.0).abs() <= 1e-9);
    assert!((sol.center - center).abs() <= 1e-9 * scene.eps);
    // Recomputed from the pressure: P = sum q h^2 and the centre of pressure.
    let nx = sol.x.len();
    let (mut p, mut m) = (0.0, 0.0);
    for (k, q) in sol.pressure.iter().enumerate() {
        p += q * sol.h * sol.h;
        m += q * sol.h * sol.h * (scene.lam + sol.x[k % nx]);
    }
    assert!((p / reference.force - 1.0).abs() <= 1e-9, "{p}");
    assert!((m / p - center).abs() <= 1e-9, "{}", m / p);
    assert!(sol.gamma != 0.0);
}
