//! Physical units (spec section 4): a scene in SI units and its solution in SI.
//!
//! With `theta = G / (1 - nu)`:
//!
//! ```text
//! lam = a/b,  eps = c/b,  A0 = b/(2 R1),  B0 = b/(2 R2),  A* = A (2 pi theta)^beta / b,
//! delta* = delta/b,  P* = P/(2 pi theta b^2),  q* = q/(2 pi theta),
//! x* = (x - a)/b,  y* = y/b,  H/b = center
//! ```
//!
//! `x` is the distance from the edge (for `a = inf`, the half-space, it is
//! measured from the punch axis instead, like the centre `H`); `y` runs along
//! the edge. The rotation `gamma` (radians) is the same in both forms.
//!
//! ```
//! use wedgecontact_solver::units::PhysicalScene;
//! use wedgecontact_solver::SolveOptions;
//! // A steel-like wedge (G = 80 GPa), coated, punch axis 5 mm from the edge.
//! let json = r#"{"G": 8e10, "nu": 0.3, "R1": 0.008, "R2": 0.05, "a": 0.005, "A": 3e-8,
//!                "beta": 0.4, "b": 0.005, "c": 0.0025, "delta": 2.5e-4}"#;
//! let ps: PhysicalScene = serde_json::from_str(json).unwrap();
//! let scene = ps.to_scene().unwrap();
//! assert_eq!(scene.lam, 1.0);
//! let sol = ps.solve(&SolveOptions { h: Some(0.125), ..Default::default() }).unwrap();
//! assert!(sol.force > 0.0 && sol.center > 0.0); // newtons, metres from the edge
//! ```

use serde::{Deserialize, Serialize};
use std::f64::consts::{FRAC_PI_2, PI};
use wedgecontact_kernel::wedge::Face;

use crate::base::error::{check, Result, SolverError};
use crate::geometry::punch::Profile;
use crate::model::scene::{Load, Motion, Scene};
use crate::report::solution::Solution;

fn default_face() -> Face {
    Face::Sliding
}
fn default_alpha() -> f64 {
    FRAC_PI_2
}
fn default_nu() -> f64 {
    0.3
}
fn default_beta() -> f64 {
    0.4
}

/// A contact problem in SI units. JSON keys are the field names of the
/// spec: `G, nu, R1, R2, a, A, beta, b, c, delta, P, gamma, H` (plus `face`,
/// `alpha` and `punch`); give exactly one of `delta` (displacement control)
/// and `P` (force control, optionally with its point of application `H`),
/// and either `R1, R2` (the paraboloid) or `punch` (a [`Profile`] in metres,
/// `x` measured from the punch axis at distance `a` from the edge).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PhysicalScene {
    /// Condition on the face `phi = 0` (default sliding).
    #[serde(default = "default_face")]
    pub face: Face,
    /// Aperture of the wedge, radians (default `pi/2`).
    #[serde(default = "default_alpha")]
    pub alpha: f64,
    /// Shear modulus `G`, Pa.
    #[serde(rename = "G")]
    pub shear_modulus: f64,
    /// Poisson ratio (default 0.3).
    #[serde(default = "default_nu")]
    pub nu: f64,
    /// Radius of the paraboloid across the edge (along `x`), m (absent with `punch`).
    #[serde(
        rename = "R1",
        default,
        with = "crate::model::serde_inf::opt",
        skip_serializing_if = "Option::is_none"
    )]
    pub r1: Option<f64>,
    /// Radius of the paraboloid along the edge (along `y`), m; `R2 >= R1`,
    /// `inf` = cylinder (absent with `punch`).
    #[serde(
        rename = "R2",
        default,
        with = "crate::model::serde_inf::opt",
        skip_serializing_if = "Option::is_none"
    )]
    pub r2: Option<f64>,
    /// Any other punch shape, lengths in m, `x` from the punch axis.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub punch: Option<Profile>,
    /// Distance of the punch axis from the edge, m; `inf` = half-space.
    #[serde(with = "crate::model::serde_inf")]
    pub a: f64,
    /// Coating compliance `A`, m / Pa^beta (default 0: bare wedge).
    #[serde(rename = "A", default)]
    pub coating: f64,
    /// Coating exponent (default 0.4).
    #[serde(default = "default_beta")]
    pub beta: f64,
    /// Half-size of the rectangle `S` along the edge (`y`), m: the length scale.
    pub b: f64,
    /// Half-size of the rectangle `S` across the edge (`x`), m.
    pub c: f64,
    /// Indentation, m (displacement control).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub delta: Option<f64>,
    /// Force, N (force control).
    #[serde(rename = "P", default, skip_serializing_if = "Option::is_none")]
    pub force: Option<f64>,
    /// Rotation about the edge, radians (displacement control; default 0).
    #[serde(default)]
    pub gamma: f64,
    /// With `P`: distance of its point of application from the edge, m.
    #[serde(rename = "H", default, skip_serializing_if = "Option::is_none")]
    pub center: Option<f64>,
    /// Coulomb friction coefficient `mu` (dimensionless; default 0), see [`Scene::friction`].
    #[serde(default)]
    pub friction: f64,
    /// Direction of sliding (default away from the edge).
    #[serde(default)]
    pub motion: Motion,
}

