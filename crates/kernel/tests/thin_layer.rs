//! The thin-layer limit of Problem B (face `phi = 0` clamped) as `alpha -> 0`.
//!
//! Units (spec sections 2, 4). The loaded face `phi = alpha` sinks by
//! `-u_phi = (1 / (2 pi theta)) Int K q dS`, `theta = G / (1 - nu)`,
//! `K = 1/R + K_*`; with the dimensionless pressure `q* = q / (2 pi theta)` the
//! displacement is `w = Int (1/R + K_*) q* dS` (the solver's `C = C_R + C_*`
//! applied to `q*`).
//!
//! Thin layer. At `r` the wedge is a layer of thickness `t = alpha r` bonded to
//! a rigid base. Under a pressure varying on a scale much larger than `t`
//! (frictionless top) it is in uniaxial strain: `u = q t (1 - 2 nu) / (2 G (1 - nu))`.
//! With `q = 2 pi theta q*` and `G = theta (1 - nu)`:
//!
//! ```text
//! w -> c(nu) alpha r q*,   c(nu) = pi (1 - 2 nu) / (1 - nu)^2       (alpha -> 0)
//! ```
//!
//! (`c = pi` at `nu = 0`, `2.5646` at `nu = 0.3`, `0` at `nu = 1/2`.)
//!
//! Exact at every aperture. A uniform pressure on the whole face is a
//! plane-strain wedge problem with displacements homogeneous of degree 1 in
//! `r`: Airy function `r^2 (A + C cos 2 phi + D sin 2 phi)` (a `B phi` term
//! violates compatibility), no shear and `sigma_phiphi = -p` on `phi = alpha`,
//! `u_r = u_phi = 0` on `phi = 0` (a rigid rotation fixes `u_phi`). It gives
//! `C = (1 - 2 nu) A`, `D = C tan 2 alpha`, `-u_phi(r, alpha) = r p (1 - 2 nu) sin 2 alpha / (2 G (1 - 2 nu + cos 2 alpha))`,
//! so the moment of the kernel over the face is
//!
//! ```text
//! M0(r) = Int_{x > 0} Int_y K(r, 0; x, y) dx dy = m r,
//! m(alpha, nu) = pi (1 - 2 nu) sin 2 alpha / ((1 - nu) (1 - 2 nu + cos 2 alpha))
//!              = c(nu) alpha (1 + (1 / (1 - nu) - 2/3) alpha^2 + O(alpha^4)),
//! ```
//!
//! valid while `1 - 2 nu + cos 2 alpha > 0` (beyond it the Williams exponent
//! of the clamped-free wedge falls below 1 and `M0` diverges). The thin-layer
//! constant is its limit: `m / alpha -> c(nu)` with an `O(alpha^2)` error
//! (the taper of the layer). At `nu = 1/2` the state is hydrostatic
//! (`sigma = -p I`, no strain) and `M0 = 0` at every aperture: the leading
//! thin-layer term vanishes, exactly.
//! The next order there is the bonded layer's squeeze film: under a bump of
//! width `b`, `w / (t q*) -> (16 pi / 3) (t / b)^2` (derived at its test).
//!
//! The integral is local: `1/R + K_*` decays on the scale `t` near the point
//! and like a power of `x` where the layer has grown thick (`x ~ 1/alpha`),
//! so the box `|x - r|, |y| < k t` must grow with `alpha` (at `alpha = 0.2`
//! the box `64 t` still misses 2.4e-4 in `M0` at `nu = 1/2`; at `nu = 0.3`,
//! `16 t` misses 8e-5). The uniform load is the limit of a wide bump; unlike a
//! bump (which needs `t << width << r` and has no closed form) it has an exact
//! value at every aperture. Quadrature: Gauss-Legendre on panels
//! graded from the point (first width `t`, then doubling), the `1/R` part over
//! the rectangle in closed form, so `K_*` (smooth for `r, x > 0`) is the only
//! sampled term and its cancellation of the divergent `Int 1/R` is what is
//! tested. A sign error in `K_*`, a swapped face or a wrong normalisation
//! changes `M0` at order 1 (the box's `Int 1/R` alone is ~`8 k t ln(1 + sqrt 2)`).

use std::f64::consts::PI;
use wedgecontact_kernel::quadrature::gauss_legendre;
use wedgecontact_kernel::wedge::{Face, Wedge, WedgeOptions};
use wedgecontact_kernel::Par;

