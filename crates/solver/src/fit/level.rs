//! One grid of the fit: its operator, model forces and warm starts.

use wedgecontact_kernel::Par;

use super::api::{invalid, FitError, FitOptions};
use super::sensitivities::pressure_sensitivities;
use crate::base::error::SolverError;
use crate::geometry::grid::Grid;
use crate::method::{auto, Control, Problem};
use crate::model::scene::Scene;
use crate::operator::Operator;
use crate::solving::equilibrium::moments;
use crate::solving::SolveOptions;

/// Iteration budget of a contact solve at trial parameters (at most the
/// options' `max_iter`): warm-started solves that converge take tens of
/// iterations; a trial that needs more is rejected quickly.
const TRIAL_MAX_ITER: usize = 200;

/// The iteration budget of a contact solve: the options' `max_iter`, or for
/// a `trial` at most [`TRIAL_MAX_ITER`].
pub(super) fn max_iter(opts: &SolveOptions, trial: bool) -> usize {
    if trial {
        opts.max_iter.min(TRIAL_MAX_ITER)
    } else {
        opts.max_iter
    }
}

/// The side of `grid` whose nodes carry pressure in `q`, if any.
pub(super) fn boundary_side(grid: &Grid, q: &[f64]) -> Option<&'static str> {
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

/// Counters shared by the grids.
pub(super) struct Ctx<'a> {
    pub(super) opts: &'a FitOptions,
    pub(super) solves: usize,
}

/// One grid: the operator, the gaps of the data's `delta`s and the last
/// accepted state (pressures and their sensitivities) for warm starts.
pub(super) struct Level {
    pub(super) op: Operator,
    /// Nodes a bounded punch's base covers (`None`: all).
    pub(super) mask: Option<Vec<bool>>,
    pub(super) gaps: Vec<Vec<f64>>,
    /// Parameters `(A, beta)` of the stored state.
    pub(super) at: Option<(f64, f64)>,
    pub(super) q: Vec<Vec<f64>>,
    pub(super) dq: Vec<[Vec<f64>; 2]>,
}

/// Model forces at one parameter point, and the pressures behind them.
pub(super) struct Eval {
    pub(super) q: Vec<Vec<f64>>,
    pub(super) forces: Vec<f64>,
}

impl Level {
    pub(super) fn new(
        scene: &Scene,
        grid: &Grid,
        deltas: &[f64],
        gamma: f64,
        opts: &SolveOptions,
    ) -> Result<Level, FitError> {
        // K_* to the budget's share of tol, from (and kept in) the options' cache.
        let op = Operator::with_kernel_tol(scene, grid, opts.par, opts.kernel_tol(), &opts.cache)?;
        let mask = crate::solving::equilibrium::base_mask(scene, grid)?;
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
    pub(super) fn inherit(&mut self, coarse: &Level) {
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
    pub(super) fn eval(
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
            let so = &ctx.opts.solve;
            let ctl = Control {
                max_iter,
                ..so.control()
            };
            let choice = auto::solve(&prob, &ctl, &so.params, so.method, start.as_deref())?;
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
    pub(super) fn accept(
        &mut self,
        e: Eval,
        a: f64,
        beta: f64,
        par: Par,
    ) -> Result<Vec<[f64; 2]>, FitError> {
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
pub(super) fn coating(theta: [f64; 2]) -> (f64, f64) {
    (theta[0].exp(), theta[1])
}
