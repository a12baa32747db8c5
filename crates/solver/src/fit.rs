//! Identify the coating `(A, beta)` from a measured force-indentation curve.
//!
//! Data: indentations `delta_k` and forces `P_k`, `k = 1..m`, and the
//! geometry of a scene. The model force `P(delta; A, beta) = h^2 sum_p q_p`
//! is that of the discrete problem on one grid ([`crate::method`]). The fit
//! minimises the weighted sum of squares of the relative (log) residuals
//!
//! ```text
//! r_k = ln P(delta_k; A, beta) - ln P_k,     min sum_k w_k r_k^2
//! ```
//!
//! over `theta = (ln A, beta)` (or one of them) by Levenberg-Marquardt.
//!
//! **Sensitivities** by implicit differentiation of `A q^beta + C q = g` on
//! the active set `{q > 0}` (elsewhere `q = 0` stays 0 to first order, since
//! `q ~ v^(1/beta)` leaves zero with zero slope):
//!
//! ```text
//! (C_AA + D) dq/dA    = -q^beta,           D = diag(A beta q^(beta - 1)),
//! (C_AA + D) dq/dbeta = -A q^beta ln q,    dP/d. = h^2 sum dq/d.
//! ```
//!
//! `C_AA + D` is the SPD matrix of the coated Newton step
//! ([`crate::method::newton`]); it is solved by the same preconditioned CG.
//!
//! **Covariance** `s^2 (J^T W J)^-1` with `s^2 = sum w r^2 / (m - n)` in
//! `(ln A, beta)`, mapped to `(A, beta)`. **Grid**: `h` given (fitted first on
//! `2 h`, which also gives the error estimate), or `h0, h0/2, ...` until the
//! Richardson estimate of the relative error of the fitted forces is below `tol`.
//!
//! **Warm starts**: the first solve at `delta_k` starts from the pressure at
//! `delta_(k-1)`; later solves from the last accepted pressure at `delta_k`
//! moved by its sensitivities (first-order predictor); a finer grid from the
//! coarser grid's pressures.
//!
//! ```
//! use wedgecontact_solver::fit::{fit_coating, FitOptions};
//! use wedgecontact_solver::{solve, Face, Load, Scene, SolveOptions};
//! // Data from the model itself at A = 0.4, beta = 0.45 (Problem A, h = 1/8).
//! let mut truth = Scene::table1(Face::Sliding, 0.4);
//! truth.beta = 0.45;
//! let deltas = [0.02, 0.03, 0.04, 0.05];
//! let forces: Vec<f64> = deltas.iter().map(|&delta| {
//!     let s = Scene { load: Load::Displacement { delta, gamma: 0.0 }, ..truth.clone() };
//!     solve(&s, &SolveOptions { h: Some(0.125), ..Default::default() }).unwrap().force
//! }).collect();
//! // Start from the paper's A = 0.3, beta = 0.4.
//! let opts = FitOptions { h: Some(0.125), ..Default::default() };
//! let fit = fit_coating(&Scene::table1(Face::Sliding, 0.3), &deltas, &forces, &opts).unwrap();
//! assert!((fit.compliance - 0.4).abs() < 1e-4 && (fit.beta - 0.45).abs() < 1e-4);
//! ```

use std::str::FromStr;
use std::sync::atomic::AtomicBool;
use std::sync::Arc;

use nalgebra::{DMatrix, DVector};
use serde::Serialize;
use thiserror::Error;
use wedgecontact_kernel::Par;

use crate::equilibrium::moments;
use crate::error::SolverError;
use crate::grid::Grid;
use crate::method::{auto, pcg, Control, Method, Problem};
use crate::operator::Operator;
use crate::refine::{coarsest_h, estimate, Kind};
use crate::scene::{Load, Scene};
use crate::units::PhysicalScene;

/// Range `beta` is kept in: outside it `q = (v/A)^(1/beta)` is too steep
/// (small `beta`) or the coating nearly linear, and the fit says so.
pub const BETA_RANGE: (f64, f64) = (0.05, 0.95);
/// Range the dimensionless `A` is kept in.
pub const COMPLIANCE_RANGE: (f64, f64) = (1e-8, 1e8);
/// Largest change of `ln A` and of `beta` in one step (trust region).
const MAX_STEP: [f64; 2] = [std::f64::consts::LN_10, 0.2];
/// Rejected steps in a row before giving up.
const MAX_REJECT: usize = 30;
/// Iteration budget of a contact solve (that of [`crate::solve`]) ...
const SOLVE_MAX_ITER: usize = 1000;
/// ... and of one at trial parameters: warm-started solves that converge
/// take tens of iterations; a trial that needs more is rejected quickly.
const TRIAL_MAX_ITER: usize = 200;
/// Relative residual of the sensitivity CG solves.
const SENS_RTOL: f64 = 1e-12;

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
    fn index(self) -> usize {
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

/// The side of `grid` whose nodes carry pressure in `q`, if any.
fn boundary_side(grid: &Grid, q: &[f64]) -> Option<&'static str> {
    let (nx, ny) = (grid.nx, grid.ny);
    let on = |i: usize, j: usize| q[j * nx + i] > 0.0;
    if (0..ny).any(|j| on(0, j)) {
        Some("x_lo")
    } else if (0..ny).any(|j| on(nx - 1, j)) {
        Some("x_hi")
    } else if (0..nx).any(|i| on(i, 0) || on(i, ny - 1)) {
        Some("y")
    } else {
        None
    }
}

