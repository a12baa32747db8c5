//! Double-double helpers for the large phases and exponents of `K_{i nu}(x)`.
//!
//! Region: used by every method for its few "big" quantities (phases up to
//! ~1.2e6 rad at `nu = 1500`, `x = 5e-324`; exponents up to ~1500): `nu ln(x/2)`, `nu acosh(nu/x) -
//! sqrt(nu^2 - x^2)`, `nu eps - x sin eps`, and their reduction mod `2 pi`.
//! Never used per quadrature node.
//!
//! Representation: an unevaluated sum `hi + lo` with `|lo| <= ulp(hi)/2`
//! (~106 bits). Error-free transformations: Knuth's two-sum and Dekker's
//! two-product with Veltkamp's split (not `f64::mul_add`: without the `fma`
//! target feature that is a call into software `fma`, ~10 ns each). `ln` splits `x = 2^e m` with
//! `m in [1/sqrt 2, sqrt 2)`, `ln 2` as a double-double, and
//! `ln m = 2 atanh((m-1)/(m+1))` (|r| <= 0.172) with the first terms in
//! double-double and the tail (< 2e-4 relative) in f64: error <~3e-20 absolute.
//! `sincos` uses Taylor series on |r| <= pi/4 with the same split (tail from
//! `r^6`): error <~2e-19 absolute. Both are far below what the callers need
//! (`nu, x <= 1500`: ~1e-16 absolute in the phase or exponent).
//! Sources: Dekker (1971), Knuth TAOCP vol. 2 §4.2.2, Hida-Li-Bailey QD
//! library design (2001); formulas re-derived, no code copied.

use std::ops::{Add, Mul, Neg, Sub};

/// A double-double number `hi + lo`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Dd {
    pub hi: f64,
    pub lo: f64,
}

#[inline]
pub(crate) fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let bb = s - a;
    let e = (a - (s - bb)) + (b - bb);
    (s, e)
}

#[inline]
fn quick_two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    (s, b - (s - a))
}

/// Veltkamp's split `a = hi + lo` into two 26-bit halves (exact for
/// `|a| < 2^996`).
#[inline]
fn split(a: f64) -> (f64, f64) {
    const C: f64 = 134_217_729.0; // 2^27 + 1
    let t = C * a;
    let hi = t - (t - a);
    (hi, a - hi)
}

/// Exact `a b = p + e` by Dekker's product (no fused multiply-add: without
/// the `fma` target feature `f64::mul_add` is a call into software `fma`,
/// which cost more than the rest of `ln`). Same bits as the FMA form while
/// `|a|, |b| < 2^996` and `a b` does not underflow.
#[inline]
pub(crate) fn two_prod(a: f64, b: f64) -> (f64, f64) {
    let p = a * b;
    let (ah, al) = split(a);
    let (bh, bl) = split(b);
    let e = ((ah * bh - p) + ah * bl + al * bh) + al * bl;
    (p, e)
}

/// `2 pi` as a double-double.
pub(crate) const TWO_PI: Dd = Dd {
    hi: 2.0 * std::f64::consts::PI,
    lo: 2.449_293_598_294_706_4e-16,
};
/// `pi / 2` as a double-double.
pub(crate) const HALF_PI: Dd = Dd {
    hi: std::f64::consts::FRAC_PI_2,
    lo: 6.123_233_995_736_766e-17,
};
/// `pi / 4` as a double-double.
pub(crate) const QUARTER_PI: Dd = Dd {
    hi: std::f64::consts::FRAC_PI_4,
    lo: 3.061_616_997_868_383e-17,
};
/// `ln 2` as a double-double.
pub(crate) const LN2: Dd = Dd {
    hi: std::f64::consts::LN_2,
    lo: 2.319_046_813_846_299_6e-17,
};

