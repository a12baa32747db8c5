//! The coating fit: sensitivities against finite differences, round trips
//! with noise for each face, standard errors against the spread over noise
//! draws, the Winkler limit (closed form), SI units, and every refusal.

use wedgecontact_solver::fit::{
    fit_coating, fit_coating_physical, sensitivities, CoatingFit, FitError, FitOptions, Param,
};
use wedgecontact_solver::grid::Grid;
use wedgecontact_solver::operator::Operator;
use wedgecontact_solver::units::PhysicalScene;
use wedgecontact_solver::{solve, Domain, Face, Load, Par, Scene, SolveOptions, SolverError};

/// Normal deviates from a fixed seed (splitmix64 and Box-Muller): no dependency.
struct Normal(u64);

impl Normal {
    fn uniform(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        ((z >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }
    fn sample(&mut self) -> f64 {
        let (u, v) = (self.uniform(), self.uniform());
        (-2.0 * u.ln()).sqrt() * (2.0 * std::f64::consts::PI * v).cos()
    }
}

fn at(scene: &Scene, delta: f64) -> Scene {
    Scene {
        load: Load::Displacement { delta, gamma: 0.0 },
        ..scene.clone()
    }
}

fn h_opts(h: f64) -> SolveOptions {
    SolveOptions {
        h: Some(h),
        // the fit's operator has K_* to 1e-10: the same discrete model
        kernel_tol: Some(1e-10),
        ..Default::default()
    }
}

/// Model forces of `scene` at `deltas` on the grid of spacing `h`.
fn curve(scene: &Scene, deltas: &[f64], h: f64) -> Vec<f64> {
    deltas
        .iter()
        .map(|&d| solve(&at(scene, d), &h_opts(h)).unwrap().force)
        .collect()
}

fn truth(face: Face) -> Scene {
    let mut s = Scene::table1(face, 0.4);
    s.beta = 0.45;
    s
}

// Up to 0.05: beyond it the contact of Table 1's scene reaches |y| = 1, the side of S.
const DELTAS: [f64; 7] = [0.02, 0.025, 0.03, 0.035, 0.04, 0.045, 0.05];

fn fit_at(h: f64) -> FitOptions {
    let d = FitOptions::default();
    FitOptions {
        // the data's discrete model: K_* to 1e-10 (h_opts), not the budget's tol / 100
        solve: SolveOptions {
            h: Some(h),
            kernel_tol: Some(1e-10),
            ..d.solve.clone()
        },
        ..d
    }
}

/// `o` with its contact solves' options changed by `f`.
fn with_solve(o: &FitOptions, f: impl FnOnce(&mut SolveOptions)) -> FitOptions {
    let mut o = o.clone();
    f(&mut o.solve);
    o
}

#[test]
fn sensitivities_match_central_differences() {
    for face in [Face::Sliding, Face::Clamped, Face::Free] {
        let s = at(&truth(face), 0.05);
        let h = 0.125;
        let sol = solve(&s, &h_opts(h)).unwrap();
        let op = Operator::new(&s, &Grid::new(s.eps, h).unwrap(), Par::Seq).unwrap();
        let d = sensitivities(&op, &sol.pressure, s.compliance, s.beta, Par::Seq).unwrap();
        let force = |a: f64, b: f64| {
            let mut t = s.clone();
            t.compliance = a;
            t.beta = b;
            solve(&t, &h_opts(h)).unwrap().force
        };
        let (a, b) = (s.compliance, s.beta);
        let (ea, eb) = (1e-4 * a, 1e-4);
        let fd_a = (force(a + ea, b) - force(a - ea, b)) / (2.0 * ea);
        let fd_b = (force(a, b + eb) - force(a, b - eb)) / (2.0 * eb);
        let (ra, rb) = (
            (d.d_compliance / fd_a - 1.0).abs(),
            (d.d_beta / fd_b - 1.0).abs(),
        );
        println!("{face:?}: dP/dA {:.8e} vs fd {fd_a:.8e} ({ra:.1e}); dP/dbeta {:.8e} vs fd {fd_b:.8e} ({rb:.1e})",
            d.d_compliance, d.d_beta);
        // measured: dP/dA to 6e-9, dP/dbeta to 6.4e-8 on every face: gated at 2e-7
        assert!(ra < 2e-7 && rb < 2e-7, "{face:?}: {ra:e} {rb:e}");
        assert!(d.d_compliance < 0.0, "a softer coating carries less force");
    }
}

fn noisy(forces: &[f64], rng: &mut Normal, rel: f64) -> Vec<f64> {
    forces
        .iter()
        .map(|p| p * (1.0 + rel * rng.sample()))
        .collect()
}

fn start(face: Face) -> Scene {
    Scene::table1(face, 0.3) // beta 0.4
}

#[test]
fn round_trip_each_face_within_three_standard_errors() {
    let h = 0.125;
    for (face, seed) in [(Face::Sliding, 1), (Face::Clamped, 2), (Face::Free, 3)] {
        let t = truth(face);
        let exact = curve(&t, &DELTAS, h);
        let data = noisy(&exact, &mut Normal(seed), 0.005);
        let fit = fit_coating(&start(face), &DELTAS, &data, &fit_at(h)).unwrap();
        let za = (fit.compliance - t.compliance) / fit.stderr[0];
        let zb = (fit.beta - t.beta) / fit.stderr[1];
        println!(
            "{face:?}: A = {:.5} +- {:.5} (z {za:.2}), beta = {:.5} +- {:.5} (z {zb:.2}), \
             s = {:.2e}, {} iterations, {} solves",
            fit.compliance,
            fit.stderr[0],
            fit.beta,
            fit.stderr[1],
            fit.residual_std,
            fit.iterations,
            fit.solves
        );
        assert!(
            za.abs() <= 3.0 && zb.abs() <= 3.0,
            "{face:?}: z = {za}, {zb}"
        );
        // the relative residuals are the noise, about 0.5 %
        assert!(fit.residual_std > 0.001 && fit.residual_std < 0.01);
        assert_eq!(fit.scene.compliance, fit.compliance);
        let c = fit.covariance;
        assert_eq!(c[0][1], c[1][0]);
        assert!((c[0][0].sqrt() - fit.stderr[0]).abs() <= 1e-15 * fit.stderr[0]);
        // exact data: back to the truth to the stopping tolerance
        let exact_fit = fit_coating(&start(face), &DELTAS, &exact, &fit_at(h)).unwrap();
        assert!((exact_fit.compliance / t.compliance - 1.0).abs() < 1e-4);
        assert!((exact_fit.beta - t.beta).abs() < 1e-4);
        // LM stops once the predicted change of every residual is below
        // 0.1 tol (tol = 1e-3 by default)
        let stop = 0.1 * FitOptions::default().solve.tol;
        assert!(
            exact_fit.residuals.iter().all(|r| r.abs() < stop),
            "{:?}",
            exact_fit.residuals
        );
    }
}

#[test]
fn standard_errors_match_the_spread_over_noise_draws() {
    let (face, h, draws) = (Face::Sliding, 0.125, 30);
    let exact = curve(&truth(face), &DELTAS, h);
    let mut rng = Normal(42);
    let fits: Vec<CoatingFit> = (0..draws)
        .map(|_| {
            fit_coating(
                &start(face),
                &DELTAS,
                &noisy(&exact, &mut rng, 0.005),
                &fit_at(h),
            )
            .unwrap()
        })
        .collect();
    for (i, name) in ["A", "beta"].iter().enumerate() {
        let v: Vec<f64> = fits.iter().map(|f| [f.compliance, f.beta][i]).collect();
        let mean = v.iter().sum::<f64>() / draws as f64;
        let spread =
            (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (draws - 1) as f64).sqrt();
        let rms = (fits.iter().map(|f| f.stderr[i].powi(2)).sum::<f64>() / draws as f64).sqrt();
        println!(
            "{name}: spread {spread:.3e}, rms stderr {rms:.3e}, ratio {:.2}",
            rms / spread
        );
        // measured 1.11 (A) and 1.12 (beta) on these 30 seeded draws; the
        // draws are fixed, so the gate is tight around what is measured
        assert!(
            rms / spread > 0.95 && rms / spread < 1.25,
            "{name}: {rms} vs {spread}"
        );
    }
}

/// `P = Int ((delta - A0 x^2 - B0 y^2)_+ / A)^(1/beta) dS` over the ellipse:
/// `pi delta^(1 + 1/beta) A^(-1/beta) / (sqrt(A0 B0) (1 + 1/beta))`.
fn winkler(scene: &Scene, delta: f64) -> f64 {
    let p = 1.0 / scene.beta;
    std::f64::consts::PI * delta.powf(1.0 + p) * scene.compliance.powf(-p)
        / ((scene.a0 * scene.b0).sqrt() * (1.0 + p))
}

#[test]
fn winkler_limit_closed_form() {
    // So compliant that elasticity is negligible: q = (g_+ / A)^(1/beta).
    let mut t = Scene::table1(Face::Sliding, 20.0);
    t.beta = 0.45;
    t.b0 = 0.1; // the contact ellipse (semi-axes sqrt(delta/A0), sqrt(delta/B0)) inside S
    let deltas = [0.02, 0.03, 0.04, 0.05, 0.06];
    // elasticity adds under 1e-3 of the displacement at the largest delta
    let h = 1.0 / 16.0;
    let sol = solve(&at(&t, 0.06), &h_opts(h)).unwrap();
    // on the rectangle the solve chose (domain = auto)
    let op = Operator::new(&t, &Grid::on(&sol.rectangle, h).unwrap(), Par::Seq).unwrap();
    let cq = op.mul(&sol.pressure, Par::Seq);
    let elastic = cq.iter().fold(0.0f64, |m, v| m.max(v.abs())) / 0.06;
    assert!(elastic < 1e-3, "{elastic}");
    let data: Vec<f64> = deltas.iter().map(|&d| winkler(&t, d)).collect();
    let mut guess = t.clone();
    guess.compliance = 5.0;
    guess.beta = 0.6;
    let fit = fit_coating(&guess, &deltas, &data, &FitOptions::default()).unwrap();
    println!(
        "Winkler: A = {:.5} (20), beta = {:.5} (0.45), h = {}, error estimate {:.1e}, {} iterations",
        fit.compliance, fit.beta, fit.h, fit.error_estimate, fit.iterations
    );
    assert!((fit.compliance / 20.0 - 1.0).abs() < 1e-2);
    assert!((fit.beta / 0.45 - 1.0).abs() < 1e-2);
    assert!(fit.error_estimate < 1e-3);
}

#[test]
fn physical_units_round_trip() {
    let json = r#"{"G": 8e10, "nu": 0.3, "R1": 0.008, "R2": 0.05, "a": 0.005, "A": 4e-8,
                   "beta": 0.45, "b": 0.005, "c": 0.0025, "delta": 2.5e-4}"#;
    let ps: PhysicalScene = serde_json::from_str(json).unwrap();
    let deltas: Vec<f64> = [1.0e-4, 1.5e-4, 2.0e-4, 2.5e-4].to_vec();
    let forces: Vec<f64> = deltas
        .iter()
        .map(|&d| {
            let s = PhysicalScene {
                delta: Some(d),
                ..ps.clone()
            };
            s.solve(&h_opts(0.125)).unwrap().force
        })
        .collect();
    let guess = PhysicalScene {
        coating: 3e-8,
        beta: 0.4,
        ..ps.clone()
    };
    let fit = fit_coating_physical(&guess, &deltas, &forces, &fit_at(0.125)).unwrap();
    // dA/dbeta = -A ln(2 pi theta) at fixed A* = A (2 pi theta)^beta / b: about -27 A here,
    // so A in SI units carries the error of beta 27-fold; A* is as exact as beta.
    let truth = ps.to_scene().unwrap();
    let d = &fit.dimensionless;
    assert!((d.compliance / truth.compliance - 1.0).abs() < 1e-4);
    assert!((fit.beta - 0.45).abs() < 1e-5);
    let a_si = d.compliance * ps.b / ps.pressure_scale().powf(d.beta);
    assert!((fit.compliance / a_si - 1.0).abs() < 1e-14);
    assert!((fit.compliance / 4e-8 - 1.0).abs() < 30.0 * (fit.beta - 0.45).abs() + 1e-4);
    for (p, f) in fit.forces_fitted.iter().zip(&forces) {
        assert!((p / f - 1.0).abs() < 1e-4);
    }
    assert_eq!(fit.scene.coating, fit.compliance);
    // beta fixed: the relative standard error of A is that of the dimensionless A*
    let noisy = noisy(&forces, &mut Normal(7), 0.005);
    let opts = FitOptions {
        params: vec![Param::Compliance],
        ..fit_at(0.125)
    };
    let fixed = PhysicalScene {
        beta: 0.45,
        ..guess
    };
    let f = fit_coating_physical(&fixed, &deltas, &noisy, &opts).unwrap();
    let d = &f.dimensionless;
    assert_eq!(f.stderr[1], 0.0);
    assert!((f.stderr[0] / f.compliance - d.stderr[0] / d.compliance).abs() < 1e-12);
}

fn invalid_name<T: std::fmt::Debug>(r: Result<T, FitError>) -> &'static str {
    match r {
        Err(FitError::InvalidInput { name, .. }) => name,
        Err(FitError::Solver(SolverError::InvalidInput { name, .. })) => name,
        other => panic!("expected invalid input, got {other:?}"),
    }
}