fn invalid(name: &'static str, reason: String) -> FitError {
    FitError::InvalidInput { name, reason }
}

/// Knobs of [`fit_coating`].
#[derive(Debug, Clone)]
pub struct FitOptions {
    /// Parameters to fit (default both); the others keep the scene's values.
    pub params: Vec<Param>,
    /// Relative weights `w_k > 0` of the points (default all 1).
    pub weights: Option<Vec<f64>>,
    /// Target relative error of the model forces (discretisation, when `h`
    /// is `None`) and the convergence test: stop when a Gauss-Newton step
    /// would change no model force by more than `tol / 10`. Default 1e-3.
    pub tol: f64,
    /// Fixed node spacing, or `None` to refine until the error estimate is below `tol`.
    pub h: Option<f64>,
    /// Levenberg-Marquardt iterations allowed on each grid (default 50).
    pub max_iter: usize,
    /// Method of the contact solves (default [`Method::Auto`]).
    pub method: Method,
    /// Parallelism of the contact solves (results identical for `Seq` and `Rayon`).
    pub par: Par,
    /// Set to `true` from another thread to stop with [`SolverError::Interrupted`].
    pub cancel: Option<Arc<AtomicBool>>,
}

impl Default for FitOptions {
    fn default() -> Self {
        FitOptions {
            params: vec![Param::Compliance, Param::Beta],
            weights: None,
            tol: 1e-3,
            h: None,
            max_iter: 50,
            method: Method::Auto,
            par: Par::Rayon,
            cancel: None,
        }
    }
}

/// The result of [`fit_coating`] (dimensionless, spec section 4).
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

/// `P` and its sensitivities for a converged pressure.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sensitivities {
    /// `P = h^2 sum q`.
    pub force: f64,
    /// `dP/dA` at fixed `beta` and `delta`.
    pub d_compliance: f64,
    /// `dP/dbeta` at fixed `A` and `delta`.
    pub d_beta: f64,
}

/// Sensitivities of `P` for the converged pressure `q` of the coated problem
/// (`compliance > 0`) on `op`'s grid, by implicit differentiation (module docs).
///
/// ```
/// use wedgecontact_solver::{fit::sensitivities, grid::Grid, operator::Operator};
/// use wedgecontact_solver::{solve, Face, Par, Scene, SolveOptions};
/// let s = Scene::table1(Face::Sliding, 0.5);
/// let sol = solve(&s, &SolveOptions { h: Some(0.125), ..Default::default() }).unwrap();
/// let op = Operator::new(&s, &Grid::new(s.eps, 0.125).unwrap(), Par::Seq).unwrap();
/// let d = sensitivities(&op, &sol.pressure, 0.5, 0.4, Par::Seq).unwrap();
/// assert!(d.d_compliance < 0.0 && (d.force - sol.force).abs() < 1e-15);
/// ```
pub fn sensitivities(
    op: &Operator,
    q: &[f64],
    compliance: f64,
    beta: f64,
    par: Par,
) -> Result<Sensitivities, FitError> {
    let grid = op.grid();
    if q.len() != grid.len() {
        return Err(invalid(
            "q",
            format!("has {} values for a grid of {}", q.len(), grid.len()),
        ));
    }
    let [da, db] = pressure_sensitivities(op, q, compliance, beta, par)?;
    let cell = grid.h * grid.h;
    Ok(Sensitivities {
        force: moments(grid, q).0,
        d_compliance: cell * da.iter().sum::<f64>(),
        d_beta: cell * db.iter().sum::<f64>(),
    })
}

