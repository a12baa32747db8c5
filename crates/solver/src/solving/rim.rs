//! Rim correction of a flat punch's force.
//!
//! The nodes on a flat base `D` (area `A`) load the union of their `h x h`
//! cells, a stair-cased domain of area `A_h = N h^2` (`N` nodes on the base).
//! `A_h - A` jumps irregularly with `h` (where the rim falls between the
//! nodes), and so does the grid's `P_h`: first order, not monotone (bare
//! Boussinesq disk `a = 0.3`: errors -5.1e-2, -7.1e-3, -7.7e-3, -2.5e-3,
//! -2.0e-3 at `h = 1/16 .. 1/256`). On the half-space a bare flat punch's `P`
//! is proportional to its linear size, so to first order in the rim's shift
//! `P(D) = P(D_h) sqrt(A / A_h)`: the corrected force
//!
//! ```text
//! P_c = P_h sqrt(A / A_h)
//! ```
//!
//! removes the lattice's irregular part and leaves the regular first-order
//! error of constant cells at a square-root rim (measured `-0.11 h / a` for
//! disks `a = 0.2 .. 0.35`; `a = 0.3`: -2.8e-2, -1.3e-2, -5.5e-3, -3.0e-3,
//! -1.5e-3 at `h = 1/16 .. 1/256`, ratios 2.2, 2.4, 1.8, 1.95), which the
//! estimate of [`crate::solving::refine`] brackets with order 1. Flat rectangle
//! `0.2 x 0.3` (no closed form): successive raw differences fall by 2.1, 0.89,
//! 2.0 from `h = 1/16` to `1/256`, corrected ones by 1.8, 3.3, 1.9, all of one
//! sign (`P_c` 4.4e-2 .. 2.0e-3 below its order-1 extrapolation; the base's
//! size enters through `sqrt(A)` only, exact for a disk or square, so corners
//! and aspect leave a small irregular part). Under force control
//! `P = k delta` with `k` corrected alike, so `delta_c = delta_h / sqrt(A / A_h)`.
//!
//! Where it holds (checked by [`applies`] and [`factor`]): a flat circle or
//! rectangle, bare (`A = 0`: a coating bounds the rim pressure and `P` is no
//! longer proportional to size), no rotation (a tilted flat punch may lift
//! off), and the whole base in contact (every base node loaded). On a wedge
//! `P` is not exactly proportional to size; the correction is then first
//! order in `A_h / A - 1` only up to that deviation (the estimate still sees
//! what remains, through the grids' differences).

use crate::geometry::grid::Grid;
use crate::model::scene::{Load, Scene};

/// Why the rim correction does not apply to `scene`, or `Ok` when it does
/// (a bare flat punch without rotation).
///
/// ```
/// use wedgecontact_solver::{rim, Face, Profile, Scene};
/// let mut s = Scene::table1(Face::Sliding, 0.0);
/// s.punch = Some(Profile::FlatCircle { radius: 0.2, x0: 0.0, y0: 0.0 });
/// assert!(rim::applies(&s).is_ok());
/// s.compliance = 0.3;
/// assert!(rim::applies(&s).is_err());
/// ```
pub fn applies(scene: &Scene) -> std::result::Result<(), &'static str> {
    let Some(p) = &scene.punch else {
        return Err("not a flat punch");
    };
    if p.flat_area().is_none() {
        return Err("not a flat punch");
    }
    if scene.compliance != 0.0 {
        return Err("a coated flat punch: its force is not proportional to the base's size");
    }
    match scene.load {
        Load::Displacement { gamma, .. } if gamma != 0.0 => {
            Err("a rotated flat punch (gamma != 0) may lift off its base")
        }
        Load::Force {
            center: Some(_), ..
        } => Err("a flat punch with a given centre is rotated and may lift off its base"),
        _ => Ok(()),
    }
}

