//! The operator against the dense `C` built from its definition.

use super::*;
use crate::base::error::SolverError;
use wedgecontact_kernel::par::dot;
use wedgecontact_kernel::wedge::KStarGrid;
use wedgecontact_kernel::wedge::{Face, Wedge};

#[test]
fn fused_dot_is_dot_bit_for_bit() {
    for n in [0, 1, 3, 4, 7, 97, 129] {
        let v = |s: usize| -> Vec<f64> {
            (0..n)
                .map(|i| (((i * s) % 13) as f64 - 6.0).exp() / 3.0)
                .collect()
        };
        let (t, a, b) = (v(5), v(7), v(11));
        let (re, im) = dot2(&t, &a, &b);
        assert_eq!(
            (re.to_bits(), im.to_bits()),
            (dot(&t, &a).to_bits(), dot(&t, &b).to_bits())
        );
    }
}

#[test]
fn skipped_zero_lanes_leave_the_sums_bit_for_bit() {
    let n = 23;
    let t: Vec<f64> = (0..n).map(|i| 1.0 / (1.0 + i as f64)).collect();
    for (lo, hi) in [(0, 0), (5, 6), (4, 8), (9, 21), (21, 23), (0, 23)] {
        let a: Vec<f64> = (0..n)
            .map(|k| {
                if (lo..hi).contains(&k) {
                    (k as f64).sin()
                } else {
                    0.0
                }
            })
            .collect();
        let (klo, khi) = lanes(n, |k| a[k] != 0.0);
        assert!(klo % 4 == 0 && (khi % 4 == 0 || khi == n) && klo <= khi);
        let (re, im) = dot2(&t[klo..khi], &a[klo..khi], &a[klo..khi]);
        assert_eq!(
            (re.to_bits(), im.to_bits()),
            (dot(&t, &a).to_bits(), dot(&t, &a).to_bits()),
            "{lo} {hi}"
        );
    }
}

#[test]
fn unit_cell_self_influence_is_4_asinh_1() {
    // Int over [-1/2,1/2]^2 of 1/R = 4 ln(1 + sqrt 2).
    let v = rect_integral(-0.5, 0.5, -0.5, 0.5);
    assert!((v - 4.0 * (1.0 + 2f64.sqrt()).ln()).abs() < 1e-14);
    // additive over a split straddling an axis
    let parts = rect_integral(-0.5, 0.0, 0.5, 1.5) + rect_integral(0.0, 0.5, 0.5, 1.5);
    assert!((rect_integral(-0.5, 0.5, 0.5, 1.5) - parts).abs() < 1e-14);
    assert!(
        (rect_integral(-0.5, 0.5, 0.5, 1.5) - 2.0 * rect_integral(0.0, 0.5, 0.5, 1.5)).abs()
            < 1e-14
    );
}

/// The dense `C` built from its definition: `h rect_integral` of the
/// offset and `h^2 K_*` from the kernel's own grid table (no FFT).
fn dense(scene: &Scene, grid: &Grid) -> Vec<f64> {
    let (nx, ny, h) = (grid.nx, grid.ny, grid.h);
    let n = grid.len();
    let table = if scene.is_half_space() {
        None
    } else {
        let w = Wedge::new(scene.alpha, scene.nu, scene.face).unwrap();
        let radii: Vec<f64> = grid.x.iter().map(|x| scene.lam + x).collect();
        let dz: Vec<f64> = (0..ny).map(|m| m as f64 * h).collect();
        Some(w.k_star_grid(&radii, &dz, Par::Seq).unwrap())
    };
    let mut c = vec![0.0; n * n];
    for p in 0..n {
        for s in 0..n {
            let (i, j, k, l) = (p % nx, p / nx, s % nx, s / nx);
            let (a, b) = (i.abs_diff(k) as f64, j.abs_diff(l) as f64);
            let star = table.as_ref().map_or(0.0, |t| t.get(i, k, j.abs_diff(l)));
            c[p * n + s] = h * rect_integral(a - 0.5, a + 0.5, b - 0.5, b + 0.5) + h * h * star;
        }
    }
    c
}

