//! The tangential-load kernel `L = kappa1 (r - x) / rho^2 + L_*` (issue 23):
//! the normal displacement of the loaded face `phi = alpha` (into the wedge, in
//! the units of `K`, i.e. per `1 / (2 pi theta)`) at `(r, z)` under a unit
//! tangential force at `(x, y)` on that face, perpendicular to the edge and
//! pointing away from it. `rho^2 = (r - x)^2 + (z - y)^2`,
//! `kappa1 = (1 - 2 nu) / (2 (1 - nu))`.
//!
//! # The half-space part, and its sign
//!
//! Betti's theorem for a unit normal force `F_A` at `A` (into the solid) and a
//! unit tangential force `F_B` at `B` gives `u_n(A; F_B) = u_t(B; F_A)`: the
//! normal displacement under a tangential load is the tangential displacement
//! under a normal load. Boussinesq's surface displacement is radial, toward the
//! load, `u_rho = -(1 - 2 nu) / (4 pi G rho)` (checked against the full
//! Boussinesq field, Navier equations, traction-free surface and resultant, by
//! `tests/test_friction_kernel.py`). With `1 / (2 pi theta) = (1 - nu) / (2 pi G)`:
//!
//! ```text
//! L_half(r, x, dz) = 2 pi theta * (-(1 - 2 nu) / (4 pi G)) (x - r) / rho^2 = +kappa1 (r - x) / rho^2
//! ```
//!
//! so the surface ahead of a tangential force sinks into the solid and rises
//! behind it. Issue 23 and the spec's section 7 print `-kappa1 (r - r') / rho^2`
//! ("the surface ahead rises"); that sign contradicts Betti's theorem with the
//! verified Boussinesq displacement, and the tests decide: the kernel uses `+`.
//!
//! # `L_*`, where it is known exactly
//!
//! - **Problem A at `alpha = pi/2`** (reflection in the sliding face). The
//!   sliding face `phi = 0` (`u_phi = 0`, no shear) is a plane of symmetry of
//!   the half-space `phi in [-pi/2, pi/2]` made by reflecting the quarter-space
//!   in it, if the load is reflected too. The reflection maps a point at
//!   distance `x` from the edge to `-x` and reverses the component of a force
//!   normal to the mirror, which is the `r`-component: the image of the
//!   tangential force `+e_r` at `x` is the force `-e_Y = +e_r(image)`, "away
//!   from the edge" again, at signed position `-x` along the surface line. Its
//!   normal displacement at `r` is the half-space part with the load at `-x`
//!   and the direction reversed:
//!
//!   ```text
//!   L_*(r, x, dz) = -kappa1 (r + x) / ((r + x)^2 + dz^2)
//!   ```
//!
//!   (the image pushes the surface near the edge towards the edge, so the
//!   points beyond it, `r > 0 > -x`, lie behind it and rise). By Betti this is
//!   also the `r`-displacement at `x` under the image of a normal load at `r`,
//!   which the mirror `K_* = 1/sqrt((r + x)^2 + dz^2)` of the normal problem
//!   gives: the tests check it that way, independently of this reflection.
//! - **Problem C at `alpha = pi`**: the face `phi = 0` continues the loaded
//!   face and the wedge is a half-space: `L_* = 0`.
//! - **The half-space** (`lam = inf`): `L_* = 0`.
//!
//! # What is not derived
//!
//! For the other apertures of Problem A and for Problems B and C the paper's
//! route ((3.1)-(3.4): the Fourier transform in `z`, the Kontorovich-Lebedev
//! transform in `r`, and the Fredholm equation (3.2) for the coupling that the
//! `(1 - 2 nu)` terms of the wedge's boundary conditions bring) would have to
//! be redone with a tangential load: the load enters the transformed boundary
//! conditions as `sigma_{r phi}` instead of `sigma_phi`, which changes the
//! right-hand sides of the algebraic system for the Papkovich-Neuber
//! potentials, the functions `W_m` and the free terms of (3.2). That
//! derivation is not done here; [`Tangential::new`] returns `None` for those
//! wedges and the solver refuses friction on them (`Unsupported`).
//!
//! The plane-strain limit (a load uniform along the edge) of the known cases is
//! `Int L dz = pi kappa1 sgn(r - x) - pi kappa1` for Problem A at 90 degrees: the
//! 2-D half-plane's `(1 - 2 nu) / (4 G)` step under a tangential line load and
//! its image; the tests check the `dz` integral.

use super::face::{check_wedge, Face};
use super::reach::{in_range, mirror, DZ, RADII};
use crate::error::{KernelError, Result};

