//! Friction by splitting (issue 23): the operator `C + s mu F` is not
//! symmetric, so the projected CG of the bare active set (an energy
//! minimisation) and the CG of coated Newton do not apply to it. Instead the
//! friction term goes to the right-hand side and the symmetric problem is
//! solved again until the pressure stops moving:
//!
//! ```text
//! q_{n+1} = S(g - s mu F q_n),   S: the frictionless solve (any method) with C alone
//! ```
//!
//! A fixed point is exactly the frictional complementarity problem. For the
//! half-space the symbols are `C ~ 1 / |k|` and `F ~ i kappa1 k_x / |k|^2`, so
//! the plain map contracts at about `mu kappa1 |k_x| / |k| <= mu kappa1` (0.17
//! at `mu = 0.6`, `nu = 0.3`; 0.3 at `nu = 0`). The inputs are mixed by
//! Anderson's method ([`ANDERSON_DEPTH`] steps of history, restarted when a
//! step does not lower the residual), which needs fewer inner solves than
//! the plain map. Each inner solve runs to a quarter of the residual
//! tolerance; the splitting stops when the residual of the full problem,
//! recomputed with `C + s mu F` at an output of `S`, meets it, and fails with
//! a [`SolverError::Convergence`] when it does not within [`MAX_SPLIT`] steps
//! or stops falling.

use super::anderson::Anderson;
use super::auto::{self, Choice};
use super::{newton, Attempt, Control, Method, Outcome, Params, Problem, Termination};
use crate::base::error::{Result, SolverError};

/// Most splitting steps (the plain contraction `mu kappa1` needs about 15 at `mu = 0.6`).
pub const MAX_SPLIT: usize = 60;

/// Steps of history of the Anderson mixing of the splitting's inputs.
pub const ANDERSON_DEPTH: usize = 5;

/// One frictionless solve from a warm start: its outcome, attempts and the
/// force multiplier `delta` (0 under displacement control).
type Inner<'f> =
    dyn FnMut(&Problem, &Control, Option<&[f64]>) -> Result<(Outcome, Vec<Attempt>, f64)> + 'f;

/// The splitting around `inner` (a frictionless solve from a warm start,
/// returning its outcome, attempts and the force multiplier `delta`, 0 under
/// displacement control); `full_gap(delta)` is the gap the full residual is
/// measured against.
fn split(
    prob: &Problem,
    ctl: &Control,
    q0: Option<&[f64]>,
    inner: &mut Inner,
) -> Result<(Choice, f64)> {
    split_mixed(prob, ctl, q0, inner, ANDERSON_DEPTH)
}

/// [`split`] with `depth` steps of Anderson history (0: the plain map).
fn split_mixed(
    prob: &Problem,
    ctl: &Control,
    q0: Option<&[f64]>,
    inner: &mut Inner,
    depth: usize,
) -> Result<(Choice, f64)> {
    let sym = prob.op.without_friction();
    let inner_ctl = Control {
        residual_tol: 0.25 * ctl.residual_tol,
        ..ctl.clone()
    };
    let n = prob.g.len();
    let mut q: Option<Vec<f64>> = q0.map(<[f64]>::to_vec);
    let mut mix = Anderson::new(depth);
    let mut last_r = f64::INFINITY;
    let (mut attempts, mut iterations, mut residuals) = (Vec::new(), 0, Vec::new());
    let mut best = f64::INFINITY;
    let mut since_best = 0;
    for _ in 0..MAX_SPLIT {
        ctl.check_cancel()?;
        let fq = match &q {
            Some(q) => prob.op.friction_mul(q, ctl.par),
            None => vec![0.0; n],
        };
        let g: Vec<f64> = prob.g.iter().zip(&fq).map(|(g, f)| g - f).collect();
        let p = Problem {
            op: &sym,
            g: &g,
            ..*prob
        };
        let (out, att, delta) = match inner(&p, &inner_ctl, q.as_deref()) {
            Ok(v) => v,
            Err(SolverError::Convergence {
                method,
                iterations: it,
                residual,
                hint,
                attempts: a,
            }) => {
                attempts.extend(a);
                return Err(SolverError::Convergence {
                    method: format!("friction splitting (inner: {method})"),
                    iterations: iterations + it,
                    residual,
                    hint,
                    attempts,
                });
            }
            Err(e) => return Err(e),
        };
        iterations += out.iterations;
        attempts.extend(att);
        // the full problem's residual, at the multiplier's gap
        let gd: Vec<f64> = prob.g.iter().map(|g| g + delta).collect();
        let full = Problem { g: &gd, ..*prob };
        let r = full.residual(&out.q, &prob.op.mul(&out.q, ctl.par));
        residuals.push(r);
        if r <= ctl.residual_tol {
            let outcome = Outcome {
                q: out.q,
                iterations,
                residuals,
                termination: Termination::Converged,
            };
            return Ok((Choice { outcome, attempts }, delta));
        }
        if r < 0.9 * best {
            (best, since_best) = (r, 0);
        } else {
            since_best += 1;
            if since_best >= 4 {
                break;
            }
        }
        // a mixed step that raised the residual: forget the history (the
        // contact set moved and the linearisation with it)
        if r >= last_r {
            mix.restart();
        }
        last_r = r;
        let x = q.unwrap_or_else(|| vec![0.0; n]);
        let mut next = mix.next(&x, &out.q);
        // the input is a pressure: S and F see it only through F q and the
        // warm start, which stay physical when it does
        for v in &mut next {
            *v = v.max(0.0);
        }
        q = Some(next);
    }
    Err(SolverError::Convergence {
        method: "friction splitting".into(),
        iterations,
        residual: residuals.last().copied().unwrap_or(f64::INFINITY),
        hint: format!(
            "the splitting of the friction term s mu F (s mu = {}) did not settle in {} steps: \
             use a smaller friction coefficient",
            prob.op.friction_coef(),
            residuals.len()
        ),
        attempts,
    })
}

/// [`auto::solve`] for an operator with friction (displacement control, or
/// one inner solve of the outer search on `delta`).
pub fn solve(
    prob: &Problem,
    ctl: &Control,
    params: &Params,
    method: Method,
    q0: Option<&[f64]>,
) -> Result<Choice> {
    let mut inner = |p: &Problem, c: &Control, q: Option<&[f64]>| {
        let choice = auto::solve(p, c, params, method, q)?;
        Ok((choice.outcome, choice.attempts, 0.0))
    };
    Ok(split(prob, ctl, q0, &mut inner)?.0)
}

/// [`newton::run_force`] for an operator with friction: the bare problem
/// under force control, `delta` the multiplier of the last inner solve.
pub fn run_force(
    prob: &Problem,
    ctl: &Control,
    params: &Params,
    q0: &[f64],
    load: f64,
) -> Result<(Outcome, f64)> {
    let mut inner = |p: &Problem, c: &Control, q: Option<&[f64]>| {
        let (out, delta) = newton::run_force(p, c, params, q.unwrap_or(q0), load)?;
        if out.termination != Termination::Converged {
            return Err(SolverError::Convergence {
                method: "force-controlled active set".into(),
                iterations: out.iterations,
                residual: out.residuals.last().copied().unwrap_or(f64::INFINITY),
                hint: "force-controlled active set".into(),
                attempts: Vec::new(),
            });
        }
        Ok((out, Vec::new(), delta))
    };
    let (choice, delta) = split(prob, ctl, Some(q0), &mut inner)?;
    Ok((choice.outcome, delta))
}