/// The product, every entry, the diagonal and `||C||_inf` against the dense `C`.
fn check_against_dense(scene: &Scene, grid: &Grid, tol: f64) {
    let op = Operator::new(scene, grid, Par::Seq).unwrap();
    let n = grid.len();
    let c = dense(scene, grid);
    let q: Vec<f64> = (0..n).map(|p| ((p * 5 % 11) as f64 - 4.0) / 3.0).collect();
    let fast = op.mul(&q, Par::Seq);
    let mut norm: f64 = 0.0;
    for p in 0..n {
        let row = &c[p * n..(p + 1) * n];
        let slow: f64 = row.iter().zip(&q).map(|(c, q)| c * q).sum();
        let scale: f64 = row.iter().zip(&q).map(|(c, q)| (c * q).abs()).sum();
        assert!(
            (fast[p] - slow).abs() <= tol * scale,
            "p {p}: {} vs {slow}",
            fast[p]
        );
        for s in 0..n {
            assert!(
                (op.entry(p, s) - row[s]).abs() <= tol * row[s].abs(),
                "{p} {s}"
            );
        }
        assert!((op.diag(p) - row[p]).abs() <= tol * row[p]);
        norm = norm.max(row.iter().map(|c| c.abs()).sum());
    }
    assert!((op.norm_inf() - norm).abs() <= tol * norm);
    let par = Operator::new(scene, grid, Par::Rayon).unwrap();
    assert_eq!(par.mul(&q, Par::Rayon), fast);
    assert_eq!(op.mul(&q, Par::Rayon), fast);
}

#[test]
fn half_space_matvec_equals_dense_sum() {
    // 2-D circulant only; nx = 5, ny = 9: periods 8 x 16, and nx = 4,
    // ny = 7: periods 6 x 12 (not powers of two); a rectangle off centre.
    let mut scene = Scene::table1(Face::Sliding, 0.0);
    scene.lam = f64::INFINITY;
    check_against_dense(&scene, &Grid::new(0.5, 0.25).unwrap(), 1e-13);
    check_against_dense(&scene, &Grid::new(0.5, 1.0 / 3.0).unwrap(), 1e-13);
    let r = crate::geometry::grid::Rectangle {
        x_lo: -0.25,
        x_hi: 1.0,
        y_half: 0.75,
    };
    check_against_dense(&scene, &Grid::on(&r, 0.125).unwrap(), 1e-13);
}

#[test]
fn matvec_equals_dense_sum_with_k_star() {
    // The mirror wedge (closed form) and a general-route wedge, so K_*
    // enters every block; ny = 7 gives a period 12.
    let mirror = Scene::table1(Face::Sliding, 0.0);
    check_against_dense(&mirror, &Grid::new(0.5, 0.25).unwrap(), 1e-13);
    let mut scene = Scene::table1(Face::Clamped, 0.0);
    scene.alpha = 1.4;
    check_against_dense(&scene, &Grid::new(0.5, 1.0 / 3.0).unwrap(), 1e-13);
    // symmetric, mirror term included
    let grid = Grid::new(0.5, 0.25).unwrap();
    let op = Operator::new(&mirror, &grid, Par::Seq).unwrap();
    let (x, y) = (&grid.x, &grid.y);
    let (p, s) = (2 * grid.nx + 1, 5 * grid.nx + 4);
    let image = grid.h * grid.h / ((2.0 + x[1] + x[4]).powi(2) + (y[2] - y[5]).powi(2)).sqrt();
    let r = grid.h * rect_integral(2.5, 3.5, 2.5, 3.5);
    assert!((op.entry(p, s) - op.entry(s, p)).abs() < 1e-15);
    assert!((op.entry(p, s) - r - image).abs() < 1e-14);
}