/// A [`Solution`] in SI units (and the dimensionless original).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PhysicalSolution {
    /// Force `P`, N.
    pub force: f64,
    /// Friction force `mu P`, N.
    pub tangential_force: f64,
    /// Point of application `H` of the force, m from the edge (half-space: from the punch axis).
    pub center: f64,
    /// Indentation, m.
    pub delta: f64,
    /// Rotation, radians.
    pub gamma: f64,
    /// Node spacing, m.
    pub h: f64,
    /// Node abscissae, m from the edge (half-space: from the punch axis).
    pub x: Vec<f64>,
    /// Node ordinates along the edge, m.
    pub y: Vec<f64>,
    /// Nodal pressure, Pa, index `j * x.len() + i`.
    pub pressure: Vec<f64>,
    /// Semi-axes of the contact set along `x` and `y`, m.
    pub contact_size: [f64; 2],
    /// Where the dimensionless `x = 0` (the punch axis) lies on `x`, m: `a`,
    /// or 0 for the half-space (whose `x` is measured from the punch axis).
    pub x_origin: f64,
    /// True for the half-space (`a = inf`).
    pub half_space: bool,
    /// The length scale `b`, m.
    pub length_scale: f64,
    /// The pressure scale `2 pi theta`, Pa.
    pub pressure_scale: f64,
    /// The dimensionless solution.
    pub dimensionless: Solution,
}

impl PhysicalSolution {
    /// Pressure, Pa, at `(x, y)` in metres (`x` as [`PhysicalSolution::x`]):
    /// the dimensionless [`Solution::pressure_at`] at `((x - x_origin)/b, y/b)`.
    ///
    /// ```
    /// use wedgecontact_solver::units::PhysicalScene;
    /// use wedgecontact_solver::SolveOptions;
    /// let json = r#"{"G": 8e10, "R1": 0.008, "R2": 0.05, "a": 0.005, "b": 0.005,
    ///                "c": 0.0025, "delta": 2.5e-4}"#;
    /// let ps: PhysicalScene = serde_json::from_str(json).unwrap();
    /// let sol = ps.solve(&SolveOptions { h: Some(0.125), ..Default::default() }).unwrap();
    /// let k = sol.x.len() * (sol.y.len() / 2) + sol.x.len() / 2; // a node
    /// let (x, y) = (sol.x[sol.x.len() / 2], sol.y[sol.y.len() / 2]);
    /// assert!((sol.pressure_at(x, y) - sol.pressure[k]).abs() <= 1e-12 * sol.pressure[k]);
    /// assert_eq!(sol.edge(), 0.0);
    /// ```
    pub fn pressure_at(&self, x: f64, y: f64) -> f64 {
        let b = self.length_scale;
        self.pressure_scale
            * self
                .dimensionless
                .pressure_at((x - self.x_origin) / b, y / b)
    }

    /// Position of the wedge's edge on the `x` axis, m: 0, or `-inf` for the half-space.
    pub fn edge(&self) -> f64 {
        if self.half_space {
            f64::NEG_INFINITY
        } else {
            0.0
        }
    }
}

