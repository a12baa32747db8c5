//! Punch shapes on the half-space (`lam = inf`, `A = 0`: `Int q / R dS = g`,
//! i.e. `E* = 1/pi`) against closed forms, a height map against the
//! paraboloid it samples, and Problem A at 90 degrees with a flat punch
//! against two flat punches on the half-space (the mirror image).
//! The grids are the coarsest that show each check (the whole file runs in
//! seconds); the errors reached are printed with `--nocapture`.

use std::f64::consts::PI;
use std::time::Instant;
use wedgecontact_solver::{
    solve, Face, ForceValue, Load, Method, Profile, Scene, Solution, SolveOptions,
};

fn half_space(punch: Profile, delta: f64, compliance: f64) -> Scene {
    let mut s = Scene::table1(Face::Sliding, compliance);
    s.lam = f64::INFINITY;
    s.punch = Some(punch);
    s.load = Load::Displacement { delta, gamma: 0.0 };
    s
}

fn at(h: f64) -> SolveOptions {
    SolveOptions {
        h: Some(h),
        ..Default::default()
    }
}

fn timed(scene: &Scene, opts: &SolveOptions) -> (Solution, f64) {
    let t = Instant::now();
    let sol = solve(scene, opts).unwrap();
    (sol, t.elapsed().as_secs_f64())
}

fn nodes(sol: &Solution) -> impl Iterator<Item = (usize, f64, f64)> + '_ {
    let nx = sol.x.len();
    (0..sol.pressure.len()).map(move |p| (p, sol.x[p % nx], sol.y[p / nx]))
}

#[test]
fn flat_circle_is_boussinesq() {
    let a = 0.3;
    let delta = 0.05;
    let exact = 2.0 * a * delta / PI;
    let punch = Profile::FlatCircle {
        radius: a,
        x0: 0.0,
        y0: 0.0,
    };
    for h in [1.0 / 32.0, 1.0 / 64.0] {
        let (sol, secs) = timed(&half_space(punch.clone(), delta, 0.0), &at(h));
        let err = sol.force / exact - 1.0;
        println!(
            "flat circle, h = 1/{}: P error {err:+.2e} (estimate {:.2e}), {secs:.2} s",
            1.0 / h,
            sol.error_estimate
        );
        // rim-corrected: measured -1.30e-2, -5.49e-3 (stair-cased: -7.1e-3, -7.7e-3),
        // i.e. 0.125 h / a and 0.105 h / a: gated at 0.15 h / a
        assert_eq!(sol.force_value, ForceValue::RimCorrected);
        assert!(
            err < 0.0 && err.abs() < 0.15 * h / a,
            "h = {h}: P error {err:e}"
        );
        assert!(sol.error_estimate >= err.abs(), "h = {h}: {sol:?}");
        // the raw Int q dS is the corrected force over sqrt(A / A_h)
        let on_base = nodes(&sol).filter(|&(_, x, y)| x.hypot(y) <= a).count();
        let raw: f64 = sol.pressure.iter().sum::<f64>() * h * h;
        let f = (PI * a * a / (on_base as f64 * h * h)).sqrt();
        assert!((sol.force / (raw * f) - 1.0).abs() < 1e-12);
        // q = P / (2 pi a sqrt(a^2 - rho^2)) away from the rim; nothing off the base
        let mut worst: f64 = 0.0;
        for (p, x, y) in nodes(&sol) {
            let rho = x.hypot(y);
            if rho > a {
                assert_eq!(sol.pressure[p], 0.0, "pressure off the base at ({x}, {y})");
            } else if rho <= 0.6 * a {
                let q = exact / (2.0 * PI * a * (a * a - rho * rho).sqrt());
                worst = worst.max((sol.pressure[p] / q - 1.0).abs());
            }
        }
        println!("  q / q_Boussinesq - 1 up to {worst:.2e} for rho <= 0.6 a");
        assert!(worst < 3e-2, "h = {h}: pressure shape off by {worst:e}");
    }
}

