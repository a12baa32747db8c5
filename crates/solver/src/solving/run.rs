//! The entry points [`solve`] and [`curve`], and their input checks.

use super::options::SolveOptions;
use super::{domain, rim};
use crate::base::error::{Result, SolverError};
use crate::geometry::grid;
use crate::model::scene::Scene;
use crate::model::units::{PhysicalScene, PhysicalSolution};
use crate::report::Solution;

/// Solve the contact problem of `scene`.
///
/// Every returned solution has a relative complementarity residual
/// <= [`SolveOptions::residual_tol`] (at most [`crate::method::RESIDUAL_TOL`]),
/// checked afresh from the final pressure. With `h: None`, the grid is refined
/// from the coarsest `h` (1/8 for `eps = 1/2`) until at least three grids are
/// solved, the contact is resolved, and the estimate ([`crate::refine`]) of the
/// relative error of `P` (of `delta` under force control:
/// [`crate::Solution::error_estimate`]) is below `tol`; a `tol` that no grid
/// within the memory budget can reach, even at the fastest rate the grids
/// showed, fails early with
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
/// previous point's grids of the same `h` ([`crate::refine::run_from`]): the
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
    opts.check()?;
    if let Some(h) = opts.h {
        if let Err(e) = grid::Grid::new(scene.eps, h) {
            // Too large even on the coarsest grid: the rectangle's fault, not h's.
            if let SolverError::TooLarge { .. } = e {
                super::refine::coarsest_h(scene.eps)?;
            }
            return Err(e);
        }
    }
    // A flat punch's P converges irregularly unless the rim correction holds
    // (crate::solving::rim): refuse a tolerance there rather than promise one.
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

// Here rather than in model/units.rs: solving is a layer above the scene.
impl PhysicalScene {
    /// Convert, solve and convert back.
    pub fn solve(&self, opts: &SolveOptions) -> Result<PhysicalSolution> {
        let scene = self.to_scene()?;
        let sol = crate::solve(&scene, opts).map_err(|e| self.in_si(e))?;
        Ok(self.solution_to_si(&sol))
    }

    /// An error of the dimensionless solve naming a parameter of the load or
    /// rectangle, named instead by the SI key it comes from (`P`, `delta`,
    /// `c`), its dimensionless value kept in the message.
    pub fn in_si(&self, e: SolverError) -> SolverError {
        let SolverError::InvalidInput { name, value, range } = e else {
            return e;
        };
        let (key, si) = match name {
            "force" => ("P", self.force.unwrap_or(f64::NAN)),
            "delta" => ("delta", self.delta.unwrap_or(f64::NAN)),
            "eps" => ("c", self.c),
            _ => return SolverError::InvalidInput { name, value, range },
        };
        SolverError::InvalidInput {
            name: key,
            value: si,
            range: format!("{range} (dimensionless: {name} = {value})"),
        }
    }
}
