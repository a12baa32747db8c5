//! `K_*` on thin wedges (down to `ALPHA_MIN`, `FREE_ALPHA_MIN`), beside the
//! special apertures where a layer of width `~|sin b|` or `~|cos b|` forms in
//! the `t`-integral of the Fredholm kernel, and near the edge (radii ~0.01
//! against `dz ~ 2`, where the `s`-quadrature switches to the softplus map).

use std::f64::consts::PI;
use wedgecontact_kernel::wedge::{Face, Wedge, WedgeOptions};
use wedgecontact_kernel::Par;

/// The points of the self-convergence table: `r` close to `x` with small
/// `dz` is where a truncated `s` or `u` range shows first.
/// `dz = 4 r` at `(0.5, 0.5, 2)`: where the log map in `s` lost its tolerance
/// (high orders against the growth of `cos(dz s)` in its strip).
const POINTS: [(f64, f64, f64); 5] = [
    (1.0, 1.0, 0.0),
    (0.5, 0.5, 0.2),
    (1.2, 0.8, 1.0),
    (0.6, 1.4, 0.3),
    (0.5, 0.5, 2.0),
];

fn values(face: Face, alpha: f64, tol: f64, pts: &[(f64, f64, f64)]) -> Vec<f64> {
    let w = Wedge::with_options(alpha, 0.3, face, WedgeOptions { tol }).unwrap();
    let r: Vec<f64> = pts.iter().map(|p| p.0).collect();
    let x: Vec<f64> = pts.iter().map(|p| p.1).collect();
    let dz: Vec<f64> = pts.iter().map(|p| p.2).collect();
    w.k_star_batch(&r, &x, &dz, Par::Rayon).unwrap()
}

/// Largest `|a - b| (r + x)`.
fn scaled_gap(a: &[f64], b: &[f64], pts: &[(f64, f64, f64)]) -> f64 {
    a.iter()
        .zip(b)
        .zip(pts)
        .map(|((a, b), p)| (a - b).abs() * (p.0 + p.1))
        .fold(0.0, f64::max)
}

#[test]
fn self_convergence_in_tol_on_thin_wedges() {
    // Default tol (1e-10) against 1e-12: the promise is 1e-8 relative to
    // 1/(r + x); measured ~1.5e-10 (before the s-range followed the largest
    // order u, 6e-4 at alpha = 0.2, clamped; with the log map in s, 3.8e-8 at
    // (0.5, 0.5, 2), clamped 0.1, and 1.2e-7, clamped 0.5).
    let cases = [
        (Face::Sliding, 0.1),
        (Face::Sliding, 0.3),
        (Face::Clamped, 0.1),
        (Face::Clamped, 0.2),
        (Face::Clamped, 0.5),
        (Face::Free, 0.2),
        (Face::Free, 0.3),
        (Face::Free, 0.6),
    ];
    for (face, alpha) in cases {
        let d = values(face, alpha, 1e-10, &POINTS);
        let f = values(face, alpha, 1e-12, &POINTS);
        let gap = scaled_gap(&d, &f, &POINTS);
        eprintln!("self-convergence {face} alpha = {alpha}: {gap:.2e}");
        assert!(gap < 1e-9, "{face} alpha = {alpha}: {gap:e}");
    }
}

/// `K_*` at `alpha0 - eps` predicted by the cubic through `alpha0 - k delta`,
/// `k = 1..4` (one-sided: the layer's weight is `~|sin b|`, smooth on each
/// side), from values at tol 1e-13 (the weights 4, -6, 4, -1 amplify their
/// errors 15 times).
fn extrapolated(face: Face, alpha0: f64, eps: f64, pts: &[(f64, f64, f64)]) -> Vec<f64> {
    // delta = 1e-5: K_* has weak singularities at alpha0 (terms like
    // d^2 ln d, d = alpha0 - alpha, from the layer; with delta = 2e-3 the
    // cubic missed them by 2e-9 for B at pi/4), left at ~delta^2 here, while
    // the layers at alpha0 - k delta (width ~1e-5) still need the grading.
    let delta = 1e-5;
    let xs: Vec<f64> = (1..=4).map(|k| -(k as f64) * delta).collect();
    let vals: Vec<Vec<f64>> = xs
        .iter()
        .map(|&x| values(face, alpha0 + x, 1e-13, pts))
        .collect();
    let at = -eps;
    (0..pts.len())
        .map(|p| {
            (0..4)
                .map(|k| {
                    let l: f64 = (0..4)
                        .filter(|&m| m != k)
                        .map(|m| (at - xs[m]) / (xs[k] - xs[m]))
                        .product();
                    l * vals[k][p]
                })
                .sum()
        })
        .collect()
}