/// `1/3`, `1/6`, `1/24`, `1/120` as double-doubles (mpmath, 200 bits).
const THIRD: Dd = Dd {
    hi: 0.333_333_333_333_333_3,
    lo: 1.850_371_707_708_594e-17,
};
const SIXTH: Dd = Dd {
    hi: 0.166_666_666_666_666_66,
    lo: 9.251_858_538_542_97e-18,
};
const INV24: Dd = Dd {
    hi: 0.041_666_666_666_666_664,
    lo: 2.312_964_634_635_742_7e-18,
};
const INV120: Dd = Dd {
    hi: 0.008_333_333_333_333_333,
    lo: 1.156_482_317_317_871_4e-19,
};

/// `1/k` for `k = 23, 21, ..., 5` (the f64 tail of `atanh`, Horner order;
/// constants, so no division at run time).
const ATANH_TAIL: [f64; 10] = {
    let mut c = [0.0; 10];
    let mut j = 0;
    while j < 10 {
        c[j] = 1.0 / (23 - 2 * j) as f64;
        j += 1;
    }
    c
};

/// `1/(k (k + 1))` and `1/((k - 1) k)` for `k = 22, 20, ..., 6` (the f64
/// tails of `sin` and `cos`, nested order).
const SIN_TAIL: [f64; 9] = {
    let mut c = [0.0; 9];
    let mut j = 0;
    while j < 9 {
        let k = (22 - 2 * j) as f64;
        c[j] = 1.0 / (k * (k + 1.0));
        j += 1;
    }
    c
};
const COS_TAIL: [f64; 9] = {
    let mut c = [0.0; 9];
    let mut j = 0;
    while j < 9 {
        let k = (22 - 2 * j) as f64;
        c[j] = 1.0 / ((k - 1.0) * k);
        j += 1;
    }
    c
};

impl Dd {
    #[inline]
    pub(crate) const fn from_f64(a: f64) -> Dd {
        Dd { hi: a, lo: 0.0 }
    }

    /// Exact `a * b`.
    #[inline]
    pub(crate) fn prod(a: f64, b: f64) -> Dd {
        let (hi, lo) = two_prod(a, b);
        Dd { hi, lo }
    }

    /// Exact `a + b`.
    #[inline]
    pub(crate) fn sum(a: f64, b: f64) -> Dd {
        let (hi, lo) = two_sum(a, b);
        Dd { hi, lo }
    }

    #[inline]
    pub(crate) fn to_f64(self) -> f64 {
        self.hi + self.lo
    }

    #[inline]
    pub(crate) fn mul_f64(self, b: f64) -> Dd {
        let (p, e) = two_prod(self.hi, b);
        let e = self.lo * b + e;
        let (hi, lo) = quick_two_sum(p, e);
        Dd { hi, lo }
    }

    #[inline]
    pub(crate) fn add_f64(self, b: f64) -> Dd {
        let (s, e) = two_sum(self.hi, b);
        let (hi, lo) = quick_two_sum(s, e + self.lo);
        Dd { hi, lo }
    }

    /// `self / b` for a double `b`.
    #[inline]
    pub(crate) fn div_f64(self, b: f64) -> Dd {
        let q1 = self.hi / b;
        let (p, e) = two_prod(q1, b);
        let (s, f) = two_sum(self.hi, -p);
        let r = s + (f - e + self.lo);
        let q2 = r / b;
        let (hi, lo) = quick_two_sum(q1, q2);
        Dd { hi, lo }
    }

    /// Square root (`self >= 0`).
    #[inline]
    pub(crate) fn sqrt(self) -> Dd {
        if self.hi <= 0.0 {
            return Dd::from_f64(0.0);
        }
        let q = self.hi.sqrt();
        let r = self - Dd::prod(q, q);
        let (hi, lo) = quick_two_sum(q, r.hi / (2.0 * q));
        Dd { hi, lo }
    }