/// `dq/dA` and `dq/dbeta` at the nodes.
fn pressure_sensitivities(
    op: &Operator,
    q: &[f64],
    a: f64,
    beta: f64,
    par: Par,
) -> Result<[Vec<f64>; 2], FitError> {
    let n = q.len();
    let mask: Vec<bool> = q.iter().map(|&v| v > 0.0).collect();
    // D = d(A q^beta)/dq on the active set
    let dcoat: Vec<f64> = q
        .iter()
        .map(|&v| {
            if v > 0.0 {
                a * beta * v.powf(beta - 1.0)
            } else {
                0.0
            }
        })
        .collect();
    let precond: Vec<f64> = (0..n)
        .map(|p| if mask[p] { op.diag(p) + dcoat[p] } else { 1.0 })
        .collect();
    let apply = |x: &[f64], out: &mut [f64]| {
        op.apply(x, out, par);
        for p in 0..n {
            if mask[p] {
                out[p] += dcoat[p] * x[p];
            }
        }
    };
    let rhs_a: Vec<f64> = q
        .iter()
        .map(|&v| if v > 0.0 { -v.powf(beta) } else { 0.0 })
        .collect();
    let rhs_b: Vec<f64> = q
        .iter()
        .map(|&v| {
            if v > 0.0 {
                -a * v.powf(beta) * v.ln()
            } else {
                0.0
            }
        })
        .collect();
    let mut out = [vec![0.0; n], vec![0.0; n]];
    for (rhs, s) in [rhs_a, rhs_b].iter().zip(out.iter_mut()) {
        if pcg(&apply, &precond, &mask, rhs, s, SENS_RTOL, 20 * n.max(50)).is_none() {
            return Err(SolverError::Convergence {
                method: "sensitivity (conjugate gradients)".into(),
                iterations: 20 * n.max(50),
                residual: f64::NAN,
                hint: "the linearised system on the contact set is not positive definite here"
                    .into(),
                attempts: Vec::new(),
            }
            .into());
        }
    }
    Ok(out)
}

/// The data, sorted by `delta`, as the fit uses them.
struct Data {
    /// `order[k]`: index in the caller's arrays of the k-th smallest `delta`.
    order: Vec<usize>,
    deltas: Vec<f64>,
    ln_forces: Vec<f64>,
    weights: Vec<f64>,
}

fn check_data(deltas: &[f64], forces: &[f64], opts: &FitOptions) -> Result<Data, FitError> {
    if deltas.is_empty() {
        return Err(invalid("deltas", "is empty".into()));
    }
    if forces.len() != deltas.len() {
        return Err(invalid(
            "forces",
            format!(
                "has {} values but deltas has {}",
                forces.len(),
                deltas.len()
            ),
        ));
    }
    for (name, values) in [("deltas", deltas), ("forces", forces)] {
        if let Some((k, v)) = values
            .iter()
            .enumerate()
            .find(|(_, v)| !(v.is_finite() && **v > 0.0))
        {
            return Err(invalid(
                name,
                format!("[{k}] = {v}: every value must be finite and > 0"),
            ));
        }
    }
    let weights = match &opts.weights {
        None => vec![1.0; deltas.len()],
        Some(w) => {
            if w.len() != deltas.len() {
                return Err(invalid(
                    "weights",
                    format!("has {} values but deltas has {}", w.len(), deltas.len()),
                ));
            }
            if let Some((k, v)) = w
                .iter()
                .enumerate()
                .find(|(_, v)| !(v.is_finite() && **v > 0.0))
            {
                return Err(invalid(
                    "weights",
                    format!("[{k}] = {v}: every weight must be finite and > 0"),
                ));
            }
            let mean = w.iter().sum::<f64>() / w.len() as f64;
            w.iter().map(|v| v / mean).collect()
        }
    };
    let mut order: Vec<usize> = (0..deltas.len()).collect();
    order.sort_by(|&i, &j| deltas[i].total_cmp(&deltas[j]));
    for pair in order.windows(2) {
        let (i, j) = (pair[0], pair[1]);
        if deltas[j] > deltas[i] && forces[j] <= forces[i] {
            return Err(invalid(
                "forces",
                format!(
                    "not increasing with delta: P = {} at delta = {} but P = {} at delta = {}",
                    forces[i], deltas[i], forces[j], deltas[j]
                ),
            ));
        }
    }
    Ok(Data {
        deltas: order.iter().map(|&i| deltas[i]).collect(),
        ln_forces: order.iter().map(|&i| forces[i].ln()).collect(),
        weights: order.iter().map(|&i| weights[i]).collect(),
        order,
    })
}

/// The fitted parameters: indices into `theta = [ln A, beta]`.
fn check_params(params: &[Param]) -> Result<Vec<usize>, FitError> {
    if params.is_empty() {
        return Err(invalid(
            "fit",
            "is empty: name \"compliance\", \"beta\" or both".into(),
        ));
    }
    let mut free: Vec<usize> = Vec::new();
    for p in params {
        if free.contains(&p.index()) {
            return Err(invalid("fit", format!("names {p:?} twice")));
        }
        free.push(p.index());
    }
    free.sort_unstable();
    Ok(free)
}

/// Counters shared by the grids.
struct Ctx<'a> {
    opts: &'a FitOptions,
    solves: usize,
}

/// One grid: the operator, the gaps of the data's `delta`s and the last
/// accepted state (pressures and their sensitivities) for warm starts.
struct Level {
    op: Operator,
    /// Nodes a bounded punch's base covers (`None`: all).
    mask: Option<Vec<bool>>,
    gaps: Vec<Vec<f64>>,
    /// Parameters `(A, beta)` of the stored state.
    at: Option<(f64, f64)>,
    q: Vec<Vec<f64>>,
    dq: Vec<[Vec<f64>; 2]>,
}