#[test]
fn flat_circle_by_tolerance_is_honest() {
    let (a, delta) = (0.3, 0.05);
    let exact = 2.0 * a * delta / PI;
    let scene = half_space(
        Profile::FlatCircle {
            radius: a,
            x0: 0.0,
            y0: 0.0,
        },
        delta,
        0.0,
    );
    // measured: tol 1e-2 stops at h = 1/64 (actual 5.5e-3, estimate 7.7e-3),
    // 3e-3 at 1/256 (actual 1.5e-3, estimate 2.0e-3)
    for tol in [1e-2, 3e-3] {
        let (sol, secs) = timed(
            &scene,
            &SolveOptions {
                tol,
                ..Default::default()
            },
        );
        let actual = (sol.force / exact - 1.0).abs();
        println!(
            "flat circle, tol {tol:e}: h = 1/{}, actual {actual:.2e}, estimate {:.2e} ({:?}), {secs:.2} s",
            1.0 / sol.h,
            sol.error_estimate,
            sol.estimate_rule
        );
        assert!(actual <= tol, "tol {tol}: actual {actual:e}");
        assert!(sol.error_estimate < tol && sol.error_estimate >= actual / 2.0);
    }
}

#[test]
fn flat_circle_under_force_control_corrects_delta() {
    // P = k delta on every grid: force control at the rim-corrected force of
    // delta = 0.05 returns delta = 0.05 (delta_h / sqrt(A / A_h)), and an estimate
    let scene = half_space(
        Profile::FlatCircle {
            radius: 0.3,
            x0: 0.0,
            y0: 0.0,
        },
        0.05,
        0.0,
    );
    let disp = solve(&scene, &at(1.0 / 32.0)).unwrap();
    let mut forced = scene.clone();
    forced.load = Load::Force {
        force: disp.force,
        center: None,
    };
    let f = solve(&forced, &at(1.0 / 32.0)).unwrap();
    assert_eq!(f.force_value, ForceValue::RimCorrected);
    assert!((f.delta / 0.05 - 1.0).abs() < 1e-8, "{}", f.delta);
    assert!(f.error_estimate.is_finite());
}

#[test]
fn flat_rectangle_converges_at_first_order() {
    // no closed form: self-convergence. Rim-corrected P on h = 1/64, 1/128, 1/256
    // (edges between the nodes) falls like h, so the 1/128 solve's estimate
    // brackets its distance to the order-1 extrapolation of the finer pair.
    let scene = half_space(
        Profile::FlatRectangle {
            half_x: 0.2,
            half_y: 0.3,
            x0: 0.0,
            y0: 0.0,
        },
        0.05,
        0.0,
    );
    let (fine, secs) = timed(&scene, &at(1.0 / 256.0));
    let p: Vec<f64> = fine.levels.iter().map(|l| l.1).collect();
    let (d1, d2) = (p[1] - p[0], p[2] - p[1]);
    println!(
        "flat rectangle: differences {:.2e}, {:.2e} (ratio {:.2}), {secs:.2} s",
        d1 / p[2],
        d2 / p[2],
        d1 / d2
    );
    assert!(d1 > 0.0 && d2 > 0.0 && (1.6..2.4).contains(&(d1 / d2))); // measured 1.93
    let limit = p[2] + d2;
    let (mid, _) = timed(&scene, &at(1.0 / 128.0));
    assert!((mid.force / p[1] - 1.0).abs() < 1e-10); // the same grid, warm-started alike
    let actual = (mid.force / limit - 1.0).abs();
    println!(
        "  h = 1/128: actual {actual:.2e}, estimate {:.2e}",
        mid.error_estimate
    );
    assert!(mid.error_estimate >= actual / 2.0);
    // by tolerance
    let sol = solve(
        &scene,
        &SolveOptions {
            tol: 1e-2,
            ..Default::default()
        },
    )
    .unwrap();
    let actual = (sol.force / limit - 1.0).abs();
    assert!(
        actual <= 1e-2 && sol.error_estimate >= actual / 2.0,
        "{sol:?}"
    );
}

#[test]
fn flat_punches_refuse_a_tolerance_where_the_rim_correction_fails() {
    let circle = Profile::FlatCircle {
        radius: 0.2,
        x0: 0.0,
        y0: 0.0,
    };
    let by_tol = SolveOptions {
        tol: 1e-2,
        ..Default::default()
    };
    // Refused as unsupported, naming why, with what to pass instead.
    let refused = |s: &Scene| match solve(s, &by_tol) {
        Err(wedgecontact_solver::SolverError::Unsupported { why, instead, .. }) => {
            assert!(instead.contains("fixed node spacing h"), "{instead}");
            why
        }
        other => panic!("{other:?}"),
    };
    // coated: P is not proportional to the base's size
    let coated = half_space(circle.clone(), 0.05, 0.3);
    assert!(refused(&coated).contains("coated"));
    let fixed = solve(&coated, &at(1.0 / 16.0)).unwrap();
    assert!(fixed.error_estimate.is_nan());
    assert_eq!(fixed.force_value, ForceValue::FinestGrid);
    // rotated: it may lift off
    let mut tilted = half_space(circle, 0.05, 0.0);
    tilted.load = Load::Displacement {
        delta: 0.01,
        gamma: 0.1,
    };
    assert!(refused(&tilted).contains("gamma"));
    let lifted = solve(&tilted, &at(1.0 / 16.0)).unwrap();
    let lifted_off = nodes(&lifted)
        .filter(|&(p, x, y)| x.hypot(y) <= 0.2 && lifted.pressure[p] == 0.0)
        .count();
    assert!(lifted_off > 0 && lifted.error_estimate.is_nan());
    assert_eq!(lifted.force_value, ForceValue::FinestGrid);
}

