//! Trapezoid rule on a horizontal line through (or just below) the saddle.
//!
//! Region (see `mod.rs`): `x >= nu`, `x > 1` (outside the series), and the
//! turning-point band `x < nu` with `Phi(nu, x) < PHI_SADDLE`, where
//! `Phi = nu acosh(nu/x) - sqrt(nu^2 - x^2)`.
//!
//! Method: in `K = (1/2) Int_R e^{-x ch t + i nu t} dt` shift the path to
//! `Im t = pi/2 - eps` (`0 < eps <= pi/2`; the integrand decays doubly
//! exponentially in the strip, so the shift is exact). With `p = x sin eps`,
//! `q = x cos eps`:
//!
//! `e^{pi nu/2} K_{i nu}(x) = e^{E} Int_0^inf e^{-p (ch s - 1)} cos(a s - q (sh s - s)) ds`,
//! `E = nu eps - x sin eps`, `a = nu - q`.
//!
//! For `x >= nu` the choice `eps = acos(nu/x)` puts the line through the
//! saddle `t = i asin(nu/x)` along its steepest-descent direction (`a = 0`):
//! the integrand is Gaussian-like with a mild cubic phase and no
//! cancellation. `acos` is taken to 2.2e-8 (`vmath::acos_approx`): the
//! formula is exact for every `eps`, and `E` is stationary at the saddle, so
//! the line passes a little off it at no cost (`|a| <~ 3e-5`, formed exactly).
//! Near the turning point (`eps -> 0`) eps is kept at
//! `>= EPS_SCALE nu^{-1/3}`, the Airy scale of the merging saddles, which
//! costs a factor `e^{nu (eps - sin eps)} <~ 1.3` (x >= nu) or
//! `e^{E} <~ 25` (x < nu, band: `E ~ z + 1/6` with `z = (nu - x) nu^{-1/3}`,
//! `Phi ~ 0.94 z^{3/2}`, so `z <~ 3` at `Phi < PHI_SADDLE = 5`) in cancellation.
//!
//! Step: the integrand is entire; shifting the rule's contour by `+-i d`
//! (`d < eps`) grows it by `e^{G(d)}`, `G(d) = max E(eps -+ d) - E(eps)`, so the
//! trapezoid error is ~`e^{G(d) - 2 pi d / h}`: `h = 2 pi d / (39 + G(d))`
//! with `d = min(8.8 / sqrt(p), 0.9 eps)`. Truncation at `p (ch s - 1) = 40 + E^+`
//! (`s_max = acosh` of it by `vmath::ln_approx`, rounded up).
//! `G(d) = p (1 - cos d) + |nu d - q sin d|` is formed directly (one
//! `sin_cos`, no cancellation of the large `E`); `sh s_max` is
//! `sqrt(ch^2 s_max - 1)`. `E` (up to ~1500 in size) and `a` are formed in
//! double-double (`sin eps`, `cos eps` by `dd::sincos_dd`). Typically 12-60
//! nodes.
//!
//! Setup (`rule`): branch-free and without libm, so that a batch forms the
//! rules of 8 points in one vectorised pass (`rule_lanes`, same bits as one
//! at a time). Formed one point at a time with libm's `acos`, `cbrt` and
//! `acosh`, it was about half the region's time; now about a fifth
//! (`examples/bessel_profile.rs`, perf).
//!
//! Node loop: 8 independent partial sums over the nodes with the
//! branch-free `exp`/`cos` of `vmath.rs` (~2 ulp each; the Horner steps,
//! also of the series for `ch s - 1`, `sh s - s`, fused), compiled for
//! AVX-512F + FMA / AVX2 + FMA / SSE2 and chosen at run time (same bits on each); libm
//! only where the phase could exceed `vmath::COS_MAX` (far outside the domain).
//! About 7 ns per node with AVX-512 against 26 ns with libm. The nodes go
//! in one pass of blocks of 8: a block below `s = 1` takes the series for
//! `ch s - 1`, `sh s - s`, one above the `exp` form, and the one block that
//! straddles `s = 1` forms both and selects per node (each node's formula is
//! the one it had when the two kinds were summed in separate passes, which
//! left two partly empty blocks: on the 77 488 line points of the
//! `bench_bessel.py` batch 25.9 node evaluations for 18.2 nodes).
//!
//! Error: ~1e-16 times the cancellation factor above; measured <= 7.0e-16
//! for `x >= nu` and <= 5.3e-15 in the band `x < nu` (`nu, x <= 1500`,
//! dense check).
//! Sources: DLMF 10.32.9 and 10.45; Trefethen & Weideman, SIAM Rev. 56
//! (2014) (trapezoid rule for analytic integrands); the shifted-line form is
//! derived here.

