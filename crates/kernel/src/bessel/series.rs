//! Power series of `e^{pi nu/2} K_{i nu}(x)` for small `x`.
//!
//! Region (see `mod.rs`): `x <= 1` (any `nu`), or `x < nu` with the terms
//! `|(x^2/4)^k / (k! (1 + i nu)_k)|` growing to at most `SERIES_GROWTH = 20`
//! (roughly `x^2 <~ 12 nu` for large `nu`, all `x < nu` for `nu <~ 12`).
//!
//! Method: `K_{i nu}(x) = -pi Im(I_{i nu}(x)) / sinh(pi nu)` with
//! `I_{i nu}(x) = (x/2)^{i nu} / Gamma(1 + i nu) * S`,
//! `S = sum_k (x^2/4)^k / (k! (1 + i nu)_k)`. With
//! `|1/Gamma(1 + i nu)| = sqrt(sinh(pi nu)/(pi nu))` the scaled function is
//!
//! `Ks = -sqrt(2 pi nu / (1 - e^{-2 pi nu})) [ (sin theta / nu) Re S + cos theta (Im S / nu) ]`,
//! `theta = nu ln(x/2) - arg Gamma(1 + i nu)`,
//!
//! which is regular at `nu = 0` (the `K_0` series): `Im S / nu` is carried by
//! its own recurrence, and `sin theta / nu = (theta / nu) sinc theta` for small
//! `theta`. The phase `theta` (up to ~1.2e6 rad at `nu = 1500`, `x = 5e-324`)
//! is formed in double-double: `nu ln(x/(2 nu)) + nu - pi/4 - stirling(nu)`
//! for `nu >= 10`, and `nu ln(x/2) - arg Gamma(1 + i nu)` with `arg Gamma` by
//! 10 upward shifts and Stirling at `10 + i nu` otherwise.
//!
//! Error: ~1e-16 times the growth of the largest term over the result (<= 20
//! in the region; the `K_0`-like cancellation at `x ~ 1`, `nu ~ 0` gives
//! ~2e-15), plus ~1e-16 * |arg Gamma| (<= 14 rad, f64) for `nu < 10`:
//! measured <= 7e-15 (worst at `5 < nu < 10`, `x` small).
//! Cost: ~165 ns per value on the `scripts/bench_bessel.py` grid, about half
//! in the term loop and a quarter in the double-double `ln` (`dd.rs`). In a
//! batch the term loops of eight points run in lock step, vectorised
//! ([`ks_series_lanes`]; each lane stops where the scalar loop stops, so the
//! bits are the same; one AVX-512 register, or two independent AVX2 chains),
//! the rest being the phase. For `nu >= 10` (and `x / (2 nu) > 1e-300`) the
//! phase is branch-free ([`finish_big`]: double-double `ln` without its
//! checks, reduction mod `2 pi`, `vmath`'s `sin_cos` without fused steps,
//! ~1 ulp against libm's 0.5, far below the `~1e-16 |theta|` of the phase
//! itself), so the eight lanes' phases run as one vector loop with the same
//! bits as a single call (callgrind: 37 % fewer instructions on the series
//! points of the batch); the
//! factors of `nu` alone ([`nu_part`]: `arg Gamma`, nine `atan` at `nu < 10`,
//! or its Stirling sum, and the prefactor) are formed once per run of equal
//! `nu` in a batch (callgrind: 8 % fewer instructions on the series points of
//! the `bench_bessel.py` batch, whose grid repeats each `nu` 500 times).
//! Sources: DLMF 10.25.2, 10.27.4, 10.45, 5.11.1 (Stirling), 5.4.3.

use super::dd::{Dd, LN2, QUARTER_PI};
use super::vmath;

/// `B_{2j} / (2j (2j - 1))`, j = 1..8 (Stirling series for ln Gamma).
const STIRLING: [f64; 8] = [
    1.0 / 12.0,
    -1.0 / 360.0,
    1.0 / 1260.0,
    -1.0 / 1680.0,
    1.0 / 1188.0,
    -691.0 / 360_360.0,
    1.0 / 156.0,
    -3617.0 / 122_400.0,
];

/// `arg Gamma(1 + i nu) / nu` for `0 <= nu < 10` (continuous branch; `-gamma` at 0).
fn arg_gamma_over_nu(nu: f64) -> f64 {
    const M: f64 = 10.0;
    // ln Gamma(1 + i nu) = ln Gamma(M + i nu) - sum_{k=1}^{M-1} ln(k + i nu).
    let atan_over = |y: f64| if y == 0.0 { 1.0 } else { y.atan() / y };
    let mut shift = 0.0;
    for k in 1..10 {
        let k = k as f64;
        shift += atan_over(nu / k) / k;
    }
    let abs2 = M * M + nu * nu;
    // Im[(z - 1/2) ln z - z] / nu for z = M + i nu.
    let main = 0.5 * abs2.ln() - 1.0 + (M - 0.5) * atan_over(nu / M) / M;
    // Im(z^{-m}) / nu via z^{-m} = R_m + i nu Q_m.
    let (c, d) = (M / abs2, 1.0 / abs2);
    let nu2 = nu * nu;
    let (mut r, mut q) = (1.0, 0.0);
    let mut corr = 0.0;
    for (j, &b) in STIRLING.iter().enumerate() {
        let steps = if j == 0 { 1 } else { 2 };
        for _ in 0..steps {
            let rn = c * r + nu2 * d * q;
            let qn = c * q - d * r;
            r = rn;
            q = qn;
        }
        corr += b * q;
    }
    main + corr - shift
}