#[test]
fn thin_layer_beside_the_special_apertures() {
    // A near pi/2, B near pi/4 and pi/2, C near pi/2, pi and 2 pi: the
    // Lorentzian layer of sh(pi t) g(t) has width ~1e-7 there. Unresolved,
    // one piece of K_* was off by 8e-8 (A at pi/2 - 1e-7, (1, 1, 0): the
    // previous route gave 0.5 + 2.15e-8, this one 0.5 + 4.0e-8).
    let pts = [(1.0, 1.0, 0.0), (0.6, 1.4, 0.5)];
    let cases = [
        (Face::Sliding, PI / 2.0),
        (Face::Clamped, PI / 4.0),
        (Face::Clamped, PI / 2.0),
        (Face::Free, PI / 2.0),
        (Face::Free, PI),
        (Face::Free, 2.0 * PI),
    ];
    let eps = 1e-7;
    for (face, alpha0) in cases {
        let direct = values(face, alpha0 - eps, 1e-10, &pts);
        let smooth = extrapolated(face, alpha0, eps, &pts);
        let gap = scaled_gap(&direct, &smooth, &pts);
        assert!(
            gap < 1e-9,
            "{face} alpha0 = {alpha0}: {gap:e} ({direct:?} vs {smooth:?})"
        );
    }
}

#[test]
fn continuous_across_the_former_limits() {
    // The previous route (kernel of main before the thin-wedge work: tol
    // 1e-10 for A at 0.135, the only tol it accepted there; tol 1e-13 for B
    // at 0.2, where it converged, since at 0.135 its tol 1e-10 value is itself
    // 2e-9 off; tol 1e-13 for C at 0.61) at points with r far from x or dz
    // large, where it had converged (A: within 2e-11 of an independent
    // evaluation; B, C: within 4e-12 between its tol 1e-12 and 1e-13). At
    // (1, 1, 0) it had not (off by 3.5e-3 for A at 0.13, 1.6e-8 between its
    // own tol 1e-12 and 1e-13 for C at 0.61): the new route is the fix there.
    let pts = [(0.6, 1.4, 0.3), (0.5, 1.5, 1.0), (1.3, 0.55, 1.2)];
    let before = [
        (
            Face::Sliding,
            0.135,
            [
                -9.830934786978398e-1,
                -5.712741085467081e-1,
                -5.739712154359251e-1,
            ],
        ),
        (
            Face::Clamped,
            0.2,
            [
                -1.17093124808116e0,
                -7.071485163190999e-1,
                -7.067079613719932e-1,
            ],
        ),
        (
            Face::Free,
            0.61,
            [3.41117687392191e1, 2.935928062268318e1, 3.012787952322338e1],
        ),
    ];
    for (face, alpha, old) in before {
        let new = values(face, alpha, 1e-10, &pts);
        let gap = scaled_gap(&new, &old, &pts);
        assert!(gap < 1e-9, "{face} {alpha}: {gap:e} ({new:?} vs {old:?})");
    }
}

#[test]
fn near_the_edge_the_softplus_map_agrees_with_the_log_map() {
    // Radii 0.01-0.05 with dz up to 2: the softplus map (~1,600 s-nodes at
    // 90 degrees) against its own tol 1e-12, and against the log map
    // (~17,600 nodes) where that one converges (the wide apertures; at
    // alpha = 0.3, B, it is off by 3e-7 at (0.015, 0.012, 2) and moves by 1e-6
    // between its tol 1e-10, 1e-12 and 1e-13, while the softplus map stays
    // within 2e-10). Previous route at tol 1e-12 (B at 90 degrees, nu = 0.3),
    // (0.01, 0.01, 0): -59.37939503504481 = 100 K_*(1, 1, 0) (homogeneity).
    let pts = [
        (0.01, 0.01, 0.0),
        (0.01, 0.3, 0.5),
        (0.02, 0.05, 1.9),
        (0.01, 1.0, 0.1),
        (0.015, 0.012, 2.0),
    ];
    let (r, x, dz): (Vec<f64>, Vec<f64>, Vec<f64>) = (
        pts.iter().map(|p| p.0).collect(),
        pts.iter().map(|p| p.1).collect(),
        pts.iter().map(|p| p.2).collect(),
    );
    for (face, alpha, log_converges) in [
        (Face::Clamped, PI / 2.0, true),
        (Face::Free, PI / 2.0, true),
        (Face::Sliding, 1.2, true),
        (Face::Clamped, 0.3, false),
    ] {
        let w = Wedge::new(alpha, 0.3, face).unwrap();
        let new = w.k_star_batch(&r, &x, &dz, Par::Rayon).unwrap();
        let fine = values(face, alpha, 1e-12, &pts);
        let g_fine = scaled_gap(&new, &fine, &pts);
        assert!(g_fine < 1e-9, "{face} {alpha}: {g_fine:e}");
        let log = w.clone().with_log_s_map();
        assert!(w.s_nodes(&r, &dz) * 4 < log.s_nodes(&r, &dz));
        if log_converges {
            let old = log.k_star_batch(&r, &x, &dz, Par::Rayon).unwrap();
            let g_old = scaled_gap(&new, &old, &pts);
            assert!(g_old < 1e-9, "{face} {alpha}: {g_old:e}");
        }
    }
    let w = Wedge::new(PI / 2.0, 0.3, Face::Clamped).unwrap();
    let k = w.k_star(0.01, 0.01, 0.0).unwrap();
    assert!((k + 59.37939503504481).abs() * 0.02 < 1e-9, "{k}");
}
