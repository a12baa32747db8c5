//! Identities of `K_{i nu}(x)` that need no table: the Bessel ODE, `K_0`
//! values, evenness, scaled/unscaled consistency, the orthogonality-type
//! integral `Int_0^inf K_{iu} K_{iv} dt`, the failure of the naive integral
//! for `x << nu`, and serial == parallel batches.

use std::f64::consts::PI;
use wedgecontact_kernel::bessel::{
    k_imag, k_imag_batch, k_imag_naive, k_imag_scaled, k_imag_scaled_unchecked, NU_MAX, X_MAX,
};
use wedgecontact_kernel::Par;

fn envelope(nu: f64, x: f64) -> f64 {
    if x >= nu {
        0.0
    } else {
        (2.0 * PI).sqrt() * (nu * nu - x * x + nu.powf(4.0 / 3.0)).powf(-0.25)
    }
}

/// `x^2 K'' + x K' - (x^2 - nu^2) K = 0` with 5-point differences
/// (`h = x min(0.01, 0.02 / (1 + nu))`, resolving the phase `nu ln x`),
/// residual relative to the sum of the three terms' sizes.
#[test]
fn satisfies_the_bessel_ode() {
    let pts = [
        (0.0, 0.5),
        (0.3, 3.0),
        (5.0, 2.0),
        (5.0, 8.0),
        (10.0, 0.1),
        (30.0, 10.0),
        (30.0, 20.0),
        (30.0, 29.0),
        (30.0, 31.0),
        (60.0, 45.0),
        (100.0, 50.0),
        (200.0, 120.0),
        (200.0, 250.0),
        (400.0, 395.0),
        (1000.0, 990.0),
        (1500.0, 140.0),
        (1500.0, 800.0),
        (1500.0, 1490.0),
        (1200.0, 1500.0),
    ];
    for &(nu, x) in &pts {
        let f = |t: f64| k_imag_scaled_unchecked(nu, t);
        let h = x * (0.02 / (1.0 + nu)).min(0.01);
        let (fm2, fm1, f0, fp1, fp2) = (f(x - 2.0 * h), f(x - h), f(x), f(x + h), f(x + 2.0 * h));
        let d1 = (fm2 - 8.0 * fm1 + 8.0 * fp1 - fp2) / (12.0 * h);
        let d2 = (-fm2 + 16.0 * fm1 - 30.0 * f0 + 16.0 * fp1 - fp2) / (12.0 * h * h);
        let terms = [x * x * d2, x * d1, -(x * x - nu * nu) * f0];
        let res: f64 = terms.iter().sum();
        let size: f64 = terms.iter().map(|t| t.abs()).sum();
        assert!(
            res.abs() <= 1e-7 * size,
            "nu={nu} x={x}: residual {res:e} vs size {size:e}"
        );
    }
}

#[test]
fn k0_known_values() {
    // K_0(x) from mpmath at 30 digits.
    for &(x, k0) in &[
        (1e-10, 23.141_782_445_598_87),
        (0.1, 2.427_069_024_702_016_4),
        (1.0, 0.421_024_438_240_708_33),
        (2.5, 0.062_347_553_200_366_19),
        (10.0, 1.778_006_231_616_765_2e-5),
    ] {
        let k = k_imag(0.0, x).unwrap();
        assert!((k - k0).abs() <= 3e-15 * k0, "x={x}: {k:e} vs {k0:e}");
    }
}

#[test]
fn even_in_nu_and_scaled_consistently() {
    for &nu in &[0.0, 1e-6, 0.7, 3.0, 25.0, 140.0] {
        for &x in &[1e-8, 0.4, 2.0, 9.0, 30.0, 150.0] {
            let a = k_imag(nu, x).unwrap();
            assert_eq!(a, k_imag(-nu, x).unwrap());
            let s = k_imag_scaled(nu, x).unwrap();
            assert_eq!(s, k_imag_scaled(-nu, x).unwrap());
            let back = s * (-0.5 * PI * nu).exp();
            assert!((a - back).abs() <= 1e-15 * back.abs().max(1e-300));
        }
    }
}

/// `Int_0^inf K_{iu}(t) K_{iv}(t) dt = pi^2 / (2 (ch(pi u) + ch(pi v)))`, by the
/// trapezoid rule in `s = ln t` (the integrand is analytic in a strip and decays
/// like `e^s` as `s -> -inf` and doubly exponentially as `s -> +inf`).
#[test]
fn product_integral_identity() {
    for &(u, v) in &[(0.5, 0.5), (0.5, 1.5), (1.0, 3.0), (2.5, 2.5), (4.0, 6.0)] {
        let h = 0.02;
        let (a, b) = (-42.0, 6.5);
        let n = ((b - a) / h) as usize;
        let mut sum = 0.0;
        for k in 0..=n {
            let s = a + k as f64 * h;
            let t = s.exp();
            let w = if k == 0 || k == n { 0.5 } else { 1.0 };
            // Scaled values: the identity scaled by e^{pi (u + v)/2}.
            sum += w * t * k_imag_scaled(u, t).unwrap() * k_imag_scaled(v, t).unwrap();
        }
        let lhs = sum * h;
        let rhs =
            PI * PI / (2.0 * ((PI * u).cosh() + (PI * v).cosh())) * (0.5 * PI * (u + v)).exp();
        assert!(
            (lhs - rhs).abs() <= 1e-12 * rhs,
            "u={u} v={v}: {lhs:e} vs {rhs:e}"
        );
    }
}

