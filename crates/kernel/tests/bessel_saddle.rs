//! The saddle region (`Region::Saddle`: `x < nu`, `Phi >= PHI_SADDLE`) on its
//! own, against the committed Arb tables (the reference one and the smaller
//! dense one, `data/bessel_dense.csv`) and, optionally, a larger dense one:
//!
//! ```text
//! BESSEL_DENSE_CSV=/tmp/dense.csv cargo test --test bessel_saddle -- --ignored --nocapture
//! ```
//!
//! Same metric as `bessel_reference.rs` (relative to the envelope
//! `m = sqrt(2 pi) (nu^2 - x^2 + nu^{4/3})^{-1/4}` for `x < nu`). The bound is
//! the saddle rule's own budget (a few 1e-16 of the envelope), tighter than the
//! 5e-14 target of the whole domain, so that a change of the rule that loses
//! accuracy here fails even while the other regions hide it.

use wedgecontact_kernel::bessel::{k_imag_scaled_unchecked, region, Region};

/// Largest error allowed in the saddle region (measured: 3.8e-16 on the 107
/// saddle rows of the committed table, 4.5e-16 on the 11 815 of a dense table
/// of 59 979 random points).
const SADDLE_BOUND: f64 = 1e-15;

fn envelope(nu: f64, x: f64) -> f64 {
    (2.0 * std::f64::consts::PI).sqrt() * (nu * nu - x * x + nu.powf(4.0 / 3.0)).powf(-0.25)
}

/// Points, max error and where, over the saddle rows of a reference CSV.
fn saddle_errors(text: &str) -> (usize, f64, f64, f64) {
    let mut worst = (0, 0.0, 0.0, 0.0);
    for l in text
        .lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with("nu"))
    {
        let f: Vec<&str> = l.split(',').collect();
        let nu: f64 = f[0].parse().unwrap();
        let x: f64 = f[1].parse().unwrap();
        let want: f64 = f[2].parse().unwrap();
        if region(nu, x) != Region::Saddle {
            continue;
        }
        let got = k_imag_scaled_unchecked(nu, x);
        let e = (got - want).abs() / want.abs().max(envelope(nu, x));
        let e = if e.is_nan() { f64::INFINITY } else { e };
        worst.0 += 1;
        if e > worst.1 {
            worst = (worst.0, e, nu, x);
        }
    }
    worst
}

#[test]
fn saddle_region_on_committed_table() {
    let (n, e, nu, x) = saddle_errors(include_str!("data/bessel_reference.csv"));
    println!("saddle: {n} points, max error {e:.3e} at nu = {nu}, x = {x}");
    assert!(n >= 100, "only {n} saddle rows");
    assert!(e <= SADDLE_BOUND, "{e:e} at nu = {nu}, x = {x}");
}

#[test]
fn saddle_region_on_committed_dense_table() {
    let (n, e, nu, x) = saddle_errors(include_str!("data/bessel_dense.csv"));
    println!("saddle: {n} points, max error {e:.3e} at nu = {nu}, x = {x}");
    assert!(n >= 300, "only {n} saddle rows");
    assert!(e <= SADDLE_BOUND, "{e:e} at nu = {nu}, x = {x}");
}

#[test]
#[ignore = "needs BESSEL_DENSE_CSV"]
fn saddle_region_on_dense_table() {
    let Ok(path) = std::env::var("BESSEL_DENSE_CSV") else {
        return;
    };
    let (n, e, nu, x) = saddle_errors(&std::fs::read_to_string(path).unwrap());
    println!("saddle: {n} points, max error {e:.3e} at nu = {nu}, x = {x}");
    assert!(n > 0, "no saddle rows");
    assert!(e <= SADDLE_BOUND, "{e:e} at nu = {nu}, x = {x}");
}
