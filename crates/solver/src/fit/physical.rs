//! [`fit_coating_physical`]: the fit of a scene in SI units.

use serde::Serialize;

use super::api::{CoatingFit, FitError, FitOptions};
use super::coating::fit_coating;
use crate::base::error::SolverError;
use crate::model::units::PhysicalScene;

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