/// Model forces at one parameter point, and the pressures behind them.
struct Eval {
    q: Vec<Vec<f64>>,
    forces: Vec<f64>,
}

impl Level {
    fn new(
        scene: &Scene,
        grid: &Grid,
        deltas: &[f64],
        gamma: f64,
        par: Par,
    ) -> Result<Level, FitError> {
        let op = Operator::new(scene, grid, par)?;
        let mask = crate::equilibrium::base_mask(scene, grid)?;
        let gaps = deltas
            .iter()
            .map(|&d| {
                (0..grid.len())
                    .map(|p| scene.gap(d, gamma, grid.x[p % grid.nx], grid.y[p / grid.nx]))
                    .collect()
            })
            .collect();
        Ok(Level {
            op,
            mask,
            gaps,
            at: None,
            q: Vec::new(),
            dq: Vec::new(),
        })
    }

    /// Warm state carried from a coarser level.
    fn inherit(&mut self, coarse: &Level) {
        let (fine, cg) = (self.op.grid(), coarse.op.grid());
        self.at = coarse.at;
        self.q = coarse.q.iter().map(|q| fine.transfer(cg, q)).collect();
        self.dq = coarse
            .dq
            .iter()
            .map(|[a, b]| [fine.transfer(cg, a), fine.transfer(cg, b)])
            .collect();
    }

    /// Solve every point at `(a, beta)`, each within `max_iter` iterations.
    fn eval(
        &self,
        a: f64,
        beta: f64,
        max_iter: usize,
        ctx: &mut Ctx,
        deltas: &[f64],
    ) -> Result<Eval, FitError> {
        let grid = self.op.grid();
        let mut q: Vec<Vec<f64>> = Vec::with_capacity(self.gaps.len());
        let mut forces = Vec::with_capacity(self.gaps.len());
        for (k, g) in self.gaps.iter().enumerate() {
            let start: Option<Vec<f64>> = match self.at {
                Some((a0, b0)) => {
                    let [da, db] = &self.dq[k];
                    Some(
                        (0..g.len())
                            .map(|p| {
                                (self.q[k][p] + da[p] * (a - a0) + db[p] * (beta - b0)).max(0.0)
                            })
                            .collect(),
                    )
                }
                None => q.last().cloned(),
            };
            let prob = Problem {
                op: &self.op,
                g,
                mask: self.mask.as_deref(),
                compliance: a,
                beta,
            };
            let ctl = Control {
                max_iter,
                residual_tol: crate::method::RESIDUAL_TOL,
                par: ctx.opts.par,
                cancel: ctx.opts.cancel.clone(),
            };
            let choice = auto::solve(
                &prob,
                &ctl,
                &crate::method::Params::default(),
                ctx.opts.method,
                start.as_deref(),
            )?;
            ctx.solves += 1;
            let p = moments(grid, &choice.outcome.q).0;
            if p <= 0.0 {
                return Err(invalid(
                    "deltas",
                    format!(
                        "the punch does not touch at delta = {} (model force 0)",
                        deltas[k]
                    ),
                ));
            }
            // The fit solves on the paper's S: a contact reaching its sides
            // would give a truncated force, never a fitted one.
            if let Some(side) = boundary_side(grid, &choice.outcome.q) {
                return Err(FitError::Solver(SolverError::Domain {
                    rectangle: grid.rect,
                    side,
                    suggested_eps: f64::NAN,
                    detail: format!(
                        "at delta = {} (A = {a}, beta = {beta}) the contact reaches the side                          {side} of the rectangle {}, so its force would be truncated; the fit                          solves on the paper's S: choose a larger eps (or length unit b), or                          smaller deltas",
                        deltas[k], grid.rect
                    ),
                }));
            }
            forces.push(p);
            q.push(choice.outcome.q);
        }
        Ok(Eval { q, forces })
    }

    /// Make `e` (at `(a, beta)`) the stored state; the Jacobian rows
    /// `[d ln P / d ln A, d ln P / d beta]`.
    fn accept(&mut self, e: Eval, a: f64, beta: f64, par: Par) -> Result<Vec<[f64; 2]>, FitError> {
        let cell = self.op.grid().h * self.op.grid().h;
        let mut rows = Vec::with_capacity(e.forces.len());
        let mut dq = Vec::with_capacity(e.forces.len());
        for (q, &p) in e.q.iter().zip(&e.forces) {
            let s = pressure_sensitivities(&self.op, q, a, beta, par)?;
            let (da, db) = (s[0].iter().sum::<f64>(), s[1].iter().sum::<f64>());
            rows.push([a * cell * da / p, cell * db / p]);
            dq.push(s);
        }
        self.at = Some((a, beta));
        self.q = e.q;
        self.dq = dq;
        Ok(rows)
    }
}

/// `(A, beta)` of `theta = [ln A, beta]`.
fn coating(theta: [f64; 2]) -> (f64, f64) {
    (theta[0].exp(), theta[1])
}