/// Whether the operator holds its `K_*` part factored.
fn is_low_rank(op: &Operator) -> bool {
    matches!(
        op.kstar.as_deref(),
        Some(KStarPart {
            blocks: Blocks::LowRank(_),
            ..
        })
    )
}

#[test]
fn factored_matvec_equals_dense_sum() {
    // 65 radii: the proxy applies (degree 32), K_* enters factored.
    let mut scene = Scene::table1(Face::Clamped, 0.0);
    scene.alpha = 1.4;
    let r = crate::geometry::grid::Rectangle {
        x_lo: -0.25,
        x_hi: 0.25,
        y_half: 1.0 / 32.0,
    };
    let grid = Grid::on(&r, 1.0 / 128.0).unwrap();
    assert!(is_low_rank(
        &Operator::new(&scene, &grid, Par::Seq).unwrap()
    ));
    check_against_dense(&scene, &grid, 1e-13);
}

#[test]
fn factored_product_equals_the_dense_product_of_the_interpolated_table() {
    // The factored part against the dense spectra of the same (interpolated)
    // table: equal but for rounding; the diagonal bit for bit.
    let mut thin = Scene::table1(Face::Sliding, 0.0);
    thin.alpha = 1.2;
    let off = crate::geometry::grid::Rectangle {
        x_lo: -0.2,
        x_hi: 0.3,
        y_half: 0.25,
    };
    for (scene, grid) in [
        (
            Scene::table1(Face::Clamped, 0.0),
            Grid::new(0.5, 1.0 / 64.0).unwrap(),
        ),
        (
            Scene::table1(Face::Free, 0.0),
            Grid::new(0.5, 1.0 / 64.0).unwrap(),
        ),
        (thin, Grid::on(&off, 1.0 / 128.0).unwrap()),
    ] {
        let op = Operator::new(&scene, &grid, Par::Seq).unwrap();
        assert!(is_low_rank(&op), "{:?}", scene.face);
        let w = Wedge::new(scene.alpha, scene.nu, scene.face).unwrap();
        let radii: Vec<f64> = grid.x.iter().map(|x| scene.lam + x).collect();
        let dz: Vec<f64> = (0..grid.ny).map(|m| m as f64 * grid.h).collect();
        let KStarGrid::Chebyshev(c) = w.k_star_grid_factored(&radii, &dz, Par::Seq).unwrap() else {
            panic!("the proxy applies on {} radii", radii.len());
        };
        let mut dense = op.clone();
        let part = KStarPart::dense(c.to_table(Par::Seq), &op.cr, &grid, &op.fy, Par::Seq);
        dense.kstar = Some(Arc::new(part));
        dense.cr_hat = Vec::new();
        dense.norm_inf = dense.row_sum_max(Par::Seq);
        let norm = (op.norm_inf() - dense.norm_inf()).abs() / dense.norm_inf();
        assert!(norm < 1e-14, "{norm:e}");
        for p in 0..grid.nx {
            assert_eq!(op.diag(p).to_bits(), dense.diag(p).to_bits());
        }
        let n = grid.len();
        // a full vector, and one with zero columns (the skipped lanes)
        let full: Vec<f64> = (0..n).map(|p| ((p * 7 % 13) as f64 - 5.0) / 4.0).collect();
        let patch: Vec<f64> = (0..n)
            .map(|p| {
                if (9..30).contains(&(p % grid.nx)) {
                    full[p]
                } else {
                    0.0
                }
            })
            .collect();
        let mut worst: f64 = 0.0;
        for q in [full, patch] {
            let (a, b) = (op.mul(&q, Par::Seq), dense.mul(&q, Par::Seq));
            let scale = op.norm_inf() * q.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            let err = a
                .iter()
                .zip(&b)
                .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
            worst = worst.max(err / scale);
            assert_eq!(op.mul(&q, Par::Rayon), a);
        }
        assert!(worst < 1e-13, "{:?}: {worst:e}", scene.face);
        for (p, s) in [(0, 1), (3, 5 * grid.nx + 40), (17 * grid.nx + 2, 60)] {
            let (a, b) = (op.entry(p, s), dense.entry(p, s));
            assert!((a - b).abs() <= 1e-13 * b.abs(), "{p} {s}: {a} vs {b}");
        }
        // assembly on rayon: the same part
        let par = Operator::new(&scene, &grid, Par::Rayon).unwrap();
        let q: Vec<f64> = (0..n).map(|p| (p % 5) as f64).collect();
        assert_eq!(par.mul(&q, Par::Seq), op.mul(&q, Par::Seq));
        assert_eq!(par.norm_inf().to_bits(), op.norm_inf().to_bits());
    }
}

