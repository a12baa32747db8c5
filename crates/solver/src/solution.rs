//! What [`crate::solve`] returns.

use serde::Serialize;

use crate::method::{Attempt, Method};
use crate::refine::EstimateRule;

/// What [`Solution::force`] is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum ForceValue {
    /// The finest grid's `P = Int q dS`, consistent with its pressure (never
    /// extrapolated: the bare `P(h)` is too irregular to extrapolate safely).
    FinestGrid,
    /// A flat punch's finest-grid `P` times the rim correction `sqrt(A / A_h)`
    /// ([`crate::rim`]): `Int q dS` of the returned pressure divided by that factor.
    /// Under force control `P` is the prescribed force (`= Int q dS`) and the
    /// correction goes to `delta` instead: the grid's `delta` divided by the factor.
    RimCorrected,
}

/// Wall-clock seconds spent in each phase (summed over grids and outer loops).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct Timings {
    /// `K_*` tables from the kernel crate.
    pub kernel: f64,
    /// Cell integrals, blocks and their spectra.
    pub assembly: f64,
    /// The iterations (all methods, all grids, all outer steps).
    pub iteration: f64,
    /// Everything.
    pub total: f64,
}

/// A converged contact solution on the finest grid used.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Solution {
    /// `P = Int q dS` (see [`Solution::force_value`]).
    pub force: f64,
    /// Which value `force` is: the finest grid's, rim-corrected for a flat punch.
    pub force_value: ForceValue,
    /// `H / b = lam + Int x q dS / P` (for `lam = inf`: the offset `Int x q / P`;
    /// with no contact: `lam`, or 0).
    pub center: f64,
    /// Indentation (given, or solved for under force control).
    pub delta: f64,
    /// Rotation (given, or solved for when the centre is given).
    pub gamma: f64,
    /// Node spacing of the grid of this solution.
    pub h: f64,
    /// The computational rectangle solved on (the contact lies strictly inside).
    pub rectangle: crate::grid::Rectangle,
    /// Node abscissae.
    pub x: Vec<f64>,
    /// Node ordinates.
    pub y: Vec<f64>,
    /// Nodal pressure, index `j * x.len() + i` for `(x[i], y[j])`.
    pub pressure: Vec<f64>,
    /// `pressure > 0`, same layout.
    pub contact: Vec<bool>,
    /// Iterations of the method on the finest grid (all outer steps).
    pub iterations: usize,
    /// Relative residual after each iteration on the finest grid (last outer step).
    pub residuals: Vec<f64>,
    /// The method that produced the result: [`Method::Picard`] or [`Method::Newton`].
    pub method: Method,
    /// Every method run, in order, with its outcome (all grids; under force
    /// control the runs of the last inner solve of each grid).
    pub attempts: Vec<Attempt>,
    /// Inner solves on the finest grid (more than one under force control).
    pub solves: usize,
    /// Estimated relative error of `P` (of `delta` under force control, where
    /// `P` is given) from the last grids by the rule of [`crate::refine`];
    /// NaN when no coarser grid fits.
    pub error_estimate: f64,
    /// How `error_estimate` was obtained.
    pub estimate_rule: EstimateRule,
    /// Convergence order used by the estimate (NaN when none was used).
    pub estimate_order: f64,
    /// `(h, P)` (`(h, delta)` under force control) of every grid solved, coarse to fine.
    pub levels: Vec<(f64, f64)>,
    /// Tolerance `K_*` was computed to, relative to `1/(r + x)` ([`crate::budget`]).
    pub kernel_tol: f64,
    /// Relative residual every iteration reached ([`crate::budget`]).
    pub residual_tol: f64,
    /// Time spent in each phase.
    pub timings: Timings,
    /// True when the punch does not touch (zero pressure, `P = 0`).
    pub no_contact: bool,
}

impl Solution {
    /// Pressure at `(x, y)`: exact at nodes, bilinear between, 0 outside the rectangle.
    ///
    /// ```
    /// use wedgecontact_solver::{solve, Scene, SolveOptions, Face};
    /// let mut s = Scene::table1(Face::Sliding, 0.5);
    /// s.lam = f64::INFINITY;
    /// let sol = solve(&s, &SolveOptions { h: Some(0.125), ..Default::default() }).unwrap();
    /// let q0 = sol.pressure_at(0.0, 0.0);
    /// let (i, j) = (sol.x.iter().position(|&x| x == 0.0), sol.y.iter().position(|&y| y == 0.0));
    /// assert_eq!(q0, sol.pressure[j.unwrap() * sol.x.len() + i.unwrap()]);
    /// assert_eq!(sol.pressure_at(3.0, 0.0), 0.0);
    /// ```
    pub fn pressure_at(&self, x: f64, y: f64) -> f64 {
        crate::grid::bilinear(&self.x, &self.y, self.h, &self.pressure, x, y)
    }
}
