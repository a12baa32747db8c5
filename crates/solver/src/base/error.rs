//! Typed errors of the solver.

use thiserror::Error;
use wedgecontact_kernel::KernelError;

use crate::report::{Attempt, Rectangle, Solution};

/// Everything that can go wrong in [`crate::solve`]. A result is never
/// returned unconverged: failure to converge is [`SolverError::Convergence`].
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SolverError {
    /// A parameter is NaN, infinite or outside its valid range.
    #[error("invalid {name} = {value}: must be {range}")]
    InvalidInput {
        /// Name of the offending parameter, as the user sees it.
        name: &'static str,
        /// The value that was passed.
        value: f64,
        /// Human-readable valid range.
        range: String,
    },
    /// A word-valued option (a method, a domain) that is not one of its words.
    #[error("invalid {name} = {got:?}: must be {expected}")]
    InvalidName {
        /// Name of the option, as the user sees it.
        name: &'static str,
        /// The word that was passed.
        got: String,
        /// The words accepted.
        expected: &'static str,
    },
    /// Valid input this scene cannot be solved with: `what` is not available
    /// because `why`; `instead` says what to pass.
    #[error("{what} is not available for {scene}: {why}; {instead}")]
    Unsupported {
        /// The request, e.g. "a solve to tol = 1e-4 with h chosen automatically".
        what: String,
        /// The scene it is refused for, e.g. "this flat punch".
        scene: &'static str,
        /// Why it is refused.
        why: String,
        /// What to do instead.
        instead: &'static str,
    },
    /// The iteration stopped without reaching the tolerance.
    #[error(
        "{method} did not converge after {iterations} iterations (residual {residual:e}): {hint}"
    )]
    Convergence {
        /// The method that failed (for `auto`: every method tried).
        method: String,
        /// Iterations done.
        iterations: usize,
        /// Last relative residual of the complementarity problem.
        residual: f64,
        /// What to try instead.
        hint: String,
        /// The method runs behind the failure, as data (empty when the
        /// failure is not a method's: force control, the final check).
        attempts: Vec<Attempt>,
    },
    /// The cancel flag of [`crate::SolveOptions`] was raised.
    #[error("interrupted")]
    Interrupted,
    /// The grid needs more memory than the budget allows.
    #[error(
        "grid of {nodes} nodes needs {:.1} GiB, more than the memory budget of {:.1} GiB",
        *bytes as f64 / (1u64 << 30) as f64,
        *budget as f64 / (1u64 << 30) as f64
    )]
    TooLarge {
        /// Nodes of the grid.
        nodes: usize,
        /// Bytes the operator would need ([`crate::base::memory::operator_bytes`]).
        bytes: usize,
        /// The budget it exceeds ([`crate::base::memory::MEMORY_BUDGET`]).
        budget: usize,
    },
    /// The contact is so close to the wedge's edge that the `K_*` table on
    /// the grid would exceed the memory budget: its Bessel rows grow like
    /// `1 / (lam - eps)` (checked before anything is allocated).
    #[error(
        "lam - eps = {gap:.3e} is too close to the edge for h = {h}: the grid's nearest node is \
         {nearest:.3e} from the edge, and its K_* table (the Bessel rows of the Psi line, which \
         grow like 1 / (lam - eps)) needs {:.1} GiB, more than the memory budget of {:.1} GiB; \
         at this h the rectangle fits from lam - eps = {fits:.3e} (or use a larger h)",
        *bytes as f64 / (1u64 << 30) as f64,
        *budget as f64 / (1u64 << 30) as f64
    )]
    NearEdge {
        /// `lam - eps`, the distance of the paper's rectangle `S` from the edge.
        gap: f64,
        /// Distance of the grid's nearest node from the edge (`lam + x_lo`).
        nearest: f64,
        /// The spacing of the grid.
        h: f64,
        /// Bytes the operator would need with its `K_*` table's transient.
        bytes: usize,
        /// The budget it exceeds ([`crate::memory::MEMORY_BUDGET`]).
        budget: usize,
        /// The smallest `lam - eps` (same rectangle shifted) that fits at this `h`.
        fits: f64,
    },
    /// `tol` cannot be reached within the grid limit or the memory budget,
    /// even at the theoretical convergence rate; raised as soon as that is
    /// predicted, before building the grid that would not fit.
    #[error(
        "tol = {tol:e} cannot be reached: {reason}; best: P = {force:.6e} at h = {h} with \
         estimated relative error {estimate:.2e} (on the error's `best`)",
        force = best.force,
        h = best.h,
        estimate = best.error_estimate
    )]
    Unreachable {
        /// The requested tolerance.
        tol: f64,
        /// Why: the grid that would be needed, and its cost.
        reason: String,
        /// The finest solution computed, with its error estimate.
        best: Box<Solution>,
    },
    /// The contact reaches a side of the computational rectangle (it would be
    /// returned truncated), or would reach the edge of the wedge.
    #[error("{detail}")]
    Domain {
        /// The rectangle solved on.
        rectangle: Rectangle,
        /// The side the contact reaches: `"x_lo"`, `"x_hi"`, `"y"` (both
        /// `|y| = y_half`), or `"edge"` (the rectangle cannot pass the edge).
        side: &'static str,
        /// An `eps` whose rectangle would hold the contact (after rescaling
        /// `b` when the side is `"y"`, see `detail`); NaN when none can.
        suggested_eps: f64,
        /// The full explanation.
        detail: String,
    },
    /// The kernel crate failed (e.g. an aperture it does not support yet).
    #[error("kernel: {0}")]
    Kernel(#[from] KernelError),
}

/// Shorthand result type.
pub type Result<T> = std::result::Result<T, SolverError>;

/// `Ok(value)` when finite and `ok(value)`, else [`SolverError::InvalidInput`].
pub(crate) fn check(
    name: &'static str,
    value: f64,
    range: &str,
    ok: impl Fn(f64) -> bool,
) -> Result<f64> {
    if value.is_finite() && ok(value) {
        Ok(value)
    } else {
        Err(SolverError::InvalidInput {
            name,
            value,
            range: range.to_string(),
        })
    }
}
