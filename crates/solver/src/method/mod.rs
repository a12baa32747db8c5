//! Iterative methods for the discrete complementarity problem (spec section 5)
//!
//! ```text
//! w = A q^beta + C q - g,   q >= 0,   w >= 0,   q w = 0   at every node.
//! ```
//!
//! One driver (`driver.rs`) runs every method: it owns the cancel check, the
//! residual history and the stopping rule (`Termination::judge`); a method
//! ([`picard`], [`newton`]) only supplies its start, its step and its
//! residual. The data of the problem ([`Problem`]) are apart from the run
//! control ([`Control`]) and the methods' thresholds ([`Params`]). Only
//! [`Termination::Converged`] is ever turned into a result; every run is
//! reported as an [`Attempt`].

pub mod anderson;
pub mod auto;
mod driver;
pub mod friction;
pub mod newton;
mod params;
pub mod picard;
mod precond;

pub use driver::Outcome;
pub use params::{NewtonParams, Params, PicardParams};
// The tolerance budget owns it (crate::base::budget); the public path stays here.
pub use crate::base::budget::RESIDUAL_TOL;
// The report types live below every layer (crate::report); their public paths stay here.
pub use crate::report::{Attempt, Method, Scheme, Termination};

use std::str::FromStr;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use wedgecontact_kernel::Par;

use crate::base::error::{Result, SolverError};
use crate::operator::Operator;

// Here rather than beside the enum (report/attempt.rs): parsing fails with a SolverError,
// a layer above the report data.
impl FromStr for Method {
    type Err = SolverError;
    fn from_str(s: &str) -> Result<Self> {
        match s.to_ascii_lowercase().as_str() {
            "auto" => Ok(Method::Auto),
            "picard" => Ok(Method::Picard),
            "newton" => Ok(Method::Newton),
            _ => Err(SolverError::InvalidName {
                name: "method",
                got: s.to_string(),
                expected: "one of \"auto\", \"picard\", \"newton\"",
            }),
        }
    }
}

/// The discrete problem one method solves: data only (how to run it is
/// [`Control`], with which thresholds [`Params`]).
pub struct Problem<'a> {
    /// Influence operator `C`.
    pub op: &'a Operator,
    /// Right-hand side `g` at the nodes.
    pub g: &'a [f64],
    /// Nodes that may carry pressure (those on the punch's base); `None`: all.
    /// Elsewhere every method keeps `q = 0` and `g` is not used.
    pub mask: Option<&'a [bool]>,
    /// Coating compliance `A`.
    pub compliance: f64,
    /// Coating exponent `beta`.
    pub beta: f64,
}

/// How to run a method: budget, stopping residual, parallelism, cancel flag.
#[derive(Debug, Clone)]
pub struct Control {
    /// Iteration budget of one method run.
    pub max_iter: usize,
    /// Relative residual to reach ([`RESIDUAL_TOL`] or tighter).
    pub residual_tol: f64,
    /// Parallelism of the matvecs.
    pub par: Par,
    /// Raised from outside to stop.
    pub cancel: Option<Arc<AtomicBool>>,
}

impl Control {
    /// `Err(Interrupted)` once the cancel flag is up.
    pub(crate) fn check_cancel(&self) -> Result<()> {
        match &self.cancel {
            Some(c) if c.load(Ordering::Relaxed) => Err(SolverError::Interrupted),
            _ => Ok(()),
        }
    }
}

