//! Issue 19, item 8: `solve` fuzzed over the accepted scene space (every face
//! and aperture down to its limit, `lam - eps` down to [`LAM_GAP_MIN`],
//! coatings `A` from 0 to 1e300 and any `beta`, both load modes, punches with
//! offsets, `tol` and `h`). Each case returns a solution that is re-checked
//! here, independently of the solver's operator (a dense matrix of exact
//! cell integrals of `1/R` plus `h^2 K_*`, and the gap from the scene's
//! parameters, not from `Scene::gap`) - `q >= 0`, `w >= 0` where `q = 0`,
//! `w = 0` where `q > 0`, `P = sum q h^2`, the prescribed force and centre -
//! or a typed error, within a deadline.
//!
//! Default: 24 cases at `h >= 1/8`, `tol >= 0.05`, and contacts of moderate
//! size (curvatures `>= 0.05`, `delta <= 0.5`, `force <= 0.1`: a large
//! contact on a sharp wedge costs tens of seconds). Set
//! `WEDGECONTACT_FUZZ=deep` for 400 cases over the whole range (curvatures 0
//! and negative, `delta` to 50, `force` to 1e6, `h = 1/16`, `tol` to 1e-4),
//! or `PROPTEST_CASES=N` for N cases.

// Index loops mirror the formulas (nodes p, t of the dense operator).
#![allow(clippy::needless_range_loop)]

use proptest::prelude::*;
use proptest::test_runner::RngSeed;
use std::f64::consts::{FRAC_PI_2, PI};
use std::time::{Duration, Instant};
use wedgecontact_kernel::wedge::{Wedge, ALPHA_MIN, FREE_ALPHA_MIN};
use wedgecontact_solver::{
    solve, Face, ForceValue, Load, Profile, Scene, Solution, SolveOptions, SolverError,
};

/// The smallest gap `lam - eps` drawn: the bottom of the accepted range.
/// Scenes whose Psi line would not fit the memory budget fail with
/// `SolverError::NearEdge` before anything is allocated (issue 19 item 1).
const LAM_GAP_MIN: f64 = 1e-9;

/// A solve slower than this fails (issue 19: an accepted scene answers
/// within about a minute; wall time on a shared machine).
const DEADLINE: Duration = Duration::from_secs(60);

/// Largest grid checked against the dense operator.
const DENSE_MAX_NODES: usize = 1500;

fn deep() -> bool {
    std::env::var("WEDGECONTACT_FUZZ").is_ok_and(|v| v == "deep")
}

fn cases() -> u32 {
    match std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
    {
        Some(n) => n,
        None if deep() => 400,
        None => 24,
    }
}

/// Floats spread evenly in `log10` over `[lo, hi]`.
fn log_uniform(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    (lo.log10()..=hi.log10()).prop_map(move |e| 10f64.powf(e).clamp(lo, hi))
}

fn face_and_alpha() -> impl Strategy<Value = (Face, f64)> {
    prop_oneof![Just(Face::Sliding), Just(Face::Clamped), Just(Face::Free)].prop_flat_map(|face| {
        let (lo, hi) = match face {
            Face::Free => (FREE_ALPHA_MIN, 2.0 * PI - 1e-12),
            _ => (ALPHA_MIN, PI),
        };
        (
            Just(face),
            prop_oneof![Just(lo), Just(hi), Just(FRAC_PI_2), lo..=hi],
        )
    })
}

fn punch(eps: f64) -> impl Strategy<Value = Option<Profile>> {
    let x0 = prop_oneof![Just(0.0), -0.6 * eps..0.6 * eps];
    let y0 = prop_oneof![Just(0.0), -0.6..0.6f64];
    (0..4u8, x0, y0, 0.05..0.6f64, log_uniform(1e-3, 10.0)).prop_map(
        move |(kind, x0, y0, size, slope)| match kind {
            0 => None,
            1 => Some(Profile::Cone { slope, x0, y0 }),
            2 => Some(Profile::FlatCircle {
                radius: size * eps,
                x0,
                y0,
            }),
            _ => Some(Profile::Sphere {
                radius: slope * 10.0,
                x0,
                y0,
            }),
        },
    )
}

