//! Issue 23: sliding friction perpendicular to the edge, through the solver.

use std::f64::consts::FRAC_PI_2;
use wedgecontact_kernel::wedge::{kappa1, Tangential};
use wedgecontact_solver::operator::rect_integral;
use wedgecontact_solver::{solve, Face, Load, Motion, Scene, Solution, SolveOptions, SolverError};

fn at(h: f64) -> SolveOptions {
    SolveOptions {
        h: Some(h),
        ..Default::default()
    }
}

fn half_space(compliance: f64, mu: f64, motion: Motion) -> Scene {
    Scene {
        lam: f64::INFINITY,
        friction: mu,
        motion,
        ..Scene::table1(Face::Sliding, compliance)
    }
}

/// The complementarity residual of a solution against the dense matrix
/// `C + s mu F` built here from the definitions: `1/R` exactly per cell, the
/// half-space part of `L` by a 16 x 16 midpoint rule on each cell (0 on its
/// own), `h^2 (K_* + s mu L_*)` at the nodes (Problem A at 90 degrees: the
/// mirror images, independent of the kernel crate's code).
fn dense_residual(scene: &Scene, sol: &Solution, delta: f64) -> f64 {
    let (nx, ny, h) = (sol.x.len(), sol.y.len(), sol.h);
    let n = nx * ny;
    let coef = scene.motion.sign() * scene.friction;
    let k1 = kappa1(scene.nu);
    let sub = 16;
    let cell_l = |a: i64, b: i64| -> f64 {
        if a == 0 {
            return 0.0;
        }
        let mut s = 0.0;
        for u in 0..sub {
            for v in 0..sub {
                let x = a as f64 - 0.5 + (u as f64 + 0.5) / sub as f64;
                let y = b as f64 - 0.5 + (v as f64 + 0.5) / sub as f64;
                s += x / (x * x + y * y);
            }
        }
        h * k1 * s / (sub * sub) as f64
    };
    let mut worst: f64 = 0.0;
    let gmax = (0..n)
        .map(|p| {
            scene
                .gap(delta, sol.gamma, sol.x[p % nx], sol.y[p / nx])
                .abs()
        })
        .fold(0.0, f64::max);
    for p in 0..n {
        let (i, j) = (p % nx, p / nx);
        let mut cq = 0.0;
        for s in 0..n {
            let (k, l) = (s % nx, s / nx);
            if sol.pressure[s] == 0.0 {
                continue;
            }
            let (a, b) = (i as i64 - k as i64, j as i64 - l as i64);
            let (af, bf) = (a as f64, b as f64);
            let mut c =
                h * rect_integral(af - 0.5, af + 0.5, bf - 0.5, bf + 0.5) + coef * cell_l(a, b);
            if scene.lam.is_finite() {
                let (r, x, dz) = (scene.lam + sol.x[i], scene.lam + sol.x[k], bf * h);
                let rho2 = (r + x).powi(2) + dz * dz;
                c += h * h * (1.0 / rho2.sqrt() - coef * k1 * (r + x) / rho2);
            }
            cq += c * sol.pressure[s];
        }
        let q = sol.pressure[p];
        let g = scene.gap(delta, sol.gamma, sol.x[i], sol.y[j]);
        let coat = if q > 0.0 {
            scene.compliance * q.powf(scene.beta)
        } else {
            0.0
        };
        let w = coat + cq - g;
        worst = worst.max(if q > 0.0 { w.abs() } else { (-w).max(0.0) });
    }
    worst / gmax
}

