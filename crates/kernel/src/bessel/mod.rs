//! `K_{i nu}(x)`: the Macdonald function (modified Bessel function of the second
//! kind) of imaginary order, for real `nu` and `x > 0`.
//!
//! Domain: `|nu| <= NU_MAX = 1500`, `0 < x <= X_MAX = 1500` (that of Gil,
//! Segura & Temme's TOMS Algorithm 831, down to the smallest positive `x`).
//! The checked functions reject input outside it with
//! [`KernelError::InvalidInput`]; the unchecked hot path evaluates anywhere
//! (finite for every finite input) but is validated only inside.
//!
//! The dispatch by region lives here; each method has its own file headed by
//! its region, thresholds and sources. For `nu >= 0` (even in `nu`), `x > 0`:
//!
//! | region | method | file |
//! |---|---|---|
//! | `nu > 2e4` or `x > 1e6` (far outside the domain; unchecked path only) | leading-order asymptotics, finite only | `asymptotic.rs` |
//! | `x <= 1`, or `x < nu` with series terms growing `<= 20x` | power series, double-double phase | `series.rs` |
//! | `x < nu`, `Phi = nu acosh(nu/x) - sqrt(nu^2-x^2) >= 5` | steepest descent through one saddle, `H(w) = i tau^2`, trapezoid in `tau`; path continued to every third node, the rest by Hermite, all finished by one vectorised Chebyshev step | `saddle.rs` |
//! | `x < nu`, `Phi < 5` (turning-point band) | trapezoid on `Im t = pi/2 - eps`, `eps = nu^{-1/3}` | `line.rs` |
//! | `x >= nu`, `x > 1` | trapezoid on the line through the saddle, `eps = max(acos(nu/x), nu^{-1/3})` | `line.rs` |
//!
//! Cost per value, one thread of the 2-core test machine, mean over the
//! 576 points of `scripts/bench_bessel.py` (`benches/bessel.rs`), before the
//! changes below: series ~165 ns, line ~340 ns, band ~600 ns, saddle ~3 us.
//! On its 200 000-point batch (`examples/bessel_profile.rs`) the series
//! serves 50 % of the points, the line rule 39 %, the band 7 %, the saddle
//! rule 4 % (~1/4 of the time). Instructions per region on that batch
//! (callgrind, AVX2 path, without the grid's construction), before -> now:
//! series 104 -> 54 M (its phase vectorised across lanes, `nu` factors
//! formed once per run of equal `nu`), line 188 -> 162 M and band 70 -> 60 M
//! (fused Horner steps in the node loop), saddle 125 -> 100 M (the seed
//! chain on `vmath`); one-thread CPU time of the batch 1.41x lower (median,
//! same run, load ~7). [`k_imag_batch`] shares a batch between
//! threads by an estimate of these costs
//! ([`par::fill_weighted_slices`](crate::par::fill_weighted_slices)),
//! serially when small; within a piece the points of each region but the
//! far one are queued and go eight at a time (same bits as one at a time):
//! the series through the lock-step term loop and phase of `series.rs`, the
//! line and band points through one vectorised pass that forms their rules
//! (`line.rs`; the setup was half of those regions' time), the saddle points
//! through chains seeded in lock step across points (`saddle.rs`; the chains
//! were a quarter of the batch's time). Those two lanes took the batch on
//! one thread from a median 209-235 to 127-131 ns per value (three rounds
//! alternating with the previous build, load 1.5-1.7). What is left is
//! mostly the line rule's node loop (about a third, throughput-bound at the
//! vector width), the series (a tenth) and the saddle's chains and refining
//! pass (a fifth; perf, same batch).
//!
//! `dd.rs` holds the double-double helpers for the large phases/exponents;
//! `vmath.rs` the branch-free `exp`/`cos`/`sin_cos` of the line rules' and
//! the saddle rule's node loops, run at the CPU's vector width (with FMA
//! where the CPU has it, same bits on every width). The
//! band/saddle threshold `Phi = 5` is set by cost (the band rule is ~2.8x
//! cheaper: 0.66 vs 1.8 us per value near `Phi = 5`) within accuracy: the
//! two rules differ by <= 2.7e-15 of the envelope for `Phi` in [3, 5),
//! 7.9e-15 in [6, 8), so the band cannot move up at full accuracy.
//!
//! Error metric: `|Ks - Ks_ref| / max(|Ks_ref|, m, f64::MIN_POSITIVE)` with `Ks`
//! the scaled value `e^{pi nu/2} K_{i nu}(x)` and `m` the envelope
//! `sqrt(2 pi) (nu^2 - x^2 + nu^{4/3})^{-1/4}` for `x < nu` (`m = 0` for
//! `x >= nu`: relative error). The floor only acts where `Ks` itself underflows
//! a double (`x >~ nu + 708`); there the result is 0 or subnormal, exact to
//! ~1e-321 absolute. Measured against Arb (python-flint), target 5e-14:
//! 3.0e-15 on the committed table (1378 points over the whole domain, `x` down
//! to 5e-324; `tests/bessel_reference.rs`), 5.3e-15 on 59 979 random points of
//! the domain (3.8e-15 where `nu` or `x` > 600; `tests/bessel_dense.rs`). The
//! largest errors are at `nu < 60` (series at `5 < nu < 10`, band at `x ~ 30`).
mod asymptotic;
mod dd;
mod line;
mod naive;
mod saddle;
mod series;
mod vmath;