/// `e^{pi nu/2} K_{i nu}(x)` by the power series (see module docs).
pub(crate) fn ks_series(nu: f64, x: f64) -> f64 {
    let (sre, su) = terms(nu, x);
    finish(nu, x, sre, su, &nu_part(nu))
}

/// `e^{pi nu/2} K_{i nu}(x)` at `LANES` points at once: the term loops run in
/// lock step (independent recurrences, so the CPU overlaps their latency;
/// vectorised), each lane stopping exactly where [`ks_series`] stops, so every
/// value has the same bits as [`ks_series`]'s. `parts[j]` is
/// [`nu_part`]`(nu[j])`, formed by the caller (once per run of equal `nu`).
pub(crate) fn ks_series_lanes(
    nu: &[f64; LANES],
    x: &[f64; LANES],
    parts: &[NuPart; LANES],
) -> [f64; LANES] {
    let (sre, su) = terms_lanes(nu, x);
    finish_lanes(nu, x, &sre, &su, parts)
}

vmath::simd_fn! {
    /// [`finish`] of each lane; where every lane takes [`finish_big`] (the
    /// common case), one loop over the lanes, vectorised.
    fn finish_lanes(
        nu: &[f64; LANES],
        x: &[f64; LANES],
        sre: &[f64; LANES],
        su: &[f64; LANES],
        parts: &[NuPart; LANES],
    ) -> [f64; LANES] {
        if (0..LANES).all(|j| is_big(nu[j], x[j])) {
            let mut out = [0.0; LANES];
            for j in 0..LANES {
                out[j] = finish_big(nu[j], x[j], sre[j], su[j], parts[j].g, parts[j].pref);
            }
            out
        } else {
            std::array::from_fn(|j| finish(nu[j], x[j], sre[j], su[j], &parts[j]))
        }
    }
}

/// Whether [`finish`] takes [`finish_big`] at `(nu, x)`.
#[inline(always)]
fn is_big(nu: f64, x: f64) -> bool {
    nu >= 10.0 && 0.5 * x / nu > 1e-300
}

/// [`finish`] for `nu >= 10`, `x / (2 nu) > 1e-300`: branch-free and without
/// fused operations, so that a loop over lanes vectorises and gives the bits
/// of a scalar call. `arg Gamma(1 + i nu) = nu ln nu - nu + pi/4 + st`, so
/// `theta = nu ln(x / (2 nu)) + nu - pi/4 - st`.
#[inline(always)]
fn finish_big(nu: f64, x: f64, sre: f64, su: f64, st: f64, pref: f64) -> f64 {
    let l = Dd::from_f64(0.5 * x).div_f64(nu).ln_normal();
    let t = (l.mul_f64(nu).add_f64(nu) - QUARTER_PI).add_f64(-st);
    let r = t.rem_2pi_unbranched();
    let (s, c) = vmath::sin_cos_unfused(r.hi);
    let (c, s) = (c - s * r.lo, s + c * r.lo);
    -pref * ((s / nu) * sre + c * su)
}

/// Points evaluated together by [`ks_series_lanes`].
pub(crate) const LANES: usize = 8;

/// Stopping rule of the term loop after term `k` (`re + i nu u`, sums `sre`,
/// `su`): terms decreasing and negligible (`u` alone matters at `nu ~ 0`).
#[inline(always)]
fn converged(z: f64, k: f64, nu: f64, re: f64, u: f64, sre: f64, su: f64) -> bool {
    let mag = re.abs() + nu * u.abs();
    let smag = sre.abs() + nu * su.abs();
    // `&`, not `&&`: no branches, so that the lock-step loop vectorises.
    (z < k * k) & (mag <= 1e-17 * smag) & (u.abs() <= 1e-17 * su.abs() + 1e-300)
}

/// Largest term index of the loop.
const K_MAX: f64 = 400.0;

/// `S = sre + i nu su`, the sum of `T_k = (x^2/4)^k / (k! (1 + i nu)_k)`.
#[inline]
fn terms(nu: f64, x: f64) -> (f64, f64) {
    let z = 0.25 * x * x;
    let nu2 = nu * nu;
    // T_k = re + i nu u.
    let (mut re, mut u) = (1.0_f64, 0.0_f64);
    let (mut sre, mut su) = (1.0_f64, 0.0_f64);
    let mut k = 1.0_f64;
    loop {
        let c = z / (k * (k * k + nu2));
        let rn = c * (k * re + nu2 * u);
        let un = c * (k * u - re);
        re = rn;
        u = un;
        sre += re;
        su += u;
        if converged(z, k, nu, re, u, sre, su) {
            break;
        }
        k += 1.0;
        if k > K_MAX {
            break;
        }
    }
    (sre, su)
}

