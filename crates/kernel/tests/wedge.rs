//! Checks of `K_*` that need no table: exact limits, reciprocity, homogeneity,
//! the independent checkpoint values of the spec, self-convergence.

use std::f64::consts::PI;
use wedgecontact_kernel::wedge::{
    check_wedge, Face, KStarGrid, Wedge, WedgeOptions, ALPHA_MIN, FREE_ALPHA_MIN,
};
use wedgecontact_kernel::Par;

const POINTS: [(f64, f64, f64); 6] = [
    (1.0, 1.0, 0.0),
    (0.6, 1.4, 0.5),
    (0.5, 1.5, 2.0),
    (0.7, 0.9, 0.1),
    (1.3, 0.55, 1.2),
    (2.0, 3.5, 0.0),
];

fn mirror(r: f64, x: f64, dz: f64) -> f64 {
    1.0 / ((r + x).powi(2) + dz * dz).sqrt()
}

#[test]
fn exact_limit_1_sliding_at_90_degrees_is_the_mirror_image() {
    // Nudge alpha off pi/2 so the general route (not the closed form) runs: the
    // Psi line is O(alpha - pi/2) and the first line must reproduce the mirror.
    let w = Wedge::new(PI / 2.0 * (1.0 + 1e-12), 0.3, Face::Sliding).unwrap();
    for &(r, x, dz) in &POINTS {
        let (k, m) = (w.k_star(r, x, dz).unwrap(), mirror(r, x, dz));
        assert!((k - m).abs() <= 1e-10 * m, "({r},{x},{dz}): {k} vs {m}");
    }
    // And the closed-form route at exactly pi/2.
    let w = Wedge::new(PI / 2.0, 0.3, Face::Sliding).unwrap();
    assert_eq!(w.k_star(0.6, 1.4, 0.5).unwrap(), mirror(0.6, 1.4, 0.5));
}

#[test]
fn exact_limit_2_free_at_180_degrees_vanishes() {
    let w = Wedge::new(PI * (1.0 - 1e-12), 0.3, Face::Free).unwrap();
    for &(r, x, dz) in &POINTS {
        let k = w.k_star(r, x, dz).unwrap();
        assert!(k.abs() <= 1e-10 / (r + x), "({r},{x},{dz}): {k}");
    }
    assert!(Wedge::new(PI, 0.3, Face::Free).unwrap().is_zero());
}

#[test]
fn checkpoint_values_of_the_independent_implementation() {
    // Spec section 3: alpha = pi/2, nu = 0.3, about 9 digits.
    let table = [
        ((1.0, 1.0, 0.0), -0.59379395, 0.92256101),
        ((0.6, 1.4, 0.5), -0.55247999, 0.86497098),
        ((0.5, 1.5, 2.0), -0.37431585, 0.64259459),
    ];
    let b = Wedge::new(PI / 2.0, 0.3, Face::Clamped).unwrap();
    let c = Wedge::new(PI / 2.0, 0.3, Face::Free).unwrap();
    for ((r, x, dz), kb, kc) in table {
        let (gb, gc) = (b.k_star(r, x, dz).unwrap(), c.k_star(r, x, dz).unwrap());
        assert!((gb - kb).abs() < 2e-8, "B ({r},{x},{dz}): {gb} vs {kb}");
        assert!((gc - kc).abs() < 2e-8, "C ({r},{x},{dz}): {gc} vs {kc}");
    }
}

#[test]
fn reciprocity_for_all_faces_and_several_apertures() {
    let cases = [
        (Face::Sliding, 0.7),
        (Face::Sliding, 2.5),
        (Face::Clamped, 1.0),
        (Face::Clamped, 2.8),
        (Face::Free, 0.9),
        (Face::Free, 4.5),
    ];
    for (face, alpha) in cases {
        let w = Wedge::new(alpha, 0.3, face).unwrap();
        for &(r, x, dz) in &POINTS[1..5] {
            let (a, b) = (w.k_star(r, x, dz).unwrap(), w.k_star(x, r, dz).unwrap());
            assert!(
                (a - b).abs() <= 1e-11 / (r + x),
                "{face:?} {alpha}: {a} vs {b}"
            );
        }
    }
}

#[test]
fn homogeneous_of_degree_minus_one_and_decays_far_from_the_edge() {
    for face in [Face::Clamped, Face::Free] {
        let w = Wedge::new(1.3, 0.25, face).unwrap();
        let k1 = w.k_star(0.8, 1.1, 0.4).unwrap();
        for c in [0.1, 7.0, 40.0] {
            let kc = w.k_star(0.8 * c, 1.1 * c, 0.4 * c).unwrap();
            assert!((kc * c - k1).abs() <= 1e-10 * k1.abs(), "{face:?} c={c}");
        }
        // Far from the edge at fixed separation, K_* -> 0 (relative to 1/R).
        let near = w.k_star(1.0, 1.2, 0.0).unwrap().abs();
        let far = w.k_star(100.0, 100.2, 0.0).unwrap().abs();
        assert!(far < near / 50.0, "{face:?}: {far} vs {near}");
    }
}