/// `J^T W J` and `J^T W r` over the free parameters.
fn normal(jac: &[[f64; 2]], free: &[usize], w: &[f64], r: &[f64]) -> (DMatrix<f64>, DVector<f64>) {
    let n = free.len();
    let j = DMatrix::from_fn(jac.len(), n, |k, c| jac[k][free[c]]);
    let wj = DMatrix::from_fn(jac.len(), n, |k, c| w[k] * j[(k, c)]);
    let jtj = j.transpose() * &wj;
    let grad = wj.transpose() * DVector::from_column_slice(r);
    (jtj, grad)
}

/// Refuse a (near-)singular `J^T W J`: a zero column, or correlation 1 after
/// scaling to unit diagonal.
fn check_regular(jtj: &DMatrix<f64>, free: &[usize]) -> Result<(), FitError> {
    let n = free.len();
    let fix_beta = if n == 2 {
        "fix beta (fit compliance only) or measure over a wider range of delta"
    } else {
        "measure over a wider range of delta"
    };
    for c in 0..n {
        if !(jtj[(c, c)] > 0.0 && jtj[(c, c)].is_finite()) {
            return Err(FitError::NotIdentifiable {
                reason: format!(
                    "the forces do not depend on {}",
                    ["the compliance", "beta"][free[c]]
                ),
                hint: fix_beta.into(),
            });
        }
    }
    if n == 2 {
        let rho = jtj[(0, 1)] / (jtj[(0, 0)] * jtj[(1, 1)]).sqrt();
        if 1.0 - rho.abs() < 1e-10 {
            return Err(FitError::NotIdentifiable {
                reason: format!(
                    "J^T J is singular (correlation of A and beta {rho:.12}): \
                     the curve fixes only a combination of them"
                ),
                hint: fix_beta.into(),
            });
        }
    }
    Ok(())
}

/// Refuse a coating too stiff to matter: doubling `A` moves the forces less
/// than the scatter `s` of the data (or, for exact data, than the model's
/// accuracy `tol`).
fn check_coating_matters(
    jac: &[[f64; 2]],
    free: &[usize],
    s: f64,
    tol: f64,
) -> Result<(), FitError> {
    if !free.contains(&0) {
        return Ok(());
    }
    let effect = std::f64::consts::LN_2 * jac.iter().map(|j| j[0].abs()).fold(0.0, f64::max);
    let scatter = s.max(tol);
    if effect < scatter {
        return Err(FitError::NotIdentifiable {
            reason: format!(
                "the coating is too stiff to matter: doubling A changes the forces by at most \
                 {:.3} %, less than the scatter {:.3} % of the data",
                100.0 * effect,
                100.0 * scatter
            ),
            hint: "a bare wedge (A = 0) fits as well; the data determine no coating".into(),
        });
    }
    Ok(())
}

/// Solve `(J^T W J + mu diag) d = -J^T W r`.
fn step(jtj: &DMatrix<f64>, grad: &DVector<f64>, mu: f64) -> Option<DVector<f64>> {
    let mut m = jtj.clone();
    for c in 0..m.nrows() {
        m[(c, c)] *= 1.0 + mu;
    }
    m.cholesky().map(|ch| -ch.solve(grad))
}

/// What one Levenberg-Marquardt run on a grid leaves.
struct Fitted {
    theta: [f64; 2],
    forces: Vec<f64>,
    jac: Vec<[f64; 2]>,
    iterations: usize,
}

fn residuals(forces: &[f64], data: &Data) -> Vec<f64> {
    forces
        .iter()
        .zip(&data.ln_forces)
        .map(|(p, l)| p.ln() - l)
        .collect()
}

fn cost(r: &[f64], w: &[f64]) -> f64 {
    r.iter().zip(w).map(|(r, w)| w * r * r).sum()
}