vmath::simd_fn! {
    /// [`terms`] at `LANES` points in lock step: a lane that has stopped
    /// keeps its sums (selected, not branched), the loop ends when all have.
    fn terms_lanes(nu: &[f64; LANES], x: &[f64; LANES]) -> ([f64; LANES], [f64; LANES]) {
        let z: [f64; LANES] = std::array::from_fn(|j| 0.25 * x[j] * x[j]);
        let nu2: [f64; LANES] = std::array::from_fn(|j| nu[j] * nu[j]);
        let (mut re, mut u) = ([1.0_f64; LANES], [0.0_f64; LANES]);
        let (mut sre, mut su) = ([1.0_f64; LANES], [0.0_f64; LANES]);
        // All ones while a lane runs (bit masks, so the loop vectorises).
        let mut live = [u64::MAX; LANES];
        let sel = |m: u64, a: f64, b: f64| f64::from_bits((a.to_bits() & m) | (b.to_bits() & !m));
        let mut k = 1.0_f64;
        loop {
            for j in 0..LANES {
                let c = z[j] / (k * (k * k + nu2[j]));
                let rn = c * (k * re[j] + nu2[j] * u[j]);
                let un = c * (k * u[j] - re[j]);
                let (srn, sun) = (sre[j] + rn, su[j] + un);
                let m = live[j];
                re[j] = sel(m, rn, re[j]);
                u[j] = sel(m, un, u[j]);
                sre[j] = sel(m, srn, sre[j]);
                su[j] = sel(m, sun, su[j]);
                let stop = converged(z[j], k, nu[j], rn, un, srn, sun);
                live[j] = m & u64::from(!stop).wrapping_neg();
            }
            k += 1.0;
            if live.iter().fold(0, |a, &m| a | m) == 0 || k > K_MAX {
                break;
            }
        }
        (sre, su)
    }
}

/// The factors of the series' value that depend on `nu` alone (a batch that
/// repeats `nu` along `x` forms them once per run of equal `nu`).
#[derive(Clone, Copy, Debug)]
pub(crate) struct NuPart {
    /// `arg Gamma(1 + i nu) / nu` for `nu < 10`, else the Stirling sum `st`
    /// of `arg Gamma(1 + i nu) = nu ln nu - nu + pi/4 + st`.
    g: f64,
    /// `sqrt(2 pi nu / (1 - e^{-2 pi nu}))` (1 at `nu = 0`).
    pref: f64,
}

/// [`NuPart`] at `nu`.
#[inline]
pub(crate) fn nu_part(nu: f64) -> NuPart {
    let g = if nu < 10.0 {
        arg_gamma_over_nu(nu)
    } else {
        let mut st = 0.0;
        let inv = 1.0 / nu;
        let inv2 = inv * inv;
        let mut p = inv;
        let mut sign = -1.0;
        for &b in STIRLING.iter() {
            st += sign * b * p;
            p *= inv2;
            sign = -sign;
        }
        st
    };
    let pref = if nu == 0.0 {
        1.0
    } else if nu > 6.0 {
        // 1 - e^{-2 pi nu} rounds to 1: the same bits without expm1.
        (2.0 * std::f64::consts::PI * nu).sqrt()
    } else {
        let a = 2.0 * std::f64::consts::PI * nu;
        (a / -(-a).exp_m1()).sqrt()
    };
    NuPart { g, pref }
}

/// The series' value from its sum `S = sre + i nu su` (the phase part).
#[inline]
fn finish(nu: f64, x: f64, sre: f64, su: f64, part: &NuPart) -> f64 {
    if is_big(nu, x) {
        return finish_big(nu, x, sre, su, part.g, part.pref);
    }
    // Phase theta and sin(theta)/nu, cos(theta).
    let (sin_over_nu, cos_t) = if nu < 10.0 {
        let g = part.g;
        let l = (x.ln() - std::f64::consts::LN_2) - g;
        let theta = nu * l;
        if theta.abs() < 0.125 {
            let sinc = if theta == 0.0 {
                1.0
            } else {
                theta.sin() / theta
            };
            (l * sinc, theta.cos())
        } else {
            let t = (Dd::from_f64(x).ln() - LN2).mul_f64(nu) - Dd::prod(nu, g);
            let (c, s) = t.cos_sin();
            (s / nu, c)
        }
    } else {
        let st = part.g;
        // arg Gamma(1 + i nu) = nu ln nu - nu + pi/4 + st; x / (2 nu) <= 1e-300
        // here (else `finish_big`).
        let l = Dd::from_f64(x).ln() - LN2 - Dd::from_f64(nu).ln();
        let t = (l.mul_f64(nu).add_f64(nu) - QUARTER_PI).add_f64(-st);
        let (c, s) = t.cos_sin();
        (s / nu, c)
    };
    -part.pref * (sin_over_nu * sre + cos_t * su)
}