/// Gauss-Legendre nodes per panel (4 under-resolve the doubling panels: off
/// by 5e-5 at `alpha = 0.2`, `nu = 1/2`, box `256 t`; 6 and 8 agreed to 2e-9
/// on the finer panels of a first layout).
const NODES: usize = 6;

/// Panels from `c` towards `end`: first width `t`, then each as wide as its distance from `c`.
fn panels(c: f64, t: f64, end: f64) -> Vec<(f64, f64)> {
    let sign = (end - c).signum();
    let (mut out, mut a, mut w) = (Vec::new(), c, t);
    loop {
        let b = a + sign * w;
        if (b - end) * sign >= 0.0 {
            out.push((a.min(end), a.max(end)));
            return out;
        }
        out.push((a.min(b), a.max(b)));
        a = b;
        w = w.max((a - c).abs());
    }
}

fn nodes(p: &[(f64, f64)]) -> (Vec<f64>, Vec<f64>) {
    let (mut x, mut w) = (Vec::new(), Vec::new());
    for &(a, b) in p {
        let (xi, wi) = gauss_legendre(NODES, a, b);
        x.extend(xi);
        w.extend(wi);
    }
    (x, w)
}

/// `Int_0^U Int_0^V du dv / sqrt(u^2 + v^2)`, `U, V > 0`.
fn inv_r_quadrant(u: f64, v: f64) -> f64 {
    u * (v / u).asinh() + v * (u / v).asinh()
}

/// `Int (1/R + K_*)(1, x, dz) dx ddz` over `[x_lo, 1 + k t] x [-k t, k t]`, `t = alpha`:
/// `M0(1)` truncated to a box of `k` layer thicknesses around the point.
fn moment(w: &Wedge, x_lo: f64, k: f64) -> f64 {
    moments(w, x_lo, &[k])[0]
}

/// [`moment`] for nested boxes `ks` (powers of 2, so that every box edge is a
/// panel edge), from one batch of `K_*` on the largest.
fn moments(w: &Wedge, x_lo: f64, ks: &[f64]) -> Vec<f64> {
    let t = w.alpha();
    let e = t * ks.iter().cloned().fold(0.0, f64::max);
    let mut px = panels(1.0, t, x_lo);
    px.extend(panels(1.0, t, 1.0 + e));
    let (xs, wx) = nodes(&px);
    let (zs, wz) = nodes(&panels(0.0, t, e));
    let n = zs.len();
    let r = vec![1.0; xs.len() * n];
    let x: Vec<f64> = xs.iter().flat_map(|&x| std::iter::repeat_n(x, n)).collect();
    let dz: Vec<f64> = (0..xs.len()).flat_map(|_| zs.iter().cloned()).collect();
    let ks_values = w.k_star_batch(&r, &x, &dz, Par::Rayon).unwrap();
    ks.iter()
        .map(|&k| {
            let e = k * t;
            let k_star: f64 = (0..ks_values.len())
                .filter(|&p| x[p] < 1.0 + e && dz[p] < e)
                .map(|p| wx[p / n] * wz[p % n] * ks_values[p])
                .sum();
            let one_over_r = inv_r_quadrant(1.0 - x_lo, e) + inv_r_quadrant(e, e);
            2.0 * (k_star + one_over_r)
        })
        .collect()
}

/// `m(alpha, nu) = M0(r) / r` of the plane-strain wedge (header).
fn exact_m(alpha: f64, nu: f64) -> f64 {
    let b = 2.0 * alpha;
    PI * (1.0 - 2.0 * nu) * b.sin() / ((1.0 - nu) * (1.0 - 2.0 * nu + b.cos()))
}

/// The thin-layer constant `c(nu)` (header).
fn c_layer(nu: f64) -> f64 {
    PI * (1.0 - 2.0 * nu) / (1.0 - nu).powi(2)
}

fn wedge(alpha: f64, nu: f64) -> Wedge {
    Wedge::with_options(alpha, nu, Face::Clamped, WedgeOptions { tol: 1e-9 }).unwrap()
}