use super::dd::{sincos_dd, Dd};
use super::vmath;

/// Minimal `eps` is `EPS_SCALE * nu^{-1/3}` (Airy scale).
pub(crate) const EPS_SCALE: f64 = 1.0;

/// `1 / (2k)!` for `k = 1..=10`.
const CM1: [f64; 10] = [
    1.0 / 2.0,
    1.0 / 24.0,
    1.0 / 720.0,
    1.0 / 40_320.0,
    1.0 / 3_628_800.0,
    1.0 / 479_001_600.0,
    1.0 / 87_178_291_200.0,
    1.0 / 20_922_789_888_000.0,
    1.0 / 6_402_373_705_728_000.0,
    1.0 / 2_432_902_008_176_640_000.0,
];

/// `1 / (2k + 1)!` for `k = 1..=10`.
pub(super) const SHM: [f64; 10] = [
    1.0 / 6.0,
    1.0 / 120.0,
    1.0 / 5040.0,
    1.0 / 362_880.0,
    1.0 / 39_916_800.0,
    1.0 / 6_227_020_800.0,
    1.0 / 1_307_674_368_000.0,
    1.0 / 355_687_428_096_000.0,
    1.0 / 121_645_100_408_832_000.0,
    1.0 / 51_090_942_171_709_440_000.0,
];

/// `ch s - 1` and `sh s - s`, both to full relative accuracy.
#[inline]
fn cm1_shm(s: f64) -> (f64, f64) {
    if s < 1.0 {
        let t = s * s;
        // cosh s - 1 = sum t^k / (2k)!,  sinh s - s = s sum t^k / (2k+1)!  (k = 1..10), by Horner.
        // (Written as loops over coefficient tables: deeply nested Horner
        // expressions send rustfmt into exponential time.)
        let horner = |coef: &[f64]| coef.iter().rev().fold(0.0, |acc, &c| c + t * acc);
        let c = t * horner(&CM1);
        let sh = s * t * horner(&SHM);
        (c, sh)
    } else {
        let e = s.exp();
        let ei = 1.0 / e;
        (0.5 * (e + ei) - 1.0, 0.5 * (e - ei) - s)
    }
}

/// The rule at one point (see module docs): the nodes `1..=n` (`1..=k_small`
/// with `s < 1`; counts held as doubles, so that [`rule_lanes`] vectorises),
/// the step `h`, the integrand's `p`, `q`, `a`, `E = e_hi + e_lo`, and the
/// largest phase (libm beyond [`vmath::COS_MAX`]).
#[derive(Clone, Copy, Debug, Default)]
struct Rule {
    k_small: f64,
    n: f64,
    h: f64,
    p: f64,
    q: f64,
    a: f64,
    e_hi: f64,
    e_lo: f64,
    phase_max: f64,
}