#[test]
fn mirror_even_products_equal_the_general_ones_to_rounding() {
    // Half-space, dense K_* (ny = 9) and factored K_* (65 radii), with
    // ny odd and even; an even q takes the mirror path, an uneven one not.
    let mut half = Scene::table1(Face::Sliding, 0.0);
    half.lam = f64::INFINITY;
    let r = crate::geometry::grid::Rectangle {
        x_lo: -0.25,
        x_hi: 0.25,
        y_half: 1.0 / 32.0,
    };
    let wide = crate::geometry::grid::Rectangle {
        x_lo: -0.3,
        x_hi: 0.2,
        y_half: 0.4375,
    };
    for (scene, grid) in [
        (half, Grid::new(0.5, 0.125).unwrap()),
        (
            Scene::table1(Face::Clamped, 0.0),
            Grid::new(0.5, 0.25).unwrap(),
        ),
        (
            Scene::table1(Face::Clamped, 0.0),
            Grid::on(&r, 1.0 / 128.0).unwrap(),
        ),
        (
            Scene::table1(Face::Free, 0.0),
            Grid::on(&wide, 1.0 / 64.0).unwrap(),
        ),
    ] {
        let op = Operator::new(&scene, &grid, Par::Seq).unwrap();
        let (nx, ny, n) = (grid.nx, grid.ny, grid.len());
        let mut q: Vec<f64> = (0..n)
            .map(|p| {
                let (i, j) = (p % nx, p / nx);
                let y = (j as f64 - (ny - 1) as f64 / 2.0).abs();
                if i % 7 == 3 {
                    0.0
                } else {
                    (1.0 + i as f64).ln() * (0.3 * y).cos() + 0.1
                }
            })
            .collect();
        assert!(is_even_in_y(&q, nx, ny));
        let fast = op.mul(&q, Par::Seq);
        let mut slow = vec![0.0; n];
        op.apply_with(&q, &mut slow, Par::Seq, false);
        assert_eq!(op.mirror_products(), (1, 1));
        assert!(is_even_in_y(&fast, nx, ny));
        let scale = op.norm_inf() * q.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let err = fast
            .iter()
            .zip(&slow)
            .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
        assert!(err <= 1e-14 * scale, "{:?} {nx}x{ny}: {err:e}", scene.face);
        assert_eq!(op.mul(&q, Par::Rayon), fast);
        // one value off the mirror: the general path
        q[1] += 1.0;
        let _ = op.mul(&q, Par::Seq);
        assert_eq!(op.mirror_products(), (2, 2));
    }
}

#[test]
fn too_large_grids_are_refused() {
    for h in [1.0 / 4096.0, 1e-12] {
        assert!(matches!(
            Grid::new(0.5, h),
            Err(SolverError::TooLarge { budget, .. }) if budget == memory::MEMORY_BUDGET
        ));
    }
    let fits = Grid::new(0.5, 1.0 / 2048.0).unwrap();
    assert!(Operator::bytes_needed(&fits) <= memory::MEMORY_BUDGET);
}