#[test]
fn cone_is_love_sneddon() {
    let (k, delta) = (0.2, 0.1);
    let exact = 2.0 * delta * delta / (PI * PI * k);
    let radius = 2.0 * delta / (PI * k);
    let h = 1.0 / 32.0;
    let punch = Profile::Cone {
        slope: k,
        x0: 0.0,
        y0: 0.0,
    };
    let (sol, secs) = timed(&half_space(punch, delta, 0.0), &at(h));
    let err = sol.force / exact - 1.0;
    println!("cone, h = 1/32: P error {err:+.2e}, {secs:.2} s");
    assert!(err.abs() < 1e-3, "P error {err:e}"); // measured 4.5e-4
    let reach = nodes(&sol)
        .filter(|&(p, _, _)| sol.contact[p])
        .map(|(_, x, y)| x.hypot(y))
        .fold(0.0, f64::max);
    assert!(
        (reach - radius).abs() <= h,
        "contact radius {reach} vs {radius}"
    );
}

/// Exact sphere on the half-space (Segedin): for contact radius `a`,
/// `delta = (a/2) ln((R+a)/(R-a))`, `P = (E*/2) ((a^2+R^2) ln((R+a)/(R-a)) - 2 a R)`.
fn segedin(r: f64, a: f64) -> (f64, f64) {
    let l = ((r + a) / (r - a)).ln();
    (
        0.5 * a * l,
        ((a * a + r * r) * l - 2.0 * a * r) / (2.0 * PI),
    )
}

#[test]
fn sphere_is_hertz_when_shallow_and_exact_when_deep() {
    let h = 1.0 / 32.0;
    // shallow (a = 0.2 R): Hertz and the exact sphere agree to 0.41 %
    let r = 1.0;
    let (delta, exact) = segedin(r, 0.2);
    let hertz = 4.0 / (3.0 * PI) * r.sqrt() * delta.powf(1.5);
    assert!((hertz / exact - 1.0).abs() < 4.1e-3);
    let punch = |radius| Profile::Sphere {
        radius,
        x0: 0.0,
        y0: 0.0,
    };
    let (sol, secs) = timed(&half_space(punch(r), delta, 0.0), &at(h));
    let err = sol.force / exact - 1.0;
    println!("sphere R = 1, a = 0.2, h = 1/32: P error {err:+.2e} (Hertz differs by {:+.2e}), {secs:.2} s",
        hertz / exact - 1.0);
    assert!(err.abs() < 4e-3, "shallow sphere: P error {err:e}");
    // deep: a = 0.7 R, the exact sphere is 6 % below Hertz and we follow it
    let r = 0.5;
    let (delta, exact) = segedin(r, 0.35);
    let hertz = 4.0 / (3.0 * PI) * r.sqrt() * delta.powf(1.5);
    let (sol, secs) = timed(&half_space(punch(r), delta, 0.0), &at(h));
    let err = sol.force / exact - 1.0;
    println!("sphere R = 0.5, a = 0.35, h = 1/32: P error {err:+.2e} (Hertz differs by {:+.2e}), {secs:.2} s",
        hertz / exact - 1.0);
    assert!(hertz / exact - 1.0 > 0.05);
    assert!(err.abs() < 5e-3, "deep sphere: P error {err:e}");
}

