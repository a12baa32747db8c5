//! Method choice and fallback.
//!
//! For `A = 0` only the bare active-set method applies. For `A > 0` the
//! Lipschitz constant of `v -> C q(v)` on `{0 <= v <= g}` is bounded by
//! `L = ||C||_inf * max q'(g)` (the paper's `q_0`). With `L < 1/2` Picard
//! contracts fast enough to go first
//! (the threshold is [`Params::picard_first_below`]); otherwise Newton goes first. The
//! fallback after Newton is Picard damped by `omega = 2 / (2 + L)`: the damped
//! map's Jacobian `I - omega (I + C D)` has spectrum in `[1 - omega (1 + L), 1 - omega]`
//! (`C D` is similar to an SPD matrix), so it contracts for every `A > 0`,
//! but its rate `1 - omega` is useless for a stiff coating (`L >> 1`).
//!
//! A stiff coating (large `L`, which is about the ratio of the elastic
//! displacement `C q` to the coating's `A q^beta`) defeats coated Newton in
//! two ways (clamped Table 1 scene, `tol = 1e-4`, on the old plan): from the
//! cold start `v = A q^beta` is tiny and `q(v) = (v / A)^(1/beta)` so steep
//! that the line search on `||F||_2` accepts steps of `t ~ 1e-16` (stagnant
//! from `A = 3e-5` at `h = 1/8`), and a warm start `v = g - C q0` from a
//! coarser grid is off by the whole elastic misfit, far more than `v` itself
//! (`A = 3e-4` at `h = 1/16`: `max q(v)` 29 against 0.027, stagnant). The
//! solution is `O(A)` from the bare one (`P(0) - P(A) = s_0 A + O(A^2)`),
//! so for `L` above [`Params::stiff_above`] a run first solves the bare
//! problem from the given start ([`Scheme::BareStart`], a few projected-CG
//! steps) and starts Newton from it through the coating lift
//! (`Problem::coating_lift`), `O(A)` from the solution in `v` too. When the
//! bare pressure already meets the coated tolerance (a coating below
//! rounding, `A = 1e-300`) it is the result. Under `auto` every coated plan
//! holds Newton from the given start, Newton from the bare start and damped
//! Picard, in the order `L` suggests. Measured (clamped, `tol = 1e-4`, `h =
//! 1/128`): `A = 3e-4 ... 1e-7` now converge in 0.7-1.0 s with 2-7 Newton
//! steps on the finest grid; `A = 1e-3` 0.70 s against 1.37 s before.
//!
//! A compliance so large that `(max g / A)^(1/beta)` underflows (every
//! pressure below the range of f64) is refused as invalid input; where only
//! some pressures underflow (`A MIN_POSITIVE^beta` above the residual
//! tolerance, e.g. `beta = 0.01`) a failure says so.

// In method/ itself so newton.rs, which auto.rs calls, needs nothing from here.
pub use super::contraction_estimate;
use super::{
    newton, picard, Attempt, Control, Method, Outcome, Params, Problem, Scheme, Termination,
};
use crate::base::error::{Result, SolverError};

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
    // `A q^beta <= g` bounds the pressure by `(max g / A)^(1/beta)`: below
    // the smallest normal f64 no pressure of the solution is representable.
    let gmax = prob.g_max();
    if !bare && gmax > 0.0 && (gmax / prob.compliance).powf(1.0 / prob.beta) < f64::MIN_POSITIVE {
        return Err(SolverError::InvalidInput {
            name: "compliance",
            value: prob.compliance,
            range: format!(
                "small enough that (max g / A)^(1/beta) >= {:e} (beta = {}, max g = {gmax:e}): \
                 beyond it every pressure is below the range of f64",
                f64::MIN_POSITIVE,
                prob.beta
            ),
        });
    }
    let l = contraction_estimate(prob);
    let newton = if bare {
        Scheme::ActiveSet
    } else {
        Scheme::Newton
    };
    // A stiff run goes through the bare start first, warm or cold (a warm
    // start from a coarser grid is off by more than the coating displacement);
    // under `auto` every coated plan holds both Newton starts.
    let stiff = !bare && l > params.stiff_above;
    use Scheme::{BareStart, DampedPicard, Newton, Picard};
    let plan: Vec<Scheme> = match method {
        Method::Picard => vec![Picard],
        Method::Newton if stiff => vec![BareStart, Newton],
        Method::Newton => vec![newton],
        Method::Auto if bare => vec![newton],
        Method::Auto if l < params.picard_first_below => vec![Picard, Newton],
        Method::Auto if stiff => vec![BareStart, Newton, Newton, DampedPicard],
        Method::Auto => vec![Newton, BareStart, Newton, DampedPicard],
    };
    let mut attempts = Vec::new();
    let (mut iterations, mut residual) = (0, f64::INFINITY);
    // The start of the next run: `q0`, or a converged bare start for the
    // Newton run right after it (then `q0` again); a failed bare start skips
    // that run. A bare start is judged on the coated problem: it is the
    // result when its pressure meets the tolerance there.
    let mut bare_q: Option<Vec<f64>> = None;
    let mut skip = false;
    for scheme in plan {
        if std::mem::take(&mut skip) {
            continue;
        }
        let start = bare_q.take();
        let start = start.as_deref().or(q0);
        let out = match scheme {
            Picard => picard::run(prob, ctl, &params.picard, start, 1.0)?,
            DampedPicard => picard::run(prob, ctl, &params.picard, start, 2.0 / (2.0 + l))?,
            Newton | Scheme::ActiveSet => newton::run(prob, ctl, params, start)?,
            BareStart => {
                let mut out = newton::run(&prob.bare(), ctl, params, start)?;
                if out.termination == Termination::Converged {
                    // judged on the coated problem from here on
                    let r = prob.residual(&out.q, &prob.op.mul(&out.q, ctl.par));
                    out.residuals.push(r);
                }
                out
            }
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
        let converged = out.termination == Termination::Converged;
        if scheme == BareStart {
            if !converged {
                skip = true;
                continue;
            }
            if last > ctl.residual_tol {
                residual = residual.min(last);
                bare_q = Some(out.q);
                continue;
            }
            // The coating is below the tolerance: the bare solution is the result.
        }
        residual = residual.min(last);
        if converged {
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
        } else if !bare
            && prob.compliance * f64::MIN_POSITIVE.powf(prob.beta) > ctl.residual_tol * prob.scale()
        {
            // A node whose pressure underflows to 0 may still carry a coating
            // displacement up to `A MIN_POSITIVE^beta`, which the residual sees.
            format!(
                "the coating's pressures span more than f64 holds (A * {:e}^beta = {:.1e} exceeds \
                 the residual tolerance): use a smaller compliance or a larger beta",
                f64::MIN_POSITIVE,
                prob.compliance * f64::MIN_POSITIVE.powf(prob.beta)
            )
        } else {
            "raise max_iter or use a coarser h".into()
        },
        attempts,
    })
}
