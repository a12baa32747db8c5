//! # wedgecontact-solver
//!
//! Discretisation, iterations and equilibrium for the contact of a rigid
//! elliptic punch with a coated elastic wedge (spec sections 4-5): find
//! `q >= 0` on a rectangle `S` holding the contact (the paper's
//! `{|x| <= eps, |y| <= 1}`, or one chosen from the scene) with
//!
//! ```text
//! A q^beta + Int_S K q dS' = g = delta + gamma (lam + x) - A0 x^2 - B0 y^2   where q > 0,
//!            Int_S K q dS' >= g                                             where q = 0,
//! ```
//!
//! `K = 1/R + K_*`; other punch shapes `f` (flat ends, cone, exact sphere,
//! height maps) replace `A0 x^2 + B0 y^2` through [`punch::Profile`]. Nodes every `h`, pressure constant on the `h x h` cell of
//! each node, collocation at the nodes ([`grid`], [`operator`]); Picard, Newton
//! and the bare active-set method ([`method`]); force control ([`equilibrium`]);
//! the choice of `h` from the tolerance ([`refine`]) and of the rectangle
//! from the scene ([`domain`]); the paper's Table 1 ([`table1`]).
//!
//! ```
//! use wedgecontact_solver::{solve, Scene, SolveOptions, Face};
//! // Problem A at 90 degrees (exact mirror kernel), coating A = 0.5
//! let scene = Scene::table1(Face::Sliding, 0.5);
//! let sol = solve(&scene, &SolveOptions { h: Some(0.125), ..Default::default() }).unwrap();
//! assert!((sol.force * 1e3 - 0.891).abs() < 0.03); // paper: 0.891
//! assert!(*sol.residuals.last().unwrap() <= 1e-10);
//! ```

#![warn(missing_docs)]
// Index loops mirror the formulas (node p, line i, frequency f).
#![allow(clippy::needless_range_loop)]

pub mod budget;
pub mod cache;
pub mod domain;
pub mod equilibrium;
pub mod error;
mod fft;
pub mod fit;
pub mod grid;
pub mod memory;
pub mod method;
pub mod operator;
pub mod punch;
pub mod refine;
pub mod rim;
pub mod scene;
pub mod serde_inf;
pub mod solution;
pub mod table1;
pub mod units;

use std::sync::atomic::AtomicBool;
use std::sync::Arc;

pub use domain::Domain;
pub use error::{Result, SolverError};
pub use grid::Rectangle;
pub use method::{Attempt, Method, Scheme, Termination};
pub use punch::{BoundingBox, Profile};
pub use refine::{EstimateRule, Kind};
pub use scene::{Load, Scene};
pub use solution::{ForceValue, Solution, Timings};
pub use wedgecontact_kernel::{wedge::Face, KernelError, Par};

/// Knobs of [`solve`].
#[derive(Debug, Clone)]
pub struct SolveOptions {
    /// Target relative error of `P` when `h` is chosen automatically (default
    /// 1e-4); it also sets the kernel and iteration tolerances ([`budget`]).
    pub tol: f64,
    /// Tolerance of `K_*` relative to `1/(r + x)`, in `(0, 1e-3]`, overriding
    /// the budget's `tol / 100` ([`budget::kernel_tol`]); for experts.
    pub kernel_tol: Option<f64>,
    /// Fixed node spacing, or `None` to refine until the error estimate is below `tol`.
    pub h: Option<f64>,
    /// Iteration method (default [`Method::Auto`]).
    pub method: Method,
    /// Iteration budget of one method run (default 1000).
    pub max_iter: usize,
    /// Thresholds of the methods (default [`method::Params::default`]).
    pub params: method::Params,
    /// Parallelism (results are identical for `Seq` and `Rayon`).
    pub par: Par,
    /// The computational rectangle (default [`Domain::Auto`]).
    pub domain: Domain,
    /// Set to `true` from another thread to stop with [`SolverError::Interrupted`].
    pub cancel: Option<Arc<AtomicBool>>,
    /// Wedges and `K_*` tables built so far (default: a fresh, empty cache;
    /// clones of the options share it, so pass one to reuse across solves).
    pub cache: cache::KernelCache,
}

impl Default for SolveOptions {
    fn default() -> Self {
        SolveOptions {
            tol: 1e-4,
            kernel_tol: None,
            h: None,
            method: Method::Auto,
            max_iter: 1000,
            params: method::Params::default(),
            par: Par::Rayon,
            domain: Domain::Auto,
            cancel: None,
            cache: cache::KernelCache::new(),
        }
    }
}

impl SolveOptions {
    /// The kernel tolerance used: `kernel_tol`, or the budget's share of `tol`.
    pub fn kernel_tol(&self) -> f64 {
        self.kernel_tol
            .unwrap_or_else(|| budget::kernel_tol(self.tol))
    }

