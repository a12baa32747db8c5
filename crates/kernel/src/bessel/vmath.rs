//! Branch-free `exp` and `cos` for the quadrature loops, written so that the
//! compiler vectorises a loop of calls (no table look-ups, no data-dependent
//! branches: selections are bit masks).
//!
//! Region: the node loop of `line.rs` (arguments `-p (ch s - 1) <= 0`, `s`,
//! and the phase `a s - q (sh s - s)`) and the node pass of `saddle.rs`
//! (`exp` of `Re w / 2` and `-tau^2`, `sin_cos` of `Im w / 2`, all small).
//!
//! `exp(x)`: `x` clamped to `[-708, 709]` (below, the true value `< 3.3e-308`
//! is replaced by `~3e-308`: far below what a sum of O(1) nodes can see),
//! `x = k ln 2 + r`, `k = round(x / ln 2)` by the `1.5 * 2^52` rounding trick,
//! `r = (x - k L1) - k L2` with fdlibm's split `ln 2 = L1 + L2` (`L1` has 32
//! trailing zero bits, so `k L1` and the first difference are exact for
//! `|k| <= 1023`), `|r| <= 0.3466`; `e^r = 1 + r (1 + r p(r))` (fused
//! multiply-adds, as every Horner step here) with `p` a
//! degree-9 Chebyshev fit (approximation error ~0.02 ulp; the degree-13
//! Taylor polynomial it replaced cost two more steps), in Horner form, then
//! `2^k` by building the exponent bits. Error: <= ~2 ulp (two roundings in
//! the reduction, ~1 ulp from the last Horner steps).
//!
//! `cos(y)`: `n = round(2 y / pi)`, `r = ((y - n P1) - n P2) - n P2t` with
//! fdlibm's 33-bit pieces of `pi/2` (`n P1`, `n P2` exact and the first
//! difference exact for `|n| < 2^20`), `|r| <= pi/4 + tiny`; `cos r` and
//! `sin r` by Chebyshev fits in `r^2` (to `r^14` and `r^13`; approximation
//! error < 0.03 ulp, as the Taylor polynomials to `r^16`, `r^17` before),
//! and the quadrant `n mod 4` selects `+-cos r`, `+-sin r`.
//! Error: ~1 ulp plus `|n| * 2e-32` from the reduction, valid for
//! `|y| <= COS_MAX = 2^19` (callers check their bound and use libm beyond).
//! The argument itself already carries `|y| * 1.1e-16` from its formation,
//! so the reduction is not the limiting error.
//!
//! For the line rule's setup, vectorised across points (`line::rule_lanes`),
//! plain operations only: `acos_approx` (`0 <= r <= 1`, Abramowitz & Stegun
//! 4.4.46, 2.2e-8 absolute: a contour choice), `ln_approx` (`v` normal,
//! `2 atanh` series on `[sqrt(1/2), sqrt 2)`, ~1e-15: node counts, rounded up
//! by the caller), `floor_f`, `ceil_f` (`0 <= v < 2^51`, exact, by the
//! `1.5 * 2^52` trick). Each is checked against libm in the tests below.
//!
//! Sources: Cody & Waite, Software Manual for the Elementary Functions
//! (1980); Abramowitz & Stegun, Handbook (1964) 4.4.46; fdlibm `e_exp.c`, `k_rem_pio2.c` (constants); Muller, Elementary
//! Functions (2016) ch. 11; the coefficients are fitted by `mpmath.chebyfit`
//! in `scripts/fit_vmath.py`
//! (Chebyshev interpolation, 40 digits) and checked against mpmath on a dense
//! grid. The code is written here.

