//! Levenberg-Marquardt on one grid.

use nalgebra::{DMatrix, DVector};

use super::api::{FitError, BETA_RANGE, COMPLIANCE_RANGE};
use super::checks::{check_coating_matters, check_regular, Data};
use super::level::{coating, max_iter, Ctx, Level};
use crate::base::error::SolverError;

/// Largest change of `ln A` and of `beta` in one step (trust region).
pub(super) const MAX_STEP: [f64; 2] = [std::f64::consts::LN_10, 0.2];
/// Rejected steps in a row before giving up.
pub(super) const MAX_REJECT: usize = 30;

/// `J^T W J` and `J^T W r` over the free parameters.
pub(super) fn normal(
    jac: &[[f64; 2]],
    free: &[usize],
    w: &[f64],
    r: &[f64],
) -> (DMatrix<f64>, DVector<f64>) {
    let n = free.len();
    let j = DMatrix::from_fn(jac.len(), n, |k, c| jac[k][free[c]]);
    let wj = DMatrix::from_fn(jac.len(), n, |k, c| w[k] * j[(k, c)]);
    let jtj = j.transpose() * &wj;
    let grad = wj.transpose() * DVector::from_column_slice(r);
    (jtj, grad)
}

/// Solve `(J^T W J + mu diag) d = -J^T W r`.
pub(super) fn step(jtj: &DMatrix<f64>, grad: &DVector<f64>, mu: f64) -> Option<DVector<f64>> {
    let mut m = jtj.clone();
    for c in 0..m.nrows() {
        m[(c, c)] *= 1.0 + mu;
    }
    m.cholesky().map(|ch| -ch.solve(grad))
}

/// What one Levenberg-Marquardt run on a grid leaves.
pub(super) struct Fitted {
    pub(super) theta: [f64; 2],
    pub(super) forces: Vec<f64>,
    pub(super) jac: Vec<[f64; 2]>,
    pub(super) iterations: usize,
}

pub(super) fn residuals(forces: &[f64], data: &Data) -> Vec<f64> {
    forces
        .iter()
        .zip(&data.ln_forces)
        .map(|(p, l)| p.ln() - l)
        .collect()
}

pub(super) fn cost(r: &[f64], w: &[f64]) -> f64 {
    r.iter().zip(w).map(|(r, w)| w * r * r).sum()
}

/// Levenberg-Marquardt on one grid from `theta`.
pub(super) fn levenberg_marquardt(
    level: &mut Level,
    mut theta: [f64; 2],
    free: &[usize],
    data: &Data,
    ctx: &mut Ctx,
) -> Result<Fitted, FitError> {
    let par = ctx.opts.solve.par;
    let (a, b) = coating(theta);
    let e = level.eval(a, b, max_iter(&ctx.opts.solve, false), ctx, &data.deltas)?;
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
        if change <= 0.1 * ctx.opts.solve.tol {
            return Ok(Fitted {
                theta,
                forces,
                jac,
                iterations: it,
            });
        }
        let scatter = (f / (data.deltas.len() - free.len()) as f64).sqrt();
        if it >= ctx.opts.max_iter {
            check_coating_matters(&jac, free, scatter, ctx.opts.solve.tol)?;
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
            check_coating_matters(&jac, free, 0.0, ctx.opts.solve.tol)?;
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
                check_coating_matters(&jac, free, scatter, ctx.opts.solve.tol)?;
                return Err(lm_failure(
                    it,
                    f,
                    "the parameters run to the ends of their ranges",
                ));
            }
            let (ta, tb) = coating(trial);
            let out = match level.eval(ta, tb, max_iter(&ctx.opts.solve, true), ctx, &data.deltas) {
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
                check_coating_matters(&jac, free, scatter, ctx.opts.solve.tol)?;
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

pub(super) fn lm_failure(it: usize, f: f64, hint: &str) -> FitError {
    FitError::Solver(SolverError::Convergence {
        method: "levenberg-marquardt".into(),
        iterations: it,
        residual: f.sqrt(),
        hint: hint.into(),
        attempts: Vec::new(),
    })
}