/// Semi-axes of the contact set along `x` and `y` (dimensionless): half the
/// extent of the nodes in contact plus `h/2` (the boundary is put half-way to
/// the first node out of contact), so the resolution is `h/2`. Zero without contact.
pub fn contact_size(sol: &Solution) -> [f64; 2] {
    let nx = sol.x.len();
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for (k, &c) in sol.contact.iter().enumerate() {
        if c {
            let (x, y) = (sol.x[k % nx], sol.y[k / nx]);
            x0 = x0.min(x);
            x1 = x1.max(x);
            y0 = y0.min(y);
            y1 = y1.max(y);
        }
    }
    if x0 > x1 {
        return [0.0, 0.0];
    }
    [(x1 - x0 + sol.h) / 2.0, (y1 - y0 + sol.h) / 2.0]
}

fn invalid(name: &'static str, value: f64, range: impl Into<String>) -> SolverError {
    SolverError::InvalidInput {
        name,
        value,
        range: range.into(),
    }
}

impl PhysicalScene {
    /// `theta = G / (1 - nu)`, Pa.
    pub fn theta(&self) -> f64 {
        self.shear_modulus / (1.0 - self.nu)
    }

    /// `2 pi theta`, the pressure scale (Pa): `q = 2 pi theta q*`.
    pub fn pressure_scale(&self) -> f64 {
        2.0 * PI * self.theta()
    }

    /// An error message of the dimensionless solve that names `force`,
    /// `delta` or `eps` (`"invalid force = 2.5: cause"`), restated with the SI
    /// key it comes from (`P` in N, `delta` or `c` in m) and its SI value, the
    /// dimensionless value kept in brackets; `None` for any other message.
    ///
    /// ```
    /// use wedgecontact_solver::units::PhysicalScene;
    /// let json = r#"{"G": 8e10, "R1": 0.008, "R2": 0.05, "a": 0.005, "b": 0.005,
    ///                "c": 0.0025, "P": 1e14}"#;
    /// let scene: PhysicalScene = serde_json::from_str(json).unwrap();
    /// let m = scene.message_in_si("invalid force = 2.5e8: too large").unwrap();
    /// assert_eq!(m, "invalid P = 1e14 N: too large (dimensionless: force = 2.5e8)");
    /// assert!(scene.message_in_si("invalid h: too small").is_none());
    /// ```
    pub fn message_in_si(&self, message: &str) -> Option<String> {
        let (name, rest) = message.strip_prefix("invalid ")?.split_once(" = ")?;
        let (value, cause) = rest.split_once(": ")?;
        let (key, unit, si) = match name {
            "force" => ("P", "N", self.force?),
            "delta" => ("delta", "m", self.delta?),
            "eps" => ("c", "m", self.c),
            _ => return None,
        };
        Some(format!(
            "invalid {key} = {si:e} {unit}: {cause} (dimensionless: {name} = {value})"
        ))
    }

