//! `K_*` over its whole accepted domain (issue 19 item 2): finite and right at
//! tiny and huge scales, or an `InvalidInput` naming the range; never NaN and
//! never an allocation beyond `KSTAR_BYTES_MAX`.
//!
//! References: homogeneity `K_*(t r, t x, t dz) = K_*(r, x, dz) / t` against
//! the kernel at scale 1, and the exact mirror image `1/sqrt((r+x)^2 + dz^2)`
//! of Problem A at `alpha = pi/2`, which the general route (3.1)/(3.4) must
//! reproduce one ulp away from `pi/2` (where the mirror shortcut is not taken).

use proptest::prelude::*;
use std::f64::consts::FRAC_PI_2;
use wedgecontact_kernel::wedge::{Face, Wedge, KSTAR_BYTES_MAX, RADIUS_MAX, RADIUS_MIN};
use wedgecontact_kernel::Par;

fn mirror(r: f64, x: f64, dz: f64) -> f64 {
    1.0 / (r + x).hypot(dz)
}

/// Problem A one ulp above pi/2: the general route, equal to the mirror within tol.
fn near_mirror() -> Wedge {
    Wedge::new(f64::from_bits(FRAC_PI_2.to_bits() + 1), 0.3, Face::Sliding).unwrap()
}

/// Scales from 1e-300 to 1e300 (decades 1e-300, 1e-250, ..., 1e300 and a few between).
fn scales() -> Vec<f64> {
    let mut s: Vec<f64> = (-6..=6).map(|k| 10f64.powi(50 * k)).collect();
    s.extend([1e-17, 3e-9, 7e11, 2.5e33]);
    s
}

#[test]
fn issue_19_point_is_finite_and_homogeneous() {
    // Returned NaN: (r - x)^2 / (2 r x) was 0/0 once r x underflowed.
    let w = Wedge::new(FRAC_PI_2, 0.3, Face::Clamped).unwrap();
    let k = w.k_star(1e-200, 1e-200, 0.0).unwrap();
    let one = w.k_star(1.0, 1.0, 0.0).unwrap();
    assert!(k.is_finite(), "{k}");
    assert!(
        (k * 1e-200 - one).abs() < 1e-10 * one.abs(),
        "{k:e} vs {one:e}"
    );
    assert!((k + 5.94e199).abs() < 0.01e199, "{k:e}");
    let g = w.green(1e-200, 2e-200, 1e-200).unwrap();
    let g1 = w.green(1.0, 2.0, 1.0).unwrap();
    assert!(
        (g * 1e-200 - g1).abs() < 1e-10 * g1.abs(),
        "{g:e} vs {g1:e}"
    );
}

#[test]
fn general_route_matches_the_mirror_from_1e_minus_300_to_1e300() {
    let w = near_mirror();
    let exact = Wedge::new(FRAC_PI_2, 0.3, Face::Sliding).unwrap();
    let shapes = [
        (1.0, 1.0, 0.0),
        (0.6, 1.4, 0.5),
        (1.0, 0.01, 0.0),
        (1.0, 1e-6, 1e-7),
        (0.3, 0.2, 3.0),
    ];
    for t in scales() {
        for (r, x, dz) in shapes {
            let (r, x, dz) = (r * t, x * t, dz * t);
            if r.min(x) < 1e-300 || r.max(x).max(dz) > 1e300 {
                // Scaled out of the accepted range: a named error, not a value.
                assert!(w.k_star(r, x, dz).is_err(), "({r:e}, {x:e}, {dz:e})");
                continue;
            }
            let want = mirror(r, x, dz);
            let got = w.k_star(r, x, dz).unwrap();
            // tol 1e-10 relative to 1/(r + x), with a factor 3 of room
            let err = (got - want).abs() * (r + x);
            assert!(
                err < 3e-10,
                "t = {t:e} ({r:e}, {x:e}, {dz:e}): {got:e} vs {want:e}"
            );
            let m = exact.k_star(r, x, dz).unwrap();
            assert!(
                (m - want).abs() <= 1e-15 * want,
                "mirror route at {t:e}: {m:e}"
            );
            if r == x && dz == 0.0 {
                continue; // green is inf at R = 0 (documented)
            }
            let g = exact.green(r, x, dz).unwrap();
            let g_want = want + 1.0 / (r - x).hypot(dz);
            assert!(
                (g - g_want).abs() <= 1e-15 * g_want,
                "green at {t:e}: {g:e}"
            );
        }
    }
}