/// Levenberg-Marquardt on one grid from `theta`.
fn levenberg_marquardt(
    level: &mut Level,
    mut theta: [f64; 2],
    free: &[usize],
    data: &Data,
    ctx: &mut Ctx,
) -> Result<Fitted, FitError> {
    let par = ctx.opts.par;
    let (a, b) = coating(theta);
    let e = level.eval(a, b, SOLVE_MAX_ITER, ctx, &data.deltas)?;
    let mut forces = e.forces.clone();
    let mut jac = level.accept(e, a, b, par)?;
    let mut r = residuals(&forces, data);
    let mut f = cost(&r, &data.weights);
    let mut mu = 1e-3;
    let lo = [COMPLIANCE_RANGE.0.ln(), BETA_RANGE.0];
    let hi = [COMPLIANCE_RANGE.1.ln(), BETA_RANGE.1];
    for it in 0.. {
        let (jtj, grad) = normal(&jac, free, &data.weights, &r);
        check_regular(&jtj, free)?;
        let gn = step(&jtj, &grad, 0.0).ok_or_else(|| FitError::NotIdentifiable {
            reason: "J^T J is not positive definite".into(),
            hint: "fix beta (fit compliance only)".into(),
        })?;
        // Converged when the Gauss-Newton step moves no model force, nor
        // ln A or beta, by more than tol/10.
        let change = jac
            .iter()
            .map(|row| {
                (0..free.len())
                    .map(|c| row[free[c]] * gn[c])
                    .sum::<f64>()
                    .abs()
            })
            .chain(gn.iter().map(|d| d.abs()))
            .fold(0.0, f64::max);
        if change <= 0.1 * ctx.opts.tol {
            return Ok(Fitted {
                theta,
                forces,
                jac,
                iterations: it,
            });
        }
        let scatter = (f / (data.deltas.len() - free.len()) as f64).sqrt();
        if it >= ctx.opts.max_iter {
            check_coating_matters(&jac, free, scatter, ctx.opts.tol)?;
            return Err(lm_failure(
                it,
                f,
                "raise max_iter or start nearer the answer",
            ));
        }
        // The data pull A down to where it changes the forces by less than
        // the model's accuracy: a bare wedge fits (the misfit is no scale
        // here: far from the answer it is large for any coating).
        if free[0] == 0 && gn[0] < 0.0 {
            check_coating_matters(&jac, free, 0.0, ctx.opts.tol)?;
        }
        let mut rejected = 0;
        loop {
            let d = step(&jtj, &grad, mu).ok_or_else(|| lm_failure(it, f, "singular step"))?;
            let scale = (0..free.len())
                .map(|c| MAX_STEP[free[c]] / d[c].abs())
                .fold(1.0, f64::min);
            let mut trial = theta;
            for c in 0..free.len() {
                let i = free[c];
                trial[i] = (theta[i] + scale * d[c]).clamp(lo[i], hi[i]);
            }
            if trial == theta {
                // Pinned at the ends of the ranges: no step left.
                check_coating_matters(&jac, free, scatter, ctx.opts.tol)?;
                return Err(lm_failure(
                    it,
                    f,
                    "the parameters run to the ends of their ranges",
                ));
            }
            let (ta, tb) = coating(trial);
            let out = match level.eval(ta, tb, TRIAL_MAX_ITER, ctx, &data.deltas) {
                Ok(e) => Some(e),
                // A trial the contact solver cannot do (no convergence, or a
                // contact leaving S) counts as a failed step.
                Err(FitError::Solver(
                    SolverError::Convergence { .. } | SolverError::Domain { .. },
                )) => None,
                Err(e) => return Err(e),
            };
            if let Some(e) = out {
                let rt = residuals(&e.forces, data);
                let ft = cost(&rt, &data.weights);
                if ft < f {
                    forces = e.forces.clone();
                    jac = level.accept(e, ta, tb, par)?;
                    (theta, r, f) = (trial, rt, ft);
                    mu = (mu / 3.0).max(1e-9);
                    break;
                }
            }
            mu *= 4.0;
            rejected += 1;
            if rejected >= MAX_REJECT {
                check_coating_matters(&jac, free, scatter, ctx.opts.tol)?;
                return Err(lm_failure(
                    it,
                    f,
                    "no step lowers the misfit: the data may be inconsistent with the model",
                ));
            }
        }
    }
    unreachable!("the loop returns")
}

fn lm_failure(it: usize, f: f64, hint: &str) -> FitError {
    FitError::Solver(SolverError::Convergence {
        method: "levenberg-marquardt".into(),
        iterations: it,
        residual: f.sqrt(),
        hint: hint.into(),
        attempts: Vec::new(),
    })
}

