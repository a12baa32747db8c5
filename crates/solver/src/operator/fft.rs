//! Real FFTs of one length for the Toeplitz-in-y matvec: a thin wrapper over
//! `realfft` (real-to-complex on `rustfft`: SIMD, any length) that owns the
//! two plans and hands out per-thread work buffers.

use rayon::prelude::*;
use realfft::num_complex::Complex;
use realfft::{ComplexToReal, RealFftPlanner, RealToComplex};
use std::sync::{Arc, Mutex};
use wedgecontact_kernel::Par;

/// Buffers kept between products: a product takes one set (or makes one
/// when every set is in use, e.g. by another thread) and gives it back, so
/// the iteration does not map fresh pages each product (about a tenth of
/// a bare solve's time went to those page faults). A clone starts empty.
#[derive(Default)]
pub(crate) struct Pool<T>(Mutex<Vec<T>>);

impl<T> Pool<T> {
    /// A set from the pool, or `make()`.
    pub(crate) fn take(&self, make: impl FnOnce() -> T) -> T {
        let got = self.0.lock().ok().and_then(|mut v| v.pop());
        got.unwrap_or_else(make)
    }

    /// Give a set back.
    pub(crate) fn give(&self, t: T) {
        if let Ok(mut v) = self.0.lock() {
            v.push(t);
        }
    }
}

impl<T> Clone for Pool<T> {
    fn clone(&self) -> Self {
        Pool(Mutex::new(Vec::new()))
    }
}

impl<T> std::fmt::Debug for Pool<T> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("Pool")
    }
}

/// A complex number in f64.
pub(crate) type C64 = Complex<f64>;

/// Forward and inverse real FFT plans of one length `n`.
#[derive(Clone)]
pub(crate) struct Fft {
    fwd: Arc<dyn RealToComplex<f64>>,
    inv: Arc<dyn ComplexToReal<f64>>,
}

impl std::fmt::Debug for Fft {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Fft").field("len", &self.len()).finish()
    }
}

/// Buffers of one thread: the real signal `x` (length `n`), its half
/// spectrum `spec` (`n/2 + 1` bins) and the plans' scratch.
pub(crate) struct Work {
    pub(crate) x: Vec<f64>,
    pub(crate) spec: Vec<C64>,
    scratch: Vec<C64>,
}

impl Fft {
    /// Plans for length `n >= 1`.
    pub(crate) fn new(n: usize) -> Fft {
        let mut planner = RealFftPlanner::new();
        Fft {
            fwd: planner.plan_fft_forward(n),
            inv: planner.plan_fft_inverse(n),
        }
    }

    /// Length `n` of the transform.
    pub(crate) fn len(&self) -> usize {
        self.fwd.len()
    }

    /// Number of stored bins `n/2 + 1` (the rest follow by conjugate symmetry).
    pub(crate) fn bins(&self) -> usize {
        self.len() / 2 + 1
    }

    /// Zeroed buffers sized for these plans.
    pub(crate) fn work(&self) -> Work {
        let scratch = self.fwd.get_scratch_len().max(self.inv.get_scratch_len());
        Work {
            x: vec![0.0; self.len()],
            spec: vec![C64::default(); self.bins()],
            scratch: vec![C64::default(); scratch],
        }
    }

    /// `spec_f = sum_m x_m e^{-2 pi i f m / n}`, `f <= n/2`; `x` is overwritten.
    pub(crate) fn forward(&self, w: &mut Work) {
        // Only fails on buffer lengths, which `work()` fixes.
        let ok = self
            .fwd
            .process_with_scratch(&mut w.x, &mut w.spec, &mut w.scratch);
        debug_assert!(ok.is_ok());
    }

    /// `x_m = sum_f spec_f e^{2 pi i f m / n}` over the full Hermitian
    /// spectrum (no `1/n` factor); `spec` is overwritten. The imaginary parts
    /// of bin 0 (and `n/2` for even `n`) are taken as zero.
    pub(crate) fn inverse(&self, w: &mut Work) {
        w.spec[0].im = 0.0;
        if self.len().is_multiple_of(2) {
            w.spec[self.bins() - 1].im = 0.0;
        }
        let ok = self
            .inv
            .process_with_scratch(&mut w.spec, &mut w.x, &mut w.scratch);
        debug_assert!(ok.is_ok());
    }
}

