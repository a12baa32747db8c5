//! The dimensionless scene of spec section 4: wedge, punch, coating and load.

use serde::{Deserialize, Serialize};
use std::f64::consts::FRAC_PI_2;
use wedgecontact_kernel::wedge::{check_wedge, Face, Tangential};
use wedgecontact_kernel::KernelError;

use crate::base::error::{check, Result, SolverError};
use crate::geometry::punch::Profile;

/// How the punch is loaded.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase", deny_unknown_fields)]
pub enum Load {
    /// Prescribed indentation `delta` and rotation `gamma` about the edge.
    Displacement {
        /// Indentation of the punch.
        delta: f64,
        /// Rotation of the punch about the edge.
        gamma: f64,
    },
    /// Prescribed force `P`; `delta` is solved for, and also `gamma` when the
    /// centre `H / b` is given (for `lam = inf`: the offset `Int x q / P`).
    Force {
        /// The force `P > 0`.
        force: f64,
        /// Point of application `H / b`, or `None` to keep `gamma = 0`.
        center: Option<f64>,
    },
}

/// The direction the punch slides in, perpendicular to the edge (issue 23):
/// the friction traction on the face is `tau_r = s mu q`, `s = +1` away from
/// the edge, `-1` toward it.
///
/// ```
/// use wedgecontact_solver::Motion;
/// assert_eq!(Motion::default(), Motion::Away);
/// assert_eq!(Motion::Toward.sign(), -1.0);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Motion {
    /// Sliding away from the edge (`s = +1`).
    #[default]
    Away,
    /// Sliding toward the edge (`s = -1`).
    Toward,
}

impl Motion {
    /// `s`: `+1` away from the edge, `-1` toward it.
    pub fn sign(self) -> f64 {
        match self {
            Motion::Away => 1.0,
            Motion::Toward => -1.0,
        }
    }
}

/// The kernel's range of `(face, alpha, nu)` ([`check_wedge`]) as a
/// [`SolverError::InvalidInput`].
pub(crate) fn wedge_ok(face: Face, alpha: f64, nu: f64) -> Result<()> {
    check_wedge(face, alpha, nu).map_err(|e| match e {
        KernelError::InvalidInput { name, value, range } => SolverError::InvalidInput {
            name,
            value,
            range: range.into_owned(),
        },
        other => SolverError::Kernel(other),
    })
}

/// A contact problem in the dimensionless variables of spec section 4.
///
/// `alpha` is in `[ALPHA_MIN, pi]` for the sliding and clamped faces and in
/// `[FREE_ALPHA_MIN, 2 pi)` for the free face (the constants of
/// `wedgecontact_kernel::wedge`), `nu` in `(-1, 0.5]`.
///
/// ```
/// use wedgecontact_solver::{Scene, Face};
/// let s = Scene::table1(Face::Sliding, 0.3);
/// assert!(s.validate().is_ok());
/// let mut bad = s.clone();
/// bad.beta = 1.5;
/// assert!(bad.validate().is_err());
/// ```
///
/// A missing field takes its value in [`Scene::default`] (serde), so scene
/// files may give only what differs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Scene {
    /// Condition on the face `phi = 0` (Problem A, B or C).
    pub face: Face,
    /// Aperture of the wedge, radians.
    pub alpha: f64,
    /// Poisson ratio.
    pub nu: f64,
    /// `lambda = a / b`: distance of the rectangle's centre from the edge;
    /// `inf` = half-space (`"inf"` in JSON, see [`crate::model::serde_inf`]).
    #[serde(with = "crate::model::serde_inf")]
    pub lam: f64,
    /// Half-width `eps = c / b` of the rectangle `S` across the edge.
    pub eps: f64,
    /// Curvature `A0 = b / (2 R1)` across the edge (unused when `punch` is given).
    pub a0: f64,
    /// Curvature `B0 = b / (2 R2)` along the edge (unused when `punch` is given).
    pub b0: f64,
    /// Coating compliance `A >= 0` (0 = bare wedge).
    pub compliance: f64,
    /// Coating exponent `0 < beta < 1`.
    pub beta: f64,
    /// The load.
    pub load: Load,
    /// The punch's shape `f`; `None` is the paper's paraboloid from `a0`, `b0`
    /// (and is left out of the JSON, so older scene files read the same).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub punch: Option<Profile>,
    /// Coulomb friction coefficient `mu >= 0` of the sliding punch (0: the
    /// paper's frictionless problem, bit for bit). Friction needs the
    /// tangential-load kernel's `L_*`, derived for the half-space, Problem A
    /// at exactly 90 degrees and Problem C at exactly 180 degrees; other wedges
    /// are refused with [`SolverError::Unsupported`].
    pub friction: f64,
    /// Direction of sliding ([`Motion`]); unused when `friction = 0`.
    pub motion: Motion,
}

/// The scene of the paper's Table 1 with `A = 0.3` (the Python API's defaults).
impl Default for Scene {
    fn default() -> Self {
        Scene::table1(Face::Sliding, 0.3)
    }
}

impl Scene {
    /// The scene of the paper's Table 1: `nu = 0.3, beta = 0.4, gamma = 0,
    /// B0 = 0.05, eps = 0.5, alpha = 90 deg, delta = 0.05, A0 = 0.3, lambda = 1`.
    pub fn table1(face: Face, compliance: f64) -> Scene {
        Scene {
            face,
            alpha: FRAC_PI_2,
            nu: 0.3,
            lam: 1.0,
            eps: 0.5,
            a0: 0.3,
            b0: 0.05,
            compliance,
            beta: 0.4,
            load: Load::Displacement {
                delta: 0.05,
                gamma: 0.0,
            },
            punch: None,
            friction: 0.0,
            motion: Motion::Away,
        }
    }