    /// Natural logarithm (`self > 0`).
    pub(crate) fn ln(self) -> Dd {
        if self.hi.is_nan() || self.hi <= 0.0 {
            return Dd::from_f64(f64::NEG_INFINITY);
        }
        if self.hi < f64::MIN_POSITIVE {
            // Subnormal: scale by 2^600 first (exact).
            let t = Dd {
                hi: self.hi * f64::from_bits((1023 + 600) << 52),
                lo: self.lo * f64::from_bits((1023 + 600) << 52),
            };
            return t.ln() - LN2.mul_f64(600.0);
        }
        // Split self = 2^e m with m in [1/sqrt2, sqrt2) (exact scaling).
        let bits = self.hi.to_bits();
        let mut e = ((bits >> 52) & 0x7ff) as i32 - 1023;
        let mut m = Dd {
            hi: f64::from_bits((bits & !(0x7ff << 52)) | (1023 << 52)),
            lo: 0.0,
        };
        m.lo = self.lo * (m.hi / self.hi);
        if m.hi > std::f64::consts::SQRT_2 {
            m = m.mul_f64(0.5);
            e += 1;
        }
        // ln m = 2 atanh(r), r = (m - 1)/(m + 1), with one division: q1 from
        // the reciprocal, then the remainder's correction (error ~1e-32 |r|).
        let (num, den) = (m.add_f64(-1.0), m.add_f64(1.0));
        let inv = 1.0 / den.hi;
        let q1 = num.hi * inv;
        let q2 = (num - den.mul_f64(q1)).hi * inv;
        let (hi, lo) = quick_two_sum(q1, q2);
        let r = Dd { hi, lo };
        let r2 = r * r;
        let t = r2.hi;
        // t * tail = r^4/5 + r^6/7 + ... + r^24/23 in f64 (<= 1.8e-4).
        let tail = ATANH_TAIL.iter().fold(0.0, |acc, &c| t * (c + acc));
        // 1 + r^2/3 + tail
        let inner = (r2 * THIRD + Dd::from_f64(t * tail)).add_f64(1.0);
        let lnm = (r * inner).mul_f64(2.0);
        LN2.mul_f64(e as f64) + lnm
    }

    /// Reduce mod `2 pi` into `[-pi, pi]` (for |self| up to ~1e8).
    #[inline]
    pub(crate) fn rem_2pi(self) -> Dd {
        // Nearest integer by the 1.5 * 2^52 trick (`f64::round` is a libm
        // call without SSE4.1; ties may go either way, which is harmless).
        const MAGIC: f64 = 6_755_399_441_055_744.0;
        let k = (self.hi / TWO_PI.hi + MAGIC) - MAGIC;
        if k == 0.0 {
            return self;
        }
        self - TWO_PI.mul_f64(k)
    }

    /// `(cos, sin)` of a double-double angle, to ~1e-16 absolute.
    #[inline]
    pub(crate) fn cos_sin(self) -> (f64, f64) {
        let r = self.rem_2pi();
        let (s, c) = r.hi.sin_cos();
        (c - s * r.lo, s + c * r.lo)
    }
}

/// `(sin a, cos a)` as double-doubles for `a in [0, pi/2]` (error <~2e-19).
pub(crate) fn sincos_dd(a: f64) -> (Dd, Dd) {
    let (r, swap) = if a <= std::f64::consts::FRAC_PI_4 {
        (Dd::from_f64(a), false)
    } else {
        (HALF_PI - Dd::from_f64(a), true)
    };
    let r2 = r * r;
    let r4 = r2 * r2;
    let t = r2.hi;
    // sin r = r (1 - r^2/6 + r^4/120 - tail_s), tail_s = r^6/5040 - ...
    // (nested: ts = 1/(6*7) (1 - r^2/(8*9) (1 - ...)), tc = 1/(5*6) (...)).
    let (mut ts, mut tc) = (0.0, 0.0);
    for (&a, &b) in SIN_TAIL.iter().zip(&COS_TAIL) {
        ts = a * (1.0 - t * ts);
        tc = b * (1.0 - t * tc);
    }
    let t3 = t * t * t;
    let tail_s = t3 * ts * INV120.hi; // r^6/5040 (1 - ...)
    let tail_c = t3 * tc * INV24.hi; // r^6/720 (1 - ...)
    let s_inner = ((r4 * INV120 - r2 * SIXTH) - Dd::from_f64(tail_s)).add_f64(1.0);
    let c = ((r4 * INV24 - r2.mul_f64(0.5)) - Dd::from_f64(tail_c)).add_f64(1.0);
    let s = r * s_inner;
    if swap {
        (c, s)
    } else {
        (s, c)
    }
}