#[test]
fn bad_input_names_the_argument() {
    let s = start(Face::Sliding);
    let d = [0.02, 0.03, 0.04];
    let p = [1e-4, 2e-4, 3e-4];
    let o = fit_at(0.25);
    let fit = |d: &[f64], p: &[f64], o: &FitOptions| fit_coating(&s, d, p, o);
    assert_eq!(invalid_name(fit(&d, &p[..2], &o)), "forces");
    assert_eq!(invalid_name(fit(&[], &[], &o)), "deltas");
    assert_eq!(invalid_name(fit(&[0.02, -0.03, 0.04], &p, &o)), "deltas");
    assert_eq!(invalid_name(fit(&[0.02, f64::NAN, 0.04], &p, &o)), "deltas");
    assert_eq!(invalid_name(fit(&d, &[1e-4, 0.0, 3e-4], &o)), "forces");
    assert_eq!(
        invalid_name(fit(&d, &[1e-4, f64::INFINITY, 3e-4], &o)),
        "forces"
    );
    assert_eq!(invalid_name(fit(&d, &[1e-4, 3e-4, 2e-4], &o)), "forces");
    let w = |w: Vec<f64>| FitOptions {
        weights: Some(w),
        ..o.clone()
    };
    assert_eq!(invalid_name(fit(&d, &p, &w(vec![1.0, 1.0]))), "weights");
    assert_eq!(
        invalid_name(fit(&d, &p, &w(vec![1.0, 0.0, 1.0]))),
        "weights"
    );
    let params = |v: Vec<Param>| FitOptions {
        params: v,
        ..o.clone()
    };
    assert_eq!(invalid_name(fit(&d, &p, &params(vec![]))), "fit");
    assert_eq!(
        invalid_name(fit(&d, &p, &params(vec![Param::Beta, Param::Beta]))),
        "fit"
    );
    assert_eq!(invalid_name("thickness".parse::<Param>()), "fit");
    assert_eq!(
        invalid_name(fit(&d, &p, &with_solve(&o, |s| s.tol = 0.0))),
        "tol"
    );
    assert_eq!(
        invalid_name(fit(&d, &p, &with_solve(&o, |s| s.h = Some(0.3)))),
        "h"
    );
    // The contact solves' options are checked as a solve checks them ...
    assert_eq!(
        invalid_name(fit(&d, &p, &with_solve(&o, |s| s.kernel_tol = Some(0.1)))),
        "kernel_tol"
    );
    assert_eq!(
        invalid_name(fit(&d, &p, &with_solve(&o, |s| s.max_iter = 0))),
        "max_iter"
    );
    // ... and the fit solves on the paper's S only.
    assert_eq!(
        invalid_name(fit(&d, &p, &with_solve(&o, |s| s.domain = Domain::Auto))),
        "domain"
    );
    let bare = Scene {
        compliance: 0.0,
        ..s.clone()
    };
    assert_eq!(invalid_name(fit_coating(&bare, &d, &p, &o)), "compliance");
    let ps: PhysicalScene = serde_json::from_str(
        r#"{"G": 8e10, "R1": 0.008, "R2": 0.05, "a": 0.005, "b": 0.005, "c": 0.0025, "delta": 1e-4}"#,
    )
    .unwrap();
    assert_eq!(invalid_name(fit_coating_physical(&ps, &d, &p, &o)), "A");
}

