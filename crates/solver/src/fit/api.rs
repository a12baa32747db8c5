//! The fit's API types: the parameters, options, result and error.

use std::str::FromStr;

use serde::Serialize;
use thiserror::Error;

use crate::base::error::SolverError;
use crate::model::scene::Scene;
use crate::solving::{Domain, SolveOptions};

/// Range `beta` is kept in: outside it `q = (v/A)^(1/beta)` is too steep
/// (small `beta`) or the coating nearly linear, and the fit says so.
pub const BETA_RANGE: (f64, f64) = (0.05, 0.95);
/// Range the dimensionless `A` is kept in.
pub const COMPLIANCE_RANGE: (f64, f64) = (1e-8, 1e8);

/// A coating parameter the fit can adjust.
///
/// ```
/// use wedgecontact_solver::fit::Param;
/// assert_eq!("beta".parse::<Param>().unwrap(), Param::Beta);
/// assert!("delta".parse::<Param>().is_err());
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Param {
    /// The compliance `A`.
    Compliance,
    /// The exponent `beta`.
    Beta,
}

impl Param {
    pub(super) fn index(self) -> usize {
        match self {
            Param::Compliance => 0,
            Param::Beta => 1,
        }
    }
}

impl FromStr for Param {
    type Err = FitError;
    fn from_str(s: &str) -> Result<Self, FitError> {
        match s {
            "compliance" => Ok(Param::Compliance),
            "beta" => Ok(Param::Beta),
            _ => Err(invalid(
                "fit",
                format!("names {s:?}: must name only \"compliance\" and \"beta\""),
            )),
        }
    }
}

/// What can go wrong in a fit.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum FitError {
    /// Bad data or options; `name` is the argument (`deltas`, `forces`, `weights`, `fit`, `tol`).
    #[error("invalid {name}: {reason}")]
    InvalidInput {
        /// The argument, as the user sees it.
        name: &'static str,
        /// What is wrong with it.
        reason: String,
    },
    /// The data do not determine the fitted parameters.
    #[error("coating not identifiable: {reason}; {hint}")]
    NotIdentifiable {
        /// Why not.
        reason: String,
        /// What to do instead (e.g. fix `beta`).
        hint: String,
    },
    /// The scene was invalid, a contact solve failed, the fit did not converge
    /// (`Convergence` with method `levenberg-marquardt`), or it was interrupted.
    #[error(transparent)]
    Solver(#[from] SolverError),
}

pub(super) fn invalid(name: &'static str, reason: String) -> FitError {
    FitError::InvalidInput { name, reason }
}

/// Knobs of [`fit_coating`](super::fit_coating): what to fit, and the
/// [`SolveOptions`] of its contact solves.
///
/// `solve.tol` is the target relative error of the model forces
/// (discretisation, when `solve.h` is `None`) and the convergence test: stop
/// when a Gauss-Newton step would change no model force by more than
/// `tol / 10`. As in a solve, it sets the kernel and iteration tolerances
/// through the budget ([`crate::budget`]); `solve.method`, `max_iter`, `par`,
/// `cancel` and `cache` act on every contact solve. The fit solves on the
/// paper's `S`, so `solve.domain` must be [`Domain::Fixed`].
///
/// ```
/// use wedgecontact_solver::fit::FitOptions;
/// use wedgecontact_solver::Domain;
/// let o = FitOptions::default();
/// assert_eq!((o.solve.tol, o.solve.domain, o.max_iter), (1e-3, Domain::Fixed, 50));
/// assert_eq!(o.solve.kernel_tol(), 1e-5); // the budget's share of tol
/// ```
#[derive(Debug, Clone)]
pub struct FitOptions {
    /// Parameters to fit (default both); the others keep the scene's values.
    pub params: Vec<Param>,
    /// Relative weights `w_k > 0` of the points (default all 1).
    pub weights: Option<Vec<f64>>,
    /// Levenberg-Marquardt iterations allowed on each grid (default 50).
    pub max_iter: usize,
    /// Options of the contact solves (default: [`SolveOptions::default`]
    /// with `tol = 1e-3` and `domain = Fixed`).
    pub solve: SolveOptions,
}

impl Default for FitOptions {
    fn default() -> Self {
        FitOptions {
            params: vec![Param::Compliance, Param::Beta],
            weights: None,
            max_iter: 50,
            solve: SolveOptions {
                tol: 1e-3,
                domain: Domain::Fixed,
                ..SolveOptions::default()
            },
        }
    }
}

/// The result of [`fit_coating`](super::fit_coating) (dimensionless, spec section 4).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CoatingFit {
    /// Fitted (or fixed) compliance `A`.
    pub compliance: f64,
    /// Fitted (or fixed) exponent `beta`.
    pub beta: f64,
    /// Standard errors of `A` and `beta` (0 for a fixed one).
    pub stderr: [f64; 2],
    /// Covariance of `(A, beta)` (zero row and column for a fixed one).
    pub covariance: [[f64; 2]; 2],
    /// `ln(P_fitted / P_measured)` per point, in the order given.
    pub residuals: Vec<f64>,
    /// Model forces at the fitted parameters, in the order given.
    pub forces_fitted: Vec<f64>,
    /// Levenberg-Marquardt iterations (all grids).
    pub iterations: usize,
    /// Contact solves (all grids, error estimate included).
    pub solves: usize,
    /// The scene with the fitted values.
    pub scene: Scene,
    /// Node spacing of the final grid.
    pub h: f64,
    /// Estimated relative discretisation error of the fitted forces (max over
    /// points, Richardson over the grids); NaN when no coarser grid fits.
    pub error_estimate: f64,
    /// Weighted residual scatter `s = sqrt(sum w r^2 / (m - n))` (weights scaled to mean 1).
    pub residual_std: f64,
}