#[test]
fn height_map_reproduces_the_paraboloid() {
    let h = 1.0 / 16.0;
    let mut plain = Scene::table1(Face::Sliding, 0.0);
    plain.lam = f64::INFINITY;
    // samples every 1/100, not on the solver's nodes: bilinear overestimates
    // the convex f by up to (A0 + B0) / 4e4 = 1e-5 (2e-4 of delta)
    let (nx, ny) = (101, 201);
    let x: Vec<f64> = (0..nx).map(|i| -0.5 + i as f64 / 100.0).collect();
    let y: Vec<f64> = (0..ny).map(|j| -1.0 + j as f64 / 100.0).collect();
    let f: Vec<Vec<f64>> = y
        .iter()
        .map(|&yj| {
            x.iter()
                .map(|&xi| plain.a0 * xi * xi + plain.b0 * yj * yj)
                .collect()
        })
        .collect();
    let mut mapped = plain.clone();
    mapped.punch = Some(Profile::HeightMap {
        x,
        y,
        f,
        x0: 0.0,
        y0: 0.0,
    });
    for scene in [plain.clone(), {
        let mut s = plain.clone();
        s.compliance = 0.3;
        s
    }] {
        let mut m = mapped.clone();
        m.compliance = scene.compliance;
        let p = solve(&scene, &at(h)).unwrap().force;
        let q = solve(&m, &at(h)).unwrap().force;
        println!(
            "height map vs paraboloid, A = {}: {:+.2e}",
            scene.compliance,
            q / p - 1.0
        );
        assert!(
            (q / p - 1.0).abs() < 1e-3,
            "A = {}: {p} vs {q}",
            scene.compliance
        );
    }
    // the paraboloid given as a punch is the default scene (up to rounding in g)
    let mut explicit = plain.clone();
    explicit.punch = Some(Profile::paraboloid(plain.a0, plain.b0));
    let a = solve(&plain, &at(h)).unwrap();
    let b = solve(&explicit, &at(h)).unwrap();
    assert!((a.force / b.force - 1.0).abs() < 1e-12);
}

#[test]
fn masked_nodes_stay_empty_for_every_method() {
    let punch = Profile::FlatRectangle {
        half_x: 0.2,
        half_y: 0.4,
        x0: 0.1,
        y0: 0.0,
    };
    let scene = half_space(punch.clone(), 0.02, 0.3);
    let sols: Vec<Solution> = [Method::Picard, Method::Newton, Method::Auto]
        .iter()
        .map(|&method| {
            solve(
                &scene,
                &SolveOptions {
                    h: Some(0.0625),
                    method,
                    ..Default::default()
                },
            )
            .unwrap()
        })
        .collect();
    for sol in &sols {
        for (p, x, y) in nodes(sol) {
            if punch.height(x, y).is_infinite() {
                assert_eq!(sol.pressure[p], 0.0);
            }
        }
        assert!((sol.force / sols[0].force - 1.0).abs() < 1e-8);
    }
    // force control finds the same delta
    let mut forced = scene.clone();
    forced.load = Load::Force {
        force: sols[0].force,
        center: None,
    };
    let f = solve(&forced, &at(0.0625)).unwrap();
    assert!((f.delta / 0.02 - 1.0).abs() < 1e-6, "{}", f.delta);
}

/// `Int_{[x1,x2] x [y1,y2]} dx dy / sqrt(x^2 + y^2)`, an implementation of its own.
fn cell(x1: f64, x2: f64, y1: f64, y2: f64) -> f64 {
    let prim = |x: f64, y: f64| {
        let r = x.hypot(y);
        let a = if x == 0.0 {
            0.0
        } else {
            x * (y + r).abs().max(1e-300).ln()
        };
        let b = if y == 0.0 {
            0.0
        } else {
            y * (x + r).abs().max(1e-300).ln()
        };
        a + b
    };
    prim(x2, y2) - prim(x1, y2) - prim(x2, y1) + prim(x1, y1)
}