/// The line's `eps` and the [`Rule`] at `(nu, x)`: `eps = nu^{-1/3}` (the
/// Airy scale, at most `pi/2`) in the band, `max(acos(nu/x), nu^{-1/3})` on
/// the line. Branch-free and without libm or conversions, so that a loop of
/// calls vectorises; called only through [`simd_fn!`](vmath::simd_fn) (the
/// cube root uses the fused [`vmath::exp`]), it gives the same bits alone
/// and in [`rule_lanes`], on every width. `acos` is [`vmath::acos_approx`]
/// (to 2.2e-8): any `eps` gives the exact integral, and `E` is stationary in
/// `eps` at the saddle, so a line a little off it costs nothing in accuracy.
#[inline(always)]
fn rule(nu: f64, x: f64, band: bool) -> Rule {
    // nu^{-1/3} >= pi/2 below nu = 0.258: the cap, whatever the clamp.
    let cbrt_inv = vmath::exp(-vmath::ln_approx(nu.max(0.25)) * (1.0 / 3.0));
    let eps_min = (EPS_SCALE * cbrt_inv).min(std::f64::consts::FRAC_PI_2);
    let eps_line = vmath::acos_approx((nu / x).min(1.0)).max(eps_min);
    let eps = if band { eps_min } else { eps_line };
    let (sin_e, cos_e) = sincos_dd(eps);
    let p = x * sin_e.hi;
    let q = x * cos_e.hi;
    let a = (Dd::from_f64(nu) - cos_e.mul_f64(x)).to_f64();
    let big_e = Dd::prod(nu, eps) - sin_e.mul_f64(x);
    let d = (8.8 / p.sqrt()).min(0.9 * eps);
    // G(d) = max E(eps -+ d) - E(eps) = p (1 - cos d) + |nu d - q sin d|.
    let (sd, cd) = vmath::sin_cos_unfused(d);
    let g = (p * (1.0 - cd) + (nu * d - q * sd).abs()).max(0.0);
    let h = 2.0 * std::f64::consts::PI * d / (39.0 + g);
    // Truncation where p (ch s - 1) = 40 + E^+: s_max = acosh(1 + c1), by an
    // upper bound (ln_approx errs by <= 1e-15 relative; the margin 1e-12).
    let c1 = (40.0 + big_e.hi.max(0.0)) / p;
    let sh_max = (c1 * (c1 + 2.0)).sqrt();
    let s_max = vmath::ln_approx(1.0 + c1 + sh_max) * (1.0 + 1e-12);
    let n = vmath::ceil_f(s_max / h);
    // Nodes 1..=k_small have s = k h < 1 (series for ch - 1, sh - s):
    // floor(1/h) is that count or one off either way.
    let k = vmath::floor_f(1.0 / h);
    let k = if k * h >= 1.0 { (k - 1.0).max(0.0) } else { k };
    let k = if (k + 1.0) * h < 1.0 { k + 1.0 } else { k };
    Rule {
        k_small: k.min(n),
        n,
        h,
        p,
        q,
        a,
        e_hi: big_e.hi,
        e_lo: big_e.lo,
        phase_max: a.abs() * s_max + q.abs() * sh_max,
    }
}

vmath::simd_fn! {
    /// [`rule`] at one point.
    fn rule_one(nu: f64, x: f64, band: bool) -> Rule {
        rule(nu, x, band)
    }
}

vmath::simd_fn! {
    /// [`rule`] at [`LANES`] points at once (the same bits as one at a time).
    fn rule_lanes(nu: &[f64; LANES], x: &[f64; LANES], band: &[bool; LANES]) -> [Rule; LANES] {
        let mut out = [Rule::default(); LANES];
        // An indexed loop (not array::from_fn, which was not inlined and
        // kept the loop scalar).
        #[allow(clippy::needless_range_loop)]
        for j in 0..LANES {
            out[j] = rule(nu[j], x[j], band[j]);
        }
        out
    }
}

/// `e^{pi nu/2} K_{i nu}(x)` by the rule `r`.
#[inline]
fn ks_rule(r: &Rule) -> f64 {
    let (k_small, n) = (r.k_small as usize, r.n as usize);
    let sum = if r.phase_max > vmath::COS_MAX {
        nodes_libm(n, r.h, r.p, r.q, r.a)
    } else {
        0.5 + node_sum(k_small, n, r.h, r.p, r.q, r.a)
    };
    r.e_hi.exp() * (1.0 + r.e_lo) * r.h * sum
}

/// `e^{pi nu/2} K_{i nu}(x)` on the line `Im t = pi/2 - eps` (see module
/// docs), with `eps` of the band (`band`) or of the line (see [`rule`]).
pub(crate) fn ks_line(nu: f64, x: f64, band: bool) -> f64 {
    ks_rule(&rule_one(nu, x, band))
}