    /// Check the physical parameters; the error names the key (`G`, `R1`, ...).
    /// The wedge (`face`, `alpha`, `nu`) by the kernel's `check_wedge`, `beta` by [`Scene::validate`].
    pub fn validate(&self) -> Result<()> {
        check("G", self.shear_modulus, "finite and > 0 (Pa)", |v| v > 0.0)?;
        crate::model::scene::wedge_ok(self.face, self.alpha, self.nu)?;
        check("b", self.b, "finite and > 0 (m)", |v| v > 0.0)?;
        check("c", self.c, "finite and > 0 (m)", |v| v > 0.0)?;
        match (self.r1, self.r2, &self.punch) {
            (Some(r1), Some(r2), None) => {
                if r1.is_nan() || r1 <= 0.0 {
                    return Err(invalid("R1", r1, "> 0 (m), or inf"));
                }
                if r2.is_nan() || r2 < r1 {
                    return Err(invalid("R2", r2, format!(">= R1 = {r1} (m), or inf")));
                }
            }
            (None, None, Some(p)) => p.validate()?,
            (Some(r), _, Some(_)) | (_, Some(r), Some(_)) => {
                return Err(invalid(
                    "R1",
                    r,
                    "absent when a punch is given (R1, R2 describe the paraboloid)",
                ))
            }
            (None, _, None) => {
                return Err(invalid("R1", f64::NAN, "given (m), or a punch instead"))
            }
            (Some(_), None, None) => {
                return Err(invalid("R2", f64::NAN, "given (m), or a punch instead"))
            }
        }
        if self.a.is_nan() || self.a <= self.c {
            return Err(invalid(
                "a",
                self.a,
                format!(
                    "> c = {} (the rectangle must not reach the edge), or inf",
                    self.c
                ),
            ));
        }
        check("A", self.coating, "finite and >= 0 (m/Pa^beta)", |v| {
            v >= 0.0
        })?;
        check("gamma", self.gamma, "finite", |_| true)?;
        match (self.delta, self.force) {
            (Some(d), None) => {
                check("delta", d, "finite (m)", |_| true)?;
                if let Some(h) = self.center {
                    return Err(invalid(
                        "H",
                        h,
                        "absent under displacement control (H goes with P)",
                    ));
                }
            }
            (None, Some(p)) => {
                check("P", p, "finite and > 0 (N)", |v| v > 0.0)?;
                if self.gamma != 0.0 {
                    return Err(invalid(
                        "gamma",
                        self.gamma,
                        "0 under force control (give H instead)",
                    ));
                }
            }
            (Some(_), Some(p)) => {
                return Err(invalid(
                    "P",
                    p,
                    "absent when delta is given (give exactly one of delta and P)",
                ))
            }
            (None, None) => {
                return Err(invalid(
                    "delta",
                    f64::NAN,
                    "given, or P instead (one of delta and P is required)",
                ))
            }
        }
        if let Some(h) = self.center {
            let mid = if self.a == f64::INFINITY { 0.0 } else { self.a };
            let range = format!(
                "inside the rectangle, in ({}, {}) (m)",
                mid - self.c,
                mid + self.c
            );
            check("H", h, &range, |v| (v - mid).abs() < self.c)?;
        }
        Ok(())
    }

    /// The dimensionless scene (spec section 4), validated.
    pub fn to_scene(&self) -> Result<Scene> {
        self.validate()?;
        let b = self.b;
        let theta2 = self.pressure_scale();
        let load = match (self.delta, self.force) {
            (Some(delta), _) => Load::Displacement {
                delta: delta / b,
                gamma: self.gamma,
            },
            (None, Some(p)) => Load::Force {
                force: p / (theta2 * b * b),
                center: self.center.map(|h| h / b),
            },
            (None, None) => unreachable!("validated"),
        };
        let scene = Scene {
            face: self.face,
            alpha: self.alpha,
            nu: self.nu,
            lam: self.a / b,
            eps: self.c / b,
            a0: self.r1.map_or(0.0, |r| b / (2.0 * r)),
            b0: self.r2.map_or(0.0, |r| b / (2.0 * r)),
            compliance: self.coating * theta2.powf(self.beta) / b,
            beta: self.beta,
            load,
            punch: self.punch.as_ref().map(|p| p.scaled(1.0 / b)),
            friction: self.friction,
            motion: self.motion,
        };
        scene.validate()?;
        Ok(scene)
    }

    /// The inverse of [`PhysicalScene::to_scene`] for a chosen shear modulus
    /// `G` (Pa) and length scale `b` (m). Without a punch, needs `A0 >= 0,
    /// B0 >= 0` (a convex punch; 0 is an infinite radius) and `A0 >= B0`
    /// (`R1 <= R2`).
    pub fn from_scene(scene: &Scene, shear_modulus: f64, b: f64) -> Result<PhysicalScene> {
        scene.validate()?;
        check("G", shear_modulus, "finite and > 0 (Pa)", |v| v > 0.0)?;
        check("b", b, "finite and > 0 (m)", |v| v > 0.0)?;
        if scene.punch.is_none() {
            check("a0", scene.a0, ">= 0 (a convex punch)", |v| v >= 0.0)?;
            check(
                "b0",
                scene.b0,
                &format!("in [0, a0 = {}] (R2 >= R1)", scene.a0),
                |v| v >= 0.0 && v <= scene.a0,
            )?;
        }
        let theta2 = 2.0 * PI * shear_modulus / (1.0 - scene.nu);
        let (delta, force, gamma, center) = match scene.load {
            Load::Displacement { delta, gamma } => (Some(delta * b), None, gamma, None),
            Load::Force { force, center } => (
                None,
                Some(force * theta2 * b * b),
                0.0,
                center.map(|h| h * b),
            ),
        };
        let ps = PhysicalScene {
            face: scene.face,
            alpha: scene.alpha,
            shear_modulus,
            nu: scene.nu,
            r1: scene.punch.is_none().then(|| b / (2.0 * scene.a0)),
            r2: scene.punch.is_none().then(|| b / (2.0 * scene.b0)),
            punch: scene.punch.as_ref().map(|p| p.scaled(b)),
            a: scene.lam * b,
            coating: scene.compliance * b / theta2.powf(scene.beta),
            beta: scene.beta,
            b,
            c: scene.eps * b,
            delta,
            force,
            gamma,
            center,
            friction: scene.friction,
            motion: scene.motion,
        };
        ps.validate()?;
        Ok(ps)
    }