pub use naive::k_imag_naive;

/// Series region: `x <= SERIES_X`, or `x < nu` with the largest term of the
/// series at most `SERIES_GROWTH` times the first (see [`series_ok`]).
const SERIES_X: f64 = 1.0;
const SERIES_GROWTH: f64 = 20.0;
/// Saddle-point integral for `x < nu` where `Phi(nu, x) >= PHI_SADDLE`.
const PHI_SADDLE: f64 = 5.0;
/// Beyond these (far outside the domain, reachable only through the unchecked
/// path) only the leading-order asymptotics are used, to stay finite.
const NU_FAR: f64 = 2.0e4;
const X_FAR: f64 = 1.0e6;

/// Largest `|nu|` of the validated domain (the checked functions reject more).
pub const NU_MAX: f64 = 1500.0;
/// Largest `x` of the validated domain (the checked functions reject more).
pub const X_MAX: f64 = 1500.0;
/// The ranges as the error messages state them (kept equal to the constants by a test).
const NU_RANGE: &str = "finite with |nu| <= 1500 (the validated domain)";
const X_RANGE: &str = "finite, > 0 and <= 1500 (the validated domain)";

use crate::error::{check, KernelError, Result};
use crate::par::{fill_weighted_slices, Par};

/// Validate `(nu, x)` against the domain and return `|nu|` (the function is
/// even in `nu`).
fn checked(nu: f64, x: f64) -> Result<(f64, f64)> {
    check("nu", nu, NU_RANGE, |v| v.abs() <= NU_MAX)?;
    check("x", x, X_RANGE, |v| v > 0.0 && v <= X_MAX)?;
    Ok((nu.abs(), x))
}

/// Whether the power series' terms `|(x^2/4)^k / (k! (1 + i nu)_k)|` stay below
/// `SERIES_GROWTH` (the cancellation factor of the series for `x < nu`).
#[inline]
fn series_ok(nu: f64, x: f64) -> bool {
    let z = 0.25 * x * x;
    let mut g = 1.0;
    let mut k = 1.0_f64;
    loop {
        let r = z / (k * (k * k + nu * nu).sqrt());
        if r <= 1.0 {
            return true;
        }
        g *= r;
        if g > SERIES_GROWTH {
            return false;
        }
        k += 1.0;
    }
}

/// The method [`k_imag_scaled_unchecked`] uses at `(nu, x)`: the rows of the
/// table in the module docs (exposed for benchmarks and tests that measure a
/// region on its own).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Region {
    /// `nu > 2e4` or `x > 1e6`: leading-order asymptotics (outside the domain).
    Far,
    /// Power series (`x <= 1`, or `x < nu` with mild term growth).
    Series,
    /// `x < nu`, `Phi >= 5`: steepest descent through one saddle.
    Saddle,
    /// `x < nu`, `Phi < 5`: trapezoid on the line below the merging saddles.
    Band,
    /// `x >= nu`, `x > 1`: trapezoid on the line through the saddle.
    Line,
}