impl Problem<'_> {
    /// The same problem without the coating (`A = 0`).
    pub(crate) fn bare(&self) -> Problem<'_> {
        Problem {
            compliance: 0.0,
            ..*self
        }
    }

    /// True when node `p` may carry pressure.
    pub fn allowed(&self, p: usize) -> bool {
        match self.mask {
            None => true,
            Some(m) => m[p],
        }
    }

    /// `max g` over the nodes that may carry pressure (`-inf` if none).
    pub(crate) fn g_max(&self) -> f64 {
        (0..self.g.len())
            .filter(|&p| self.allowed(p))
            .fold(f64::NEG_INFINITY, |m, p| m.max(self.g[p]))
    }

    /// Scale of the residual: `max |g|` on the allowed nodes (1 if `g` vanishes).
    pub(crate) fn scale(&self) -> f64 {
        let m = (0..self.g.len())
            .filter(|&p| self.allowed(p))
            .fold(0.0f64, |m, p| m.max(self.g[p].abs()));
        if m > 0.0 {
            m
        } else {
            1.0
        }
    }

    /// Relative residual `max_p |min(w_p, c_pp q_p)| / max |g|` of the
    /// complementarity problem, from `q` and `cq = C q`; 0 only at a solution.
    /// The diagonal `c_pp` turns pressure into displacement units. Off the
    /// mask the condition is `q = 0`, measured as `c_pp |q|`.
    pub fn residual(&self, q: &[f64], cq: &[f64]) -> f64 {
        let mut worst: f64 = 0.0;
        for p in 0..q.len() {
            if !self.allowed(p) {
                worst = worst.max(self.op.diag(p) * q[p].abs());
                continue;
            }
            let coat = if q[p] > 0.0 {
                self.compliance * q[p].powf(self.beta)
            } else {
                0.0
            };
            let w = coat + cq[p] - self.g[p];
            let phi = w.min(self.op.diag(p) * q[p]);
            if !phi.is_finite() {
                return f64::INFINITY;
            }
            worst = worst.max(phi.abs());
        }
        worst / self.scale()
    }

    /// Pressure from the Hammerstein variable: `q = (max(v, 0) / A)^(1/beta)`
    /// (0 off the mask).
    pub(crate) fn pressure_of(&self, v: &[f64]) -> Vec<f64> {
        let b0 = 1.0 / self.beta;
        v.iter()
            .enumerate()
            .map(|(p, &v)| {
                if v > 0.0 && self.allowed(p) {
                    (v / self.compliance).powf(b0)
                } else {
                    0.0
                }
            })
            .collect()
    }

    /// The coating lift of a warm pressure `q` (`cq = C q`): `v = A q^beta`
    /// where `q > 0`, so that `q(v) = q` there, and `min(g - C q, 0)`
    /// elsewhere. It is exact where the coating law is, whatever the elastic
    /// misfit; the elastic lift `g - C q` ([`Self::v_from_pressure`]) is
    /// exact where `C q` is. For a stiff coating `v` is tiny against `g`, and
    /// the elastic lift of a coarse grid's pressure puts it wrong by the whole
    /// misfit: measured on the clamped scene, `A = 3e-4`, at `h = 1/16` from
    /// `1/8`, `max v` 1.2e-3 against 7e-5, `max q(v)` 29 against 0.027.
    pub(crate) fn coating_lift(&self, q: &[f64], cq: &[f64]) -> Vec<f64> {
        (0..q.len())
            .map(|p| {
                if q[p] > 0.0 && self.allowed(p) {
                    self.compliance * q[p].powf(self.beta)
                } else {
                    (self.g[p] - cq[p]).min(0.0)
                }
            })
            .collect()
    }

    /// Start for the Hammerstein variable: `v = g - C q` from a warm pressure;
    /// cold, the scaled `v = theta g` that best balances `v + C q(v) = g`.
    pub(crate) fn v_from_pressure(&self, q: Option<&[f64]>, par: Par) -> Vec<f64> {
        match q {
            Some(q) => {
                let cq = self.op.mul(q, par);
                self.g.iter().zip(&cq).map(|(g, c)| g - c).collect()
            }
            None => {
                let theta = self.cold_scale(par);
                self.g.iter().map(|g| theta * g).collect()
            }
        }
    }

    /// `theta` in (0, 1] minimising `||theta g + C q(theta g) - g||_2`: with
    /// `q(theta g) = (theta / theta0)^(1/beta) q(theta0 g)` one matvec at the
    /// scale `theta0` where `max q = 1` serves every `theta` (no overflow for
    /// small `A`, where `q(g)` is enormous and `v = g` a hopeless start).
    fn cold_scale(&self, par: Par) -> f64 {
        let gmax = self.g_max();
        if gmax <= 0.0 || self.compliance <= 0.0 {
            return 1.0;
        }
        let theta0 = self.compliance / gmax;
        let scaled: Vec<f64> = self.g.iter().map(|g| theta0 * g).collect();
        let c1 = self.op.mul(&self.pressure_of(&scaled), par);
        let b0 = 1.0 / self.beta;
        let misfit = |theta: f64| -> f64 {
            let s = (theta / theta0).powf(b0);
            let sum: f64 = (0..self.g.len())
                .filter(|&p| self.allowed(p))
                .map(|p| ((theta - 1.0) * self.g[p] + s * c1[p]).powi(2))
                .sum();
            sum
        };
        let (mut best, mut best_m) = (1.0, misfit(1.0));
        for k in 1..=400 {
            let theta = (-(k as f64) / 8.0).exp2();
            let m = misfit(theta);
            if m < best_m {
                (best, best_m) = (theta, m);
            }
        }
        best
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

/// Jacobi-preconditioned conjugate gradients for an SPD operator restricted to
/// the nodes where `mask` is true: solves `M x = b` to `||r|| <= rtol ||b||`.
/// Returns the iterations used, or `None` if it did not converge.
pub(crate) fn pcg(
    apply: &dyn Fn(&[f64], &mut [f64]),
    precond: &[f64],
    mask: &[bool],
    b: &[f64],
    x: &mut [f64],
    rtol: f64,
    max_iter: usize,
) -> Option<usize> {
    let jacobi = |r: &[f64], z: &mut [f64]| {
        for i in 0..r.len() {
            z[i] = r[i] / precond[i];
        }
    };
    pcg_with(apply, &jacobi, mask, b, x, rtol, max_iter)
}

/// [`pcg`] with the preconditioner `z = P r` given as an operator (SPD on
/// the masked nodes; `r` is zero off them, and `z` is read only on them).
pub(crate) fn pcg_with(
    apply: &dyn Fn(&[f64], &mut [f64]),
    precond: &dyn Fn(&[f64], &mut [f64]),
    mask: &[bool],
    b: &[f64],
    x: &mut [f64],
    rtol: f64,
    max_iter: usize,
) -> Option<usize> {
    let n = b.len();
    let dot =
        |a: &[f64], b: &[f64]| -> f64 { (0..n).filter(|&i| mask[i]).map(|i| a[i] * b[i]).sum() };
    for i in 0..n {
        if !mask[i] {
            x[i] = 0.0;
        }
    }
    let bnorm = dot(b, b).sqrt();
    if bnorm == 0.0 {
        x.iter_mut().for_each(|v| *v = 0.0);
        return Some(0);
    }
    let mut ax = vec![0.0; n];
    apply(x, &mut ax);
    let mut r: Vec<f64> = (0..n)
        .map(|i| if mask[i] { b[i] - ax[i] } else { 0.0 })
        .collect();
    let mut z = vec![0.0; n];
    precond(&r, &mut z);
    let mut p: Vec<f64> = (0..n).map(|i| if mask[i] { z[i] } else { 0.0 }).collect();
    let mut rz = dot(&r, &z);
    let mut ap = vec![0.0; n];
    for it in 0..=max_iter {
        if dot(&r, &r).sqrt() <= rtol * bnorm {
            return Some(it);
        }
        if it == max_iter {
            break;
        }
        apply(&p, &mut ap);
        let pap = dot(&p, &ap);
        if pap.is_nan() || pap <= 0.0 {
            return None;
        }
        let a = rz / pap;
        for i in 0..n {
            if mask[i] {
                x[i] += a * p[i];
                r[i] -= a * ap[i];
            }
        }
        precond(&r, &mut z);
        let rz_new = dot(&r, &z);
        let beta = rz_new / rz;
        rz = rz_new;
        for i in 0..n {
            p[i] = if mask[i] { z[i] + beta * p[i] } else { 0.0 };
        }
    }
    None
}