#[test]
fn nu_one_half_has_no_psi_line_and_is_the_limit() {
    for face in [Face::Sliding, Face::Clamped, Face::Free] {
        let w = Wedge::new(1.1, 0.5, face).unwrap();
        assert!(w.psi_matrix().is_none());
        let (r, x, dz) = (0.7, 1.2, 0.3);
        assert_eq!(w.k_star(r, x, dz).unwrap(), w.k_star_first_line(r, x, dz));
        // The Psi line is O(1 - 2 nu): continuous and linear as nu -> 1/2.
        let k0 = w.k_star(r, x, dz).unwrap();
        let dk = |e: f64| {
            Wedge::new(1.1, 0.5 - e, face)
                .unwrap()
                .k_star(r, x, dz)
                .unwrap()
                - k0
        };
        let (d1, d2) = (dk(1e-6), dk(2e-6));
        assert!(d1.abs() < 1e-4, "{face:?}: {d1}");
        assert!(
            (d2 - 2.0 * d1).abs() < 1e-3 * d1.abs() + 1e-13,
            "{face:?}: {d1} {d2}"
        );
        if face != Face::Clamped {
            // W_1, W_3, W_4 do not depend on nu: the first line is nu-free.
            let other = Wedge::new(1.1, 0.3, face).unwrap();
            let d = other.k_star_first_line(r, x, dz) - w.k_star_first_line(r, x, dz);
            assert!(d.abs() < 1e-14, "{face:?}: {d}");
        }
    }
}

#[test]
fn self_convergence_as_the_tolerance_tightens() {
    for face in [Face::Clamped, Face::Free] {
        let at = |tol| {
            Wedge::with_options(PI / 2.0, 0.3, face, WedgeOptions { tol })
                .unwrap()
                .k_star(0.6, 1.4, 0.5)
                .unwrap()
        };
        let (k6, k10, k13) = (at(1e-6), at(1e-10), at(1e-13));
        assert!((k6 - k13).abs() < 1e-6, "{face:?}: {k6} {k13}");
        assert!((k10 - k13).abs() < 2e-9, "{face:?}: {k10} {k13}");
    }
}

#[test]
fn grid_batch_and_points_agree_and_parallel_equals_serial() {
    let w = Wedge::new(PI / 2.0, 0.3, Face::Clamped).unwrap();
    let radii = [0.5, 0.75, 1.0, 1.25, 1.5];
    let dz = [0.0, 0.25, 1.0, 2.0];
    let g1 = w.k_star_grid(&radii, &dz, Par::Seq).unwrap();
    let g2 = w.k_star_grid(&radii, &dz, Par::Rayon).unwrap();
    assert_eq!(g1, g2);
    let (mut r, mut x, mut d) = (vec![], vec![], vec![]);
    for &a in &radii {
        for &b in &radii {
            for &z in &dz {
                r.push(a);
                x.push(b);
                d.push(z);
            }
        }
    }
    let b1 = w.k_star_batch(&r, &x, &d, Par::Seq).unwrap();
    let b2 = w.k_star_batch(&r, &x, &d, Par::Rayon).unwrap();
    assert_eq!(b1, b2);
    for (k, (a, b)) in g1.values.iter().zip(&b1).enumerate() {
        // Same formulas, same s-grid: agreement to rounding.
        assert!((a - b).abs() < 1e-13, "{k}: {a} vs {b}");
    }
    let single = w.k_star(0.75, 1.25, 1.0).unwrap();
    assert!((single - g1.get(1, 3, 2)).abs() < 1e-9);
}

#[test]
fn invalid_input_names_the_parameter() {
    let err = |r: wedgecontact_kernel::Result<Wedge>| r.unwrap_err().to_string();
    assert!(err(Wedge::new(3.5, 0.3, Face::Sliding)).contains("alpha"));
    assert!(err(Wedge::new(0.0, 0.3, Face::Clamped)).contains("alpha"));
    assert!(err(Wedge::new(2.0 * PI, 0.3, Face::Free)).contains("alpha"));
    assert!(Wedge::new(4.0, 0.3, Face::Free).is_ok());
    // Below the supported apertures: the message names alpha, its range and why.
    for (face, lo) in [
        (Face::Free, FREE_ALPHA_MIN),
        (Face::Clamped, ALPHA_MIN),
        (Face::Sliding, ALPHA_MIN),
    ] {
        let e = err(Wedge::new(0.9 * lo, 0.3, face));
        assert!(
            e.contains("alpha") && e.contains(&format!("[{lo}, ")),
            "{e}"
        );
        assert!(e.contains(&format!("below {lo} rad")), "{e}");
        assert_eq!(check_wedge(face, 0.9 * lo, 0.3).unwrap_err().to_string(), e);
        assert!(check_wedge(face, lo, 0.3).is_ok());
    }
    assert!(err(Wedge::new(f64::MIN_POSITIVE, 0.3, Face::Clamped)).contains("alpha"));
    assert!(err(Wedge::new(1.0, 0.6, Face::Free)).contains("nu"));
    assert!(err(Wedge::new(1.0, -1.0, Face::Free)).contains("nu"));
    assert!(err(Wedge::new(f64::NAN, 0.3, Face::Free)).contains("alpha"));
    let w = Wedge::new(1.0, 0.3, Face::Free).unwrap();
    assert!(w
        .k_star(0.0, 1.0, 0.0)
        .unwrap_err()
        .to_string()
        .contains('r'));
    assert!(w.k_star(1.0, -1.0, 0.0).is_err());
    assert!(w.k_star(1.0, 1.0, f64::INFINITY).is_err());
}