/// `kappa1 = (1 - 2 nu) / (2 (1 - nu))`, the coupling of normal and tangential
/// surface loads of the half-space in the units of `K`.
///
/// ```
/// use wedgecontact_kernel::wedge::kappa1;
/// assert!((kappa1(0.3) - 0.4 / 1.4).abs() < 1e-16);
/// assert_eq!(kappa1(0.5), 0.0);
/// ```
pub fn kappa1(nu: f64) -> f64 {
    (1.0 - 2.0 * nu) / (2.0 * (1.0 - nu))
}

/// The half-space part `kappa1 (r - x) / rho^2` of `L` (its principal-value
/// singularity is odd in `r - x`); 0 at `rho = 0`.
///
/// ```
/// use wedgecontact_kernel::wedge::{kappa1, l_half_space};
/// let k = kappa1(0.3);
/// assert!((l_half_space(0.3, 1.0, 0.0) - k).abs() < 1e-16); // ahead: into the solid
/// assert!((l_half_space(0.3, -1.0, 0.0) + k).abs() < 1e-16);
/// ```
pub fn l_half_space(nu: f64, dr: f64, dz: f64) -> f64 {
    let rho2 = dr * dr + dz * dz;
    if rho2 == 0.0 {
        return 0.0;
    }
    kappa1(nu) * dr / rho2
}

/// How `L_*` is known for a wedge.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Route {
    /// Problem A at `alpha = pi/2`: the reflected load.
    Mirror,
    /// Problem C at `alpha = pi`: a half-space.
    Zero,
}

/// The regular part `L_*` of the tangential-load kernel for one wedge, where
/// it is derived (module docs).
///
/// ```
/// use std::f64::consts::{FRAC_PI_2, PI};
/// use wedgecontact_kernel::wedge::{kappa1, Face, Tangential};
/// let t = Tangential::new(FRAC_PI_2, 0.3, Face::Sliding).unwrap().unwrap();
/// let l = t.l_star(1.0, 1.0, 0.0).unwrap();
/// assert!((l + kappa1(0.3) / 2.0).abs() < 1e-16);
/// assert!(Tangential::new(PI, 0.3, Face::Free).unwrap().unwrap().is_zero());
/// assert!(Tangential::new(1.2, 0.3, Face::Clamped).unwrap().is_none()); // not derived
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tangential {
    kappa1: f64,
    route: Route,
}

impl Tangential {
    /// `L_*` for the wedge `(alpha, nu, face)`: `Err` for a wedge outside the
    /// kernel's range ([`check_wedge`]), `Ok(None)` where `L_*` is not derived
    /// (every wedge but Problem A at exactly `pi/2` and Problem C at exactly `pi`).
    pub fn new(alpha: f64, nu: f64, face: Face) -> Result<Option<Tangential>> {
        check_wedge(face, alpha, nu)?;
        let route = match face {
            Face::Sliding if alpha == std::f64::consts::FRAC_PI_2 => Route::Mirror,
            Face::Free if alpha == std::f64::consts::PI => Route::Zero,
            _ => return Ok(None),
        };
        Ok(Some(Tangential {
            kappa1: kappa1(nu),
            route,
        }))
    }

    /// True where `L_*` vanishes identically.
    pub fn is_zero(&self) -> bool {
        self.route == Route::Zero
    }

    /// `L_*(r, x, dz)`: `r` the field point's and `x` the load's distance from
    /// the edge, `dz = z - y`; radii in `[RADIUS_MIN, RADIUS_MAX]`, `|dz| <= RADIUS_MAX`.
    pub fn l_star(&self, r: f64, x: f64, dz: f64) -> Result<f64> {
        for (name, v) in [("r", r), ("x", x)] {
            if !in_range(v) {
                return Err(KernelError::InvalidInput {
                    name,
                    value: v,
                    range: RADII.into(),
                });
            }
        }
        if !(dz.is_finite() && in_range(dz.abs().max(super::RADIUS_MIN))) {
            return Err(KernelError::InvalidInput {
                name: "dz",
                value: dz,
                range: DZ.into(),
            });
        }
        Ok(self.l_star_unchecked(r, x, dz))
    }

