//! Limits with known answers: Hertz (bare half-space), Winkler (stiff-less
//! coating), and the convergence of P as h halves.

use wedgecontact_solver::{solve, Face, Load, Scene, SolveOptions};

/// Complete elliptic integrals K(k), E(k) by the AGM.
fn elliptic(k: f64) -> (f64, f64) {
    let (mut a, mut b, mut c) = (1.0f64, (1.0 - k * k).sqrt(), k);
    let (mut sum, mut pow) = (0.5 * c * c, 0.5);
    for _ in 0..40 {
        (a, b, c) = ((a + b) / 2.0, (a * b).sqrt(), (a - b) / 2.0);
        pow *= 2.0;
        sum += pow * c * c;
    }
    let kk = std::f64::consts::PI / (2.0 * a);
    (kk, kk * (1.0 - sum))
}

/// Hertz for the kernel 1/R (no 1/(2 pi theta)): p = p0 sqrt(1 - x^2/ax^2 - y^2/ay^2)
/// gives Int p / R = p0 (L - N x^2 - M y^2) with, for ay > ax, e^2 = 1 - ax^2/ay^2,
/// L = pi ax K, M = pi ax (K - E) / (e^2 ay^2), N = pi ax (ay^2 E / ax^2 - K) / (e^2 ay^2).
/// Matching delta, A0 = p0 N, B0 = p0 M: returns (ax, ay, P = 2 pi ax ay p0 / 3).
fn hertz(a0: f64, b0: f64, delta: f64) -> (f64, f64, f64) {
    let ratio = |e: f64| {
        let (k, ee) = elliptic(e);
        (ee / (1.0 - e * e) - k) / (k - ee)
    };
    let (mut lo, mut hi) = (1e-6, 1.0 - 1e-12);
    for _ in 0..100 {
        let m = 0.5 * (lo + hi);
        if ratio(m) > a0 / b0 {
            hi = m;
        } else {
            lo = m;
        }
    }
    let e = 0.5 * (lo + hi);
    let (k, ee) = elliptic(e);
    let ay = (delta * (ee / (1.0 - e * e) - k) / (k * e * e * a0)).sqrt();
    let ax = ay * (1.0 - e * e).sqrt();
    let p0 = delta / (std::f64::consts::PI * ax * k);
    (ax, ay, 2.0 * std::f64::consts::PI * ax * ay * p0 / 3.0)
}

fn half_space(compliance: f64) -> Scene {
    let mut s = Scene::table1(Face::Sliding, compliance);
    s.lam = f64::INFINITY;
    s
}

fn at(h: f64) -> SolveOptions {
    SolveOptions {
        h: Some(h),
        ..Default::default()
    }
}

#[test]
fn hertz_circle_formula_is_consistent() {
    // Circle limit: a = sqrt(delta / (2 A0)) for the kernel 1/R.
    let (ax, ay, _) = hertz(1.0, 1.0 - 1e-9, 0.01);
    assert!((ax - 0.005f64.sqrt()).abs() < 1e-5 && (ay - ax).abs() < 1e-5);
}

#[test]
fn hertz_force_and_semi_axes() {
    let scene = half_space(0.0);
    let (ax, ay, p) = hertz(scene.a0, scene.b0, 0.05);
    let mut last_err = f64::INFINITY;
    for h in [0.125, 0.0625, 0.03125, 0.015625] {
        let sol = solve(&scene, &at(h)).unwrap();
        let err = (sol.force / p - 1.0).abs();
        // h = 1/8 is luckily close; from 1/16 on the error falls steadily
        assert!(err < 1e-3 && err < last_err, "h = {h}: P error {err:e}");
        last_err = if h > 0.1 { f64::INFINITY } else { err };
        // contact extent on the axes: the last node in contact is within one cell of the edge
        let nx = sol.x.len();
        let mid_row = sol.y.len() / 2;
        let xc = (0..nx)
            .filter(|&i| sol.contact[mid_row * nx + i])
            .map(|i| sol.x[i])
            .fold(0.0, f64::max);
        let yc = (0..sol.y.len())
            .filter(|&j| sol.contact[j * nx + nx / 2])
            .map(|j| sol.y[j])
            .fold(0.0, f64::max);
        assert!((xc - ax).abs() <= h, "x semi-axis {xc} vs {ax}");
        assert!((yc - ay).abs() <= h, "y semi-axis {yc} vs {ay}");
    }
    assert!(last_err < 1.5e-4, "P at h = 1/64 off Hertz by {last_err:e}");
}