fn not_identifiable<T: std::fmt::Debug>(r: Result<T, FitError>) -> (String, String) {
    match r {
        Err(FitError::NotIdentifiable { reason, hint }) => (reason, hint),
        other => panic!("expected NotIdentifiable, got {other:?}"),
    }
}

#[test]
fn unidentifiable_fits_are_refused() {
    let s = start(Face::Sliding);
    let o = fit_at(0.125);
    // fewer points than parameters + 1
    let (reason, hint) = not_identifiable(fit_coating(&s, &[0.03, 0.05], &[1e-4, 3e-4], &o));
    assert!(reason.contains("2 point(s) for 2 parameter(s)"), "{reason}");
    assert!(hint.contains("fix beta"));
    // repeated measurements at one delta: A and beta enter only through one
    // number, J^T J is singular; with beta fixed the same data fit
    let p0 = curve(&s, &[0.04], 0.125)[0];
    let (d, p) = ([0.04; 3], [p0 * 0.99, p0, p0 * 1.01]);
    let (reason, hint) = not_identifiable(fit_coating(&s, &d, &p, &o));
    assert!(reason.contains("singular"), "{reason}");
    assert!(hint.contains("fix beta"), "{hint}");
    let only_a = FitOptions {
        params: vec![Param::Compliance],
        ..o.clone()
    };
    let f = fit_coating(&s, &d, &p, &only_a).unwrap();
    assert!((f.compliance / 0.3 - 1.0).abs() < 1e-2 && f.beta == 0.4 && f.stderr[1] == 0.0);
    // a coating too stiff to matter: data of a nearly bare wedge with 1 % scatter
    // (beta = 0.9: nearly linear, where the solver copes with a stiff coating)
    let stiff = Scene {
        compliance: 1e-3,
        beta: 0.9,
        ..s.clone()
    };
    let exact = curve(&stiff, &DELTAS, 0.125);
    let data = noisy(&exact, &mut Normal(5), 0.01);
    let (reason, _) = not_identifiable(fit_coating(&stiff, &DELTAS, &data, &only_a));
    assert!(reason.contains("too stiff"), "{reason}");
}

