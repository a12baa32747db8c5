//! Issue 23, check 4: the plane-strain limit. A load uniform along the edge,
//! i.e. the 3-D kernels integrated over `dz`, against the 2-D wedge under a
//! line load on the face, by the Mellin transform (Airy stress function;
//! `python/wedgecontact/study/plane_strain.py`, which also checks its own
//! half-plane and Problem A at 90 degrees against their closed forms to
//! rounding). `data/plane_strain.csv` (written by `scripts/gen_plane_strain.py`)
//! holds `D(r) - D(1)`, load at `x = 1`, `D` the 2-D displacement minus the
//! half-plane's in the units of `Int K dz`: the limit of `Int K_* dz`
//! ("normal") and of `Int L_* dz` ("tangential"), up to a constant.

use wedgecontact_kernel::wedge::{kappa1, l_half_space, Face, Tangential};

struct Row {
    face: Face,
    alpha: f64,
    nu: f64,
    normal: bool,
    r: f64,
    d: f64,
}

fn rows() -> Vec<Row> {
    let text = include_str!("data/plane_strain.csv");
    text.lines()
        .skip(1)
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            let face = match f[0] {
                "sliding" => Face::Sliding,
                "clamped" => Face::Clamped,
                "free" => Face::Free,
                other => panic!("face {other}"),
            };
            let num = |i: usize| f[i].parse::<f64>().unwrap();
            Row {
                face,
                alpha: num(1),
                nu: num(2),
                normal: f[3] == "normal",
                r: num(4),
                d: num(5),
            }
        })
        .collect()
}

/// `Int_R f(dz) ddz` by the midpoint rule in `dz = tan(t)` (the integrands
/// here fall off like `1 / dz^2`).
fn along_edge(f: impl Fn(f64) -> f64) -> f64 {
    let n = 40000;
    let h = std::f64::consts::PI / n as f64;
    (0..n)
        .map(|i| {
            let t = -std::f64::consts::FRAC_PI_2 + h * (i as f64 + 0.5);
            h * f(t.tan()) / t.cos().powi(2)
        })
        .sum()
}

#[test]
fn shipped_l_star_meets_the_plane_strain_wedge_and_the_rest_is_refused() {
    let (mut checked, mut refused) = (0, 0);
    let mut worst: f64 = 0.0;
    for row in rows().iter().filter(|r| !r.normal) {
        match Tangential::new(row.alpha, row.nu, row.face).unwrap() {
            Some(t) => {
                // the half-space part: pi kappa1 sgn(r - 1), whose 2-D
                // counterpart is the half-plane's step (1 - 2 nu) / (2 G) H(r - 1)
                let total = |r: f64| {
                    along_edge(|dz| {
                        l_half_space(row.nu, r - 1.0, dz) + t.l_star_unchecked(r, 1.0, dz)
                    })
                };
                let got = total(row.r) - total(1.0);
                let k = kappa1(row.nu);
                let want = std::f64::consts::PI * k * (row.r - 1.0).signum() + row.d;
                worst = worst.max((got - want).abs());
                checked += 1;
            }
            None => refused += 1,
        }
    }
    // half-space rows come with free at pi; Problem A at 90 degrees, C at 180
    assert_eq!(checked, 2 * 3 * 4, "rows checked");
    assert!(refused > 0);
    assert!(worst < 1e-7, "plane-strain limit of L: {worst:e}");
}
