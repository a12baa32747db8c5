//! `K~_{iu}(x) = e^{pi u/2} K_{iu}(x)` for whole Bessel rows at small `x`: the
//! ascending series with its phase split off, so that one order `u` costs a
//! constant (its `Gamma` phase) plus a `sin_cos` and a few terms per `x`.
//!
//! | region | method |
//! |---|---|
//! | `u >= U_MIN` and `0 < x <= X_MAX`, or `x <= u` and `x^2 <= 16 u` ([`covers`]) | this file |
//! | elsewhere | `crate::bessel::k_imag_scaled_unchecked` |
//!
//! Formula (DLMF 10.27.3, 10.25.2 with `nu = i u`):
//! `K_{iu}(x) = -pi Im I_{iu}(x) / sh(pi u)`, `I_{iu}(x) = (x/2)^{iu} S_u(x) / Gamma(1 + i u)`,
//! `S_u(x) = sum_k (x^2/4)^k / (k! (1 + i u)_k)`, hence
//! `K~_{iu}(x) = Im[ A_u e^{i (u ln(x/2) + phi_u)} S_u(x) ]` with
//! `A_u = sqrt(2 pi / (u (1 - e^{-2 pi u})))`, `phi_u = pi - arg Gamma(1 + i u)`.
//! `arg Gamma(1 + i u)` by Stirling's series (DLMF 5.11.1, through `B_12`) at
//! `11 + i u` and the recurrence down to `1 + i u`: absolute error ~1e-16 of a
//! phase of size `u ln u`. Both factors are bounded by `A_u` (the envelope
//! `sqrt(2 pi / u)`), there is no cancellation for `u >= 1` (for small `u`,
//! `A_u ~ 1/u` and the `Im` cancels: left to the general routine), and for
//! `x <= 1` the series terms fall below 1e-17 within 9 terms. Below the turning
//! point (`x <= u`) with `x^2 <= 16 u` the term ratio is about `-i x^2 / (4 k u)`:
//! the terms peak near `e^{x^2 / (4u)} <= e^4` while the sum stays of order one,
//! so at most ~1e-14 of the envelope is lost to cancellation, within ~35 terms.
//! On thin wedges (orders up to `u ~ 12 / alpha`) this moves most of the rows'
//! evaluations at `x > 1` off the general routine. The phase
//! `u ln(x/2)` is rounded in double precision (the general routine keeps it in
//! double-double): error relative to the envelope ~`1e-16 u (|ln(x/2)| + ln u)`,
//! measured 1.3e-12 at `u = 300, x = 1e-12`, against `crate::bessel` in the
//! tests. In `K_*` the large orders carry the weight `e^{-b u}` of `Q`, so
//! this stays far below the kernel tolerance.

use std::f64::consts::PI;

/// Smallest order handled here.
pub(crate) const U_MIN: f64 = 1.0;
/// Largest argument handled here.
pub(crate) const X_MAX: f64 = 1.0;

/// True where [`Order::eval_with_phase`] is used for `K~_{iu}(x)` (`u >= U_MIN`).
#[inline]
pub(crate) fn covers(u: f64, x: f64) -> bool {
    x <= X_MAX || (x <= u && x * x <= 16.0 * u)
}

/// `arg Gamma(1 + i u)` (the continuous branch, 0 at `u = 0`).
pub(crate) fn arg_gamma_1_plus_iu(u: f64) -> f64 {
    // arg Gamma(1 + iu) = arg Gamma(11 + iu) - sum_{k=1}^{10} atan(u / k).
    let shift: f64 = (1..=10).map(|k| (u / k as f64).atan()).sum();
    let a = 11.0;
    // Im[(w - 1/2) ln w - w + sum_k B_2k / (2k (2k-1) w^{2k-1})], w = a + iu.
    let (lnr, th) = (0.5 * (a * a + u * u).ln(), u.atan2(a));
    let mut im = (a - 0.5) * th + u * lnr - u;
    // 1 / w^{2k-1}: Im of the powers of 1/w.
    let coef = [
        1.0 / 12.0,
        -1.0 / 360.0,
        1.0 / 1260.0,
        -1.0 / 1680.0,
        1.0 / 1188.0,
        -691.0 / 360360.0,
    ];
    let r2 = a * a + u * u;
    let (inv_re, inv_im) = (a / r2, -u / r2);
    let (inv2_re, inv2_im) = (inv_re * inv_re - inv_im * inv_im, 2.0 * inv_re * inv_im);
    let (mut p_re, mut p_im) = (inv_re, inv_im);
    for c in coef {
        im += c * p_im;
        let t = p_re * inv2_re - p_im * inv2_im;
        p_im = p_re * inv2_im + p_im * inv2_re;
        p_re = t;
    }
    im - shift
}