/// The region of `(nu, x)` for `nu >= 0`, `x > 0` (see [`Region`]).
///
/// ```
/// use wedgecontact_kernel::bessel::{region, Region};
/// assert_eq!(region(0.0, 0.5), Region::Series);
/// assert_eq!(region(5.0, 30.0), Region::Line);
/// assert_eq!(region(60.0, 20.0), Region::Series);
/// assert_eq!(region(60.0, 40.0), Region::Saddle);
/// assert_eq!(region(60.0, 55.0), Region::Band);
/// ```
#[inline]
pub fn region(nu: f64, x: f64) -> Region {
    if nu > NU_FAR || x > X_FAR {
        return Region::Far;
    }
    if x <= SERIES_X || (x < nu && series_ok(nu, x)) {
        return Region::Series;
    }
    if x < nu {
        // Cheap f64 estimate of the Debye phase for the dispatch only.
        let r = nu / x;
        let phi = nu * (r + (r * r - 1.0).sqrt()).ln() - ((nu - x) * (nu + x)).sqrt();
        if phi >= PHI_SADDLE {
            return Region::Saddle;
        }
        return Region::Band;
    }
    Region::Line
}

/// Rough time (ns, one thread of the 2-core test machine) of
/// [`k_imag_scaled_unchecked`] at `(nu, x)`, `nu >= 0`, for sharing a batch
/// between threads only (a wrong guess costs time, never accuracy). It mimics
/// [`region`] without its loops and logarithms: series for `x <= 1` or
/// `x^2 <= 12 nu` (about where the terms grow 20x), the line rule for
/// `x >= nu`, else the band where `nu - x < 3 nu^{1/3}` (`Phi <~ 5`) and the
/// saddle rule beyond. The times are the per-region means (module docs).
#[inline]
fn cost_ns(nu: f64, x: f64) -> u32 {
    let d = nu - x;
    if x <= SERIES_X || (d > 0.0 && x * x <= 12.0 * nu) {
        165
    } else if d <= 0.0 {
        340
    } else if d * d * d < 27.0 * nu {
        600
    } else {
        3000
    }
}

/// `e^{pi nu / 2} K_{i nu}(x)` for `nu >= 0`, `x > 0`, without validation.
///
/// This is the hot path used by the wedge kernel. Inputs must be finite with
/// `nu >= 0` and `x > 0`; the result is validated for `nu <= NU_MAX`,
/// `x <= X_MAX`, and only finite beyond.
#[inline]
pub fn k_imag_scaled_unchecked(nu: f64, x: f64) -> f64 {
    scaled_in(region(nu, x), nu, x)
}

/// [`k_imag_scaled_unchecked`] with its region already known.
#[inline]
fn scaled_in(r: Region, nu: f64, x: f64) -> f64 {
    match r {
        Region::Far => asymptotic::ks_far(nu, x),
        Region::Series => series::ks_series(nu, x),
        Region::Saddle => saddle::ks_saddle(nu, x),
        Region::Band | Region::Line => line::ks_line(nu, x, r == Region::Band),
    }
}

/// `K_{i nu}(x)` from the scaled value (the one expression of
/// [`k_imag_unchecked`], so that every path gives the same bits).
#[inline]
fn unscale(nu: f64, ks: f64) -> f64 {
    unscale_factor(nu) * ks
}

/// `e^{-pi nu / 2}`, the factor of [`unscale`].
#[inline]
fn unscale_factor(nu: f64) -> f64 {
    (-0.5 * std::f64::consts::PI * nu).exp()
}

/// Points waiting to be evaluated [`LANES`] at a time: their index in the
/// piece, `nu`, `x`, and what the lanes need besides (`T`).
struct Queue<T: Copy> {
    i: [usize; LANES],
    nu: [f64; LANES],
    x: [f64; LANES],
    extra: [T; LANES],
    len: usize,
}

/// Lanes of [`fill_piece`]'s queues (those of the series, line and saddle rules).
const LANES: usize = series::LANES;
const _: () = assert!(line::LANES == LANES && saddle::LANES == LANES);

impl<T: Copy> Queue<T> {
    fn new(fill: T) -> Self {
        Queue {
            i: [0; LANES],
            nu: [0.0; LANES],
            x: [0.0; LANES],
            extra: [fill; LANES],
            len: 0,
        }
    }

    /// Queue a point; true when the queue is full.
    fn push(&mut self, i: usize, nu: f64, x: f64, extra: T) -> bool {
        let k = self.len;
        (self.i[k], self.nu[k], self.x[k], self.extra[k]) = (i, nu, x, extra);
        self.len += 1;
        self.len == LANES
    }