impl Add for Dd {
    type Output = Dd;
    #[inline]
    fn add(self, b: Dd) -> Dd {
        let (s, e) = two_sum(self.hi, b.hi);
        let (t, f) = two_sum(self.lo, b.lo);
        let (s, e) = quick_two_sum(s, e + t);
        let (hi, lo) = quick_two_sum(s, e + f);
        Dd { hi, lo }
    }
}

impl Neg for Dd {
    type Output = Dd;
    #[inline]
    fn neg(self) -> Dd {
        Dd {
            hi: -self.hi,
            lo: -self.lo,
        }
    }
}

impl Sub for Dd {
    type Output = Dd;
    #[inline]
    fn sub(self, b: Dd) -> Dd {
        self + (-b)
    }
}

impl Mul for Dd {
    type Output = Dd;
    #[inline]
    fn mul(self, b: Dd) -> Dd {
        let (p, e) = two_prod(self.hi, b.hi);
        let e = self.hi * b.lo + (self.lo * b.hi + e);
        let (hi, lo) = quick_two_sum(p, e);
        Dd { hi, lo }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `(x, hi, lo)` of `ln x` from mpmath at 50 digits.
    const LN_REF: [(f64, f64, f64); 5] = [
        (10.0, std::f64::consts::LN_10, -2.170_756_223_382_249_4e-16),
        (1e-10, -23.025_850_929_940_457, 4.308_315_812_974_967_3e-16),
        (0.7, -0.356_674_943_938_732_45, 4.825_563_799_376_62e-18),
        (1.4, 0.336_472_236_621_212_9, -2.749_511_929_341_821_2e-17),
        (3e5, 12.611_537_753_638_338, 3.782_211_504_340_790_7e-16),
    ];

    #[test]
    fn ln_matches_mpmath_to_double_double() {
        for &(x, hi, lo) in &LN_REF {
            let l = Dd::from_f64(x).ln();
            let err = (l.hi - hi) + (l.lo - lo);
            assert!(err.abs() < 3e-20, "x={x} err={err:e}");
        }
    }

    #[test]
    fn sin_matches_mpmath_to_double_double() {
        for &(a, hi, lo) in &[
            (0.3, 0.295_520_206_661_339_55, 1.831_535_727_679_253_6e-17),
            (1.2, 0.932_039_085_967_226_3, 4.514_654_241_894_944_6e-17),
        ] {
            let (s, _) = sincos_dd(a);
            let err = (s.hi - hi) + (s.lo - lo);
            assert!(err.abs() < 3e-21, "a={a} err={err:e}");
        }
    }

    #[test]
    fn sincos_consistent() {
        for &a in &[
            1e-8,
            0.1,
            0.5,
            0.785,
            0.786,
            1.2,
            std::f64::consts::FRAC_PI_2,
        ] {
            let (s, c) = sincos_dd(a);
            let one = s * s + c * c;
            assert!((one.hi - 1.0).abs() + one.lo.abs() < 2e-19, "a={a} {one:?}");
            assert!((s.hi - a.sin()).abs() < 2e-16);
            assert!((c.hi - a.cos()).abs() < 2e-16);
        }
    }
}