/// `simd_fn!(fn name(args) -> T { body })` defines `name`, which runs `body`
/// compiled for the widest vector unit the CPU has (AVX-512F, else AVX2, else
/// the baseline SSE2), chosen at run time by `std`'s cached detection. The
/// body should be a loop of the `#[inline(always)]` functions of this module:
/// they are inlined and vectorised at that width. The wide variants also
/// enable FMA (taken only where the CPU has it): the polynomials of this
/// module are written with `f64::mul_add`, one rounding per Horner step, which
/// the baseline build computes by the (slower, software) correctly rounded
/// `fma` with the same result; nothing else is fused (Rust never contracts
/// `a * b + c` by itself). Each lane does the same operations in the same
/// order, so every width returns the same bits (tested in `line.rs` and
/// `saddle.rs`). FMA cut the instructions of the line rule's node loop by
/// ~20 % (callgrind on the `bench_bessel.py` batch).
macro_rules! simd_fn {
    ($(#[$m:meta])* fn $name:ident($($a:ident: $t:ty),* $(,)?) -> $r:ty $body:block) => {
        $(#[$m])*
        fn $name($($a: $t),*) -> $r {
            #[inline(always)]
            fn body($($a: $t),*) -> $r $body
            #[cfg(target_arch = "x86_64")]
            {
                #[target_feature(enable = "avx512f,fma")]
                unsafe fn avx512($($a: $t),*) -> $r {
                    body($($a),*)
                }
                #[target_feature(enable = "avx2,fma")]
                unsafe fn avx2($($a: $t),*) -> $r {
                    body($($a),*)
                }
                let fma = std::arch::is_x86_feature_detected!("fma");
                if fma && std::arch::is_x86_feature_detected!("avx512f") {
                    // SAFETY: the CPU supports AVX-512F and FMA (checked just above).
                    return unsafe { avx512($($a),*) };
                }
                if fma && std::arch::is_x86_feature_detected!("avx2") {
                    // SAFETY: the CPU supports AVX2 and FMA (checked just above).
                    return unsafe { avx2($($a),*) };
                }
            }
            body($($a),*)
        }
    };
}
pub(crate) use simd_fn;

/// `1.5 * 2^52`: adding and subtracting it rounds an f64 of magnitude
/// `< 2^51` to the nearest integer, whose value sits in the low mantissa bits.
const MAGIC: f64 = 6_755_399_441_055_744.0;

const LN2_HI: f64 = 0.6931471803691238;
const LN2_LO: f64 = 1.9082149292705877e-10;
const LOG2E: f64 = std::f64::consts::LOG2_E;

/// `(e^r - 1 - r) / r^2` on `|r| <= 0.3466`: degree 9, Horner order (highest
/// first), the Chebyshev fit of `scripts/fit_vmath.py` rounded to doubles (about
/// `1/k!`, `k = 11, ..., 2`). Measured on 20 001 points of the interval
/// against mpmath: `e^r` to <= 0.67 ulp (the Taylor polynomial of degree 13,
/// two coefficients more: 0.65 ulp).
const EXP_C: [f64; 10] = [
    2.510038319586702e-08,
    2.7620085455018414e-07,
    2.7557268464831627e-06,
    2.4801521302241082e-05,
    0.00019841269863050506,
    0.001388888891720967,
    0.008333333333330063,
    0.041666666666624136,
    0.16666666666666669,
    0.5000000000000001,
];

/// `e^x` (see the module docs), vectorisable.
#[inline(always)]
pub(crate) fn exp(x: f64) -> f64 {
    let x = x.clamp(-708.0, 709.0);
    let t = x * LOG2E + MAGIC;
    let kf = t - MAGIC;
    let k = (t.to_bits() as i64).wrapping_sub(MAGIC.to_bits() as i64);
    let r = (x - kf * LN2_HI) - kf * LN2_LO;
    let mut p = EXP_C[0];
    for &c in &EXP_C[1..] {
        p = p.mul_add(r, c);
    }
    let er = r.mul_add(r.mul_add(p, 1.0), 1.0);
    er * f64::from_bits(((k + 1023) as u64) << 52)
}

/// `ceil(v)` as a `usize` for `0 <= v < 2^52` (0 for NaN), as
/// `v.ceil() as usize` but without the libm call `ceil` is without SSE4.1.
#[inline(always)]
pub(crate) fn ceil_usize(v: f64) -> usize {
    let n = v as usize;
    n + usize::from((n as f64) < v)
}

/// `floor(v)` for `0 <= v < 2^51`, by the `1.5 * 2^52` rounding trick
/// (vectorisable: no conversion, no libm call).
#[inline(always)]
pub(crate) fn floor_f(v: f64) -> f64 {
    let t = (v + MAGIC) - MAGIC;
    if t > v {
        t - 1.0
    } else {
        t
    }
}

/// `ceil(v)` for `0 <= v < 2^51`, as [`floor_f`].
#[inline(always)]
pub(crate) fn ceil_f(v: f64) -> f64 {
    let t = (v + MAGIC) - MAGIC;
    if t < v {
        t + 1.0
    } else {
        t
    }
}

/// Largest `|y|` for which [`cos`] is accurate (see the module docs).
pub(crate) const COS_MAX: f64 = 524_288.0;

const PIO2_1: f64 = 1.5707963267341256;
const PIO2_2: f64 = 6.077100506303966e-11;
const PIO2_2T: f64 = 2.0222662487959506e-21;
const TWO_OVER_PI: f64 = std::f64::consts::FRAC_2_PI;

/// `(cos r - 1) / r^2` as a polynomial in `z = r^2` on `|r| <= pi/4`
/// (slightly beyond): degree 6, Horner order, the Chebyshev fit of
/// `scripts/fit_vmath.py` rounded to doubles (about `(-1)^k / (2k)!`,
/// `k = 7, ..., 1`). Measured on 20 001 points against mpmath: `cos r` to
/// <= 0.50 ulp of 1, as the Taylor polynomial to `r^16` (one more).
const COS_C: [f64; 7] = [
    -1.1367916792078899e-11,
    2.0875885348772286e-09,
    -2.7557315557573394e-07,
    2.4801587293668204e-05,
    -0.0013888888888880743,
    0.04166666666666664,
    -0.5,
];

/// `(sin r / r - 1) / r^2` in `z = r^2` on the same interval: degree 5, the
/// Chebyshev fit rounded to doubles (about `(-1)^k / (2k + 1)!`,
/// `k = 6, ..., 1`): `sin r` to <= 0.56 ulp relative (Taylor to `r^17`, two
/// more coefficients: 0.54).
const SIN_C: [f64; 6] = [
    1.5918017019945356e-10,
    -2.5051130286003502e-08,
    2.7557316095069203e-06,
    -0.00019841269836744143,
    0.00833333333333094,
    -0.16666666666666666,
];

/// `cos y` for `|y| <= COS_MAX` (see the module docs), vectorisable: the
/// cosine of [`sin_cos`] (the unused sine is optimised away when inlined).
#[inline(always)]
pub(crate) fn cos(y: f64) -> f64 {
    sin_cos(y).1
}

/// `(sin y, cos y)` for `|y| <= COS_MAX`, vectorisable: reduction by
/// `n = round(2 y / pi)` in three parts of `pi/2`, polynomials in `r^2`, the
/// quadrant `n mod 4` selecting `(s, c), (c, -s), (-s, -c), (-c, s)` from
/// `s = sin r`, `c = cos r`.
#[inline(always)]
pub(crate) fn sin_cos(y: f64) -> (f64, f64) {
    sin_cos_with::<true>(y)
}

/// [`sin_cos`] without fused multiply-adds: the same bits in a vectorised
/// loop and in a scalar call of the baseline build (the series' phase, whose
/// single calls are not dispatched).
#[inline(always)]
pub(crate) fn sin_cos_unfused(y: f64) -> (f64, f64) {
    sin_cos_with::<false>(y)
}

/// `a b + c`, fused or not.
#[inline(always)]
fn madd<const FUSED: bool>(a: f64, b: f64, c: f64) -> f64 {
    if FUSED {
        a.mul_add(b, c)
    } else {
        a * b + c
    }
}

#[inline(always)]
fn sin_cos_with<const FUSED: bool>(y: f64) -> (f64, f64) {
    let t = y * TWO_OVER_PI + MAGIC;
    let nf = t - MAGIC;
    let n = t.to_bits().wrapping_sub(MAGIC.to_bits());
    let r = ((y - nf * PIO2_1) - nf * PIO2_2) - nf * PIO2_2T;
    let z = r * r;
    let mut pc = COS_C[0];
    for &c in &COS_C[1..] {
        pc = madd::<FUSED>(pc, z, c);
    }
    let mut ps = SIN_C[0];
    for &c in &SIN_C[1..] {
        ps = madd::<FUSED>(ps, z, c);
    }
    let c = madd::<FUSED>(z, pc, 1.0);
    let s = madd::<FUSED>(r, z * ps, r);
    let odd = (n & 1).wrapping_neg(); // all ones when n is odd
    let sv = (c.to_bits() & odd) | (s.to_bits() & !odd);
    let cv = (s.to_bits() & odd) | (c.to_bits() & !odd);
    // sin is negated in quadrants 2, 3; cos in quadrants 1, 2.
    let sin_sign = (n & 2) << 62;
    let cos_sign = ((n.wrapping_add(1)) & 2) << 62;
    (f64::from_bits(sv ^ sin_sign), f64::from_bits(cv ^ cos_sign))
}

/// `acos(r)` for `0 <= r <= 1`, to <= 2.2e-8 absolute: Abramowitz & Stegun
/// 4.4.46, `sqrt(1 - r)` times a degree-7 polynomial. Plain operations only
/// (no FMA), so a call gives the same bits in every build. For choosing a
/// contour (the line rule's `eps`), where any value near the saddle is exact.
#[inline(always)]
pub(crate) fn acos_approx(r: f64) -> f64 {
    const C: [f64; 8] = [
        -0.001_262_491_1,
        0.006_670_090_1,
        -0.017_088_125_6,
        0.030_891_881,
        -0.050_174_304_6,
        0.088_978_987_4,
        -0.214_598_801_6,
        1.570_796_305,
    ];
    let p = C[1..].iter().fold(C[0], |acc, &c| acc * r + c);
    (1.0 - r).sqrt() * p
}

/// `2^52`.
const TWO52: f64 = 4_503_599_627_370_496.0;

/// `ln v` for normal `v >= 2^-1022`, to ~1e-15 relative to `max(|ln v|, 1)`:
/// `v = 2^e m` with `m` in `[sqrt(1/2), sqrt 2)`, `ln m = 2 atanh u`,
/// `u = (m - 1)/(m + 1)`, `|u| <= 0.1716`, by its series to `u^17`
/// (truncation < 4e-16). Plain operations only (same bits in every
/// build); for node counts, where a bound with a small margin is enough.
#[inline(always)]
pub(crate) fn ln_approx(v: f64) -> f64 {
    const FRAC: u64 = (1 << 52) - 1;
    let bits = v.to_bits();
    let m = f64::from_bits((bits & FRAC) | (1023 << 52));
    // The biased exponent as a double (2^52 + e + 1023), without a conversion.
    let e = f64::from_bits((bits >> 52) | 0x4330_0000_0000_0000) - (TWO52 + 1023.0);
    let big = m > std::f64::consts::SQRT_2;
    let (m, e) = if big { (0.5 * m, e + 1.0) } else { (m, e) };
    let u = (m - 1.0) / (m + 1.0);
    let u2 = u * u;
    const C: [f64; 9] = [
        1.0 / 17.0,
        1.0 / 15.0,
        1.0 / 13.0,
        1.0 / 11.0,
        1.0 / 9.0,
        1.0 / 7.0,
        1.0 / 5.0,
        1.0 / 3.0,
        1.0,
    ];
    let p = C[1..].iter().fold(C[0], |acc, &c| acc * u2 + c);
    e * std::f64::consts::LN_2 + 2.0 * u * p
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Error in ulp of `f` against libm at `n` points of `[a, b]`.
    fn max_ulp(f: fn(f64) -> f64, g: fn(f64) -> f64, a: f64, b: f64, n: usize) -> f64 {
        let mut worst = 0.0_f64;
        for i in 0..=n {
            let x = a + (b - a) * i as f64 / n as f64;
            let want = g(x);
            let got = f(x);
            // ulp of the result, floored at that of 1e-3 for cos near its zeros
            // (there the absolute error is what the quadrature sees).
            let ulp = f64::EPSILON * want.abs().max(if want.abs() < 1.0 { 1e-3 } else { 0.0 });
            worst = worst.max((got - want).abs() / ulp);
        }
        worst
    }

    #[test]
    fn ceil_usize_is_ceil() {
        for v in [
            0.0,
            0.3,
            1.0,
            1.0 + f64::EPSILON,
            7.999_999_999,
            8.0,
            12345.5,
            f64::NAN,
        ] {
            assert_eq!(ceil_usize(v), v.ceil() as usize, "{v}");
        }
    }

    #[test]
    fn exp_matches_libm() {
        assert!(max_ulp(exp, f64::exp, -700.0, 700.0, 200_001) <= 3.0);
        assert!(max_ulp(exp, f64::exp, -2.0, 2.0, 100_001) <= 3.0);
        assert_eq!(exp(0.0), 1.0);
        assert!(exp(-1e300) > 0.0 && exp(-1e300) < 1e-307);
    }

    #[test]
    fn sin_cos_matches_libm_and_cos() {
        let sin = |y: f64| sin_cos(y).0;
        assert!(max_ulp(sin, f64::sin, -10.0, 10.0, 200_001) <= 3.0);
        assert!(max_ulp(sin, f64::sin, -COS_MAX, COS_MAX, 400_001) <= 3.0);
        for i in 0..=100_000 {
            let y = -COS_MAX + 2.0 * COS_MAX * i as f64 / 100_000.0;
            assert_eq!(sin_cos(y).1.to_bits(), cos(y).to_bits());
        }
    }

    #[test]
    fn cos_matches_libm() {
        assert!(max_ulp(cos, f64::cos, -10.0, 10.0, 200_001) <= 3.0);
        assert!(max_ulp(cos, f64::cos, -COS_MAX, COS_MAX, 400_001) <= 3.0);
        // Absolute error near the zeros.
        for k in 1..2000 {
            let y = (k as f64 - 0.5) * std::f64::consts::PI;
            assert!((cos(y) - y.cos()).abs() <= 3.0 * f64::EPSILON * 1e-3_f64.max(y.cos().abs()));
        }
    }

    #[test]
    fn setup_functions_meet_their_bounds() {
        let mut worst = [0.0_f64; 3];
        assert_eq!(floor_f(2.0), 2.0);
        assert_eq!(ceil_f(2.0), 2.0);
        for i in 0..=100_000 {
            let v = 1e4 * (i as f64 / 100_000.0).powi(3) + 1e-3 * (i % 7) as f64;
            assert_eq!(floor_f(v), v.floor(), "{v}");
            assert_eq!(ceil_f(v), v.ceil(), "{v}");
        }
        for i in 0..=200_000 {
            let r = i as f64 / 200_000.0;
            worst[0] = worst[0].max((acos_approx(r) - r.acos()).abs());
            // v from 2^-1000 to 2^60, log-spaced.
            let v = (-1000.0 * std::f64::consts::LN_2 * (1.0 - i as f64 / 200_000.0 * 1.06)).exp();
            worst[2] = worst[2].max((ln_approx(v) - v.ln()).abs() / v.ln().abs().max(1.0));
        }
        assert!(worst[0] <= 2.2e-8, "acos {:e}", worst[0]);
        assert!(worst[2] <= 1e-15, "ln {:e}", worst[2]);
        assert_eq!(ln_approx(1.0), 0.0);
    }
}