    /// Evaluate the queued points by `f` and hand each `(index, nu, value)`
    /// to `put`; a part-full queue is padded with copies of its first point,
    /// which `f` is told (it gets the number of real lanes) so that it can
    /// skip their per-point work (their values are dropped).
    fn flush(
        &mut self,
        f: impl Fn(&[f64; LANES], &[f64; LANES], &[T; LANES], usize) -> [f64; LANES],
        mut put: impl FnMut(usize, f64, f64),
    ) {
        if self.len == 0 {
            return;
        }
        for j in self.len..LANES {
            (self.nu[j], self.x[j], self.extra[j]) = (self.nu[0], self.x[0], self.extra[0]);
        }
        let ks = f(&self.nu, &self.x, &self.extra, self.len);
        for ((&i, &n), v) in self.i.iter().zip(&self.nu).zip(ks).take(self.len) {
            put(i, n, v);
        }
        self.len = 0;
    }
}

/// Values `lo..lo + out.len()` of [`k_imag_batch`] (inputs already checked):
/// the series points are queued and evaluated [`LANES`] at a time by
/// [`series::ks_series_lanes`], the line and band points by
/// [`line::ks_line_lanes`], the saddle points by
/// [`saddle::ks_saddle_lanes`] (same bits as one at a time), the far ones
/// one by one; `e^{-pi nu/2}` and the series' factors of `nu` alone
/// ([`series::nu_part`]) are formed once per run of equal `nu`.
fn fill_piece(nu: &[f64], x: &[f64], scaled: bool, lo: usize, out: &mut [f64]) {
    let len = out.len();
    // The factor e^{-pi nu/2} of the last nu (a grid repeats nu along x).
    let mut last = (f64::NAN, 0.0);
    let mut put = |i: usize, n: f64, ks: f64| {
        out[i] = if scaled {
            ks
        } else {
            if n != last.0 {
                last = (n, unscale_factor(n));
            }
            last.1 * ks
        };
    };
    // The series' factors of the last nu (arg Gamma: nine atan at nu < 10).
    let mut part = (f64::NAN, series::nu_part(0.0));
    let mut sq = Queue::new(part.1);
    let mut lq = Queue::new(false);
    let mut dq = Queue::new(());
    for i in 0..len {
        let (n, v) = (nu[lo + i].abs(), x[lo + i]);
        match region(n, v) {
            Region::Series => {
                if n != part.0 {
                    part = (n, series::nu_part(n));
                }
                if sq.push(i, n, v, part.1) {
                    sq.flush(series_lanes, &mut put);
                }
            }
            r @ (Region::Line | Region::Band) => {
                if lq.push(i, n, v, r == Region::Band) {
                    lq.flush(line::ks_line_lanes, &mut put);
                }
            }
            Region::Saddle => {
                if dq.push(i, n, v, ()) {
                    dq.flush(saddle_lanes, &mut put);
                }
            }
            r => put(i, n, scaled_in(r, n, v)),
        }
    }
    sq.flush(series_lanes, &mut put);
    lq.flush(line::ks_line_lanes, &mut put);
    dq.flush(saddle_lanes, &mut put);
}

/// [`series::ks_series_lanes`] in the form of a [`Queue`]'s flush (its
/// lanes cost the same full or not).
fn series_lanes(
    nu: &[f64; LANES],
    x: &[f64; LANES],
    p: &[series::NuPart; LANES],
    _: usize,
) -> [f64; LANES] {
    series::ks_series_lanes(nu, x, p)
}

/// [`saddle::ks_saddle_lanes`] in the form of a [`Queue`]'s flush.
fn saddle_lanes(nu: &[f64; LANES], x: &[f64; LANES], _: &[(); LANES], len: usize) -> [f64; LANES] {
    saddle::ks_saddle_lanes(nu, x, len)
}

/// `K_{i nu}(x)` for `nu >= 0`, `x > 0`, without validation.
#[inline]
pub fn k_imag_unchecked(nu: f64, x: f64) -> f64 {
    unscale(nu, k_imag_scaled_unchecked(nu, x))
}

