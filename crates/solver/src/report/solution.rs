//! What [`crate::solve`] returns.

use serde::Serialize;

use super::{Attempt, EstimateRule, Method, Rectangle};

/// What [`Solution::force`] is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum ForceValue {
    /// The finest grid's `P = Int q dS`, consistent with its pressure (never
    /// extrapolated: the bare `P(h)` is too irregular to extrapolate safely).
    FinestGrid,
    /// A flat punch's finest-grid `P` times the rim correction `sqrt(A / A_h)`
    /// ([`crate::solving::rim`]): `Int q dS` of the returned pressure divided by that factor.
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

/// The operator products `C q` of the finest grid and the savings the scene
/// allowed in them ([`crate::operator::Operator::apply`]).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize)]
pub struct Products {
    /// Every product.
    pub total: usize,
    /// Those of a pressure even in y bit for bit (a centred punch whose gap
    /// and base are even): half the transforms along x and half the `K_*`
    /// products, the result the general one's to rounding.
    pub mirror: usize,
    /// Columns `x = x_k` (of the grid's `nx` per product) that the `K_*`
    /// sums skipped, summed over the products: those where the pressure
    /// vanishes beyond the contact's reach along x contribute exact zeros.
    /// 0 without `K_*` (the half-space, Problem C at 180 degrees).
    pub skipped_columns: usize,
}

/// A converged contact solution on the finest grid used.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Solution {
    /// `P = Int q dS` (see [`Solution::force_value`]).
    pub force: f64,
    /// Which value `force` is: the finest grid's, rim-corrected for a flat punch.
    pub force_value: ForceValue,
    /// The friction force `mu P` on the punch, perpendicular to the edge
    /// (against its motion; 0 without friction).
    pub tangential_force: f64,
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
    pub rectangle: Rectangle,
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
    /// Estimated relative error of the load's unknown on the returned grid,
    /// from the last grids by the rule of [`crate::solving::refine`]:
    /// * displacement control ([`crate::Load::Displacement`]): `|P_h / P - 1|`,
    ///   `P_h` the returned `force` (rim-corrected for a flat punch) and `P` the
    ///   force of the continuous problem at the given `delta`, `gamma`;
    /// * force control ([`crate::Load::Force`]): `|delta_h / delta - 1|`, the
    ///   returned `delta` against that of the continuous problem at the given
    ///   `P`, which `force` equals (to rounding); no bound on `gamma` or the pressure.
    ///
    /// It is meant to bracket that error (checked against Hertz, Boussinesq and
    /// finer grids in `tests/estimate.rs`); NaN when no coarser grid fits.
    /// `levels` holds the values it was computed from.
    pub error_estimate: f64,
    /// How `error_estimate` was obtained.
    pub estimate_rule: EstimateRule,
    /// Convergence order used by the estimate (NaN when none was used).
    pub estimate_order: f64,
    /// `(h, P)` (`(h, delta)` under force control) of every grid solved, coarse to fine.
    pub levels: Vec<(f64, f64)>,
    /// Tolerance `K_*` was computed to, relative to `1/(r + x)` ([`crate::base::budget`]).
    pub kernel_tol: f64,
    /// Relative residual every iteration reached ([`crate::base::budget`]).
    pub residual_tol: f64,
    /// Time spent in each phase.
    pub timings: Timings,
    /// Products on the finest grid, and how many used the `y -> -y` symmetry.
    pub products: Products,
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
        bilinear(&self.x, &self.y, self.h, &self.pressure, x, y)
    }
}

/// Bilinear interpolation of `values` (row-major on nodes `xs x ys`, spacing
/// `h`) at `(x, y)`: exact at nodes, 0 outside.
pub(crate) fn bilinear(xs: &[f64], ys: &[f64], h: f64, values: &[f64], x: f64, y: f64) -> f64 {
    let (nx, ny) = (xs.len(), ys.len());
    if nx < 2 || ny < 2 || values.len() != nx * ny {
        return 0.0;
    }
    let (fx, fy) = ((x - xs[0]) / h, (y - ys[0]) / h);
    let tiny = 1e-9;
    let inside =
        fx >= -tiny && fy >= -tiny && fx <= (nx - 1) as f64 + tiny && fy <= (ny - 1) as f64 + tiny;
    if !inside {
        return 0.0;
    }
    let i = (fx.max(0.0).floor() as usize).min(nx - 2);
    let j = (fy.max(0.0).floor() as usize).min(ny - 2);
    let (tx, ty) = (
        (fx - i as f64).clamp(0.0, 1.0),
        (fy - j as f64).clamp(0.0, 1.0),
    );
    let v = |i: usize, j: usize| values[j * nx + i];
    // The weights 0 and 1 pick a node value exactly.
    let lerp = |a: f64, b: f64, t: f64| {
        if t == 0.0 {
            a
        } else if t == 1.0 {
            b
        } else {
            a + t * (b - a)
        }
    };
    lerp(
        lerp(v(i, j), v(i + 1, j), tx),
        lerp(v(i, j + 1), v(i + 1, j + 1), tx),
        ty,
    )
}