/// A scene over the accepted space, and the options of its solve.
fn case() -> impl Strategy<Value = (Scene, SolveOptions)> {
    let eps = prop_oneof![Just(0.5), Just(0.25), Just(1.0)];
    (face_and_alpha(), eps).prop_flat_map(|((face, alpha), eps)| {
        let nu = prop_oneof![Just(-0.999), Just(0.5), -0.99..=0.5f64];
        let lam = prop_oneof![
            Just(f64::INFINITY),
            log_uniform(LAM_GAP_MIN, 10.0).prop_map(move |g| eps + g)
        ];
        let compliance = prop_oneof![
            Just(0.0),
            log_uniform(1e-300, 1e300),
            log_uniform(1e-3, 10.0)
        ];
        let beta = prop_oneof![Just(1e-6), Just(1.0 - 1e-9), 0.01..0.99f64];
        let big = deep();
        let curv = move || {
            if big {
                prop_oneof![Just(0.0), Just(0.3), -0.1..2.0f64].boxed()
            } else {
                prop_oneof![Just(0.3), 0.05..2.0f64].boxed()
            }
        };
        let (delta_max, force_max) = if big { (50.0, 1e6) } else { (0.5, 0.1) };
        let load = prop_oneof![
            (
                prop_oneof![-0.05..0.3f64, log_uniform(1e-12, delta_max)],
                prop_oneof![Just(0.0), -0.1..0.1f64]
            )
                .prop_map(|(delta, gamma)| Load::Displacement { delta, gamma }),
            (
                log_uniform(1e-12, force_max),
                prop_oneof![Just(None), (-0.9..0.9f64).prop_map(Some)]
            )
                .prop_map(|(force, center)| Load::Force { force, center }),
        ];
        let hs = if deep() {
            vec![0.25, 0.125, 0.0625]
        } else {
            vec![0.25, 0.125]
        };
        let opts = prop_oneof![prop::sample::select(hs).prop_map(Some), Just(None)];
        let tol = log_uniform(if big { 1e-4 } else { 5e-2 }, 0.5);
        (
            (nu, lam, compliance, beta, curv(), curv()),
            (load, punch(eps), opts, tol),
        )
            .prop_map(
                move |((nu, lam, compliance, beta, a0, b0), (load, punch, h, tol))| {
                    let mid = if lam.is_finite() { lam } else { 0.0 };
                    let load = match load {
                        Load::Force {
                            force,
                            center: Some(c),
                        } => Load::Force {
                            force,
                            center: Some(mid + c * eps),
                        },
                        other => other,
                    };
                    let scene = Scene {
                        face,
                        alpha,
                        nu,
                        lam,
                        eps,
                        a0,
                        b0,
                        compliance,
                        beta,
                        load,
                        punch,
                        ..Scene::default()
                    };
                    let opts = SolveOptions {
                        h,
                        tol,
                        ..Default::default()
                    };
                    (scene, opts)
                },
            )
    })
}

/// `Int over [x1,x2] x [y1,y2]` of `1/sqrt(x^2 + y^2)`.
fn rect_integral(x1: f64, x2: f64, y1: f64, y2: f64) -> f64 {
    let f = |x: f64, y: f64| {
        let a = if x == 0.0 {
            0.0
        } else {
            x * (y / x.abs()).asinh()
        };
        let b = if y == 0.0 {
            0.0
        } else {
            y * (x / y.abs()).asinh()
        };
        a + b
    };
    f(x2, y2) - f(x1, y2) - f(x2, y1) + f(x1, y1)
}

