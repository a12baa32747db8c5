//! Method choice and fallback.
//!
//! For `A = 0` only the bare active-set method applies. For `A > 0` the
//! Lipschitz constant of `v -> C q(v)` on `{0 <= v <= g}` is bounded by
//! `L = ||C||_inf * max q'(g)` (the paper's `q_0`). With `L < 1/2` Picard
//! contracts fast enough to go first
//! (the threshold is [`Params::picard_first_below`]); otherwise Newton goes first. The
//! fallback after Newton is Picard damped by `omega = 2 / (2 + L)`: the damped
//! map's Jacobian `I - omega (I + C D)` has spectrum in `[1 - omega (1 + L), 1 - omega]`
//! (`C D` is similar to an SPD matrix), so it contracts for every `A > 0`.

use super::{
    newton, picard, Attempt, Control, Method, Outcome, Params, Problem, Scheme, Termination,
};
use crate::error::{Result, SolverError};

/// The result of [`solve`]: the converged outcome and every attempt made, in
/// order (the last one converged).
#[derive(Debug, Clone)]
pub struct Choice {
    /// The converged outcome.
    pub outcome: Outcome,
    /// Every attempt, in order.
    pub attempts: Vec<Attempt>,
}

impl Choice {
    /// The method that produced the outcome: [`Method::Picard`] or [`Method::Newton`].
    pub fn method(&self) -> Method {
        self.attempts
            .last()
            .map_or(Method::Auto, |a| a.method.method())
    }
}

/// Estimated contraction constant `L` of the undamped Picard map (infinite for `A = 0`).
pub fn contraction_estimate(prob: &Problem) -> f64 {
    if prob.compliance <= 0.0 {
        return f64::INFINITY;
    }
    let (a, b0) = (prob.compliance, 1.0 / prob.beta);
    let gmax = prob.g_max().max(0.0);
    let dq = b0 * (gmax / a).powf(b0 - 1.0) / a;
    prob.op.norm_inf() * dq
}

/// Run `method` (with fallback for [`Method::Auto`]) from the warm start `q0`.
pub fn solve(
    prob: &Problem,
    ctl: &Control,
    params: &Params,
    method: Method,
    q0: Option<&[f64]>,
) -> Result<Choice> {
    let bare = prob.compliance <= 0.0;
    if bare && method == Method::Picard {
        return Err(SolverError::InvalidInput {
            name: "compliance",
            value: prob.compliance,
            range: "> 0 for method picard (use newton or auto for the bare wedge)".into(),
        });
    }
    let l = contraction_estimate(prob);
    let newton = if bare {
        Scheme::ActiveSet
    } else {
        Scheme::Newton
    };
    let plan: Vec<Scheme> = match method {
        Method::Picard => vec![Scheme::Picard],
        Method::Newton => vec![newton],
        Method::Auto if bare => vec![newton],
        Method::Auto if l < params.picard_first_below => vec![Scheme::Picard, Scheme::Newton],
        Method::Auto => vec![Scheme::Newton, Scheme::DampedPicard],
    };
    let mut attempts = Vec::new();
    let (mut iterations, mut residual) = (0, f64::INFINITY);
    for scheme in plan {
        let out = match scheme {
            Scheme::Picard => picard::run(prob, ctl, &params.picard, q0, 1.0)?,
            Scheme::DampedPicard => picard::run(prob, ctl, &params.picard, q0, 2.0 / (2.0 + l))?,
            Scheme::Newton | Scheme::ActiveSet => newton::run(prob, ctl, params, q0)?,
        };
        let last = out.residuals.last().copied().unwrap_or(f64::INFINITY);
        attempts.push(Attempt {
            method: scheme,
            termination: out.termination,
            iterations: out.iterations,
            residual: last,
            contraction: (!bare).then_some(l),
            h: prob.op.grid().h,
        });
        iterations += out.iterations;
        residual = residual.min(last);
        if out.termination == Termination::Converged {
            return Ok(Choice {
                outcome: out,
                attempts,
            });
        }
    }
    let method_text: Vec<String> = attempts.iter().map(Attempt::describe).collect();
    Err(SolverError::Convergence {
        method: method_text.join("; "),
        iterations,
        residual,
        hint: if method == Method::Picard {
            "Picard needs a contraction (large compliance, small delta): try method newton or auto"
                .into()
        } else {
            "raise max_iter or use a coarser h".into()
        },
        attempts,
    })
}