#[test]
fn limit_formula_is_the_thin_layer_constant() {
    // The closed form against its own expansion: m / alpha -> c(nu), error O(alpha^2).
    for nu in [0.0, 0.3] {
        for alpha in [0.05, 0.1, 0.2] {
            let ratio = exact_m(alpha, nu) / alpha / c_layer(nu);
            let second = (1.0 / (1.0 - nu) - 2.0 / 3.0) * alpha * alpha;
            assert!((ratio - 1.0 - second).abs() < alpha.powi(4), "{nu} {alpha}");
        }
    }
    assert_eq!(exact_m(0.1, 0.5), 0.0);
}

#[test]
fn incompressible_layer_carries_uniform_pressure_hydrostatically() {
    // nu = 1/2: no Psi line, so large boxes are cheap. Measured M0 / alpha:
    // alpha 0.05: 1.7e-7 (box 256 t), 0.1: 9e-8 (256 t), 0.2: 1.7e-6 (1024 t;
    // 2.4e-4 at 64 t, 6.6e-6 at 256 t: the thick part of the wedge, x ~ 1/alpha).
    // Against c(0.3) = 2.56 and the box's Int 1/R ~ 7 k t.
    for (alpha, k) in [(0.05, 256.0), (0.1, 256.0), (0.2, 1024.0)] {
        let m0 = moment(&wedge(alpha, 0.5), 0.01, k);
        eprintln!(
            "nu 0.5, alpha {alpha}, box {k} t: M0 / alpha = {:.2e}",
            m0 / alpha
        );
        assert!((m0 / alpha).abs() < 1e-5, "alpha {alpha}: M0 = {m0:e}");
    }
}

#[test]
fn compressible_layer_meets_the_plane_strain_wedge() {
    // nu = 0.3, alpha = 0.2: m / alpha = 2.6459 against c = 2.5646 (the
    // O(alpha^2) taper term, +3.2 %). The box error falls like k^-2.8 (the far
    // field of the clamped wedge): measured (tol 1e-10, 8 nodes, first panel
    // t/2) 9.7e-4 at 8 t, 3.4e-4 at 12 t, 1.5e-4 at 16 t.
    let (alpha, nu) = (0.2, 0.3);
    let m = exact_m(alpha, nu);
    let e = moments(&wedge(alpha, nu), 0.02, &[8.0, 16.0]);
    let (e8, e16) = (e[0] / m - 1.0, e[1] / m - 1.0);
    eprintln!("nu {nu}, alpha {alpha}: M0 / m - 1 = {e8:.2e} (box 8 t), {e16:.2e} (16 t)");
    assert!(e16.abs() < 3e-4, "{e16:e}");
    assert!(e16.abs() < 0.5 * e8.abs(), "{e8:e} {e16:e}");
}

#[test]
fn compressible_layer_meets_the_plane_strain_wedge_at_nu_zero() {
    // nu = 0: m / alpha = 3.1843 against c = pi; measured 4.2e-5 at 16 t.
    let (alpha, nu) = (0.2, 0.0);
    let e16 = moment(&wedge(alpha, nu), 0.02, 16.0) / exact_m(alpha, nu) - 1.0;
    eprintln!("nu {nu}, alpha {alpha}: M0 / m - 1 = {e16:.2e} (box 16 t)");
    assert!(e16.abs() < 3e-4, "{e16:e}");
}

#[test]
fn computed_ratio_meets_the_layer_closed_form_at_alpha_0_2() {
    // The smaller variant of the ignored test below, run by default: at
    // alpha = 0.2 only (the Bessel rows at 0.1 cost 5x). Measured
    // M0 / alpha - c = 0.0818 against the closed form's 0.0813 (0.6 %).
    let nu = 0.3;
    let alpha = 0.2;
    let g = moment(&wedge(alpha, nu), 0.02, 16.0) / alpha - c_layer(nu);
    let predicted = exact_m(alpha, nu) / alpha - c_layer(nu);
    eprintln!("M0 / alpha - c: {g:.5} (alpha 0.2) against {predicted:.5}");
    assert!((g / predicted - 1.0).abs() < 0.012, "{g} vs {predicted}");
}