/// The punch's `f` at `(x, y)` from the scene's parameters (`inf` off a base).
fn height(s: &Scene, x: f64, y: f64) -> f64 {
    match &s.punch {
        None => s.a0 * x * x + s.b0 * y * y,
        Some(Profile::Cone { slope, x0, y0 }) => slope * (x - x0).hypot(y - y0),
        Some(Profile::FlatCircle { radius, x0, y0 }) => {
            if (x - x0).hypot(y - y0) <= *radius {
                0.0
            } else {
                f64::INFINITY
            }
        }
        Some(Profile::Sphere { radius, x0, y0 }) => {
            let r = (x - x0).hypot(y - y0);
            if r <= *radius {
                radius - (radius * radius - r * r).max(0.0).sqrt()
            } else {
                f64::INFINITY
            }
        }
        Some(other) => panic!("no independent height for {other:?}"),
    }
}

/// Complementarity and equilibrium of `sol`, re-derived from the scene.
fn check(s: &Scene, opts: &SolveOptions, sol: &Solution) -> std::result::Result<(), String> {
    let (nx, ny, h) = (sol.x.len(), sol.y.len(), sol.h);
    let q = &sol.pressure;
    if let Some(given) = opts.h {
        if h != given {
            return Err(format!("h = {h}, asked {given}"));
        }
    }
    if q.len() != nx * ny || !q.iter().all(|v| v.is_finite() && *v >= 0.0) {
        return Err("pressure not finite and >= 0".into());
    }
    let on_boundary = (0..nx * ny).any(|p| {
        let (i, j) = (p % nx, p / nx);
        q[p] > 0.0 && (i == 0 || j == 0 || i == nx - 1 || j == ny - 1)
    });
    if on_boundary {
        return Err("pressure on the rectangle's boundary".into());
    }
    let psum: f64 = q.iter().sum::<f64>() * h * h;
    let mut p_expected = psum;
    let mut delta_grid = sol.delta;
    if sol.force_value == ForceValue::RimCorrected {
        let Some(Profile::FlatCircle { radius, .. }) = &s.punch else {
            return Err("rim correction without a flat punch".into());
        };
        let n_base = (0..nx * ny)
            .filter(|&p| height(s, sol.x[p % nx], sol.y[p / nx]).is_finite())
            .count();
        let factor = (PI * radius * radius / (n_base as f64 * h * h)).sqrt();
        // Under force control the factor divides delta instead of multiplying P.
        match s.load {
            Load::Force { .. } => delta_grid *= factor,
            Load::Displacement { .. } => p_expected *= factor,
        }
    }
    if (p_expected - sol.force).abs() > 1e-12 * p_expected.max(sol.force) {
        return Err(format!(
            "P = {} but sum q h^2 gives {p_expected}",
            sol.force
        ));
    }
    let mid = if s.lam.is_finite() { s.lam } else { 0.0 };
    match s.load {
        Load::Force { force, center } => {
            // Force control promises P to 1e-9, or raises.
            if (sol.force / force - 1.0).abs() > 1e-9 + 4e-16 {
                return Err(format!("P = {} for the force {force}", sol.force));
            }
            if let Some(c) = center {
                let xq: f64 = (0..nx * ny).map(|p| sol.x[p % nx] * q[p]).sum();
                let hh = mid + xq / q.iter().sum::<f64>();
                if (hh - c).abs() > 1e-7 * c.abs().max(1.0) {
                    return Err(format!("H = {hh} for the centre {c}"));
                }
            }
        }
        Load::Displacement { delta, gamma } => {
            if sol.delta != delta || sol.gamma != gamma {
                return Err("delta or gamma changed under displacement control".into());
            }
        }
    }
    let n = nx * ny;
    if sol.no_contact || n > DENSE_MAX_NODES {
        return Ok(());
    }
    // The gap and the dense operator, from scratch.
    let xy = |p: usize| (sol.x[p % nx], sol.y[p / nx]);
    let g: Vec<f64> = (0..n)
        .map(|p| {
            let (x, y) = xy(p);
            let rot = if s.lam.is_finite() { s.lam + x } else { x };
            delta_grid + sol.gamma * rot - height(s, x, y)
        })
        .collect();
    let wedge = if s.lam.is_finite() {
        Some(Wedge::new(s.alpha, s.nu, s.face).map_err(|e| e.to_string())?)
    } else {
        None
    };
    let mut cq = vec![0.0; n];
    let mut diag = vec![0.0; n];
    for p in 0..n {
        let (xp, yp) = xy(p);
        let mut acc = 0.0;
        for t in 0..n {
            let (xt, yt) = xy(t);
            let (dx, dy) = ((xp - xt) / h, (yp - yt) / h);
            let mut c = h * rect_integral(dx - 0.5, dx + 0.5, dy - 0.5, dy + 0.5);
            if let Some(w) = &wedge {
                c += h
                    * h
                    * w.k_star(s.lam + xp, s.lam + xt, yp - yt)
                        .map_err(|e| e.to_string())?;
            }
            if p == t {
                diag[p] = c;
            }
            acc += c * q[t];
        }
        cq[p] = acc;
    }
    let scale = g
        .iter()
        .filter(|v| v.is_finite())
        .fold(0.0f64, |m, v| m.max(v.abs()))
        .max(1e-300);
    let cq_max = cq.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let gate = 1e-9 + 30.0 * sol.kernel_tol * (cq_max / scale).max(1.0);
    for p in 0..n {
        if !g[p].is_finite() {
            if q[p] > 0.0 {
                return Err(format!("pressure off the punch's base at node {p}"));
            }
            continue;
        }
        let coat = if q[p] > 0.0 {
            s.compliance * q[p].powf(s.beta)
        } else {
            0.0
        };
        let w = coat + cq[p] - g[p];
        let phi = w.min(diag[p] * q[p]).abs() / scale;
        if phi > gate {
            return Err(format!(
                "independent complementarity residual {phi:e} > {gate:e} at node {p} \
                 (q = {}, w = {w:e})",
                q[p]
            ));
        }
    }
    Ok(())
}