/// Fit the coating of `scene` to the curve `(deltas[k], forces[k])` (module docs).
///
/// The scene gives the geometry and the starting values (`compliance > 0`,
/// `beta`); its load is ignored except for the rotation `gamma` of a
/// displacement load. Needs more points than fitted parameters.
pub fn fit_coating(
    scene: &Scene,
    deltas: &[f64],
    forces: &[f64],
    opts: &FitOptions,
) -> Result<CoatingFit, FitError> {
    scene.validate()?;
    let free = check_params(&opts.params)?;
    let data = check_data(deltas, forces, opts)?;
    if !(opts.tol.is_finite() && opts.tol > 0.0 && opts.tol < 1.0) {
        return Err(invalid("tol", format!("= {}: must be in (0, 1)", opts.tol)));
    }
    if opts.max_iter == 0 {
        return Err(invalid("max_iter", "= 0: must be >= 1".into()));
    }
    if scene.compliance <= 0.0 {
        return Err(SolverError::InvalidInput {
            name: "compliance",
            value: scene.compliance,
            range: "> 0 (the starting value of the fit)".into(),
        }
        .into());
    }
    for (i, (lo, hi)) in [COMPLIANCE_RANGE, BETA_RANGE].into_iter().enumerate() {
        let v = [scene.compliance, scene.beta][i];
        if free.contains(&i) && !(lo..=hi).contains(&v) {
            return Err(SolverError::InvalidInput {
                name: ["compliance", "beta"][i],
                value: v,
                range: format!("in [{lo}, {hi}] (the starting value of the fit)"),
            }
            .into());
        }
    }
    let (m, n) = (deltas.len(), free.len());
    if m <= n {
        return Err(FitError::NotIdentifiable {
            reason: format!(
                "{m} point(s) for {n} parameter(s): at least {} are needed \
                 (one more than the parameters, for the error bars)",
                n + 1
            ),
            hint: if n == 2 {
                "measure more points, or fix beta (fit compliance only)".into()
            } else {
                "measure more points".into()
            },
        });
    }
    let gamma = match scene.load {
        Load::Displacement { gamma, .. } => gamma,
        Load::Force { .. } => 0.0,
    };
    // The grids: coarse to fine.
    let (first, fixed) = match opts.h {
        Some(h) => {
            let fine = Grid::new(scene.eps, h)?;
            match Grid::new(scene.eps, 2.0 * h) {
                Ok(c) if c.nx >= 3 && c.ny >= 3 => (2.0 * h, Some(fine.h)),
                _ => (fine.h, Some(fine.h)),
            }
        }
        None => (coarsest_h(scene.eps)?, None),
    };
    let mut ctx = Ctx { opts, solves: 0 };
    let mut levels: Vec<Level> = Vec::new();
    let mut theta = [scene.compliance.ln(), scene.beta];
    let mut h = first;
    let mut iterations = 0;
    loop {
        let grid = Grid::new(scene.eps, h)?;
        let mut level = Level::new(scene, &grid, &data.deltas, gamma, opts.par)?;
        if let Some(coarse) = levels.last() {
            level.inherit(coarse);
        }
        let fitted = levenberg_marquardt(&mut level, theta, &free, &data, &mut ctx)?;
        iterations += fitted.iterations;
        theta = fitted.theta;
        // Forces at the new parameters on the (up to two) coarser grids.
        let (a, b) = coating(theta);
        let mut history: Vec<Vec<f64>> = Vec::new();
        let from = levels.len().saturating_sub(2);
        for coarse in levels[from..].iter_mut() {
            let e = coarse.eval(a, b, SOLVE_MAX_ITER, &mut ctx, &data.deltas)?;
            history.push(e.forces.clone());
            coarse.accept(e, a, b, opts.par)?;
        }
        history.push(fitted.forces.clone());
        let error_estimate = if history.len() < 2 {
            f64::NAN
        } else {
            (0..m)
                .map(|k| {
                    let forces: Vec<f64> = history.iter().map(|f| f[k]).collect();
                    estimate(&forces, Kind::of(scene).theory_order()).error
                })
                .fold(0.0, f64::max)
        };
        levels.push(level);
        let done = match fixed {
            Some(hf) => h <= hf,
            None => error_estimate < opts.tol,
        };
        if done {
            return finish(
                scene,
                &data,
                &free,
                fitted,
                iterations,
                ctx.solves,
                h,
                error_estimate,
                opts.tol,
            );
        }
        h /= 2.0;
        Grid::new(scene.eps, h)?;
    }
}

/// Covariance, identifiability checks and the result in the caller's order.
#[allow(clippy::too_many_arguments)]
fn finish(
    scene: &Scene,
    data: &Data,
    free: &[usize],
    fitted: Fitted,
    iterations: usize,
    solves: usize,
    h: f64,
    error_estimate: f64,
    tol: f64,
) -> Result<CoatingFit, FitError> {
    let (m, n) = (data.deltas.len(), free.len());
    let (a, beta) = coating(fitted.theta);
    let lo = [COMPLIANCE_RANGE.0.ln(), BETA_RANGE.0];
    let hi = [COMPLIANCE_RANGE.1.ln(), BETA_RANGE.1];
    let fix_beta = if n == 2 {
        "fix beta (fit compliance only)"
    } else {
        "check the data and the geometry of the scene"
    };
    for &i in free {
        if fitted.theta[i] <= lo[i] || fitted.theta[i] >= hi[i] {
            let (name, range) = [
                (
                    "A",
                    format!("{:e}..{:e}", COMPLIANCE_RANGE.0, COMPLIANCE_RANGE.1),
                ),
                ("beta", format!("{}..{}", BETA_RANGE.0, BETA_RANGE.1)),
            ][i]
                .clone();
            return Err(FitError::NotIdentifiable {
                reason: format!(
                    "{name} runs to the end of its range {range}: the curve does not determine it"
                ),
                hint: fix_beta.into(),
            });
        }
    }
    let r = residuals(&fitted.forces, data);
    let s2 = cost(&r, &data.weights) / (m - n) as f64;
    let s = s2.sqrt();
    let (jtj, _) = normal(&fitted.jac, free, &data.weights, &r);
    check_regular(&jtj, free)?;
    let inv =
        jtj.clone()
            .cholesky()
            .map(|c| c.inverse())
            .ok_or_else(|| FitError::NotIdentifiable {
                reason: "J^T J is singular".into(),
                hint: fix_beta.into(),
            })?;
    // Covariance of theta = (ln A, beta), then of (A, beta).
    let jac_t = [a, 1.0];
    let mut cov = [[0.0; 2]; 2];
    for (ci, &i) in free.iter().enumerate() {
        for (cj, &j) in free.iter().enumerate().skip(ci) {
            cov[i][j] = s2 * inv[(ci, cj)] * jac_t[i] * jac_t[j];
            cov[j][i] = cov[i][j];
        }
    }
    let stderr = [cov[0][0].sqrt(), cov[1][1].sqrt()];
    check_coating_matters(&fitted.jac, free, s, tol)?;
    if free.contains(&0) && stderr[0] > a {
        return Err(FitError::NotIdentifiable {
            reason: format!(
                "A = {a:.4e} has a standard error of {:.4e}, larger than itself",
                stderr[0]
            ),
            hint: fix_beta.into(),
        });
    }
    if free.contains(&1) && stderr[1] > 0.5 {
        return Err(FitError::NotIdentifiable {
            reason: format!(
                "beta = {beta:.4} has a standard error of {:.3}: it is undetermined",
                stderr[1]
            ),
            hint: fix_beta.into(),
        });
    }
    let mut in_order = vec![0.0; m];
    let mut res_order = vec![0.0; m];
    for (k, &i) in data.order.iter().enumerate() {
        in_order[i] = fitted.forces[k];
        res_order[i] = r[k];
    }
    Ok(CoatingFit {
        compliance: a,
        beta,
        stderr,
        covariance: cov,
        residuals: res_order,
        forces_fitted: in_order,
        iterations,
        solves,
        scene: Scene {
            compliance: a,
            beta,
            ..scene.clone()
        },
        h,
        error_estimate,
        residual_std: s,
    })
}

