//! The one iteration driver: cancel check, residual history, stopping rule.
//!
//! A method implements [`Iteration`] (its start, one step, the residual of
//! its state); [`drive`] runs it under a [`Control`] until
//! [`Termination::judge`] stops it.

use super::Control;
use crate::base::error::Result;
use crate::report::Termination;

impl Termination {
    /// The stopping rule shared by the methods, after iteration `it` with
    /// residual `r`: converged (`r <= tol`), diverged (`r` not finite, or `blew_up` as the
    /// method judges it), stagnated (no new best since `best_at` for
    /// `patience` iterations), out of budget, or `None` to go on.
    pub(crate) fn judge(
        r: f64,
        tol: f64,
        blew_up: bool,
        it: usize,
        best_at: usize,
        patience: usize,
        max_iter: usize,
    ) -> Option<Termination> {
        if r <= tol {
            Some(Termination::Converged)
        } else if !r.is_finite() || blew_up {
            Some(Termination::Diverged)
        } else if it >= best_at + patience {
            Some(Termination::Stagnated)
        } else if it >= max_iter {
            Some(Termination::MaxIter)
        } else {
            None
        }
    }
}

/// What a method run returns.
#[derive(Debug, Clone)]
pub struct Outcome {
    /// Nodal pressure.
    pub q: Vec<f64>,
    /// Iterations (outer steps) done.
    pub iterations: usize,
    /// Relative residual after each step.
    pub residuals: Vec<f64>,
    /// Why it stopped.
    pub termination: Termination,
}

/// What [`drive`] needs from a method.
pub(crate) trait Iteration {
    /// Everything the method carries from one step to the next.
    type State;
    /// The start, from the warm pressure `q0` or cold.
    fn init(&self, q0: Option<&[f64]>) -> Self::State;
    /// Relative residual of `state` ([`super::Problem::residual`]).
    fn residual(&self, state: &Self::State) -> f64;
    /// One step; `false` when the method finds no way on (no descent
    /// direction, a failed inner solve), which stops it as stagnated.
    fn step(&self, state: &mut Self::State) -> bool;
    /// The pressure of `state`.
    fn pressure(&self, state: Self::State) -> Vec<f64>;
    /// Steps without a new best residual after which it is stagnant.
    fn patience(&self) -> usize;
    /// Divergence as the method sees it, from the residual `r`, the best so
    /// far and the count of consecutive rises (beyond non-finite residuals,
    /// which always are).
    fn blew_up(&self, _r: f64, _best: f64, _rises: usize) -> bool {
        false
    }
}

/// A new best must beat the old one by this factor (noise is no progress).
const PROGRESS: f64 = 0.999;

/// Run `method` from `q0` under `ctl`: check the cancel flag, record the
/// residual, judge, step; only [`Termination::judge`] ends a run (or a step
/// that finds no way on, as [`Termination::Stagnated`]).
pub(crate) fn drive<M: Iteration>(
    method: &M,
    ctl: &Control,
    q0: Option<&[f64]>,
) -> Result<Outcome> {
    let mut state = method.init(q0);
    let mut residuals: Vec<f64> = Vec::new();
    let (mut best, mut best_at, mut rises) = (f64::INFINITY, 0, 0);
    let mut it = 0;
    loop {
        ctl.check_cancel()?;
        let r = method.residual(&state);
        if let Some(&last) = residuals.last() {
            rises = if r > last { rises + 1 } else { 0 };
        }
        if r < PROGRESS * best {
            best = r;
            best_at = it;
        }
        residuals.push(r);
        let blew_up = method.blew_up(r, best, rises);
        let judged = Termination::judge(
            r,
            ctl.residual_tol,
            blew_up,
            it,
            best_at,
            method.patience(),
            ctl.max_iter,
        );
        let termination = match judged {
            Some(t) => t,
            None if method.step(&mut state) => {
                it += 1;
                continue;
            }
            None => Termination::Stagnated,
        };
        return Ok(Outcome {
            q: method.pressure(state),
            iterations: it,
            residuals,
            termination,
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::base::error::SolverError;
    use std::cell::Cell;
    use std::sync::atomic::AtomicBool;
    use std::sync::Arc;
    use wedgecontact_kernel::Par;

    /// A residual sequence `r_k = r0 * ratio^k`; `stuck_at` makes step `k` fail.
    struct Toy {
        r0: f64,
        ratio: f64,
        stuck_at: Option<usize>,
        patience: usize,
        steps: Cell<usize>,
    }

    impl Iteration for Toy {
        type State = usize;
        fn init(&self, _: Option<&[f64]>) -> usize {
            0
        }
        fn residual(&self, k: &usize) -> f64 {
            self.r0 * self.ratio.powi(*k as i32)
        }
        fn step(&self, k: &mut usize) -> bool {
            self.steps.set(self.steps.get() + 1);
            if self.stuck_at == Some(*k) {
                return false;
            }
            *k += 1;
            true
        }
        fn pressure(&self, k: usize) -> Vec<f64> {
            vec![k as f64]
        }
        fn patience(&self) -> usize {
            self.patience
        }
        fn blew_up(&self, r: f64, best: f64, _: usize) -> bool {
            r > 10.0 * best
        }
    }

    fn toy(r0: f64, ratio: f64) -> Toy {
        Toy {
            r0,
            ratio,
            stuck_at: None,
            patience: 5,
            steps: Cell::new(0),
        }
    }

    fn ctl(max_iter: usize) -> Control {
        Control {
            max_iter,
            residual_tol: 1e-3,
            par: Par::Seq,
            cancel: None,
        }
    }

    #[test]
    fn every_stopping_rule_is_the_judges() {
        // 1, 1/2, ..., 1/1024 <= 1e-3: converged after 10 steps, history of 11
        let out = drive(&toy(1.0, 0.5), &ctl(100), None).unwrap();
        assert_eq!(
            (out.termination, out.iterations),
            (Termination::Converged, 10)
        );
        assert_eq!(out.residuals.len(), 11);
        assert_eq!(out.q, [10.0]);
        // the budget
        let out = drive(&toy(1.0, 0.5), &ctl(4), None).unwrap();
        assert_eq!((out.termination, out.iterations), (Termination::MaxIter, 4));
        // no new best for `patience` steps
        let out = drive(&toy(1.0, 1.0), &ctl(100), None).unwrap();
        assert_eq!(
            (out.termination, out.iterations),
            (Termination::Stagnated, 5)
        );
        // the method's own divergence test, and a non-finite residual
        let out = drive(&toy(1.0, 3.0), &ctl(100), None).unwrap();
        assert_eq!(
            (out.termination, out.iterations),
            (Termination::Diverged, 3)
        );
        let out = drive(&toy(f64::NAN, 1.0), &ctl(100), None).unwrap();
        assert_eq!(
            (out.termination, out.iterations),
            (Termination::Diverged, 0)
        );
        // a step that finds no way on
        let mut t = toy(1.0, 0.5);
        t.stuck_at = Some(2);
        let out = drive(&t, &ctl(100), None).unwrap();
        assert_eq!(
            (out.termination, out.iterations),
            (Termination::Stagnated, 2)
        );
        assert_eq!(t.steps.get(), 3);
    }

    #[test]
    fn the_cancel_flag_stops_before_any_step() {
        let t = toy(1.0, 0.5);
        let mut c = ctl(100);
        c.cancel = Some(Arc::new(AtomicBool::new(true)));
        assert_eq!(drive(&t, &c, None).unwrap_err(), SolverError::Interrupted);
        assert_eq!(t.steps.get(), 0);
    }
}