#[test]
fn problem_a_at_90_degrees_is_two_flat_punches_on_the_half_space() {
    let h = 1.0 / 16.0;
    let (radius, x0, delta) = (0.2, -0.2, 0.05);
    let mut scene = Scene::table1(Face::Sliding, 0.0);
    scene.punch = Some(Profile::FlatCircle {
        radius,
        x0,
        y0: 0.0,
    });
    scene.load = Load::Displacement { delta, gamma: 0.0 };
    let (sol, secs) = timed(&scene, &at(h));
    // the same nodes on the half-space, and their mirror images x -> -2 lam - x
    let base: Vec<(usize, f64, f64)> = nodes(&sol)
        .filter(|&(_, x, y)| (x - x0).hypot(y) <= radius)
        .collect();
    let n = base.len();
    let mut c = vec![vec![0.0; n + 1]; n];
    for (i, &(_, x, y)) in base.iter().enumerate() {
        for (k, &(_, xk, yk)) in base.iter().enumerate() {
            let (dy1, dy2) = (yk - h / 2.0 - y, yk + h / 2.0 - y);
            let direct = cell(xk - h / 2.0 - x, xk + h / 2.0 - x, dy1, dy2);
            let xm = -2.0 * scene.lam - xk;
            let mirror = cell(xm - h / 2.0 - x, xm + h / 2.0 - x, dy1, dy2);
            c[i][k] = direct + mirror;
        }
        c[i][n] = delta;
    }
    // Gaussian elimination (the matrix is SPD: no pivoting needed)
    for col in 0..n {
        let pivot = c[col].clone();
        for row in c.iter_mut().skip(col + 1) {
            let m = row[col] / pivot[col];
            for (v, p) in row.iter_mut().zip(&pivot).skip(col) {
                *v -= m * p;
            }
        }
    }
    let mut q = vec![0.0; n];
    for row in (0..n).rev() {
        let s: f64 = (row + 1..n).map(|k| c[row][k] * q[k]).sum();
        q[row] = (c[row][n] - s) / c[row][row];
    }
    assert!(q.iter().all(|&v| v > 0.0), "the whole base is in contact");
    let force: f64 = q.iter().sum::<f64>() * h * h;
    let qmax = q.iter().cloned().fold(0.0, f64::max);
    let worst = base
        .iter()
        .zip(&q)
        .map(|(&(p, _, _), &v)| (sol.pressure[p] - v).abs())
        .fold(0.0, f64::max);
    // K_* is the midpoint rule of the image cell, the reference its exact
    // integral; both rim-corrected by sqrt(A / A_h)
    let force = force * (PI * radius * radius / (n as f64 * h * h)).sqrt();
    assert_eq!(sol.force_value, ForceValue::RimCorrected);
    println!(
        "mirror, h = 1/16: P {:+.2e}, max |dq| / max q {:.2e}, {secs:.2} s",
        sol.force / force - 1.0,
        worst / qmax
    );
    assert!((sol.force / force - 1.0).abs() < 1e-4);
    assert!(worst < 1e-3 * qmax);
}

#[test]
fn bad_punches_name_their_field() {
    let name = |s: &Scene| match s.validate() {
        Err(wedgecontact_solver::SolverError::InvalidInput { name, .. }) => name,
        other => panic!("expected InvalidInput, got {other:?}"),
    };
    let with = |punch: Profile| {
        let mut s = Scene::table1(Face::Clamped, 0.3);
        s.punch = Some(punch);
        s
    };
    let circle = |radius, x0| Profile::FlatCircle {
        radius,
        x0,
        y0: 0.0,
    };
    assert!(with(circle(0.2, -0.2)).validate().is_ok());
    assert_eq!(name(&with(circle(-0.2, 0.0))), "punch.radius");
    assert_eq!(name(&with(circle(f64::INFINITY, 0.0))), "punch.radius");
    // a flat base must lie inside S (|x| < eps = 0.5) and never reach the edge (x = -lam)
    assert_eq!(name(&with(circle(0.3, -0.25))), "punch");
    let mut wide = with(Profile::HeightMap {
        x: vec![-1.2, 0.0, 0.4],
        y: vec![-1.0, 1.0],
        f: vec![vec![0.0; 3]; 2],
        x0: 0.0,
        y0: 0.0,
    });
    assert_eq!(name(&wide), "punch");
    wide.lam = f64::INFINITY; // no edge on the half-space
    assert!(wide.validate().is_ok());
    assert_eq!(
        name(&with(Profile::Cone {
            slope: 0.0,
            x0: 0.0,
            y0: 0.0
        })),
        "punch.slope"
    );
    // a base holding no node of the grid is refused, naming h
    let tiny = with(circle(0.01, 0.03));
    match solve(&tiny, &at(0.125)) {
        Err(wedgecontact_solver::SolverError::InvalidInput { name, .. }) => assert_eq!(name, "h"),
        other => panic!("{other:?}"),
    }
    // serde: absent punch is left out of the JSON; a punch round-trips
    let plain = Scene::table1(Face::Sliding, 0.3);
    assert!(!serde_json::to_string(&plain).unwrap().contains("punch"));
    let s = with(circle(0.2, -0.1));
    let back: Scene = serde_json::from_str(&serde_json::to_string(&s).unwrap()).unwrap();
    assert_eq!(back, s);
}