/// `sqrt(A / A_h)` for the nodal pressure `q` on `grid` (nodes on the base
/// where `mask` is true), or `None` when the correction does not apply: not
/// [`applies`], or a base node without pressure (the base is not all in
/// contact, so its rim is not the contact's).
///
/// ```
/// use wedgecontact_solver::{grid::Grid, rim, Face, Profile, Scene};
/// let mut s = Scene::table1(Face::Sliding, 0.0);
/// s.punch = Some(Profile::FlatRectangle { half_x: 0.25, half_y: 0.25, x0: 0.0, y0: 0.0 });
/// let g = Grid::new(0.5, 0.25).unwrap();
/// // the 3 x 3 nodes of |x|, |y| <= 0.25 load cells of total area 0.75^2
/// let mask: Vec<bool> = (0..g.len())
///     .map(|p| g.x[p % g.nx].abs() <= 0.25 && g.y[p / g.nx].abs() <= 0.25)
///     .collect();
/// let q: Vec<f64> = mask.iter().map(|&m| if m { 1.0 } else { 0.0 }).collect();
/// assert!((rim::factor(&s, &g, &mask, &q).unwrap() - (0.25f64 / 0.5625).sqrt()).abs() < 1e-15);
/// let mut lifted = q.clone();
/// lifted[mask.iter().position(|&m| m).unwrap()] = 0.0;
/// assert!(rim::factor(&s, &g, &mask, &lifted).is_none());
/// ```
pub fn factor(scene: &Scene, grid: &Grid, mask: &[bool], q: &[f64]) -> Option<f64> {
    applies(scene).ok()?;
    let area = scene.punch.as_ref()?.flat_area()?;
    let mut nodes = 0usize;
    for (&m, &v) in mask.iter().zip(q) {
        if m {
            if v <= 0.0 {
                return None;
            }
            nodes += 1;
        }
    }
    (nodes > 0).then(|| (area / (nodes as f64 * grid.h * grid.h)).sqrt())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Face, Profile};

    fn flat(load: Load, compliance: f64) -> Scene {
        let mut s = Scene::table1(Face::Clamped, compliance);
        s.punch = Some(Profile::FlatCircle {
            radius: 0.2,
            x0: 0.0,
            y0: 0.0,
        });
        s.load = load;
        s
    }

    #[test]
    fn applies_only_to_bare_unrotated_flat_punches() {
        let d = |gamma| Load::Displacement { delta: 0.01, gamma };
        assert!(applies(&flat(d(0.0), 0.0)).is_ok());
        let force = |center| Load::Force {
            force: 1e-3,
            center,
        };
        assert!(applies(&flat(force(None), 0.0)).is_ok());
        assert!(applies(&flat(d(0.01), 0.0)).unwrap_err().contains("gamma"));
        assert!(applies(&flat(force(Some(0.6)), 0.0))
            .unwrap_err()
            .contains("centre"));
        assert!(applies(&flat(d(0.0), 0.1)).unwrap_err().contains("coated"));
        let mut s = flat(d(0.0), 0.0);
        s.punch = Some(Profile::Cone {
            slope: 1.0,
            x0: 0.0,
            y0: 0.0,
        });
        assert!(applies(&s).is_err());
        s.punch = None;
        assert!(applies(&s).is_err());
    }

    #[test]
    fn factor_is_the_root_of_the_area_ratio_of_the_staircase() {
        // disk of radius 0.2 on h = 1/16: count the nodes independently
        let s = flat(
            Load::Displacement {
                delta: 0.01,
                gamma: 0.0,
            },
            0.0,
        );
        let g = Grid::new(0.5, 1.0 / 16.0).unwrap();
        let mut n = 0;
        for i in -8i32..=8 {
            for j in -16i32..=16 {
                if ((i * i + j * j) as f64) <= (0.2f64 * 16.0).powi(2) {
                    n += 1;
                }
            }
        }
        assert_eq!(n, 37); // lattice points in a disk of radius 3.2
        let mask: Vec<bool> = (0..g.len())
            .map(|p| g.x[p % g.nx].hypot(g.y[p / g.nx]) <= 0.2)
            .collect();
        let q = vec![1.0; g.len()];
        let f = factor(&s, &g, &mask, &q).unwrap();
        let want = (std::f64::consts::PI * 0.04 / (37.0 / 256.0)).sqrt();
        assert!((f - want).abs() < 1e-15, "{f} vs {want}");
    }
}