/// [`ks_line`] at the first `len` of [`LANES`] points (the others are
/// padding, returned as 0), their rules formed together (same bits).
pub(crate) fn ks_line_lanes(
    nu: &[f64; LANES],
    x: &[f64; LANES],
    band: &[bool; LANES],
    len: usize,
) -> [f64; LANES] {
    let rules = rule_lanes(nu, x, band);
    std::array::from_fn(|j| if j < len { ks_rule(&rules[j]) } else { 0.0 })
}

vmath::simd_fn! {
    /// Nodes `1..=n` of the sum (`1..=k_small` with `s < 1`), vectorised.
    fn node_sum(k_small: usize, n: usize, h: f64, p: f64, q: f64, a: f64) -> f64 {
        nodes(k_small, n, h, p, q, a)
    }
}

/// Lanes of the node loop (independent partial sums, so the loop vectorises;
/// the result does not depend on the machine's vector width).
pub(crate) const LANES: usize = 8;

/// `ch s - 1` and `sh s - s` for `s < 1` by their series (Horner in `s^2`).
#[inline(always)]
fn cm1_shm_small(s: f64) -> (f64, f64) {
    let t = s * s;
    // Fused steps (see `vmath::simd_fn!`).
    let horner = |coef: &[f64]| coef.iter().rev().fold(0.0_f64, |acc, &c| acc.mul_add(t, c));
    (t * horner(&CM1), s * t * horner(&SHM))
}

/// `ch s - 1` and `sh s - s` for `s >= 1` from the vector `exp`.
#[inline(always)]
fn cm1_shm_large(s: f64) -> (f64, f64) {
    let e = vmath::exp(s);
    let ei = 1.0 / e;
    (0.5 * (e + ei) - 1.0, 0.5 * (e - ei) - s)
}

/// Which formula a block of [`nodes`] uses for `ch s - 1`, `sh s - s`.
const SMALL: u8 = 0;
const LARGE: u8 = 1;
const MIXED: u8 = 2;

/// One block of nodes `k..k + LANES` (those beyond `n` give 0): by the
/// series where `s < 1` (`kj <= k_small`), else from `exp`; `MODE` says
/// whether all lanes are of one kind (`SMALL`, `LARGE`) or both are formed
/// and selected per lane (`MIXED`, the one block that straddles `s = 1`).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn block<const MODE: u8>(
    k: usize,
    k_small: usize,
    n: usize,
    h: f64,
    p: f64,
    q: f64,
    a: f64,
) -> [f64; LANES] {
    let mut v = [0.0; LANES];
    for (j, vj) in v.iter_mut().enumerate() {
        let kj = k + j;
        let s = kj as f64 * h;
        let (c, sh) = match MODE {
            SMALL => cm1_shm_small(s),
            LARGE => cm1_shm_large(s),
            _ => {
                let (cs, ss) = cm1_shm_small(s);
                let (cl, sl) = cm1_shm_large(s);
                if kj <= k_small {
                    (cs, ss)
                } else {
                    (cl, sl)
                }
            }
        };
        let f = vmath::exp(-p * c) * vmath::cos(a * s - q * sh);
        *vj = if kj <= n { f } else { 0.0 };
    }
    v
}

/// `sum_{k=1..=n} e^{-p (ch s - 1)} cos(a s - q (sh s - s))`, `s = k h`,
/// with the branch-free [`vmath`] functions and the series for `ch s - 1`,
/// `sh s - s` at nodes `1..=k_small` (`s < 1`): blocks of [`LANES`] nodes
/// in one pass, so only the last block is partly empty.
#[inline(always)]
fn nodes(k_small: usize, n: usize, h: f64, p: f64, q: f64, a: f64) -> f64 {
    let mut acc = [0.0; LANES];
    let mut k = 1;
    while k <= n {
        let v = if k + LANES - 1 <= k_small {
            block::<SMALL>(k, k_small, n, h, p, q, a)
        } else if k > k_small {
            block::<LARGE>(k, k_small, n, h, p, q, a)
        } else {
            block::<MIXED>(k, k_small, n, h, p, q, a)
        };
        for (aj, vj) in acc.iter_mut().zip(v) {
            *aj += vj;
        }
        k += LANES;
    }
    acc.iter().sum()
}