/// The result of [`fit_coating_physical`], in SI units.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PhysicalCoatingFit {
    /// Fitted compliance `A`, m / Pa^beta.
    pub compliance: f64,
    /// Fitted exponent `beta`.
    pub beta: f64,
    /// Standard errors of `A` (m / Pa^beta) and `beta`.
    pub stderr: [f64; 2],
    /// Covariance of `(A, beta)` in SI units.
    pub covariance: [[f64; 2]; 2],
    /// Model forces at the fitted parameters, N, in the order given.
    pub forces_fitted: Vec<f64>,
    /// The scene with the fitted values.
    pub scene: PhysicalScene,
    /// The fit in the dimensionless variables (residuals, iterations, grid, ...).
    pub dimensionless: CoatingFit,
}

/// [`fit_coating`] for a scene in SI units: `deltas` in m, `forces` in N.
///
/// The dimensionless `A* = A (2 pi theta)^beta / b` depends on `beta`, so
/// the covariance is mapped with the Jacobian of `(A*, beta) -> (A, beta)`.
pub fn fit_coating_physical(
    scene: &PhysicalScene,
    deltas: &[f64],
    forces: &[f64],
    opts: &FitOptions,
) -> Result<PhysicalCoatingFit, FitError> {
    if !(scene.coating > 0.0 && scene.coating.is_finite()) {
        return Err(SolverError::InvalidInput {
            name: "A",
            value: scene.coating,
            range: "finite and > 0 (the starting value of the fit, m/Pa^beta)".into(),
        }
        .into());
    }
    // The load is irrelevant to the fit; give it one so that the scene converts.
    let mut base = scene.clone();
    if base.delta.is_none() {
        base.delta = Some(deltas.first().copied().unwrap_or(0.0).max(0.0));
        base.force = None;
        base.center = None;
    }
    let dimensionless = base.to_scene()?;
    let (b, q) = (scene.b, scene.pressure_scale());
    let fit = fit_coating(
        &dimensionless,
        &deltas.iter().map(|d| d / b).collect::<Vec<f64>>(),
        &forces.iter().map(|p| p / (q * b * b)).collect::<Vec<f64>>(),
        opts,
    )?;
    let beta = fit.beta;
    let a_si = fit.compliance * b / q.powf(beta);
    // d A / d A* and d A / d beta at fixed A*
    let t = [[a_si / fit.compliance, -a_si * q.ln()], [0.0, 1.0]];
    let mut cov = [[0.0; 2]; 2];
    for i in 0..2 {
        for j in 0..2 {
            cov[i][j] = (0..2)
                .flat_map(|k| (0..2).map(move |l| (k, l)))
                .map(|(k, l)| t[i][k] * fit.covariance[k][l] * t[j][l])
                .sum();
        }
    }
    Ok(PhysicalCoatingFit {
        compliance: a_si,
        beta,
        stderr: [cov[0][0].max(0.0).sqrt(), cov[1][1].max(0.0).sqrt()],
        covariance: cov,
        forces_fitted: fit.forces_fitted.iter().map(|p| p * q * b * b).collect(),
        scene: PhysicalScene {
            coating: a_si,
            beta,
            ..scene.clone()
        },
        dimensionless: fit,
    })
}