/// The per-order constants of the series route.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Order {
    u: f64,
    amp: f64,
    phase: f64,
}

impl Order {
    pub(crate) fn new(u: f64) -> Self {
        let amp = (2.0 * PI / (u * -(-2.0 * PI * u).exp_m1())).sqrt();
        Order {
            u,
            amp,
            phase: PI - arg_gamma_1_plus_iu(u),
        }
    }

    /// `K~_{iu}(x)` where [`covers`]`(u, x)` (and `u >= U_MIN`), `ln_half_x = ln(x / 2)`.
    #[cfg(test)]
    pub(crate) fn eval(&self, x: f64, ln_half_x: f64) -> f64 {
        self.eval_with_phase(x, (self.u * ln_half_x + self.phase).sin_cos())
    }

    /// `K~_{iu}(x)` (as `eval` in the tests) given `(sin, cos)` of its phase `u ln(x/2) + phi_u`
    /// (see [`Order::phase`]: a grid shares the `ln s` part between radii).
    #[inline]
    pub(crate) fn eval_with_phase(&self, x: f64, (sn, cs): (f64, f64)) -> f64 {
        let w = 0.25 * x * x;
        // S = sum_k t_k, t_k = t_{k-1} w / (k (k + i u)).
        let (mut s_re, mut s_im) = (1.0f64, 0.0f64);
        let (mut t_re, mut t_im) = (1.0f64, 0.0f64);
        let mut k = 1.0;
        while t_re.abs() + t_im.abs() > 1e-17 {
            // t * w / (k (k + iu)) = t * w (k - iu) / (k (k^2 + u^2))
            let f = w / (k * (k * k + self.u * self.u));
            let (a, b) = (f * k, -f * self.u);
            let re = t_re * a - t_im * b;
            t_im = t_re * b + t_im * a;
            t_re = re;
            s_re += t_re;
            s_im += t_im;
            k += 1.0;
        }
        self.amp * (sn * s_re + cs * s_im)
    }

    /// `phi_u = pi - arg Gamma(1 + iu)`, the constant of the phase.
    pub(crate) fn phase(&self) -> f64 {
        self.phase
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bessel::k_imag_scaled_unchecked;

    #[test]
    fn series_rows_agree_with_the_bessel_module() {
        let mut worst = 0.0f64;
        let mut at = (0.0, 0.0, 0.0);
        for iu in 0..60 {
            let u = U_MIN + 5.0 * iu as f64 + 0.37 * (iu % 7) as f64;
            let o = Order::new(u);
            // x from 1e-12 up to the edge of the region, 4 sqrt(u) or u.
            let x_top = X_MAX.max(u.min(4.0 * u.sqrt()) * (1.0 - 1e-12));
            for ix in 0..120 {
                let x = x_top * 10f64.powf(-(12.0 + x_top.log10()) * ix as f64 / 119.0);
                assert!(covers(u, x));
                let a = o.eval(x, (0.5 * x).ln());
                let b = k_imag_scaled_unchecked(u, x);
                // Error relative to the envelope sqrt(2 pi) / (u^2 - x^2)^{1/4}.
                let env = (2.0 * PI).sqrt() / (u * u - x * x).max(1.0).powf(0.25);
                // The phase u ln(x/2) - arg Gamma(1 + iu) is rounded in double:
                // ~1e-16 u (|ln(x/2)| + ln u + 1) absolute; the terms peak
                // near e^{x^2/(4u)} (at most e^4) of the sum.
                let peak = (0.25 * x * x / u).exp().max(1.0);
                let allowed = (1e-14 + 6e-16 * u * ((0.5 * x).ln().abs() + u.ln() + 1.0)) * peak;
                let e = (a - b).abs() / env / allowed;
                if e > worst {
                    worst = e;
                    at = (u, x, (a - b).abs() / env);
                }
            }
        }
        assert!(
            worst < 1.0,
            "worst {worst:e} of the allowed error at {at:?}"
        );
    }

    #[test]
    fn gamma_phase_matches_known_values() {
        // arg Gamma(1 + i) = -0.3016403204675331 (mpmath: im(loggamma(1+1j))).
        assert!((arg_gamma_1_plus_iu(1.0) + 0.301_640_320_467_533_1).abs() < 1e-15);
        // Stirling check at large u: arg Gamma(1 + iu) ~ u ln u - u + pi/4 + ...
        let u = 1e3_f64;
        let approx = u * u.ln() - u + PI / 4.0 - 1.0 / (12.0 * u);
        assert!((arg_gamma_1_plus_iu(u) - approx).abs() < 1e-9);
    }
}