#[test]
fn weights_and_order_do_not_matter_for_exact_data() {
    let t = truth(Face::Sliding);
    let d = [0.05, 0.02, 0.04, 0.03];
    let p = curve(&t, &d, 0.125);
    let o = FitOptions {
        weights: Some(vec![1.0, 2.0, 0.5, 3.0]),
        ..fit_at(0.125)
    };
    let f = fit_coating(&start(Face::Sliding), &d, &p, &o).unwrap();
    assert!((f.compliance / t.compliance - 1.0).abs() < 1e-4 && (f.beta - t.beta).abs() < 1e-4);
    for ((fitted, r), p) in f.forces_fitted.iter().zip(&f.residuals).zip(&p) {
        assert!((fitted / p - 1.0).abs() < 1e-5);
        assert!((r - (fitted / p).ln()).abs() < 1e-15);
    }
}

#[test]
fn serial_and_rayon_fits_are_identical_and_cancel_stops() {
    let t = truth(Face::Clamped);
    let d = [0.02, 0.035, 0.05];
    let p = curve(&t, &d, 0.125);
    let run = |par| {
        fit_coating(
            &start(Face::Clamped),
            &d,
            &p,
            &with_solve(&fit_at(0.125), |s| s.par = par),
        )
    };
    assert_eq!(run(Par::Seq).unwrap(), run(Par::Rayon).unwrap());
    let cancel = Some(std::sync::Arc::new(std::sync::atomic::AtomicBool::new(
        true,
    )));
    let r = fit_coating(
        &start(Face::Clamped),
        &d,
        &p,
        &with_solve(&fit_at(0.125), |s| s.cancel = cancel),
    );
    assert_eq!(r, Err(FitError::Solver(SolverError::Interrupted)));
}

