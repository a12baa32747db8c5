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

/// Estimated work (ns) below which [`fill_weighted`] runs on the calling
/// thread: a sleeping rayon worker of this 2-vCPU VM starts some 30-45 us
/// after it is woken (measured), so a second thread cannot pay off below
/// about twice that.
pub const WEIGHTED_SERIAL_NS: u64 = 80_000;

/// Fill `out[i] = f(i)` like [`fill`], with `cost[i]` the estimated time
/// (ns) of `f(i)`: serial below [`WEIGHTED_SERIAL_NS`] in total; else the
/// slice is split recursively at its cost midpoint (`rayon::join`) down to
/// pieces of about `1 / (8 threads)` of the total, so a batch whose
/// expensive points are clustered (at large `nu` in a nu-major grid) is
/// still shared evenly, and a worker that wakes late takes what is left.
/// The schedule changes only the time: each value is the same `f(i)`.
///
/// ```
/// use wedgecontact_kernel::par::{fill_weighted, Par};
/// let cost: Vec<u32> = (0..1000).map(|i| if i < 900 { 100 } else { 5000 }).collect();
/// let (mut a, mut b) = (vec![0.0; 1000], vec![0.0; 1000]);
/// fill_weighted(Par::Seq, &mut a, &cost, |i| (i as f64).sqrt());
/// fill_weighted(Par::Rayon, &mut b, &cost, |i| (i as f64).sqrt());
/// assert_eq!(a, b);
/// ```
///
/// # Panics
/// If `cost.len() != out.len()`.
pub fn fill_weighted<F>(par: Par, out: &mut [f64], cost: &[u32], f: F)
where
    F: Fn(usize) -> f64 + Sync + Send,
{
    fill_weighted_slices(par, out, cost, |lo, out| {
        for (i, o) in out.iter_mut().enumerate() {
            *o = f(lo + i);
        }
    });
}

/// [`fill_weighted`] for a caller that fills a whole piece at once:
/// `fill(lo, piece)` sets `piece[i]` to value `lo + i` (so it can evaluate
/// several values together, such as independent recurrences in lock step),
/// on pieces chosen exactly as [`fill_weighted`] chooses them. Whatever the
/// pieces, each value must come out the same for the bits not to depend on
/// the schedule.
///
/// ```
/// use wedgecontact_kernel::par::{fill_weighted_slices, Par};
/// let cost = vec![100u32; 5000];
/// let mut out = vec![0.0; 5000];
/// fill_weighted_slices(Par::Rayon, &mut out, &cost, |lo, piece| {
///     for (i, o) in piece.iter_mut().enumerate() {
///         *o = (lo + i) as f64;
///     }
/// });
/// assert!(out.iter().enumerate().all(|(i, &v)| v == i as f64));
/// ```
///
/// # Panics
/// If `cost.len() != out.len()`.
pub fn fill_weighted_slices<F>(par: Par, out: &mut [f64], cost: &[u32], fill: F)
where
    F: Fn(usize, &mut [f64]) + Sync + Send,
{
    assert_eq!(cost.len(), out.len(), "one cost per value");
    let serial = |out: &mut [f64], lo: usize| fill(lo, out);
    // prefix[i] = sum of cost[..i].
    let mut prefix = Vec::with_capacity(cost.len() + 1);
    let mut acc = 0u64;
    prefix.push(0);
    for &c in cost {
        acc += u64::from(c);
        prefix.push(acc);
    }
    if par == Par::Seq || acc < WEIGHTED_SERIAL_NS || rayon::current_num_threads() < 2 {
        return serial(out, 0);
    }
    let leaf = acc / (8 * rayon::current_num_threads() as u64);
    split_at_cost(out, 0, &prefix, leaf.max(1), &serial);
}

/// [`fill_weighted`]'s recursion on `out = values lo..lo + out.len()`.
fn split_at_cost<S>(out: &mut [f64], lo: usize, prefix: &[u64], leaf: u64, serial: &S)
where
    S: Fn(&mut [f64], usize) + Sync,
{
    let hi = lo + out.len();
    let work = prefix[hi] - prefix[lo];
    if work <= leaf || out.len() < 2 {
        return serial(out, lo);
    }
    // Split where the cost of lo..mid first reaches half, kept inside (lo, hi).
    let half = prefix[lo] + work / 2;
    let below = prefix[lo..=hi].partition_point(|&p| p <= half);
    let mid = (lo + below).clamp(lo + 1, hi - 1);
    let (a, b) = out.split_at_mut(mid - lo);
    rayon::join(
        || split_at_cost(a, lo, prefix, leaf, serial),
        || split_at_cost(b, mid, prefix, leaf, serial),
    );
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

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::atomic::{AtomicUsize, Ordering};

    /// Every index is evaluated exactly once, whatever the cost profile.
    #[test]
    fn fill_weighted_evaluates_each_value_once() {
        let profiles: Vec<Vec<u32>> = vec![
            vec![],
            vec![u32::MAX],
            vec![0; 1000],
            vec![1, u32::MAX, 1],
            (0..5000)
                .map(|i| if i > 4900 { 3000 } else { 165 })
                .collect(),
            (0..777).map(|i| (i * 37 % 1000) as u32 * 1000).collect(),
        ];
        for cost in &profiles {
            let calls: Vec<AtomicUsize> = cost.iter().map(|_| AtomicUsize::new(0)).collect();
            let mut out = vec![-1.0; cost.len()];
            fill_weighted(Par::Rayon, &mut out, cost, |i| {
                calls[i].fetch_add(1, Ordering::Relaxed);
                i as f64
            });
            for (i, (o, c)) in out.iter().zip(&calls).enumerate() {
                assert_eq!(*o, i as f64);
                assert_eq!(c.load(Ordering::Relaxed), 1, "index {i}");
            }
        }
    }
}