#[test]
fn grids_are_homogeneous_dense_and_proxied() {
    // Dense (few radii) and the Chebyshev proxy (65 radii) at 1e-250 and 1e250
    // against the grid at scale 1.
    let w = Wedge::new(1.3, 0.3, Face::Free).unwrap();
    for n in [5usize, 65] {
        let radii: Vec<f64> = (0..n).map(|i| 0.5 + i as f64 / (n - 1) as f64).collect();
        let dz: Vec<f64> = (0..5).map(|k| k as f64 / 4.0).collect();
        let base = w.k_star_grid(&radii, &dz, Par::Seq).unwrap();
        for t in [1e-250, 1e250] {
            let sr: Vec<f64> = radii.iter().map(|v| v * t).collect();
            let sd: Vec<f64> = dz.iter().map(|v| v * t).collect();
            let g = w.k_star_grid(&sr, &sd, Par::Seq).unwrap();
            assert_eq!(g.radii, sr);
            for (i, (a, b)) in g.values.iter().zip(&base.values).enumerate() {
                assert!(a.is_finite(), "n = {n}, t = {t:e}, {i}");
                assert!(
                    (a * t - b).abs() < 1e-10,
                    "n = {n}, t = {t:e}, {i}: {a:e} vs {b:e}"
                );
            }
        }
    }
}

#[test]
fn outside_the_domain_is_a_named_error_not_an_allocation() {
    let w = Wedge::new(FRAC_PI_2, 0.3, Face::Clamped).unwrap();
    let msg = |e: wedgecontact_kernel::KernelError| e.to_string();
    // Near the edge at fixed dz: the s-rule would need ~6 dz / r nodes (the
    // allocation that killed the process was 58 GB); refused up front.
    let e = msg(w.k_star(1e-9, 1e-9, 2.0).unwrap_err());
    assert!(
        e.contains("dz") && e.contains("min(r, x)") && e.contains("GiB"),
        "{e}"
    );
    let radii: Vec<f64> = (0..17).map(|i| 1e-9 + i as f64 / 16.0).collect();
    let dz: Vec<f64> = (0..33).map(|k| k as f64 / 16.0).collect();
    assert!(w.grid_bytes(&radii, &dz) > KSTAR_BYTES_MAX);
    let e = msg(w.k_star_grid(&radii, &dz, Par::Seq).unwrap_err());
    assert!(e.contains("dz") && e.contains("GiB"), "{e}");
    // Out of the scale range, and pairs too unequal for f64.
    for (r, x) in [(RADIUS_MIN / 2.0, 1e-300), (1.0, RADIUS_MAX * 2.0)] {
        let e = msg(w.k_star(r, x, 0.0).unwrap_err());
        assert!(e.contains("1e-300") && e.contains("1e300"), "{e}");
    }
    let e = msg(w.k_star(1e-250, 1.0, 0.0).unwrap_err());
    assert!(e.contains("min(r, x)"), "{e}");
    assert!(w.k_star(1.0, 1.0, 2e300).is_err());
    // Far from the edge the same dz is cheap.
    assert!(w.k_star(1.0, 1.0, 2.0).unwrap().is_finite());
}

proptest! {
    // Fixed cases: the default suite must not flake.
    #![proptest_config(ProptestConfig {
        cases: 48,
        rng_seed: proptest::test_runner::RngSeed::Fixed(19),
        ..ProptestConfig::default()
    })]

    /// Over the accepted domain (scales 1e-297..1e297, so that with r / x in
    /// [1e-2, 1e2] and dz / (r + x) in [0, 3] every scaled input stays within
    /// [1e-300, 1e300]): finite, homogeneous against scale 1, and on the
    /// near-mirror wedge equal to the mirror image.
    #[test]
    fn finite_homogeneous_and_right(
        log_t in -297.0f64..297.0,
        log_ratio in -2.0f64..2.0,
        d in 0.0f64..3.0,
    ) {
        let t = 10f64.powf(log_t);
        let x = 10f64.powf(log_ratio);
        let (r, dz) = (1.0, d * (1.0 + x));
        let w = near_mirror();
        let one = w.k_star(r, x, dz).unwrap();
        let k = w.k_star(r * t, x * t, dz * t).unwrap();
        prop_assert!(k.is_finite());
        prop_assert!((k * t - one).abs() * (r + x) < 1e-10, "{} vs {}", k * t, one);
        prop_assert!((one - mirror(r, x, dz)).abs() * (r + x) < 3e-10);
        let c = Wedge::new(1.1, 0.25, Face::Clamped).unwrap();
        let one = c.k_star(r, x, dz).unwrap();
        let k = c.k_star(r * t, x * t, dz * t).unwrap();
        prop_assert!(k.is_finite() && (k * t - one).abs() * (r + x) < 1e-10);
    }
}
