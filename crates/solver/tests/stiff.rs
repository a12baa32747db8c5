//! Stiff coatings (`A -> 0`): every compliance converges, and the solution
//! tends to the bare one at the rate theory gives.
//!
//! On the bare contact set `I` (all `q_0 > 0`) the coated equations
//! `A q^beta + C_II q = g_I` have, at `A = 0`, the derivative
//! `dq/dA = -C_II^{-1} q_0^beta`; the set holds for small `A` at fixed `h`, so
//! `P(A) = P(0) - s_0 A + O(A^2)` with `s_0 = h^2 1^T C_II^{-1} q_0^beta`. The
//! tests compute `s_0` apart from the solver (their own CG on `C_II` from the
//! bare pressure) and check that `(P(0) - P(A)) / A` tends to it linearly in
//! `A`. `P(A)` falls as `A` grows: `-dP/dA = h^2 (J^{-1} 1)^T q^beta` with
//! `J = C_II + diag(A beta q^(beta - 1))`, and `J^{-1} 1` is the pressure
//! under a flat punch on the coated wedge, positive.

use wedgecontact_solver::cache::KernelCache;
use wedgecontact_solver::grid::Grid;
use wedgecontact_solver::operator::Operator;
use wedgecontact_solver::{
    solve, Face, Load, Method, Par, Scene, Scheme, Solution, SolveOptions, SolverError, Termination,
};

/// The compliances of the sweep, largest first (0 last: the bare scene).
const SWEEP: [f64; 11] = [
    1e-1, 3e-2, 1e-2, 3e-3, 1e-3, 3e-4, 1e-4, 1e-5, 1e-6, 1e-7, 0.0,
];

fn at(h: f64, cache: &KernelCache) -> SolveOptions {
    SolveOptions {
        h: Some(h),
        cache: cache.clone(),
        ..Default::default()
    }
}

fn scene(face: Face, compliance: f64, beta: f64) -> Scene {
    Scene {
        beta,
        ..Scene::table1(face, compliance)
    }
}

/// `s_0 = h^2 1^T C_II^{-1} q_0^beta` from the bare solution, by plain CG on
/// the contact set `I = {q_0 > 0}` (to a relative residual 1e-13).
fn slope_at_zero(bare: &Solution, face: Face, beta: f64) -> f64 {
    let grid = Grid::on(&bare.rectangle, bare.h).unwrap();
    let op = Operator::new(&scene(face, 0.0, beta), &grid, Par::Seq).unwrap();
    let on: Vec<bool> = bare.pressure.iter().map(|&q| q > 0.0).collect();
    let b: Vec<f64> = bare
        .pressure
        .iter()
        .map(|&q| if q > 0.0 { q.powf(beta) } else { 0.0 })
        .collect();
    let restrict = |v: &mut Vec<f64>| {
        for (x, &o) in v.iter_mut().zip(&on) {
            if !o {
                *x = 0.0;
            }
        }
    };
    let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(a, b)| a * b).sum::<f64>();
    let mut x = vec![0.0; b.len()];
    let (mut r, mut p) = (b.clone(), b.clone());
    let (mut rr, bb) = (dot(&r, &r), dot(&b, &b));
    for _ in 0..2000 {
        if rr.sqrt() <= 1e-13 * bb.sqrt() {
            break;
        }
        let mut ap = op.mul(&p, Par::Seq);
        restrict(&mut ap);
        let a = rr / dot(&p, &ap);
        for i in 0..x.len() {
            x[i] += a * p[i];
            r[i] -= a * ap[i];
        }
        let rr_new = dot(&r, &r);
        for i in 0..x.len() {
            p[i] = r[i] + rr_new / rr * p[i];
        }
        rr = rr_new;
    }
    assert!(
        rr.sqrt() <= 1e-13 * bb.sqrt(),
        "CG on C_II did not converge"
    );
    bare.h * bare.h * x.iter().sum::<f64>()
}