#[test]
fn winkler_limit_of_a_soft_coating() {
    // A -> inf: A q^beta = g, so q -> (g / A)^(1/beta); the relative error ~ ||C|| q / g.
    let mut errs = Vec::new();
    for a in [10.0, 100.0] {
        let scene = half_space(a);
        let sol = solve(&scene, &at(0.125)).unwrap();
        let nx = sol.x.len();
        let mut worst: f64 = 0.0;
        for (p, &q) in sol.pressure.iter().enumerate() {
            let g = scene.gap(0.05, 0.0, sol.x[p % nx], sol.y[p / nx]);
            let winkler = if g > 0.0 {
                (g / a).powf(1.0 / scene.beta)
            } else {
                0.0
            };
            if winkler > 0.0 {
                worst = worst.max((q / winkler - 1.0).abs());
            } else {
                assert_eq!(q, 0.0);
            }
        }
        errs.push(worst);
    }
    assert!(errs[0] < 1e-2, "{errs:?}");
    assert!(errs[1] < errs[0] / 100.0, "{errs:?}"); // error ~ A^(-1/beta)
}

#[test]
fn force_converges_at_second_order_and_estimate_brackets_error() {
    let scene = Scene::table1(Face::Sliding, 0.5);
    let hs = [0.125, 0.0625, 0.03125, 0.015625];
    let sols: Vec<_> = hs.iter().map(|&h| solve(&scene, &at(h)).unwrap()).collect();
    let p: Vec<f64> = sols.iter().map(|s| s.force).collect();
    let reference = solve(&scene, &at(1.0 / 128.0)).unwrap().force;
    let (d1, d2) = (p[1] - p[0], p[2] - p[1]);
    let order = (d1 / d2).log2();
    assert!(
        (1.5..3.0).contains(&order),
        "observed order {order}, P = {p:?}"
    );
    for (s, &h) in sols.iter().zip(&hs).skip(1) {
        let actual = (s.force / reference - 1.0).abs();
        let est = s.error_estimate;
        // the promise: never under by more than 2x (measured 0.89x at h = 1/32,
        // where the order observed on 1/8 ... 1/32 is 2.3 and clipped to 2); at
        // most 4x over (at h = 1/16 the one-difference estimate |d| is 3x an h^2 tail)
        assert!(
            est >= actual / 2.0 && est < actual * 4.0,
            "h = {h}: estimate {est:e} vs actual {actual:e}"
        );
    }
    // tolerance-driven refinement reaches its estimate
    let auto = solve(
        &scene,
        &SolveOptions {
            tol: 1e-4,
            ..Default::default()
        },
    )
    .unwrap();
    // against the 1/256 grid, finer than the one the refinement stopped on, with
    // that grid's own uncertainty |P(1/256) - P(1/128)| (order >= 1, monotone):
    // the estimate brackets the error and the error is within tol
    let fine = solve(&scene, &at(1.0 / 256.0)).unwrap().force;
    assert!(auto.h > 1.0 / 256.0, "h = {}", auto.h);
    let unc = (fine - reference).abs() / fine;
    let actual = (auto.force / fine - 1.0).abs();
    assert!(
        unc < actual / 2.0,
        "reference uncertainty {unc:e}, actual {actual:e}"
    );
    assert!(actual + unc <= 1e-4, "actual {actual:e} + {unc:e}");
    assert!(
        auto.error_estimate >= actual + unc && auto.error_estimate < 1e-4,
        "estimate {:e} vs actual {actual:e} +- {unc:e}",
        auto.error_estimate
    );
}

#[test]
fn no_contact_is_a_valid_zero_solution() {
    let mut scene = half_space(0.3);
    scene.load = Load::Displacement {
        delta: -0.01,
        gamma: 0.0,
    };
    let sol = solve(&scene, &at(0.125)).unwrap();
    assert!(sol.no_contact);
    assert_eq!(sol.force, 0.0);
    assert!(sol.pressure.iter().all(|&q| q == 0.0));
}