    /// `sol` (a solution of [`PhysicalScene::to_scene`]) in SI units.
    pub fn solution_to_si(&self, sol: &Solution) -> PhysicalSolution {
        let b = self.b;
        let q = self.pressure_scale();
        let x0 = if self.a == f64::INFINITY { 0.0 } else { self.a };
        let [sx, sy] = contact_size(sol);
        PhysicalSolution {
            force: sol.force * q * b * b,
            tangential_force: sol.tangential_force * q * b * b,
            center: sol.center * b,
            delta: sol.delta * b,
            gamma: sol.gamma,
            h: sol.h * b,
            x: sol.x.iter().map(|&x| x0 + b * x).collect(),
            y: sol.y.iter().map(|&y| b * y).collect(),
            pressure: sol.pressure.iter().map(|&p| p * q).collect(),
            contact_size: [sx * b, sy * b],
            x_origin: x0,
            half_space: self.a == f64::INFINITY,
            length_scale: b,
            pressure_scale: q,
            dimensionless: sol.clone(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solving::SolveOptions;
    use approx::{assert_abs_diff_eq, assert_relative_eq};

    fn sample() -> PhysicalScene {
        PhysicalScene {
            face: Face::Clamped,
            alpha: 1.2,
            shear_modulus: 7.0e9,
            nu: 0.25,
            r1: Some(0.04),
            r2: Some(0.1),
            punch: None,
            a: 0.03,
            coating: 2.0e-6,
            beta: 0.5,
            b: 0.02,
            c: 0.01,
            delta: Some(1.0e-4),
            force: None,
            gamma: 0.001,
            center: None,
            friction: 0.0,
            motion: Motion::Away,
        }
    }

    #[test]
    fn hand_computed_case() {
        // theta = 7e9 / 0.75 = 9.333e9; 2 pi theta = 5.864306286700948e10
        let s = sample().to_scene().unwrap();
        let two_pi_theta = 2.0 * PI * 7.0e9 / 0.75;
        assert_abs_diff_eq!(two_pi_theta, 5.864306286700948e10, epsilon = 1e-3);
        assert_eq!(s.face, Face::Clamped);
        assert_eq!(s.alpha, 1.2);
        assert_abs_diff_eq!(s.lam, 1.5, epsilon = 1e-15);
        assert_abs_diff_eq!(s.eps, 0.5, epsilon = 1e-15);
        assert_abs_diff_eq!(s.a0, 0.25, epsilon = 1e-15); // 0.02 / 0.08
        assert_abs_diff_eq!(s.b0, 0.1, epsilon = 1e-15); // 0.02 / 0.2
                                                         // A* = 2e-6 * sqrt(5.8643062867e10) / 0.02 = 24.2163297936
        assert!(
            (s.compliance - 24.216329793552).abs() < 1e-9,
            "{}",
            s.compliance
        );
        match s.load {
            Load::Displacement { delta, gamma } => {
                assert_abs_diff_eq!(delta, 0.005, epsilon = 1e-15);
                assert_eq!(gamma, 0.001);
            }
            _ => panic!(),
        }
        let mut f = sample();
        f.delta = None;
        f.gamma = 0.0;
        f.force = Some(1000.0);
        f.center = Some(0.031);
        match f.to_scene().unwrap().load {
            Load::Force { force, center } => {
                // P* = 1000 / (5.8643e10 * 4e-4) = 4.263148e-5
                assert!((force - 1000.0 / (two_pi_theta * 4e-4)).abs() < 1e-18);
                assert!((force - 4.26307e-5).abs() < 1e-9, "{force}");
                assert_abs_diff_eq!(center.unwrap(), 1.55, epsilon = 1e-14);
            }
            _ => panic!(),
        }
    }

    #[test]
    fn round_trip() {
        for ps in [sample(), {
            let mut f = sample();
            f.delta = None;
            f.gamma = 0.0;
            f.force = Some(12.5);
            f.center = Some(0.028);
            f.a = f64::INFINITY;
            f.center = Some(-0.002);
            f.r2 = Some(f64::INFINITY);
            f
        }] {
            let scene = ps.to_scene().unwrap();
            let back = PhysicalScene::from_scene(&scene, ps.shear_modulus, ps.b).unwrap();
            // (infinite radii and `a` compare equal: relative_eq treats inf == inf)
            let close = |x: Option<f64>, y: Option<f64>, tol: f64| {
                assert_eq!(x.is_some(), y.is_some());
                assert_relative_eq!(x.unwrap_or(1.0), y.unwrap_or(1.0), max_relative = tol);
            };
            close(back.r1, ps.r1, 1e-14);
            close(back.r2, ps.r2, 1e-14);
            assert_relative_eq!(back.a, ps.a, max_relative = 1e-14);
            assert_relative_eq!(back.c, ps.c, max_relative = 1e-14);
            assert_relative_eq!(back.coating, ps.coating, max_relative = 1e-14);
            close(back.delta, ps.delta, 1e-14);
            close(back.force, ps.force, 1e-14);
            close(back.center, ps.center, 1e-13);
            assert_eq!(back.to_scene().unwrap().face, scene.face);
            // serde round trip, with "inf" for the infinite lengths
            let json = serde_json::to_string(&ps).unwrap();
            let again: PhysicalScene = serde_json::from_str(&json).unwrap();
            assert_eq!(again, ps);
        }
    }

    #[test]
    fn errors_name_the_key() {
        let name = |ps: PhysicalScene| match ps.to_scene() {
            Err(SolverError::InvalidInput { name, .. }) => name,
            other => panic!("{other:?}"),
        };
        let mut s = sample();
        s.shear_modulus = -1.0;
        assert_eq!(name(s), "G");
        let mut s = sample();
        s.r2 = Some(0.01);
        assert_eq!(name(s), "R2");
        let mut s = sample();
        s.punch = Some(Profile::FlatCircle {
            radius: 0.004,
            x0: 0.0,
            y0: 0.0,
        });
        assert_eq!(name(s), "R1"); // R1, R2 go with the paraboloid only
        let mut s = sample();
        (s.r1, s.r2) = (None, None);
        assert_eq!(name(s), "R1");
        let mut s = sample();
        s.a = 0.005;
        assert_eq!(name(s), "a");
        let mut s = sample();
        s.force = Some(1.0);
        assert_eq!(name(s), "P");
        let mut s = sample();
        s.delta = None;
        assert_eq!(name(s), "delta");
        let mut s = sample();
        s.beta = 1.5;
        assert_eq!(name(s), "beta");
        let err = serde_json::from_str::<PhysicalScene>(r#"{"G": 1, "Rone": 2}"#).unwrap_err();
        assert!(err.to_string().contains("Rone"), "{err}");
    }

    #[test]
    fn solution_in_si() {
        let ps = sample();
        let opts = SolveOptions {
            h: Some(0.125),
            ..Default::default()
        };
        let si = ps.solve(&opts).unwrap();
        let d = &si.dimensionless;
        let q = ps.pressure_scale();
        assert_relative_eq!(si.force, d.force * q * 4e-4, max_relative = 1e-12);
        assert_abs_diff_eq!(si.delta, 1e-4, epsilon = 1e-18);
        assert_abs_diff_eq!(si.center, d.center * 0.02, epsilon = 1e-18);
        // r = a + b x, z = b y on the rectangle solved on
        assert_abs_diff_eq!(si.x[0], 0.03 + 0.02 * d.x[0], epsilon = 1e-15);
        assert_abs_diff_eq!(si.y[0], 0.02 * d.y[0], epsilon = 1e-15);
        let [sx, sy] = contact_size(d);
        assert!(sx > 0.0 && sx <= d.x[d.x.len() - 1] + d.h / 2.0);
        assert_abs_diff_eq!(si.contact_size[1], sy * 0.02, epsilon = 1e-15);
        assert_eq!(si.pressure.len(), d.pressure.len());
    }
}
