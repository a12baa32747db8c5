//! Where the time of the Bessel batch goes, by region: the points of
//! `scripts/bench_bessel.py --batch` (its grid with `N_NU x N_X` points, `nu`
//! in [0, 60], `x` log-spaced in [0.01, 1] for a quarter, linear in [2, 60]
//! for the rest), each region's points evaluated on one thread, best of
//! `REPS` rounds; then the whole batch through `k_imag_batch` (`Par::Seq`
//! and `Par::Rayon`, median of `REPS`; and `Par::Seq` in CPU time of the
//! thread, which a loaded machine disturbs less).
//!
//! `cargo run --release -p wedgecontact-kernel --example bessel_profile -- [N_NU N_X REPS [REGION]]`
//!
//! With `REGION` (`Series`, `Line`, `Band`, `Saddle`) only that region's
//! points are used; with `REPS = 0` the batch is evaluated once on one
//! thread (for `valgrind --tool=callgrind`, whose instruction counts are
//! repeatable on a loaded machine).

use std::hint::black_box;
use std::time::Instant;
use wedgecontact_kernel::bessel::{k_imag_batch, k_imag_scaled_unchecked, region, Region};
use wedgecontact_kernel::Par;

/// The grid of `scripts/bench_bessel.py` (`grid(n_nu, n_x)`).
fn grid(n_nu: usize, n_x: usize) -> (Vec<f64>, Vec<f64>) {
    let n_small = (n_x / 4).max(2);
    let xs: Vec<f64> = (0..n_x)
        .map(|j| {
            if j < n_small {
                (0.01f64.ln() * (1.0 - j as f64 / (n_small - 1) as f64)).exp()
            } else {
                2.0 + 58.0 * (j - n_small) as f64 / (n_x - n_small - 1) as f64
            }
        })
        .collect();
    let (mut nu, mut x) = (Vec::new(), Vec::new());
    for i in 0..n_nu {
        for &v in &xs {
            nu.push(60.0 * i as f64 / (n_nu - 1) as f64);
            x.push(v);
        }
    }
    (nu, x)
}

/// CPU time of this thread (ns, from `/proc/thread-self/schedstat`), or 0
/// where that file does not exist: on a loaded machine it counts only this
/// thread's time slices.
fn thread_cpu_ns() -> u64 {
    std::fs::read_to_string("/proc/thread-self/schedstat")
        .ok()
        .and_then(|s| s.split_whitespace().next()?.parse().ok())
        .unwrap_or(0)
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let arg = |i: usize, d: usize| args.get(i).map_or(d, |s| s.parse().unwrap());
    let (n_nu, n_x, reps) = (arg(1, 400), arg(2, 500), arg(3, 5));
    let (nu, x) = grid(n_nu, n_x);
    let regions = [Region::Series, Region::Line, Region::Band, Region::Saddle];
    let (nu, x) = match args.get(4) {
        None => (nu, x),
        Some(name) => {
            let r = *regions
                .iter()
                .find(|r| format!("{r:?}") == *name)
                .expect("region: Series, Line, Band or Saddle");
            nu.iter()
                .zip(&x)
                .filter(|&(&n, &v)| region(n, v) == r)
                .unzip()
        }
    };
    if reps == 0 {
        let v = k_imag_batch(&nu, &x, false, Par::Seq).unwrap();
        println!("{} points: sum {:e}", v.len(), v.iter().sum::<f64>());
        return;
    }
    let mut total = 0.0;
    let mut rows = Vec::new();
    for r in regions {
        let pts: Vec<(f64, f64)> = nu
            .iter()
            .zip(&x)
            .map(|(&n, &v)| (n, v))
            .filter(|&(n, v)| region(n, v) == r)
            .collect();
        let mut best = f64::INFINITY;
        for _ in 0..reps {
            let t0 = Instant::now();
            for &(n, v) in &pts {
                black_box(k_imag_scaled_unchecked(black_box(n), black_box(v)));
            }
            best = best.min(t0.elapsed().as_secs_f64());
        }
        total += best;
        rows.push((r, pts.len(), best));
    }
    for (r, n, t) in rows {
        println!(
            "{:>7}: {n:7} points ({:4.1} %), {:7.1} ns/value, {:4.1} % of the time",
            format!("{r:?}"),
            100.0 * n as f64 / nu.len() as f64,
            1e9 * t / n.max(1) as f64,
            100.0 * t / total
        );
    }
    println!(
        "  total: {} points, {:.1} ns/value (one thread, best of {reps})",
        nu.len(),
        1e9 * total / nu.len() as f64
    );
    for (name, par) in [("seq", Par::Seq), ("rayon", Par::Rayon)] {
        let mut t: Vec<f64> = (0..reps)
            .map(|_| {
                let t0 = Instant::now();
                black_box(k_imag_batch(&nu, &x, false, par).unwrap());
                t0.elapsed().as_secs_f64()
            })
            .collect();
        t.sort_by(f64::total_cmp);
        println!(
            "k_imag_batch {name:>5}: median {:.1} ns/value, best {:.1} (wall)",
            1e9 * t[t.len() / 2] / nu.len() as f64,
            1e9 * t[0] / nu.len() as f64
        );
    }
    let mut t: Vec<u64> = (0..reps)
        .map(|_| {
            let c0 = thread_cpu_ns();
            black_box(k_imag_batch(&nu, &x, false, Par::Seq).unwrap());
            thread_cpu_ns() - c0
        })
        .collect();
    t.sort_unstable();
    println!(
        "k_imag_batch   seq: median {:.1} ns/value, best {:.1} (CPU time of the thread)",
        t[t.len() / 2] as f64 / nu.len() as f64,
        t[0] as f64 / nu.len() as f64
    );
}
