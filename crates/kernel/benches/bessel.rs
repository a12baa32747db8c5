//! Per-value cost of `K_{i nu}(x)`: `k_imag_scaled_unchecked` vs the naive
//! cosine integral `k_imag_naive`, on fixed point sets:
//!
//! * `hot`: 2048 points, `nu` uniform in [0, 60], `x` uniform in (0, 60];
//! * `range`: 2048 points, `nu` uniform in [0, 500], `x` log-uniform in [1e-10, 600];
//! * `domain`: 2048 points, `nu` uniform in [0, 1500], `x` log-uniform in
//!   [1e-10, 1500] (the whole domain; ours only: the naive integral needs
//!   ~1e5 nodes per value there).
//!
//! Criterion reports the time per batch, with `Throughput::Elements` giving
//! values per second. Before that, a quick pass prints the median (and the
//! 90th percentile) over the points of the per-point time, each point timed
//! over repeated calls, and where the time goes by region
//! ([`wedgecontact_kernel::bessel::region`]) on the 576 points of
//! `scripts/bench_bessel.py` (`nu` in [0, 60] by 24, `x` log-spaced in
//! [0.01, 1] by 6 then linear in [2, 60] by 18): points, mean time per value
//! and share of the total, each point's time the best of 5 rounds.
//! `bessel_batch_script` times `k_imag_batch` on those 576 points, serial
//! and on the rayon pool.
//!
//! `CARGO_TARGET_DIR=/tmp/targets/bessel cargo bench -p wedgecontact-kernel --bench bessel`

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use std::collections::BTreeMap;
use std::hint::black_box;
use std::time::Instant;
use wedgecontact_kernel::bessel::{
    k_imag_batch, k_imag_naive, k_imag_scaled_unchecked, region, Region,
};
use wedgecontact_kernel::Par;

/// Deterministic uniform numbers in [0, 1) (64-bit LCG, top 53 bits).
struct Lcg(u64);

impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn hot_points() -> Vec<(f64, f64)> {
    let mut r = Lcg(1);
    (0..2048)
        .map(|_| (60.0 * r.next(), 60.0 * (1.0 - r.next())))
        .collect()
}

fn range_points() -> Vec<(f64, f64)> {
    let mut r = Lcg(2);
    let (a, b) = (1e-10f64.ln(), 600f64.ln());
    (0..2048)
        .map(|_| (500.0 * r.next(), (a + (b - a) * r.next()).exp()))
        .collect()
}

fn domain_points() -> Vec<(f64, f64)> {
    let mut r = Lcg(3);
    let (a, b) = (1e-10f64.ln(), 1500f64.ln());
    (0..2048)
        .map(|_| (1500.0 * r.next(), (a + (b - a) * r.next()).exp()))
        .collect()
}

/// The grid of `scripts/bench_bessel.py` (its defaults `--n-nu 24 --n-x 24`).
fn script_points() -> Vec<(f64, f64)> {
    let mut pts = Vec::with_capacity(576);
    for i in 0..24 {
        let nu = 60.0 * i as f64 / 23.0;
        for j in 0..24 {
            let x = if j < 6 {
                (0.01f64.ln() * (1.0 - j as f64 / 5.0)).exp()
            } else {
                2.0 + 58.0 * (j - 6) as f64 / 17.0
            };
            pts.push((nu, x));
        }
    }
    pts
}

/// Per region: points, mean ns per value, share of the total time.
fn by_region(pts: &[(f64, f64)]) -> BTreeMap<Region, (usize, f64)> {
    let mut out = BTreeMap::new();
    for &(nu, x) in pts {
        let reps = 50;
        let mut best = f64::INFINITY;
        for _ in 0..5 {
            let start = Instant::now();
            for _ in 0..reps {
                black_box(k_imag_scaled_unchecked(black_box(nu), black_box(x)));
            }
            best = best.min(start.elapsed().as_nanos() as f64 / reps as f64);
        }
        let e = out.entry(region(nu, x)).or_insert((0, 0.0));
        e.0 += 1;
        e.1 += best;
    }
    out
}

/// A function of `(nu, x)` under test.
type Kfn = fn(f64, f64) -> f64;

/// Median and 90th percentile over points of the per-call time (ns).
fn per_point(pts: &[(f64, f64)], f: Kfn) -> (f64, f64) {
    let mut t: Vec<f64> = pts
        .iter()
        .map(|&(nu, x)| {
            let reps = 20;
            let start = Instant::now();
            for _ in 0..reps {
                black_box(f(black_box(nu), black_box(x)));
            }
            start.elapsed().as_nanos() as f64 / reps as f64
        })
        .collect();
    t.sort_by(|a, b| a.partial_cmp(b).unwrap());
    (t[t.len() / 2], t[t.len() * 9 / 10])
}

fn bench(c: &mut Criterion) {
    let both: &[(&str, Kfn)] = &[
        ("k_imag_scaled_unchecked", k_imag_scaled_unchecked),
        ("k_imag_naive", k_imag_naive),
    ];
    let sets = [
        ("hot", hot_points(), both),
        ("range", range_points(), both),
        ("domain", domain_points(), &both[..1]),
    ];
    for (set, pts, funcs) in &sets {
        for (name, f) in funcs.iter() {
            let (med, p90) = per_point(pts, *f);
            eprintln!("{set:>5} {name:<24} per-point median {med:8.1} ns, p90 {p90:8.1} ns");
        }
    }
    let grid = by_region(&script_points());
    let total: f64 = grid.values().map(|v| v.1).sum();
    for (r, (n, t)) in &grid {
        eprintln!(
            "script grid {r:>7?}: {n:3} points, mean {:7.1} ns/value, {:4.1} % of the time",
            t / *n as f64,
            100.0 * t / total
        );
    }
    eprintln!("script grid   total: mean {:.1} ns/value", total / 576.0);
    for (set, pts, funcs) in &sets {
        let mut g = c.benchmark_group(format!("bessel_{set}"));
        g.throughput(Throughput::Elements(pts.len() as u64));
        g.sample_size(20);
        for (name, f) in funcs.iter() {
            g.bench_with_input(BenchmarkId::new(*name, pts.len()), pts, |b, pts| {
                b.iter(|| {
                    let mut s = 0.0;
                    for &(nu, x) in pts {
                        s += f(black_box(nu), black_box(x));
                    }
                    s
                })
            });
        }
        g.finish();
    }
    // The batch entry point on the script's grid, one thread and the pool:
    // what `scripts/bench_bessel.py` times from Python, without Python.
    let (nu, x): (Vec<f64>, Vec<f64>) = script_points().into_iter().unzip();
    let mut g = c.benchmark_group("bessel_batch_script");
    g.throughput(Throughput::Elements(nu.len() as u64));
    g.sample_size(50);
    for (name, par) in [("seq", Par::Seq), ("rayon", Par::Rayon)] {
        g.bench_function(BenchmarkId::new("k_imag_batch", name), |b| {
            b.iter(|| k_imag_batch(black_box(&nu), black_box(&x), false, par).unwrap())
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