#[test]
fn fine_grids_use_the_radial_proxy_within_tolerance() {
    // 65 radii trigger the Chebyshev proxy; compare with direct point evaluation.
    let radii: Vec<f64> = (0..65).map(|i| 0.5 + i as f64 / 64.0).collect();
    let dz: Vec<f64> = (0..9).map(|k| k as f64 / 4.0).collect();
    for (face, alpha) in [(Face::Clamped, PI / 2.0), (Face::Free, 2.2)] {
        let w = Wedge::new(alpha, 0.3, face).unwrap();
        let g = w.k_star_grid(&radii, &dz, Par::Rayon).unwrap();
        assert_eq!(g, w.k_star_grid(&radii, &dz, Par::Seq).unwrap());
        let picks = [
            (0, 0, 0),
            (3, 17, 2),
            (64, 64, 8),
            (11, 29, 5),
            (64, 0, 1),
            (33, 47, 3),
        ];
        for (i, j, l) in picks {
            let direct = w.k_star(radii[i], radii[j], dz[l]).unwrap();
            let err = (g.get(i, j, l) - direct).abs() * (radii[i] + radii[j]);
            assert!(err < 1e-10, "{face:?} ({i},{j},{l}): {err:e}");
        }
    }
}

#[test]
fn outer_product_equals_the_pointwise_batch_bit_for_bit() {
    // r and x differ (the grid runs on their union), dz of both signs.
    let r = [0.55, 0.8, 1.0, 1.3];
    let x = [1.0, 0.6, 1.45];
    let dz = [0.0, 0.25, -0.7, 1.9];
    for (face, alpha) in [
        (Face::Sliding, 1.5),
        (Face::Clamped, PI / 2.0),
        (Face::Free, PI / 2.0),
        (Face::Sliding, PI / 2.0),
    ] {
        let w = Wedge::new(alpha, 0.3, face).unwrap();
        let grid = w.k_star_outer(&r, &x, &dz, Par::Rayon).unwrap();
        let (mut pr, mut px, mut pz) = (vec![], vec![], vec![]);
        for &a in &r {
            for &b in &x {
                for &d in &dz {
                    pr.push(a);
                    px.push(b);
                    pz.push(d);
                }
            }
        }
        let fresh = Wedge::new(alpha, 0.3, face).unwrap();
        let points = fresh.k_star_batch(&pr, &px, &pz, Par::Seq).unwrap();
        assert_eq!(grid, points, "{face:?} at {alpha}");
    }
    let w = Wedge::new(PI / 2.0, 0.3, Face::Clamped).unwrap();
    let err = w.k_star_outer(&[1.0], &[1.0, -1.0], &[0.0], Par::Seq);
    assert!(format!("{}", err.unwrap_err()).contains("invalid x"));
}

#[test]
fn the_mirror_kernel_on_many_radii_goes_through_the_proxy_within_tol() {
    // Problem A at 90 degrees: K_* = 1/sqrt((r + x)^2 + dz^2) exactly; on more
    // than 48 radii it is interpolated from Chebyshev radii (the operator then
    // keeps it low-rank), within the default tol relative to 1/(r + x).
    let w = Wedge::new(PI / 2.0, 0.3, Face::Sliding).unwrap();
    let radii: Vec<f64> = (0..65).map(|i| 0.5 + i as f64 / 64.0).collect();
    let dz: Vec<f64> = (0..33).map(|l| l as f64 / 16.0).collect();
    let factored = w.k_star_grid_factored(&radii, &dz, Par::Seq).unwrap();
    assert!(matches!(factored, KStarGrid::Chebyshev(_)));
    let g = w.k_star_grid(&radii, &dz, Par::Rayon).unwrap();
    let (n, m) = (radii.len(), dz.len());
    let mut worst = 0.0f64;
    for a in 0..n {
        for b in 0..n {
            for (l, &d) in dz.iter().enumerate() {
                let (r, x) = (radii[a], radii[b]);
                let exact = 1.0 / ((r + x).powi(2) + d * d).sqrt();
                worst = worst.max((g.values[(a * n + b) * m + l] - exact).abs() * (r + x));
            }
        }
    }
    assert!(
        worst <= 1e-10,
        "interpolated mirror kernel off by {worst:e}"
    );
}