    /// [`Tangential::l_star`] without validation.
    pub fn l_star_unchecked(&self, r: f64, x: f64, dz: f64) -> f64 {
        match self.route {
            // -kappa1 (r + x) / rho'^2 as ((r + x) m) m, m = 1 / rho' (no overflow).
            Route::Mirror => {
                let m = mirror(r, x, dz);
                -self.kappa1 * (((r + x) * m).min(1.0) * m)
            }
            Route::Zero => 0.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::{FRAC_PI_2, PI};

    fn sliding() -> Tangential {
        Tangential::new(FRAC_PI_2, 0.3, Face::Sliding)
            .unwrap()
            .unwrap()
    }

    /// Boussinesq's surface displacement toward a unit normal load at distance
    /// `d` (`-(1 - 2 nu) / (4 pi G d)`), in the units of `K` times `-1`:
    /// `2 pi theta (1 - 2 nu) / (4 pi G) / d = kappa1 / d`.
    fn boussinesq_inward(nu: f64, d: f64) -> f64 {
        kappa1(nu) / d
    }

    #[test]
    fn betti_reciprocity_with_the_mirrored_normal_load() {
        // Independent of the reflection of the tangential load: the normal
        // load at r and its mirror image (the mirror K_* of the normal
        // problem) displace the point x of the face along e_r; Betti turns
        // that into the normal displacement at r under a tangential force at x.
        let (nu, t) = (0.3, sliding());
        let mut worst: f64 = 0.0;
        for &(r, x, dz) in &[
            (1.0f64, 1.0f64, 0.3f64),
            (0.6, 1.4, 0.5),
            (0.5, 1.5, 2.0),
            (1.7, 0.2, -0.9),
            (3.0, 2.5, 0.0),
        ] {
            // real load at (r, 0), image at (-r, 0) in the reflected half-space,
            // field point (x, dz): the e_r component of the inward displacement
            let (d, di) = (
                ((x - r).powi(2) + dz * dz).sqrt(),
                ((x + r).powi(2) + dz * dz).sqrt(),
            );
            let u_r =
                -boussinesq_inward(nu, d) * (x - r) / d - boussinesq_inward(nu, di) * (x + r) / di;
            let l = l_half_space(nu, r - x, dz) + t.l_star(r, x, dz).unwrap();
            worst = worst.max((l - u_r).abs() / u_r.abs().max(1e-300));
        }
        assert!(worst < 1e-14, "{worst:e}");
    }

    #[test]
    fn mirror_is_the_reflected_half_space_part_to_rounding() {
        let t = sliding();
        for &(r, x, dz) in &[(1.0, 1.0, 0.0), (0.6, 1.4, 0.5), (1e-3, 2.0, 7.0)] {
            let want = -l_half_space(0.3, r + x, dz);
            let got = t.l_star(r, x, dz).unwrap();
            assert!((got - want).abs() <= 2e-16 * want.abs(), "{got} {want}");
        }
        // homogeneous of degree -1, also at the extremes of the range
        let one = t.l_star(1.0, 0.5, 0.25).unwrap();
        for c in [1e-290, 1e-100, 1e100, 1e290] {
            let v = t.l_star(c, 0.5 * c, 0.25 * c).unwrap() * c;
            assert!((v - one).abs() < 1e-14 * one.abs(), "{c:e}: {v}");
        }
    }

    #[test]
    fn far_from_the_edge_l_star_vanishes_like_one_over_the_distance() {
        let t = sliding();
        for d in [10.0, 100.0, 1e4] {
            let l = t.l_star(d, d + 0.3, 0.2).unwrap();
            assert!(l.abs() < 0.3 / d && l.abs() > 0.1 / d, "{d}: {l}");
        }
        let zero = Tangential::new(PI, 0.3, Face::Free).unwrap().unwrap();
        assert_eq!(zero.l_star(1.0, 2.0, 0.5).unwrap(), 0.0);
    }

    #[test]
    fn plane_strain_limit_is_the_half_planes_step_and_its_image() {
        // Int L dz over the line along the edge (substitution dz = tan t):
        // pi kappa1 sgn(r - x) - pi kappa1.
        let (nu, t) = (0.3, sliding());
        let k = kappa1(nu);
        for &(r, x) in &[(1.0, 0.5), (0.5, 1.0), (2.0, 0.1)] {
            let n = 20000;
            let mut sum = 0.0;
            for i in 0..n {
                let th = -FRAC_PI_2 + PI * (i as f64 + 0.5) / n as f64;
                let dz = th.tan();
                let w = PI / n as f64 / th.cos().powi(2);
                sum += w * (l_half_space(nu, r - x, dz) + t.l_star(r, x, dz).unwrap());
            }
            let want = PI * k * (r - x).signum() - PI * k;
            assert!((sum - want).abs() < 1e-6, "{r} {x}: {sum} vs {want}");
        }
    }

    #[test]
    fn not_derived_wedges_are_none_and_bad_wedges_errors() {
        assert!(Tangential::new(1.0, 0.3, Face::Sliding).unwrap().is_none());
        assert!(Tangential::new(FRAC_PI_2, 0.3, Face::Clamped)
            .unwrap()
            .is_none());
        assert!(Tangential::new(FRAC_PI_2, 0.3, Face::Free)
            .unwrap()
            .is_none());
        assert!(Tangential::new(FRAC_PI_2 + 1e-15, 0.3, Face::Sliding)
            .unwrap()
            .is_none());
        assert!(Tangential::new(4.0, 0.3, Face::Sliding).is_err());
        let t = sliding();
        assert!(t.l_star(0.0, 1.0, 0.0).is_err());
        assert!(t.l_star(1.0, 1.0, f64::NAN).is_err());
    }
}
