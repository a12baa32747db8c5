//! The error budget: how the solve's `tol` (relative error of `P`) is split
//! between the discretisation, the kernel `K_*` and the iteration.
//!
//! * Kernel: `K_*` to `tol / 100` relative to `1/(r + x)` ([`kernel_tol`]),
//!   clipped to `[1e-12, 1e-3]`. An absolute error `e / (r + x)` in `K_*`
//!   perturbs every matrix entry by at most `e` times its `1/R` part
//!   (`R <= r + x`), so it moves `P` by about `e` relative: 1 % of `tol`.
//! * Iteration: relative complementarity residual `min(1e-10, tol / 1000)`
//!   ([`residual_tol`]). A residual `r` (relative to `max g`) is a
//!   displacement misfit of `r max g`, which moves `P` by about `1.5 r`
//!   relative (Hertz: `P ~ delta^1.5`). The floor 1e-10 is cheap (Newton
//!   converges quadratically) and keeps force control's root finding on `P`
//!   (to 1e-9) well posed.
//! * Discretisation: the rest, about 99 % of `tol`; it is what
//!   [`crate::solving::refine`] estimates and drives below `tol`.
//!
//! ```
//! use wedgecontact_solver::budget::{kernel_tol, residual_tol};
//! assert_eq!(kernel_tol(1e-4), 1e-6);
//! assert_eq!(residual_tol(1e-4), 1e-10);
//! assert!((residual_tol(1e-8) - 1e-11).abs() < 1e-25);
//! ```

/// Relative residual of the complementarity problem every result reaches at
/// least (tighter for very small `tol`: [`residual_tol`]).
pub const RESIDUAL_TOL: f64 = 1e-10;

// Here rather than beside the enum: parsing fails with a SolverError, a layer above the report.

/// Loosest kernel tolerance accepted (also the largest `kernel_tol` option).
pub const KERNEL_TOL_MAX: f64 = 1e-3;
/// Tightest kernel tolerance the budget asks for.
pub const KERNEL_TOL_MIN: f64 = 1e-12;

/// Kernel tolerance (relative to `1/(r + x)`) for a solve to `tol`.
pub fn kernel_tol(tol: f64) -> f64 {
    (tol / 100.0).clamp(KERNEL_TOL_MIN, KERNEL_TOL_MAX)
}

/// Relative residual the iteration must reach for a solve to `tol`.
pub fn residual_tol(tol: f64) -> f64 {
    RESIDUAL_TOL.min(tol / 1000.0).max(1e-13)
}
