//! The knobs of a solve ([`SolveOptions`]) and the choice of rectangle ([`Domain`]).

use std::str::FromStr;
use std::sync::atomic::AtomicBool;
use std::sync::Arc;

use serde::{Deserialize, Serialize};
use wedgecontact_kernel::Par;

use crate::base::budget;
use crate::base::error::{Result, SolverError};
use crate::method::{self, Method};
use crate::operator::cache;
use crate::report::Rectangle;

/// Knobs of [`crate::solve`].
///
/// Its serde form is the options a caller sets (`tol, kernel_tol, h, method,
/// max_iter, domain`), each missing one at its default; the Python API and
/// the CLIs take their options and defaults from it.
///
/// ```
/// use wedgecontact_solver::{Domain, SolveOptions};
/// let o: SolveOptions = serde_json::from_str(r#"{"h": 0.125, "domain": "fixed"}"#).unwrap();
/// assert_eq!((o.h, o.domain, o.tol), (Some(0.125), Domain::Fixed, 1e-4));
/// assert!(serde_json::from_str::<SolveOptions>(r#"{"tolerance": 1}"#).is_err());
/// ```
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SolveOptions {
    /// Target relative error of `P` when `h` is chosen automatically (default
    /// 1e-4); it also sets the kernel and iteration tolerances ([`budget`]).
    pub tol: f64,
    /// Tolerance of `K_*` relative to `1/(r + x)`, in `(0, 1e-3]`, overriding
    /// the budget's `tol / 100` ([`budget::kernel_tol`]); for experts.
    pub kernel_tol: Option<f64>,
    /// Fixed node spacing, or `None` to refine until the error estimate is below `tol`.
    pub h: Option<f64>,
    /// Iteration method (default [`Method::Auto`]).
    pub method: Method,
    /// Iteration budget of one method run (default 1000).
    pub max_iter: usize,
    /// Thresholds of the methods (default [`method::Params::default`]).
    #[serde(skip)]
    pub params: method::Params,
    /// Parallelism (results are identical for `Seq` and `Rayon`).
    #[serde(skip)]
    pub par: Par,
    /// The computational rectangle (default [`Domain::Auto`]; `"auto"` or
    /// `"fixed"` in the serde form).
    #[serde(with = "domain_name")]
    pub domain: Domain,
    /// Set to `true` from another thread to stop with [`SolverError::Interrupted`].
    #[serde(skip)]
    pub cancel: Option<Arc<AtomicBool>>,
    /// Wedges and `K_*` tables built so far (default: a fresh, empty cache;
    /// clones of the options share it, so pass one to reuse across solves).
    #[serde(skip)]
    pub cache: cache::KernelCache,
}

impl Default for SolveOptions {
    fn default() -> Self {
        SolveOptions {
            tol: 1e-4,
            kernel_tol: None,
            h: None,
            method: Method::Auto,
            max_iter: 1000,
            params: method::Params::default(),
            par: Par::Rayon,
            domain: Domain::Auto,
            cancel: None,
            cache: cache::KernelCache::new(),
        }
    }
}

impl SolveOptions {
    /// Check the options that do not depend on a scene (`tol`, `kernel_tol`,
    /// `max_iter`), naming the first bad one.
    ///
    /// ```
    /// use wedgecontact_solver::{SolveOptions, SolverError};
    /// let bad = SolveOptions { kernel_tol: Some(0.1), ..Default::default() };
    /// assert!(matches!(bad.check(), Err(SolverError::InvalidInput { name: "kernel_tol", .. })));
    /// assert!(SolveOptions::default().check().is_ok());
    /// ```
    pub fn check(&self) -> Result<()> {
        crate::base::error::check("tol", self.tol, "finite and in (0, 1)", |t| {
            t > 0.0 && t < 1.0
        })?;
        if let Some(k) = self.kernel_tol {
            crate::base::error::check("kernel_tol", k, "finite and in (0, 1e-3]", |t| {
                t > 0.0 && t <= budget::KERNEL_TOL_MAX
            })?;
        }
        if self.max_iter == 0 {
            return Err(SolverError::InvalidInput {
                name: "max_iter",
                value: 0.0,
                range: ">= 1".into(),
            });
        }
        Ok(())
    }

    /// The kernel tolerance used: `kernel_tol`, or the budget's share of `tol`.
    pub fn kernel_tol(&self) -> f64 {
        self.kernel_tol
            .unwrap_or_else(|| budget::kernel_tol(self.tol))
    }

    /// The relative residual every iteration must reach (the budget's share of `tol`).
    pub fn residual_tol(&self) -> f64 {
        budget::residual_tol(self.tol)
    }

    /// The run control of one method run under these options.
    pub fn control(&self) -> method::Control {
        method::Control {
            max_iter: self.max_iter,
            residual_tol: self.residual_tol(),
            par: self.par,
            cancel: self.cancel.clone(),
        }
    }
}

/// Which computational rectangle [`crate::solve`] uses.
///
/// ```
/// use wedgecontact_solver::{solve, Domain, Face, Scene, SolveOptions, SolverError};
/// // Table 1's scene pressed 4 times deeper: the contact reaches |y| = 1.
/// let mut s = Scene::table1(Face::Sliding, 0.0);
/// s.load = wedgecontact_solver::Load::Displacement { delta: 0.2, gamma: 0.0 };
/// let fixed = SolveOptions { h: Some(0.125), domain: Domain::Fixed, ..Default::default() };
/// assert!(matches!(solve(&s, &fixed), Err(SolverError::Domain { side: "y", .. })));
/// let auto = SolveOptions { h: Some(0.125), ..Default::default() };
/// let sol = solve(&s, &auto).unwrap();
/// assert_eq!(sol.rectangle.y_half, 2.0); // S0 = {g > 0} reaches |y| = 2
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum Domain {
    /// Chosen from the scene: holds `S0 = {g > 0}`, grows when needed (default).
    #[default]
    Auto,
    /// The paper's `S = {|x| <= eps, |y| <= 1}`.
    Fixed,
    /// Exactly this rectangle (its sides whole multiples of the grids' `h`).
    Given(Rectangle),
}

impl FromStr for Domain {
    type Err = SolverError;
    fn from_str(s: &str) -> Result<Domain> {
        match s {
            "auto" => Ok(Domain::Auto),
            "fixed" => Ok(Domain::Fixed),
            _ => Err(SolverError::InvalidName {
                name: "domain",
                got: s.to_string(),
                expected: "one of \"auto\", \"fixed\"",
            }),
        }
    }
}

/// [`Domain`] by name in serde forms: `"auto"`, `"fixed"` (a given rectangle
/// is written as `"given"` and not read back: it is set in code).
mod domain_name {
    use super::Domain;
    use serde::{Deserialize, Deserializer, Serializer};

    pub fn serialize<S: Serializer>(d: &Domain, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(match d {
            Domain::Auto => "auto",
            Domain::Fixed => "fixed",
            Domain::Given(_) => "given",
        })
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Domain, D::Error> {
        let name = String::deserialize(d)?;
        name.parse().map_err(serde::de::Error::custom)
    }
}