#[test]
fn zero_friction_is_bit_identical_to_no_friction() {
    for scene in [
        Scene::table1(Face::Sliding, 0.3),
        Scene::table1(Face::Clamped, 0.0),
        half_space(0.0, 0.0, Motion::Away),
    ] {
        let plain = solve(&scene, &at(0.125)).unwrap();
        let zero = Scene {
            friction: 0.0,
            motion: Motion::Toward,
            ..scene.clone()
        };
        let z = solve(&zero, &at(0.125)).unwrap();
        let bits = |s: &Solution| s.pressure.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&plain), bits(&z));
        assert_eq!(plain.force.to_bits(), z.force.to_bits());
        assert_eq!(z.tangential_force, 0.0);
    }
    // a scene file without the new keys reads as friction 0, away
    let s: Scene = serde_json::from_str(r#"{"face": "clamped"}"#).unwrap();
    assert_eq!((s.friction, s.motion), (0.0, Motion::Away));
    let t: Scene = serde_json::from_str(r#"{"friction": 0.3, "motion": "toward"}"#).unwrap();
    assert_eq!((t.friction, t.motion), (0.3, Motion::Toward));
    assert!(serde_json::from_str::<Scene>(r#"{"motion": "sideways"}"#).is_err());
}

#[test]
fn wedges_without_a_verified_l_star_refuse_friction() {
    for (face, alpha) in [
        (Face::Clamped, FRAC_PI_2),
        (Face::Free, FRAC_PI_2),
        (Face::Sliding, 1.2),
    ] {
        let scene = Scene {
            face,
            alpha,
            friction: 0.2,
            ..Scene::table1(Face::Sliding, 0.3)
        };
        match solve(&scene, &at(0.125)) {
            Err(SolverError::Unsupported { why, .. }) => assert!(why.contains("L_*"), "{why}"),
            other => panic!("{face:?} {alpha}: {other:?}"),
        }
        assert!(Tangential::new(alpha, 0.3, face).unwrap().is_none());
    }
    let bad = Scene {
        friction: -0.1,
        ..Scene::table1(Face::Sliding, 0.3)
    };
    assert!(matches!(
        bad.validate(),
        Err(SolverError::InvalidInput {
            name: "friction",
            ..
        })
    ));
}

#[test]
fn friction_solutions_satisfy_the_dense_problem_built_from_the_definitions() {
    for (scene, tol) in [
        (half_space(0.0, 0.5, Motion::Away), 2e-4),
        (half_space(0.3, 0.6, Motion::Toward), 2e-4),
        (
            Scene {
                friction: 0.5,
                ..Scene::table1(Face::Sliding, 0.0)
            },
            2e-4,
        ),
        (
            Scene {
                friction: 0.4,
                motion: Motion::Toward,
                ..Scene::table1(Face::Sliding, 0.3)
            },
            2e-4,
        ),
    ] {
        let sol = solve(&scene, &at(0.125)).unwrap();
        let r = dense_residual(&scene, &sol, sol.delta);
        // the sub-cell rule's error (1e-5 of the gap) and nothing else
        assert!(r < tol, "{:?} mu {}: {r:e}", scene.face, scene.friction);
        assert_eq!(sol.tangential_force, scene.friction * sol.force);
        // friction matters at this size: the same scene without it misses
        let plain = Scene {
            friction: 0.0,
            ..scene.clone()
        };
        let p = solve(&plain, &at(0.125)).unwrap();
        assert!(dense_residual(&scene, &p, p.delta) > 10.0 * tol);
    }
}

#[test]
fn toward_is_the_mirror_image_of_away_on_the_half_space() {
    let away = solve(&half_space(0.3, 0.5, Motion::Away), &at(0.125)).unwrap();
    let toward = solve(&half_space(0.3, 0.5, Motion::Toward), &at(0.125)).unwrap();
    let (nx, ny) = (away.x.len(), away.y.len());
    assert_eq!(toward.x.len(), nx);
    let scale = away.pressure.iter().fold(0.0f64, |m, v| m.max(*v));
    for j in 0..ny {
        for i in 0..nx {
            let (a, t) = (
                away.pressure[j * nx + i],
                toward.pressure[j * nx + nx - 1 - i],
            );
            assert!((a - t).abs() < 1e-8 * scale, "{i} {j}: {a} {t}");
        }
    }
    assert!((away.force - toward.force).abs() < 1e-9 * away.force);
    assert!((away.center + toward.center).abs() < 1e-9);
    // Sliding away from the edge, the surface ahead sinks (L > 0 there): the
    // pressure's centre moves back, toward the edge.
    assert!(away.center < -1e-4, "{}", away.center);
}

#[test]
fn force_control_with_friction_keeps_the_force_and_the_centre() {
    for compliance in [0.0, 0.3] {
        let scene = Scene {
            friction: 0.5,
            load: Load::Force {
                force: 2e-3,
                center: Some(1.02),
            },
            ..Scene::table1(Face::Sliding, compliance)
        };
        let sol = solve(&scene, &at(0.125)).unwrap();
        assert!((sol.force - 2e-3).abs() < 1e-9, "{}", sol.force);
        assert!((sol.center - 1.02).abs() < 1e-6, "{}", sol.center);
        let r = dense_residual(&scene, &sol, sol.delta);
        assert!(r < 2e-4, "A = {compliance}: {r:e}");
    }
}

#[test]
fn the_error_estimate_stays_honest_with_friction() {
    // tol 1e-2 against a grid four times finer of the same scene.
    let scene = Scene {
        friction: 0.6,
        ..Scene::table1(Face::Sliding, 0.3)
    };
    let sol = solve(
        &scene,
        &SolveOptions {
            tol: 1e-2,
            ..Default::default()
        },
    )
    .unwrap();
    // the fine grid's own error is a quarter of the returned grid's or less
    let fine = solve(&scene, &at(sol.h / 4.0)).unwrap();
    let err = (sol.force / fine.force - 1.0).abs();
    assert!(sol.error_estimate <= 1e-2, "{}", sol.error_estimate);
    assert!(err <= 1e-2, "true error {err:e} above tol (h = {})", sol.h);
    // and the estimate is not a wild over-estimate either
    assert!(
        sol.error_estimate < 30.0 * err.max(1e-5),
        "{} vs {err:e}",
        sol.error_estimate
    );
}

#[test]
fn mixing_reaches_where_the_plain_splitting_stalled() {
    // nu = 0 (kappa1 = 1/2) and mu = 2: the plain map q <- S(g - s mu F q)
    // contracts by mu kappa1 = 1 at best and stalled above tol (residual
    // 1.6e-8 on the half-space, 4e-9 on Problem A); Anderson mixing converges,
    // and the solution satisfies the dense problem built from the definitions.
    for scene in [
        Scene {
            nu: 0.0,
            ..half_space(0.0, 2.0, Motion::Away)
        },
        Scene {
            nu: 0.0,
            friction: 2.0,
            motion: Motion::Toward,
            ..Scene::table1(Face::Sliding, 0.0)
        },
    ] {
        let sol = solve(&scene, &at(0.125)).unwrap();
        let r = dense_residual(&scene, &sol, sol.delta);
        assert!(r < 2e-4, "lam {}: {r:e}", scene.lam);
        let plain = Scene {
            friction: 0.0,
            ..scene.clone()
        };
        let p = solve(&plain, &at(0.125)).unwrap();
        assert!(dense_residual(&scene, &p, p.delta) > 10.0 * 2e-4);
    }
}

#[test]
fn past_the_mixings_reach_the_solve_fails_with_a_convergence_error() {
    // mu kappa1 = 2.5: neither the plain nor the mixed splitting settles; the
    // call fails with the typed error (ConvergenceError in Python), no number.
    let scene = Scene {
        nu: 0.0,
        ..half_space(0.0, 5.0, Motion::Away)
    };
    match solve(&scene, &at(0.125)) {
        Err(SolverError::Convergence { method, hint, .. }) => {
            assert!(method.contains("friction splitting"), "{method}");
            assert!(hint.contains("friction coefficient"), "{hint}");
        }
        other => panic!("{other:?}"),
    }
}