    /// The relative residual every iteration must reach (the budget's share of `tol`).
    pub fn residual_tol(&self) -> f64 {
        budget::residual_tol(self.tol)
    }

    /// The run control of one method run under these options.
    pub fn control(&self) -> method::Control {
        method::Control {
            max_iter: self.max_iter,
            residual_tol: self.residual_tol(),
            par: self.par,
            cancel: self.cancel.clone(),
        }
    }
}

/// Solve the contact problem of `scene`.
///
/// Every returned solution has a relative complementarity residual
/// <= [`SolveOptions::residual_tol`] (at most [`method::RESIDUAL_TOL`]),
/// checked afresh from the final pressure. With `h: None`, the grid is refined
/// from the coarsest `h` (1/8 for `eps = 1/2`) until at least three grids are
/// solved and the estimate of the relative error of `P` ([`refine`]) is below
/// `tol`; a `tol` no grid within the memory budget can reach fails early with
/// [`SolverError::Unreachable`], carrying the best solution. With `h: Some(h)`
/// up to two coarser grids `4 h, 2 h`, none coarser than the refinement's first
/// grid, give `error_estimate` (NaN when there is none).
/// The rectangle is chosen as `opts.domain` says ([`domain`]); a solution
/// is only returned when no boundary node of it carries pressure
/// ([`SolverError::Domain`] otherwise).
pub fn solve(scene: &Scene, opts: &SolveOptions) -> Result<Solution> {
    check(scene, opts)?;
    domain::solve(scene, opts)
}

/// Solve `scenes` in order (the points of a force-indentation curve), as
/// [`solve`] would each. With `warm`, each point's grids start from the
/// previous point's grids of the same `h` ([`refine::run_from`]): the
/// iteration starts nearer the solution and, under force control, the outer
/// solve nearer its `delta`; the results meet the same tolerances as cold
/// solves. Stops at the first point that fails: the solutions before it and
/// its error.
///
/// ```
/// use wedgecontact_solver::{curve, Load, Scene, SolveOptions, Face};
/// let scenes: Vec<Scene> = [0.02, 0.03]
///     .iter()
///     .map(|&delta| Scene { load: Load::Displacement { delta, gamma: 0.0 }, ..Scene::table1(Face::Sliding, 0.5) })
///     .collect();
/// let opts = SolveOptions { h: Some(0.125), ..Default::default() };
/// let (sols, err) = curve(&scenes, &opts, true);
/// assert!(err.is_none() && sols.len() == 2 && sols[1].force > sols[0].force);
/// ```
pub fn curve(
    scenes: &[Scene],
    opts: &SolveOptions,
    warm: bool,
) -> (Vec<Solution>, Option<SolverError>) {
    let mut sols = Vec::with_capacity(scenes.len());
    let (mut prev, mut levels) = (Vec::new(), Vec::new());
    for scene in scenes {
        let sol = check(scene, opts).and_then(|()| {
            let start = if warm { prev.as_slice() } else { &[] };
            domain::solve_from(scene, opts, start, &mut levels)
        });
        match sol {
            Ok(s) => sols.push(s),
            Err(e) => return (sols, Some(e)),
        }
        std::mem::swap(&mut prev, &mut levels);
    }
    (sols, None)
}

/// The input checks of [`solve`].
fn check(scene: &Scene, opts: &SolveOptions) -> Result<()> {
    scene.validate()?;
    error::check("tol", opts.tol, "finite and in (0, 1)", |t| {
        t > 0.0 && t < 1.0
    })?;
    if let Some(k) = opts.kernel_tol {
        error::check("kernel_tol", k, "finite and in (0, 1e-3]", |t| {
            t > 0.0 && t <= budget::KERNEL_TOL_MAX
        })?;
    }
    if opts.max_iter == 0 {
        return Err(SolverError::InvalidInput {
            name: "max_iter",
            value: 0.0,
            range: ">= 1".into(),
        });
    }
    if let Some(h) = opts.h {
        if let Err(e) = grid::Grid::new(scene.eps, h) {
            // Too large even on the coarsest grid: the rectangle's fault, not h's.
            if let SolverError::TooLarge { .. } = e {
                refine::coarsest_h(scene.eps)?;
            }
            return Err(e);
        }
    }
    // A flat punch's P converges irregularly unless the rim correction holds
    // (crate::rim): refuse a tolerance there rather than promise one.
    if let (Some(p), None) = (&scene.punch, opts.h) {
        if p.is_flat() {
            if let Err(why) = rim::applies(scene) {
                return Err(SolverError::Unsupported {
                    what: format!(
                        "a solve to tol = {:e} with h chosen automatically",
                        opts.tol
                    ),
                    scene: "this flat punch",
                    why: format!(
                        "{why}, so the rim correction does not hold, P(h) converges \
                         irregularly and no error estimate would be reliable"
                    ),
                    instead:
                        "pass a fixed node spacing h (the solution then has no error estimate)",
                });
            }
        }
    }
    Ok(())
}