/// `K_{i nu}(x)`, the Macdonald function of imaginary order.
///
/// Even in `nu`; defined on `|nu| <= NU_MAX`, `0 < x <= X_MAX` (an
/// [`KernelError::InvalidInput`] naming the parameter otherwise).
///
/// ```
/// use wedgecontact_kernel::bessel::{k_imag, NU_MAX};
/// // K_0(1) = 0.42102443824070833...
/// let k = k_imag(0.0, 1.0).unwrap();
/// assert!((k - 0.42102443824070833).abs() < 1e-15);
/// assert!(k_imag(1.0, -1.0).is_err());
/// assert!(k_imag(2.0 * NU_MAX, 1.0).is_err());
/// ```
pub fn k_imag(nu: f64, x: f64) -> Result<f64> {
    let (nu, x) = checked(nu, x)?;
    Ok(k_imag_unchecked(nu, x))
}

/// The scaled function `e^{pi |nu| / 2} K_{i nu}(x)`, representable where
/// `K_{i nu}(x)` underflows (large `nu`, `x < nu`). Same domain as [`k_imag`].
///
/// ```
/// use wedgecontact_kernel::bessel::{k_imag, k_imag_scaled};
/// let (nu, x) = (3.0, 2.0);
/// let ratio = k_imag_scaled(nu, x).unwrap() / k_imag(nu, x).unwrap();
/// assert!((ratio - (std::f64::consts::PI * nu / 2.0).exp()).abs() < 1e-10 * ratio);
/// ```
pub fn k_imag_scaled(nu: f64, x: f64) -> Result<f64> {
    let (nu, x) = checked(nu, x)?;
    Ok(k_imag_scaled_unchecked(nu, x))
}

/// Element-wise `K_{i nu}(x)` (or the scaled form) over two equal-length slices;
/// fails on the first point outside the domain of [`k_imag`].
///
/// `Par::Seq` and `Par::Rayon` return identical numbers (each value is
/// [`k_imag_scaled_unchecked`]'s, the series points evaluated eight at a time
/// with the same operations per point). With `Par::Rayon` the points are split
/// between threads by their estimated cost (a batch of expensive points,
/// such as the saddle region at large `nu`, is spread too), and a batch
/// estimated below ~80 us runs on the calling thread.
///
/// ```
/// use wedgecontact_kernel::{bessel::k_imag_batch, Par};
/// let nu = [0.0, 1.0, 2.0];
/// let x = [1.0, 1.0, 1.0];
/// let a = k_imag_batch(&nu, &x, false, Par::Seq).unwrap();
/// let b = k_imag_batch(&nu, &x, false, Par::Rayon).unwrap();
/// assert_eq!(a, b);
/// ```
pub fn k_imag_batch(nu: &[f64], x: &[f64], scaled: bool, par: Par) -> Result<Vec<f64>> {
    if nu.len() != x.len() {
        return Err(KernelError::LengthMismatch {
            what: "nu and x",
            left: nu.len(),
            right: x.len(),
        });
    }
    let mut cost = Vec::with_capacity(nu.len());
    for (&n, &v) in nu.iter().zip(x) {
        let (n, v) = checked(n, v)?;
        cost.push(cost_ns(n, v));
    }
    let mut out = vec![0.0; nu.len()];
    fill_weighted_slices(par, &mut out, &cost, |lo, piece| {
        fill_piece(nu, x, scaled, lo, piece)
    });
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn range_messages_state_the_constants() {
        assert!(NU_RANGE.contains(&format!("<= {NU_MAX}")));
        assert!(X_RANGE.contains(&format!("<= {X_MAX}")));
    }

    #[test]
    fn domain_edges() {
        assert!(k_imag(NU_MAX, X_MAX).is_ok());
        assert!(k_imag(-NU_MAX, f64::MIN_POSITIVE * f64::EPSILON).is_ok());
        let above = |v: f64| f64::from_bits(v.to_bits() + 1);
        for (nu, x) in [
            (above(NU_MAX), 1.0),
            (-above(NU_MAX), 1.0),
            (1.0, above(X_MAX)),
            (1.0, 0.0),
        ] {
            let e = k_imag_scaled(nu, x).unwrap_err();
            let KernelError::InvalidInput { name, value, .. } = e else {
                panic!("{e:?}");
            };
            assert_eq!(value, if name == "nu" { nu } else { x });
        }
    }
}