/// The node sum with libm `exp`/`cos`, for phases beyond [`vmath::COS_MAX`]
/// (reachable only far outside the domain).
fn nodes_libm(n: usize, h: f64, p: f64, q: f64, a: f64) -> f64 {
    let mut sum = 0.5;
    for k in 1..=n {
        let s = k as f64 * h;
        let (c, sh) = cm1_shm(s);
        sum += (-p * c).exp() * (a * s - q * sh).cos();
    }
    sum
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Points of both kinds: the line (`x >= nu`, `x > 1`) and the band.
    fn points() -> Vec<(f64, f64, bool)> {
        let mut pts = Vec::new();
        for i in 0..400 {
            let nu = 1500.0 * (i as f64 / 399.0).powi(3);
            pts.push((nu, (nu * 1.37).max(1.0 + i as f64 * 1e-3), false));
            pts.push((nu, nu + 1.0 + (i % 13) as f64, false));
            let z = 3.0 * (i % 17) as f64 / 16.0;
            if nu > 2.0 {
                pts.push((nu, (nu - z * nu.cbrt()).max(1.0 + 1e-9), true));
            }
        }
        pts
    }

    /// The rule's node counts are those the loops need: `k_small` counts the
    /// nodes `k h < 1` exactly, and `n h` reaches the truncation point
    /// `p (ch s - 1) = 40 + E^+`.
    #[test]
    fn rule_counts_the_nodes_it_needs() {
        for (nu, x, band) in points() {
            let r = rule_one(nu, x, band);
            let (k, n) = (r.k_small as usize, r.n as usize);
            assert_eq!(r.k_small, k as f64);
            assert_eq!(r.n, n as f64);
            let below = (1..=n).filter(|&j| (j as f64) * r.h < 1.0).count();
            assert_eq!(k, below, "nu = {nu}, x = {x}");
            let s = n as f64 * r.h;
            let need = 40.0 + r.e_hi.max(0.0);
            assert!(
                r.p * (s.cosh() - 1.0) >= need * (1.0 - 1e-12),
                "nu = {nu}, x = {x}"
            );
            assert!(r.p * (((n - 1) as f64 * r.h).cosh() - 1.0) < need * 1.01);
        }
    }

    /// Lanes of mixed kinds give each point's rule bit for bit.
    #[test]
    fn rule_lanes_match_single_rules() {
        let pts = points();
        for chunk in pts.chunks(LANES) {
            let mut nu = [chunk[0].0; LANES];
            let mut x = [chunk[0].1; LANES];
            let mut band = [chunk[0].2; LANES];
            for (j, &(n, v, b)) in chunk.iter().enumerate() {
                (nu[j], x[j], band[j]) = (n, v, b);
            }
            let lanes = rule_lanes(&nu, &x, &band);
            // The last chunk is part-full: its other lanes are padding.
            let ks = ks_line_lanes(&nu, &x, &band, chunk.len());
            for j in 0..LANES {
                let one = rule_one(nu[j], x[j], band[j]);
                assert_eq!(format!("{:?}", lanes[j]), format!("{one:?}"));
                if j < chunk.len() {
                    assert_eq!(ks[j].to_bits(), ks_line(nu[j], x[j], band[j]).to_bits());
                }
            }
        }
    }

    /// The run-time-dispatched sum (AVX-512 or AVX2 where the CPU has them)
    /// gives the same bits as the baseline build, and agrees with libm.
    #[test]
    fn node_sum_is_width_independent_and_matches_libm() {
        for &(h, p, q, a, n) in &[
            (0.1, 3.0, 20.0, 0.7, 41),
            (0.05, 0.5, 59.0, 1e-3, 130),
            (0.3, 40.0, 0.0, 0.0, 9),
            (0.02, 1e-3, 1.2, 5.0, 400),
        ] {
            let k_small = ((1.0 / h) as usize - 1).min(n);
            let got = node_sum(k_small, n, h, p, q, a);
            let base = nodes(k_small, n, h, p, q, a);
            assert_eq!(got.to_bits(), base.to_bits());
            let libm = nodes_libm(n, h, p, q, a) - 0.5;
            let scale: f64 = (1..=n).map(|k| (-p * cm1_shm(k as f64 * h).0).exp()).sum();
            assert!((got - libm).abs() <= 1e-15 * scale, "{got} {libm}");
        }
    }
}