proptest! {
    // The default suite draws the same cases on every run (CI must not
    // flake); the deep profile explores afresh.
    #![proptest_config(ProptestConfig {
        cases: cases(),
        rng_seed: if deep() { RngSeed::Random } else { RngSeed::Fixed(19) },
        ..ProptestConfig::default()
    })]
    /// A checked solution or a typed error, within the deadline.
    #[test]
    fn solve_answers_checked_or_typed((scene, opts) in case()) {
        if scene.validate().is_err() {
            return Ok(()); // refused by name: what tests/domain.rs and the validate tests check
        }
        let t0 = Instant::now();
        let result = solve(&scene, &opts);
        prop_assert!(t0.elapsed() < DEADLINE, "{:?} for {scene:?}", t0.elapsed());
        match result {
            Ok(sol) => {
                if let Err(why) = check(&scene, &opts, &sol) {
                    prop_assert!(false, "{why}: {scene:?} {:?}", opts.h);
                }
            }
            Err(SolverError::Kernel(e)) => prop_assert!(false, "kernel error {e} on {scene:?}"),
            Err(SolverError::Interrupted) => prop_assert!(false, "interrupted without a flag"),
            Err(e) => {
                let m = e.to_string();
                prop_assert!(!m.is_empty() && !m.contains("NaN:"), "{m}");
            }
        }
    }
}

/// The check above rejects a perturbed solution (it can fail).
#[test]
fn the_check_can_fail() {
    let mut s = Scene::table1(Face::Sliding, 0.0);
    s.lam = f64::INFINITY;
    let opts = SolveOptions {
        h: Some(0.125),
        ..Default::default()
    };
    let sol = solve(&s, &opts).unwrap();
    check(&s, &opts, &sol).unwrap();
    let mut bad = sol.clone();
    let (k, _) = bad
        .pressure
        .iter()
        .enumerate()
        .fold((0, 0.0), |b, (k, &v)| if v > b.1 { (k, v) } else { b });
    bad.pressure[k] *= 1.01;
    bad.force = bad.pressure.iter().sum::<f64>() * bad.h * bad.h;
    let why = check(&s, &opts, &bad).unwrap_err();
    assert!(why.contains("complementarity"), "{why}");
}
