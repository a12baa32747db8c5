//! Dense check of `K_{i nu}(x)` against Arb (python-flint) tables of random
//! points, by default the committed `data/bessel_dense.csv` (4 000 points):
//!
//! ```text
//! python3 scripts/gen_bessel_reference.py --dense 4000 --seed 7 --out crates/kernel/tests/data/bessel_dense.csv
//! ```
//!
//! and optionally a larger uncommitted one:
//!
//! ```text
//! python3 scripts/gen_bessel_reference.py --dense 60000 --seed 7 --out /tmp/dense.csv
//! BESSEL_DENSE_CSV=/tmp/dense.csv cargo test --test bessel_dense -- --ignored --nocapture
//! ```
//!
//! The generator spreads its random points over the whole domain `nu <= 1500`,
//! `1e-10 <= x <= 1500` (a quarter each: uniform `nu` with log-uniform `x`;
//! `x / nu` in [0.5, 1.5]; the turning band `|x - nu| <= 6 nu^{1/3}`; `nu, x <= 60`);
//! 60 000 points take ~5 min to generate and ~0.5 s to check. Prints the error
//! by region; fails on the target of `bessel_reference.rs` (5e-14, same metric).

use wedgecontact_kernel::bessel::k_imag_scaled_unchecked;

const TARGET: f64 = 5e-14;

fn envelope(nu: f64, x: f64) -> f64 {
    if x >= nu {
        0.0
    } else {
        (2.0 * std::f64::consts::PI).sqrt() * (nu * nu - x * x + nu.powf(4.0 / 3.0)).powf(-0.25)
    }
}

/// Rough region split, as the dispatch in `bessel/mod.rs`.
const REGIONS: [&str; 4] = ["x<=1", "x>=nu", "x<nu,Phi<5", "x<nu,Phi>=5"];

fn region(nu: f64, x: f64) -> usize {
    if x <= 1.0 {
        0
    } else if x >= nu {
        1
    } else {
        let r = nu / x;
        let phi = nu * (r + (r * r - 1.0).sqrt()).ln() - ((nu - x) * (nu + x)).sqrt();
        if phi < 5.0 {
            2
        } else {
            3
        }
    }
}

/// Checks every row of a table against the target; prints the error by region.
fn check(text: &str) {
    let mut worst: Vec<(f64, f64, f64)> = Vec::new();
    // Max error per region, for nu, x <= 600 (the former range) and beyond.
    let mut by_region = [[0.0f64; 4]; 2];
    let mut count = [[0usize; 4]; 2];
    for l in text
        .lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with("nu"))
    {
        let f: Vec<&str> = l.split(',').collect();
        let nu: f64 = f[0].parse().unwrap();
        let x: f64 = f[1].parse().unwrap();
        let want: f64 = f[2].parse().unwrap();
        let got = k_imag_scaled_unchecked(nu, x);
        let scale = want.abs().max(envelope(nu, x)).max(f64::MIN_POSITIVE);
        let mut e = (got - want).abs() / scale;
        if e.is_nan() {
            e = f64::INFINITY;
        }
        let (far, reg) = (usize::from(nu > 600.0 || x > 600.0), region(nu, x));
        by_region[far][reg] = by_region[far][reg].max(e);
        count[far][reg] += 1;
        worst.push((e, nu, x));
    }
    worst.sort_by(|a, b| b.0.partial_cmp(&a.0).unwrap());
    for w in worst.iter().take(25) {
        println!("err {:.3e} at nu = {}, x = {}", w.0, w.1, w.2);
    }
    for (far, label) in ["nu, x <= 600", "nu or x > 600"].iter().enumerate() {
        for (reg, name) in REGIONS.iter().enumerate() {
            println!(
                "{label:>14} {name:<12} {:>6} points, max error {:.2e}",
                count[far][reg], by_region[far][reg]
            );
        }
    }
    let over = worst.iter().filter(|w| w.0 > TARGET).count();
    println!("{} rows; over {TARGET:e}: {over}", worst.len());
    assert!(!worst.is_empty(), "empty table");
    assert_eq!(over, 0);
}

#[test]
fn committed_dense_table() {
    let text = include_str!("data/bessel_dense.csv");
    assert!(text.lines().count() > 3000);
    check(text);
}

#[test]
#[ignore = "needs BESSEL_DENSE_CSV"]
fn dense_table() {
    let Ok(path) = std::env::var("BESSEL_DENSE_CSV") else {
        return;
    };
    check(&std::fs::read_to_string(path).unwrap());
}