#[test]
fn a_contact_reaching_the_rectangle_is_an_error_not_a_fit() {
    // Table 1's scene pressed to delta = 0.15-0.25: S0 reaches |x| = 0.7, |y| = 1.7,
    // past S, so every model force would be truncated.
    let s = start(Face::Sliding);
    let d = [0.15, 0.2, 0.25];
    let p = [0.05, 0.08, 0.12];
    match fit_coating(&s, &d, &p, &fit_at(0.125)) {
        Err(FitError::Solver(SolverError::Domain { side, .. })) => {
            assert!(["x_lo", "x_hi", "y"].contains(&side), "{side}")
        }
        other => panic!("expected a domain error, got {other:?}"),
    }
}

#[test]
fn the_fit_takes_its_kernel_from_the_options_cache_at_the_budgets_tolerance() {
    // The fit's contact solves use the options' cache and the budget's kernel
    // tolerance (tol / 100), as a solve does: a solve with the same options
    // afterwards finds its K_* part built.
    let s = truth(Face::Clamped);
    let d = [0.02, 0.03, 0.04];
    let mut o = FitOptions::default();
    o.solve.h = Some(0.125);
    let cache = o.solve.cache.clone();
    assert!(cache.is_empty());
    let p = curve(&s, &d, 0.125);
    let fit = fit_coating(&s, &d, &p, &o).unwrap();
    assert_eq!(fit.h, 0.125);
    // the wedge and the K_* parts of the grids 1/4 and 1/8
    let filled = cache.len();
    assert_eq!(filled, 3);
    // A solve at the fit's tolerance (kernel_tol 1e-5) on the same grid reuses them ...
    let so = SolveOptions {
        tol: o.solve.tol,
        domain: Domain::Fixed,
        ..o.solve.clone()
    };
    solve(&at(&s, 0.03), &so).unwrap();
    assert_eq!(cache.len(), filled, "fit filled {filled}");
    // ... one at another kernel tolerance does not.
    solve(
        &at(&s, 0.03),
        &SolveOptions {
            kernel_tol: Some(1e-10),
            ..so
        },
    )
    .unwrap();
    assert!(cache.len() > filled);
}
