//! Explicit parallelism: every batch entry point takes a [`Par`]; and the
//! fixed-order reduction [`dot`] that keeps threads' bits identical.

use rayon::prelude::*;

/// How a batch evaluation is spread over threads.
///
/// `Par::Seq` and `Par::Rayon` give bit-identical results: each value is
/// computed by the same scalar code, only the order of work differs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Par {
    /// One thread.
    Seq,
    /// The current rayon thread pool.
    #[default]
    Rayon,
}

/// Work (roughly floating-point operations) below which a parallel region
/// runs on the calling thread: waking a rayon worker and joining it costs
/// some 10-50 us, about what 2^16 operations take, so smaller regions (the
/// products on coarse grids, short fills) were slower on two threads than on
/// one, and their idle workers spun in `sched_yield`.
pub const GRAIN: usize = 1 << 16;

impl Par {
    /// `self` for a region of about `work` operations, `Par::Seq` when
    /// `work < GRAIN`. Callers give regions whose bits do not depend on the
    /// schedule, so the threshold changes only the time.
    ///
    /// ```
    /// use wedgecontact_kernel::par::{Par, GRAIN};
    /// assert_eq!(Par::Rayon.for_work(GRAIN - 1), Par::Seq);
    /// assert_eq!(Par::Rayon.for_work(GRAIN), Par::Rayon);
    /// assert_eq!(Par::Seq.for_work(usize::MAX), Par::Seq);
    /// ```
    #[inline]
    pub fn for_work(self, work: usize) -> Par {
        if work < GRAIN {
            Par::Seq
        } else {
            self
        }
    }
}

/// Fill `out[i] = f(i)` serially or in parallel (serially below 256 values:
/// each `f` costs some 10-1000 operations, see [`GRAIN`]).
pub fn fill<F>(par: Par, out: &mut [f64], f: F)
where
    F: Fn(usize) -> f64 + Sync + Send,
{
    match par.for_work(out.len() << 8) {
        Par::Seq => out.iter_mut().enumerate().for_each(|(i, o)| *o = f(i)),
        Par::Rayon => out
            .par_iter_mut()
            .with_min_len(64)
            .enumerate()
            .for_each(|(i, o)| *o = f(i)),
    }
}

/// `sum a_i b_i` in four interleaved partial sums: vectorisable (a single
/// running sum is bound by the latency of one add per term), and in a fixed
/// order, so every thread and every caller gets the same bits. Extra entries
/// of the longer slice are ignored.
///
/// ```
/// use wedgecontact_kernel::par::dot;
/// let a = [1.0, 2.0, 3.0, 4.0, 5.0];
/// assert_eq!(dot(&a, &a), 55.0);
/// ```
#[inline]
pub fn dot(a: &[f64], b: &[f64]) -> f64 {
    let (ca, cb) = (a.chunks_exact(4), b.chunks_exact(4));
    let tail: f64 = ca
        .remainder()
        .iter()
        .zip(cb.remainder())
        .map(|(x, y)| x * y)
        .sum();
    let mut acc = [0.0f64; 4];
    for (x, y) in ca.zip(cb) {
        for l in 0..4 {
            acc[l] += x[l] * y[l];
        }
    }
    (acc[0] + acc[1]) + (acc[2] + acc[3]) + tail
}
