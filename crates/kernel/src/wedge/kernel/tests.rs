//! Unit tests of `Wedge`: the first line of (3.1)/(3.4) by identity I1
//! against the double integral over `u` and `s`.

use super::*;
use crate::bessel::k_imag_scaled_unchecked;
use crate::quadrature::gauss_legendre;
use std::f64::consts::PI;

/// The first line of (3.1)/(3.4) the long way: the double integral over
/// `u` and `s` of the Bessel products, with no use of identity I1.
fn first_line_by_bessel_route(w: &Wedge, r: f64, x: f64, dz: f64) -> f64 {
    let modes = Mode::of(w.face(), w.alpha(), w.nu());
    // The u integrand decays like e^{-b u}: to b u = 30 (at least 16), 25 nodes per unit.
    let u_max = (30.0 / modes[0].rate()).max(16.0);
    let (u, wu) = gauss_legendre((25.0 * u_max) as usize, 0.0, u_max);
    let sg = SGrid::new(r + x, dz, modes[0].rate(), 1e-11, u_max, false);
    let mut total = 0.0;
    for (&u, &wu) in u.iter().zip(&wu) {
        let wm = if modes.len() == 1 {
            modes[0].w(u)
        } else {
            0.5 * (modes[0].w(u) - modes[1].w(u))
        };
        // sh(pi u) [W - cth(pi u)] K K  =  (1 - e^{-2 pi u})/2 [W - cth] K~ K~.
        let c = 0.5 * (1.0 - (-2.0 * PI * u).exp()) * (wm - 1.0 / (PI * u).tanh());
        let s_int = sg.integrate(
            |k| {
                let s = sg.node(k);
                k_imag_scaled_unchecked(u, s * x) * k_imag_scaled_unchecked(u, s * r)
            },
            dz,
        );
        total += wu * c * s_int;
    }
    4.0 / (PI * PI) * total
}

#[test]
fn bessel_route_and_conical_route_agree() {
    for (face, alpha) in [
        (Face::Clamped, PI / 2.0),
        (Face::Free, PI / 2.0),
        (Face::Sliding, 1.2),
    ] {
        let w = Wedge::new(alpha, 0.3, face).unwrap();
        for (r, x, dz) in [(1.0, 1.0, 0.0), (0.6, 1.4, 0.5), (0.8, 1.1, 1.5)] {
            let a = w.k_star_first_line(r, x, dz);
            let b = first_line_by_bessel_route(&w, r, x, dz);
            assert!((a - b).abs() < 2e-12, "{face:?} ({r},{x},{dz}): {a} vs {b}");
        }
    }
}

#[test]
fn bessel_route_and_conical_route_agree_on_thin_wedges() {
    // Thin wedges: h(u) varies on the scale 1/b, omega and F1 on the scale b.
    for (face, alpha) in [
        (Face::Sliding, 0.3),
        (Face::Clamped, 0.2),
        (Face::Free, 0.4),
    ] {
        let w = Wedge::new(alpha, 0.3, face).unwrap();
        for (r, x, dz) in [(1.0, 1.0, 0.0), (0.6, 1.4, 0.3), (0.5, 0.5, 0.2)] {
            let a = w.k_star_first_line(r, x, dz);
            let b = first_line_by_bessel_route(&w, r, x, dz);
            let err = (a - b).abs() * (r + x);
            assert!(err < 1e-9, "{face:?} {alpha} ({r},{x},{dz}): {a} vs {b}");
        }
    }
}