/// The naive cosine integral loses ~(pi nu/2 - x)/ln 10 digits for x < nu.
#[test]
fn naive_integral_fails_for_x_below_nu_and_is_fine_above() {
    let metric = |nu: f64, x: f64| {
        let good = k_imag_scaled_unchecked(nu, x);
        let naive = (0.5 * PI * nu).exp() * k_imag_naive(nu, x);
        (naive - good).abs() / good.abs().max(envelope(nu, x))
    };
    let e = metric(30.0, 1.0);
    assert!(e > 1e-6, "naive unexpectedly accurate at nu=30, x=1: {e:e}");
    for &(nu, x) in &[
        (0.0, 1.5),
        (0.5, 1.0),
        (2.0, 5.0),
        (10.0, 20.0),
        (20.0, 60.0),
    ] {
        let e = metric(nu, x);
        assert!(e < 1e-12, "naive off at nu={nu}, x={x}: {e:e}");
    }
}

#[test]
fn serial_and_parallel_batches_are_identical() {
    let n = 4000;
    let nu: Vec<f64> = (0..n)
        .map(|i| (i as f64 * 0.618_033_988_7).fract() * 200.0)
        .collect();
    let x: Vec<f64> = (0..n)
        .map(|i| 10f64.powf(-8.0 + 10.5 * (i as f64 * 0.414_213_562_3).fract()))
        .collect();
    for scaled in [false, true] {
        let a = k_imag_batch(&nu, &x, scaled, Par::Seq).unwrap();
        let b = k_imag_batch(&nu, &x, scaled, Par::Rayon).unwrap();
        assert_eq!(a.len(), n);
        for i in 0..n {
            assert_eq!(a[i].to_bits(), b[i].to_bits(), "i={i}");
            let single = if scaled {
                k_imag_scaled(nu[i], x[i]).unwrap()
            } else {
                k_imag(nu[i], x[i]).unwrap()
            };
            assert_eq!(a[i].to_bits(), single.to_bits());
        }
    }
    assert!(k_imag_batch(&nu[..3], &x[..2], false, Par::Seq).is_err());
}

/// A grid that repeats each `nu` along `x` (as `scripts/bench_bessel.py`'s
/// batch and the wedge kernel's tables do): the batch forms the factors of
/// `nu` alone once per run of equal `nu`, and must still give every value the
/// bits of a single call (series, line, band and saddle points, `nu` below
/// and above the series' switch at 10, runs split between threads).
#[test]
fn grid_batches_match_single_calls() {
    let (mut nu, mut x) = (Vec::new(), Vec::new());
    for i in 0..48 {
        for j in 0..60 {
            nu.push(if i % 7 == 3 {
                0.0
            } else {
                0.37 + 1.25 * i as f64
            });
            x.push(if j < 20 {
                0.01 * 1.26f64.powi(j)
            } else {
                1.5 * (j - 19) as f64
            });
        }
    }
    for scaled in [false, true] {
        let a = k_imag_batch(&nu, &x, scaled, Par::Seq).unwrap();
        let b = k_imag_batch(&nu, &x, scaled, Par::Rayon).unwrap();
        for i in 0..nu.len() {
            let single = if scaled {
                k_imag_scaled(nu[i], x[i]).unwrap()
            } else {
                k_imag(nu[i], x[i]).unwrap()
            };
            assert_eq!(a[i].to_bits(), single.to_bits(), "nu={} x={}", nu[i], x[i]);
            assert_eq!(b[i].to_bits(), single.to_bits(), "nu={} x={}", nu[i], x[i]);
        }
    }
}

/// Inside the domain every point is accepted; outside, the checked functions
/// fail naming the parameter, and the unchecked hot path stays finite.
#[test]
fn domain_is_checked_and_unchecked_stays_finite() {
    for &nu in &[0.0, 1e-300, 1.0, 499.0, 1499.0, NU_MAX] {
        for &x in &[5e-324, 1e-300, 1e-12, 1.0, 600.0, X_MAX] {
            let s = k_imag_scaled(nu, x).unwrap();
            let k = k_imag(-nu, x).unwrap();
            assert!(s.is_finite() && k.is_finite(), "nu={nu:e} x={x:e}: {s} {k}");
        }
    }
    for &(nu, x, name) in &[
        (1600.0, 1.0, "nu"),
        (-1e12, 1.0, "nu"),
        (1.0, 1600.0, "x"),
        (1.0, 1e300, "x"),
    ] {
        let e = k_imag(nu, x).unwrap_err().to_string();
        assert!(e.contains(name) && e.contains("validated domain"), "{e}");
        assert!(k_imag_batch(&[0.5, nu], &[1.0, x], true, Par::Seq).is_err());
    }
    for &nu in &[0.0, 1e-300, 1.0, 5e3, 1e5, 1e12, 1e300, f64::MAX] {
        for &x in &[5e-324, 1e-300, 1e-12, 1.0, 600.0, 1e4, 1e7, 1e300, f64::MAX] {
            let s = k_imag_scaled_unchecked(nu, x);
            assert!(s.is_finite(), "nu={nu:e} x={x:e}: {s}");
        }
    }
}