/// `(dot(t, a), dot(t, b))` in one pass over `t`, bit for bit
/// [`wedgecontact_kernel::par::dot`]'s
/// order (four lanes, then the tail): the products' hot loop reads each
/// block once for the real and imaginary parts and has eight independent sums.
#[inline]
pub(crate) fn dot2(t: &[f64], a: &[f64], b: &[f64]) -> (f64, f64) {
    let n = t.len();
    debug_assert!(a.len() == n && b.len() == n);
    let full = n - n % 4;
    let (mut sa, mut sb) = ([0.0f64; 4], [0.0f64; 4]);
    for ((x, y), z) in t[..full]
        .chunks_exact(4)
        .zip(a[..full].chunks_exact(4))
        .zip(b[..full].chunks_exact(4))
    {
        for l in 0..4 {
            sa[l] += x[l] * y[l];
            sb[l] += x[l] * z[l];
        }
    }
    let tail = |v: &[f64]| -> f64 { t[full..].iter().zip(&v[full..]).map(|(x, y)| x * y).sum() };
    (
        (sa[0] + sa[1]) + (sa[2] + sa[3]) + tail(a),
        (sb[0] + sb[1]) + (sb[2] + sb[3]) + tail(b),
    )
}

/// The range `klo..khi` of `0..n` holding every `k` with `nonzero(k)`, widened
/// so that [`dot2`] on it groups the products in the same lanes as on `0..n`:
/// `klo` a multiple of 4, `khi` a multiple of 4 or `n` (empty: `0..0`).
pub(crate) fn lanes(n: usize, nonzero: impl Fn(usize) -> bool) -> (usize, usize) {
    let Some(first) = (0..n).find(|&k| nonzero(k)) else {
        return (0, 0);
    };
    let last = (first..n).rev().find(|&k| nonzero(k)).unwrap_or(first);
    let full = n - n % 4;
    let hi = (last + 1).next_multiple_of(4);
    (first - first % 4, if hi > full { n } else { hi })
}

/// Run `f(index, chunk)` over `chunk`-sized pieces of `data`, serially or on rayon.
pub(crate) fn chunks<T, F>(par: Par, data: &mut [T], chunk: usize, f: F)
where
    T: Send,
    F: Fn(usize, &mut [T]) + Sync + Send,
{
    match par {
        Par::Seq => data
            .chunks_mut(chunk)
            .enumerate()
            .for_each(|(i, c)| f(i, c)),
        Par::Rayon => data
            .par_chunks_mut(chunk)
            .enumerate()
            .for_each(|(i, c)| f(i, c)),
    }
}

/// [`chunks`] with FFT work buffers made once per thread (results do not
/// depend on which thread ran a chunk: `f` overwrites what it reads).
pub(crate) fn chunks_fft<T, F>(par: Par, fft: &Fft, data: &mut [T], chunk: usize, f: F)
where
    T: Send,
    F: Fn(&mut Work, usize, &mut [T]) + Sync + Send,
{
    match par {
        Par::Seq => {
            let mut w = fft.work();
            data.chunks_mut(chunk)
                .enumerate()
                .for_each(|(i, c)| f(&mut w, i, c))
        }
        Par::Rayon => data
            .par_chunks_mut(chunk)
            .enumerate()
            .for_each_init(|| fft.work(), |w, (i, c)| f(w, i, c)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_naive_dft_and_inverts() {
        for n in [2, 16, 30, 31] {
            let x: Vec<f64> = (0..n)
                .map(|i| ((i * 7 % 5) as f64).sin() + 0.1 * i as f64)
                .collect();
            let fft = Fft::new(n);
            let mut w = fft.work();
            w.x.copy_from_slice(&x);
            fft.forward(&mut w);
            for f in 0..fft.bins() {
                let (mut sr, mut si) = (0.0, 0.0);
                for (m, xm) in x.iter().enumerate() {
                    let t = -2.0 * std::f64::consts::PI * (f * m) as f64 / n as f64;
                    sr += xm * t.cos();
                    si += xm * t.sin();
                }
                assert!((w.spec[f].re - sr).abs() < 1e-12, "n {n} f {f}");
                assert!((w.spec[f].im - si).abs() < 1e-12, "n {n} f {f}");
            }
            fft.inverse(&mut w);
            for i in 0..n {
                assert!((w.x[i] / n as f64 - x[i]).abs() < 1e-13, "n {n} i {i}");
            }
        }
    }
}