/// Solve the sweep at fixed `h`; check convergence, monotonicity and the
/// rate. Returns `(A, P)`.
fn sweep(face: Face, beta: f64, h: f64) -> Vec<(f64, f64)> {
    let cache = KernelCache::new();
    let sols: Vec<Solution> = SWEEP
        .iter()
        .map(|&a| {
            solve(&scene(face, a, beta), &at(h, &cache))
                .unwrap_or_else(|e| panic!("{face:?} beta {beta} A = {a:e}: {e}"))
        })
        .collect();
    for (a, s) in SWEEP.iter().zip(&sols) {
        let last = s.attempts.last().unwrap();
        assert_eq!(last.termination, Termination::Converged, "A = {a:e}");
        assert!(*s.residuals.last().unwrap() <= s.residual_tol, "A = {a:e}");
    }
    let p: Vec<(f64, f64)> = SWEEP
        .iter()
        .zip(&sols)
        .map(|(&a, s)| (a, s.force))
        .collect();
    let p0 = p[p.len() - 1].1;
    // P rises strictly as A falls to 0
    for w in p.windows(2) {
        assert!(
            w[0].1 < w[1].1,
            "{face:?} beta {beta}: P not monotone: {p:?}"
        );
    }
    // (P(0) - P(A)) / A -> s_0, the deviation O(A)
    let s0 = slope_at_zero(&sols[sols.len() - 1], face, beta);
    let dev = |a: f64, pa: f64| ((p0 - pa) / a / s0 - 1.0).abs();
    let devs: Vec<(f64, f64)> = p
        .iter()
        .filter(|&&(a, _)| a > 0.0 && a <= 1e-4)
        .map(|&(a, pa)| (a, dev(a, pa)))
        .collect();
    eprintln!("{face:?} beta {beta} h {h}: s0 {s0:.6e}, |slope / s0 - 1| {devs:?}");
    // the slope at A = 1e-6 is s_0 to 1e-4 ...
    assert!(devs[2].0 == 1e-6 && devs[2].1 < 1e-4, "{devs:?}");
    // ... and the deviation falls with A (by at least 3 per decade; once
    // the contact set holds, by 10), down to where the solver's own
    // residual (1e-10: P to about 1e-10 relative, against s_0 A / P) takes over
    for w in devs.windows(2) {
        let floor = 1e-10 / (w[1].0 * s0 / p0);
        assert!(
            w[1].1 <= (w[0].1 / 3.0).max(floor),
            "{face:?} beta {beta}: slope deviations {devs:?}"
        );
    }
    p
}

#[test]
fn compliance_sweep_sliding_face() {
    sweep(Face::Sliding, 0.4, 1.0 / 32.0);
}

#[test]
fn compliance_sweep_clamped_face() {
    sweep(Face::Clamped, 0.4, 1.0 / 16.0);
}

#[test]
fn compliance_sweep_free_face() {
    sweep(Face::Free, 0.4, 1.0 / 16.0);
}

#[test]
fn compliance_sweep_at_the_ends_of_beta() {
    // beta = 0.05: q = (v / A)^20; beta = 0.99: a nearly linear coating.
    for beta in [0.05, 0.99] {
        sweep(Face::Clamped, beta, 1.0 / 16.0);
    }
}

#[test]
fn a_cold_stiff_solve_starts_from_the_bare_solution() {
    // Cold coated Newton stagnates here (residual 0.25 after 7 steps).
    let cache = KernelCache::new();
    let mut opts = at(0.125, &cache);
    opts.method = Method::Newton;
    opts.params.stiff_above = f64::INFINITY;
    let s = scene(Face::Clamped, 1e-6, 0.4);
    let Err(SolverError::Convergence { attempts, .. }) = solve(&s, &opts) else {
        panic!("cold Newton converged at A = 1e-6: the bare start is not needed");
    };
    assert_eq!(
        (attempts[0].method, attempts[0].termination),
        (Scheme::Newton, Termination::Stagnated)
    );
    let sol = solve(&s, &at(0.125, &cache)).unwrap();
    let kinds: Vec<Scheme> = sol.attempts.iter().map(|a| a.method).collect();
    assert_eq!(kinds, [Scheme::BareStart, Scheme::Newton]);
    // method newton takes the bare start too
    opts.params = Default::default();
    let sol = solve(&s, &opts).unwrap();
    assert_eq!(sol.attempts.last().unwrap().method, Scheme::Newton);
}

