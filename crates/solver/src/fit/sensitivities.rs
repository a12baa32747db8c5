//! The sensitivities of `P` by implicit differentiation (module docs of [`crate::fit`]).

use wedgecontact_kernel::Par;

use super::api::{invalid, FitError};
use crate::base::error::SolverError;
use crate::method::pcg;
use crate::operator::Operator;
use crate::solving::equilibrium::moments;

/// Relative residual of the sensitivity CG solves.
pub(super) const SENS_RTOL: f64 = 1e-12;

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
pub(super) fn pressure_sensitivities(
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