    /// Check every parameter; the error names the first bad one and its range.
    pub fn validate(&self) -> Result<()> {
        wedge_ok(self.face, self.alpha, self.nu)?;
        check("eps", self.eps, "finite and > 0", |v| v > 0.0)?;
        if self.lam.is_nan() || self.lam <= self.eps {
            return Err(SolverError::InvalidInput {
                name: "lam",
                value: self.lam,
                range: format!(
                    "> eps = {} (the rectangle must not reach the edge), or inf",
                    self.eps
                ),
            });
        }
        check("a0", self.a0, "finite", |_| true)?;
        check("b0", self.b0, "finite", |_| true)?;
        if let Some(p) = &self.punch {
            p.validate()?;
            self.check_base(p)?;
        }
        check("compliance", self.compliance, "finite and >= 0", |v| {
            v >= 0.0
        })?;
        check("beta", self.beta, "in (0, 1)", |v| v > 0.0 && v < 1.0)?;
        check("friction", self.friction, "finite and >= 0", |v| v >= 0.0)?;
        if self.friction > 0.0 {
            self.tangential()?;
        }
        match self.load {
            Load::Displacement { delta, gamma } => {
                check("delta", delta, "finite", |_| true)?;
                check("gamma", gamma, "finite", |_| true)?;
            }
            Load::Force { force, center } => {
                check("force", force, "finite and > 0", |v| v > 0.0)?;
                if let Some(c) = center {
                    let mid = self.mid();
                    let range = format!(
                        "inside the rectangle, in ({}, {})",
                        mid - self.eps,
                        mid + self.eps
                    );
                    check("center", c, &range, |v| (v - mid).abs() < self.eps)?;
                }
            }
        }
        Ok(())
    }

    /// The tangential-load kernel's `L_*` for a scene with friction: `None`
    /// for the half-space (and where `L_*` vanishes), `Unsupported` where it
    /// is not derived.
    pub(crate) fn tangential(&self) -> Result<Option<Tangential>> {
        if self.is_half_space() {
            return Ok(None);
        }
        match Tangential::new(self.alpha, self.nu, self.face)? {
            Some(t) if t.is_zero() => Ok(None),
            Some(t) => Ok(Some(t)),
            None => Err(SolverError::Unsupported {
                what: format!("friction = {}", self.friction),
                scene: "this wedge",
                why: format!(
                    "the tangential-load kernel L_* is derived and verified only for the \
                     half-space, the sliding face at alpha = pi/2 and the free face at \
                     alpha = pi (got face {:?}, alpha = {})",
                    self.face, self.alpha
                ),
                instead:
                    "use friction = 0, lam = inf, face A at alpha = pi/2 or face C at alpha = pi",
            }),
        }
    }

    /// True for the half-space (`lam = inf`): no `K_*`.
    pub fn is_half_space(&self) -> bool {
        self.lam == f64::INFINITY
    }

    /// Where `center` is measured from: `lam`, or 0 for the half-space.
    pub(crate) fn mid(&self) -> f64 {
        if self.is_half_space() {
            0.0
        } else {
            self.lam
        }
    }

    /// The punch's shape: `punch`, or the paraboloid from `a0`, `b0`.
    pub fn profile(&self) -> Profile {
        self.punch
            .clone()
            .unwrap_or_else(|| Profile::paraboloid(self.a0, self.b0))
    }

    /// Right-hand side `g(x, y) = delta + gamma (lam + x) - f(x, y)`, with
    /// the paper's `f = A0 x^2 + B0 y^2` when no punch is given. For the
    /// half-space the rotation term is `gamma x` (the constant `gamma lam` is
    /// part of `delta`). Off the base of a bounded punch `f = +inf`, so
    /// `g = -inf`: no contact is possible there.
    pub fn gap(&self, delta: f64, gamma: f64, x: f64, y: f64) -> f64 {
        let rigid = delta + gamma * (self.mid() + x);
        match &self.punch {
            None => rigid - self.a0 * x * x - self.b0 * y * y,
            Some(p) => rigid - p.height(x, y),
        }
    }

    /// A flat punch must lie inside the rectangle `S` (else the computed
    /// contact would be cut off silently); no bounded base may reach the edge.
    fn check_base(&self, p: &Profile) -> Result<()> {
        let Some(b) = p.base() else {
            return Ok(());
        };
        if !self.is_half_space() && b.x_min <= -self.lam && !matches!(p, Profile::Sphere { .. }) {
            return Err(SolverError::InvalidInput {
                name: "punch",
                value: b.x_min,
                range: format!(
                    "a base with x > -lam = {} (the punch must not reach the wedge's edge)",
                    -self.lam
                ),
            });
        }
        let inside = b.x_min > -self.eps && b.x_max < self.eps && b.y_min > -1.0 && b.y_max < 1.0;
        if p.is_flat() && !inside {
            return Err(SolverError::InvalidInput {
                name: "punch",
                value: if b.x_min <= -self.eps {
                    b.x_min
                } else {
                    b.x_max
                },
                range: format!(
                    "a flat base strictly inside the rectangle S: |x| < eps = {}, |y| < 1",
                    self.eps
                ),
            });
        }
        Ok(())
    }
}
