//! [`fit_coating`]: the fit over the grids, its covariance and result.

use super::api::{invalid, CoatingFit, FitError, FitOptions, BETA_RANGE, COMPLIANCE_RANGE};
use super::checks::{check_coating_matters, check_data, check_params, check_regular, Data};
use super::level::{coating, max_iter, Ctx, Level};
use super::lm::{cost, levenberg_marquardt, normal, residuals, Fitted};
use crate::base::error::SolverError;
use crate::geometry::grid::Grid;
use crate::model::scene::{Load, Scene};
use crate::solving::refine::{coarsest_h, estimate, Kind};
use crate::solving::Domain;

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
    let so = &opts.solve;
    so.check()?;
    if so.domain != Domain::Fixed {
        return Err(invalid(
            "domain",
            "must be \"fixed\": the fit solves on the paper's S".into(),
        ));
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
    let (first, fixed) = match so.h {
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
        let mut level = Level::new(scene, &grid, &data.deltas, gamma, so)?;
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
            let e = coarse.eval(a, b, max_iter(so, false), &mut ctx, &data.deltas)?;
            history.push(e.forces.clone());
            coarse.accept(e, a, b, so.par)?;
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
            None => error_estimate < so.tol,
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
                so.tol,
            );
        }
        h /= 2.0;
        Grid::new(scene.eps, h)?;
    }
}

/// Covariance, identifiability checks and the result in the caller's order.
#[allow(clippy::too_many_arguments)]
pub(super) fn finish(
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