/// About 80 s (the Bessel rows at `alpha = 0.1` cost 5x those at 0.2):
/// `cargo test --workspace --profile test --test thin_layer -- --ignored`.
#[test]
#[ignore]
fn computed_ratio_tends_to_the_layer_constant_like_alpha_squared() {
    // Measured M0 / alpha - c: 0.0818 (alpha 0.2), 0.0198 (0.1), ratio 4.13;
    // M0 / m - 1: 1.5e-4, 1.5e-5 (box 16 t). The closed form gives 0.0813,
    // 0.0197 (its leading term c (1 / (1 - nu) - 2/3) alpha^2: 0.0782, 0.0195).
    let nu = 0.3;
    let gap = |alpha: f64| moment(&wedge(alpha, nu), 0.02, 16.0) / alpha - c_layer(nu);
    let (g2, g1) = (gap(0.2), gap(0.1));
    eprintln!("M0 / alpha - c: {g2:.4} (alpha 0.2), {g1:.4} (0.1)");
    let predicted = |alpha: f64| exact_m(alpha, nu) / alpha - c_layer(nu);
    assert!((g2 / g1 - 4.0).abs() < 0.3, "{g2} {g1}");
    assert!((g1 / predicted(0.1) - 1.0).abs() < 0.01, "{g1}");
}

/// `Int K q dS` at `(1, 0)` (the `1/R` part as `q(1, 0) Int 1/R + Int (q - q(1, 0)) / R`) for the bump `q = exp(-((x-1)^2 + y^2) / b^2)`, box `k t`.
fn bump(w: &Wedge, b: f64, k: f64) -> f64 {
    let t = w.alpha();
    let e = k * t;
    let x_lo = 0.01;
    let mut px = panels(1.0, t, x_lo);
    px.extend(panels(1.0, t, 1.0 + e));
    let (xs, wx) = nodes(&px);
    let (zs, wz) = nodes(&panels(0.0, t, e));
    let n = zs.len();
    let r = vec![1.0; xs.len() * n];
    let x: Vec<f64> = xs.iter().flat_map(|&x| std::iter::repeat_n(x, n)).collect();
    let dz: Vec<f64> = (0..xs.len()).flat_map(|_| zs.iter().cloned()).collect();
    let ksv = w.k_star_batch(&r, &x, &dz, Par::Rayon).unwrap();
    let q = |p: usize| (-((x[p] - 1.0).powi(2) + dz[p] * dz[p]) / (b * b)).exp();
    let s: f64 = (0..ksv.len())
        .map(|p| {
            let rr = ((x[p] - 1.0).powi(2) + dz[p] * dz[p]).sqrt();
            wx[p / n] * wz[p % n] * (ksv[p] * q(p) + (q(p) - 1.0) / rr)
        })
        .sum();
    2.0 * (s + inv_r_quadrant(1.0 - x_lo, e) + inv_r_quadrant(e, e))
}

#[test]
fn incompressible_layer_under_a_bump_squeezes() {
    // nu = 1/2: the uniaxial term vanishes; a bonded incompressible layer
    // with a frictionless top squeezes like a film (flux t^3 / (3 G) grad p),
    // w = -(t^3 / (3 G)) lap p; with p = 2 pi theta q*, theta = 2 G and
    // lap q = -4 / b^2 at the centre of the bump: w / (t q) = (16 pi / 3) (t / b)^2,
    // vanishing like alpha^2. Measured w / (t q) over that prediction:
    // b = 0.5: 0.921 (alpha 0.05), 0.729 (0.1); b = 0.75: 0.997, 0.926 (box
    // 64 t and 256 t agree to 1e-6). At b = 1 (the bump reaches the edge,
    // q = e^-1 at x = 0) it is 1.029, 1.045: not explained here.
    for b in [0.5, 0.75] {
        let ratio = |alpha: f64| bump(&wedge(alpha, 0.5), b, 64.0) / alpha;
        let (r1, r2) = (ratio(0.05), ratio(0.1));
        let gap = |alpha: f64, r: f64| r / (16.0 * PI / 3.0 * (alpha / b).powi(2)) - 1.0;
        let (g1, g2) = (gap(0.05, r1), gap(0.1, r2));
        eprintln!(
            "nu 0.5, bump {b}: w / (t q) = {r1:.4e}, {r2:.4e}; / squeeze - 1 = {g1:.3}, {g2:.3}"
        );
        assert!(r1 > 0.0 && r1 < 0.35 * r2, "faster than alpha: {r1} {r2}");
        assert!(g1.abs() < 0.1 && g1.abs() < 0.5 * g2.abs(), "{g1} {g2}");
    }
}