#[test]
fn a_coating_below_rounding_gives_the_bare_solution() {
    let cache = KernelCache::new();
    let bare = solve(&scene(Face::Sliding, 0.0, 0.4), &at(0.0625, &cache)).unwrap();
    for a in [1e-300, 5e-324] {
        let sol = solve(&scene(Face::Sliding, a, 0.4), &at(0.0625, &cache)).unwrap();
        assert_eq!(sol.pressure, bare.pressure, "A = {a:e}");
        assert_eq!(sol.attempts.last().unwrap().method, Scheme::BareStart);
    }
}

#[test]
fn a_compliance_whose_pressures_underflow_is_rejected() {
    let cache = KernelCache::new();
    // (0.05 / 1e300)^(1/0.4) underflows; 1e100 does not
    let r = solve(&scene(Face::Sliding, 1e300, 0.4), &at(0.125, &cache));
    assert!(
        matches!(
            r,
            Err(SolverError::InvalidInput {
                name: "compliance",
                ..
            })
        ),
        "{r:?}"
    );
    let sol = solve(&scene(Face::Sliding, 1e100, 0.4), &at(0.125, &cache)).unwrap();
    assert!(sol.force > 0.0 && sol.force < 1e-250);
}

#[test]
fn force_control_with_a_stiff_coating() {
    // The force of the bare scene at delta = 0.05: the stiff scenes need a
    // slightly larger delta, tending to 0.05 as A -> 0.
    let cache = KernelCache::new();
    let opts = at(1.0 / 16.0, &cache);
    let bare = solve(&scene(Face::Clamped, 0.0, 0.4), &opts).unwrap();
    let mut last = f64::INFINITY;
    for a in [1e-3, 3e-4, 1e-5, 1e-7] {
        let mut s = scene(Face::Clamped, a, 0.4);
        s.load = Load::Force {
            force: bare.force,
            center: None,
        };
        let sol = solve(&s, &opts).unwrap_or_else(|e| panic!("A = {a:e}: {e}"));
        assert!((sol.force / bare.force - 1.0).abs() <= 1e-9, "A = {a:e}");
        let excess = sol.delta - 0.05;
        assert!(
            excess > 0.0 && excess < last,
            "A = {a:e}: delta {}",
            sol.delta
        );
        last = excess;
    }
    assert!(last < 1e-6, "delta - 0.05 = {last:e} at A = 1e-7");
}

#[test]
fn tolerance_driven_stiff_solve_meets_its_tolerance() {
    // Against a fixed-h solve two halvings finer than where the refinement stopped.
    let cache = KernelCache::new();
    let s = scene(Face::Sliding, 3e-4, 0.4);
    let opts = SolveOptions {
        tol: 1e-3,
        cache: cache.clone(),
        ..Default::default()
    };
    let sol = solve(&s, &opts).unwrap();
    assert!(sol.error_estimate <= 1e-3, "{}", sol.error_estimate);
    let fine = solve(&s, &at(sol.h / 4.0, &cache)).unwrap();
    let actual = (sol.force / fine.force - 1.0).abs();
    eprintln!(
        "h {} P {} estimate {:e}, against h/4: {actual:e}",
        sol.h, sol.force, sol.error_estimate
    );
    assert!(actual <= 1e-3, "{actual:e}");
    assert!(
        sol.error_estimate >= actual / 2.0,
        "{:e} vs {actual:e}",
        sol.error_estimate
    );
}

#[test]
fn stiff_solves_are_the_same_on_one_and_two_threads() {
    // The bare start, the spectral preconditioner and Newton, above the
    // work threshold at h = 1/32.
    let s = scene(Face::Clamped, 1e-4, 0.4);
    let run = |par: Par| {
        let opts = SolveOptions {
            par,
            ..at(1.0 / 32.0, &KernelCache::new())
        };
        rayon::ThreadPoolBuilder::new()
            .num_threads(2)
            .build()
            .unwrap()
            .install(|| solve(&s, &opts).unwrap())
    };
    let (seq, par) = (run(Par::Seq), run(Par::Rayon));
    assert_eq!(seq.attempts.first().unwrap().method, Scheme::BareStart);
    assert_eq!(seq.pressure, par.pressure);
    assert_eq!(seq.force, par.force);
}
