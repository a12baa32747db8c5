//! Identify the coating `(A, beta)` from a measured force-indentation curve.
//!
//! Data: indentations `delta_k` and forces `P_k`, `k = 1..m`, and the
//! geometry of a scene. The model force `P(delta; A, beta) = h^2 sum_p q_p`
//! is that of the discrete problem on one grid ([`crate::method`]). The fit
//! minimises the weighted sum of squares of the relative (log) residuals
//!
//! ```text
//! r_k = ln P(delta_k; A, beta) - ln P_k,     min sum_k w_k r_k^2
//! ```
//!
//! over `theta = (ln A, beta)` (or one of them) by Levenberg-Marquardt.
//!
//! **Sensitivities** by implicit differentiation of `A q^beta + C q = g` on
//! the active set `{q > 0}` (elsewhere `q = 0` stays 0 to first order, since
//! `q ~ v^(1/beta)` leaves zero with zero slope):
//!
//! ```text
//! (C_AA + D) dq/dA    = -q^beta,           D = diag(A beta q^(beta - 1)),
//! (C_AA + D) dq/dbeta = -A q^beta ln q,    dP/d. = h^2 sum dq/d.
//! ```
//!
//! `C_AA + D` is the SPD matrix of the coated Newton step
//! ([`crate::method::newton`]); it is solved by the same preconditioned CG.
//!
//! **Covariance** `s^2 (J^T W J)^-1` with `s^2 = sum w r^2 / (m - n)` in
//! `(ln A, beta)`, mapped to `(A, beta)`. **Grid**: `h` given (fitted first on
//! `2 h`, which also gives the error estimate), or `h0, h0/2, ...` until the
//! Richardson estimate of the relative error of the fitted forces is below `tol`.
//!
//! **Warm starts**: the first solve at `delta_k` starts from the pressure at
//! `delta_(k-1)`; later solves from the last accepted pressure at `delta_k`
//! moved by its sensitivities (first-order predictor); a finer grid from the
//! coarser grid's pressures.
//!
//! ```
//! use wedgecontact_solver::fit::{fit_coating, FitOptions};
//! use wedgecontact_solver::{solve, Face, Load, Scene, SolveOptions};
//! // Data from the model itself at A = 0.4, beta = 0.45 (Problem A, h = 1/8).
//! let mut truth = Scene::table1(Face::Sliding, 0.4);
//! truth.beta = 0.45;
//! let deltas = [0.02, 0.03, 0.04, 0.05];
//! let forces: Vec<f64> = deltas.iter().map(|&delta| {
//!     let s = Scene { load: Load::Displacement { delta, gamma: 0.0 }, ..truth.clone() };
//!     solve(&s, &SolveOptions { h: Some(0.125), ..Default::default() }).unwrap().force
//! }).collect();
//! // Start from the paper's A = 0.3, beta = 0.4.
//! let mut opts = FitOptions::default();
//! opts.solve.h = Some(0.125);
//! let fit = fit_coating(&Scene::table1(Face::Sliding, 0.3), &deltas, &forces, &opts).unwrap();
//! assert!((fit.compliance - 0.4).abs() < 1e-4 && (fit.beta - 0.45).abs() < 1e-4);
//! ```
//!
//! Files, bottom to top: the API types (`api.rs`), the sensitivities
//! (`sensitivities.rs`), the checks of the data and of identifiability
//! (`checks.rs`), one grid with its warm starts (`level.rs`),
//! Levenberg-Marquardt on a grid (`lm.rs`), the fit over the grids
//! (`coating.rs`) and its SI form (`physical.rs`).

mod api;
mod checks;
mod coating;
mod level;
mod lm;
mod physical;
mod sensitivities;

pub use api::{CoatingFit, FitError, FitOptions, Param, BETA_RANGE, COMPLIANCE_RANGE};
pub use coating::fit_coating;
pub use physical::{fit_coating_physical, PhysicalCoatingFit};
pub use sensitivities::{sensitivities, Sensitivities};
