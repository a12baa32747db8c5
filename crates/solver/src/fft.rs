//! Real FFTs of one length for the Toeplitz-in-y matvec: a thin wrapper over
//! `realfft` (real-to-complex on `rustfft`: SIMD, any length) that owns the
//! two plans and hands out per-thread work buffers.

use realfft::num_complex::Complex;
use realfft::{ComplexToReal, RealFftPlanner, RealToComplex};
use std::sync::Arc;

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
