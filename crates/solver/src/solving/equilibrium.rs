//! Equilibrium of the punch (2.2): force `P = Int q dS` and moment
//! `Int x q dS` on one grid, and force control (solve for `delta`, and for
//! `gamma` when the centre is given). A bare scene carries the force as a
//! constraint of its active-set method (one solve gives `delta`); a coated
//! one (or a bare one whose constrained run fails) searches `delta` by a
//! bracketed secant.

use std::time::Instant;

use crate::base::error::{Result, SolverError};
use crate::geometry::grid::{self, Grid};
use crate::method::{auto, friction, newton, Attempt, Method, Problem, Scheme, Termination};
use crate::model::scene::{Load, Scene};
use crate::operator::Operator;
use crate::report::solution::{Products, Timings};
use crate::solving::SolveOptions;

/// Relative accuracy of `P` (and of the centre, relative to `eps`) under force control.
const FORCE_TOL: f64 = 1e-9;
/// Outer steps allowed for each force-control unknown.
const MAX_OUTER: usize = 100;

/// `(P, Int x q dS)` of the nodal pressure `q` (constant on `h x h` cells).
///
/// ```
/// use wedgecontact_solver::{equilibrium::moments, grid::Grid};
/// let g = Grid::new(0.5, 0.5).unwrap();
/// let mut q = vec![0.0; g.len()];
/// q[1 * g.nx + 2] = 4.0; // node (x, y) = (0.5, -0.5)
/// assert_eq!(moments(&g, &q), (1.0, 0.5));
/// ```
pub fn moments(grid: &Grid, q: &[f64]) -> (f64, f64) {
    let mut p = 0.0;
    let mut mx = 0.0;
    for (idx, &v) in q.iter().enumerate() {
        p += v;
        mx += grid.x[idx % grid.nx] * v;
    }
    let cell = grid.h * grid.h;
    (p * cell, mx * cell)
}

/// A converged solution on one grid.
#[derive(Debug, Clone)]
pub struct GridSolution {
    /// The grid.
    pub grid: Grid,
    /// Nodal pressure.
    pub q: Vec<f64>,
    /// Indentation.
    pub delta: f64,
    /// Rotation.
    pub gamma: f64,
    /// `P`.
    pub force: f64,
    /// `Int x q / P` (0 without contact).
    pub offset: f64,
    /// Iterations, all inner solves.
    pub iterations: usize,
    /// Residual history of the last inner solve.
    pub residuals: Vec<f64>,
    /// Method of the last inner solve.
    pub method: Method,
    /// Attempts of the last inner solve.
    pub attempts: Vec<Attempt>,
    /// Inner solves on this grid (more than one under force control).
    pub solves: usize,
    /// Kernel, assembly and iteration time.
    pub timings: Timings,
    /// The rim correction `sqrt(A / A_h)` of a flat punch ([`crate::solving::rim`]),
    /// already applied to `force` (to `delta` under force control); `None`
    /// when it does not apply.
    pub rim_factor: Option<f64>,
    /// The operator's products on this grid (all inner solves).
    pub products: Products,
}

/// Start values carried from a coarser grid.
#[derive(Debug, Clone, Copy)]
pub struct Warm<'a> {
    /// The coarser grid.
    pub grid: &'a Grid,
    /// Its pressure.
    pub q: &'a [f64],
    /// Its indentation.
    pub delta: f64,
    /// Its rotation.
    pub gamma: f64,
}

/// One inner solve at `(delta, gamma)`.
struct Eval {
    q: Vec<f64>,
    force: f64,
    moment: f64,
    choice: auto::Choice,
}

struct Inner<'a> {
    scene: &'a Scene,
    op: Operator,
    /// Nodes on the punch's base (`None`: every node, as for the paraboloid).
    mask: Option<Vec<bool>>,
    opts: &'a SolveOptions,
    iterations: usize,
    solves: usize,
    seconds: f64,
}

impl Inner<'_> {
    /// `g` at the nodes; off the punch's base (`g = -inf`, masked) it is set
    /// to 0, a value the methods never use.
    fn gap(&self, delta: f64, gamma: f64) -> Vec<f64> {
        let grid = self.op.grid();
        (0..grid.len())
            .map(|p| {
                let g = self
                    .scene
                    .gap(delta, gamma, grid.x[p % grid.nx], grid.y[p / grid.nx]);
                if g == f64::NEG_INFINITY {
                    0.0
                } else {
                    g
                }
            })
            .collect()
    }

    /// True when `g` and the base are even in y bit for bit (a centred
    /// punch on a grid symmetric about `y = 0`) and `C` commutes with the mirror.
    fn is_even(&self, g: &[f64]) -> bool {
        let grid = self.op.grid();
        let (nx, ny) = (grid.nx, grid.ny);
        self.op.is_symmetric()
            && grid::is_even_in_y(g, nx, ny)
            && self
                .mask
                .as_deref()
                .is_none_or(|m| grid::is_even_in_y(m, nx, ny))
    }

    /// The discrete problem for right-hand side `g` on this grid.
    fn problem<'a>(&'a self, g: &'a [f64]) -> Problem<'a> {
        Problem {
            op: &self.op,
            g,
            mask: self.mask.as_deref(),
            compliance: self.scene.compliance,
            beta: self.scene.beta,
        }
    }

    fn eval(&mut self, delta: f64, gamma: f64, q0: Option<&[f64]>) -> Result<Eval> {
        let t = Instant::now();
        let g = self.gap(delta, gamma);
        let prob = self.problem(&g);
        // A warm start carried from a coarser grid is even only to rounding:
        // made even where the problem is, so the products keep the mirror path.
        let mut even_start;
        let q0 = match q0 {
            Some(q) if self.is_even(&g) => {
                let grid = self.op.grid();
                even_start = q.to_vec();
                grid::mirror_mean(&mut even_start, grid.nx, grid.ny);
                Some(&even_start[..])
            }
            q => q,
        };
        let run = if self.op.is_symmetric() {
            auto::solve
        } else {
            friction::solve
        };
        let choice = run(
            &prob,
            &self.opts.control(),
            &self.opts.params,
            self.opts.method,
            q0,
        );
        self.seconds += t.elapsed().as_secs_f64();
        let choice = choice?;
        self.iterations += choice.outcome.iterations;
        self.solves += 1;
        let q = choice.outcome.q.clone();
        let (force, moment) = moments(self.op.grid(), &q);
        Ok(Eval {
            q,
            force,
            moment,
            choice,
        })
    }

    /// [`Self::eval`] from the start `q0`; when that fails to converge (a
    /// start far from the solution can leave coated Newton stagnant), again
    /// from the method's own cold start. A failed run is never returned, and
    /// its iterations are counted.
    fn eval_or_cold(&mut self, delta: f64, gamma: f64, q0: Option<&[f64]>) -> Result<Eval> {
        match self.eval(delta, gamma, q0) {
            Err(SolverError::Convergence { iterations, .. }) if q0.is_some() => {
                self.iterations += iterations;
                self.eval(delta, gamma, None)
            }
            other => other,
        }
    }

    /// A bare scene under force control in one solve: the active-set method
    /// with `sum q` held at the force ([`newton::run_force`]), `delta` its
    /// multiplier. The start is `q0`, else the pressure `max(g(guess), 0)`
    /// (`guess` defaults to `dc + 0.05`). A run that does not converge is
    /// an error (with its iterations) and is never returned.
    fn force_direct(
        &mut self,
        force: f64,
        gamma: f64,
        guess: Option<f64>,
        q0: Option<&[f64]>,
    ) -> Result<(f64, Eval)> {
        let t = Instant::now();
        let g0 = self.gap(0.0, gamma);
        let prob = self.problem(&g0);
        let start: Vec<f64> = match q0 {
            Some(q) => q.to_vec(),
            None => {
                let d = guess.unwrap_or(0.05 - prob.g_max());
                g0.iter().map(|g| (g + d).max(0.0)).collect()
            }
        };
        let cell = self.op.grid().h * self.op.grid().h;
        let ctl = self.opts.control();
        let run = if self.op.is_symmetric() {
            newton::run_force
        } else {
            friction::run_force
        };
        let run = run(&prob, &ctl, &self.opts.params, &start, force / cell);
        self.seconds += t.elapsed().as_secs_f64();
        let (out, delta) = run?;
        let attempt = Attempt {
            method: Scheme::ActiveSet,
            termination: out.termination,
            iterations: out.iterations,
            residual: out.residuals.last().copied().unwrap_or(f64::INFINITY),
            contraction: None,
            h: self.op.grid().h,
        };
        self.iterations += out.iterations;
        if out.termination != Termination::Converged {
            return Err(SolverError::Convergence {
                method: attempt.describe(),
                iterations: out.iterations,
                residual: attempt.residual,
                hint: "force-controlled active set".into(),
                attempts: vec![attempt],
            });
        }
        self.solves += 1;
        let q = out.q.clone();
        let (force, moment) = moments(self.op.grid(), &q);
        let choice = auto::Choice {
            outcome: out,
            attempts: vec![attempt],
        };
        Ok((
            delta,
            Eval {
                q,
                force,
                moment,
                choice,
            },
        ))
    }

    /// Whether `P(delta)` is a Hertz power law, `P ~ (delta - dc)^(3/2)`: a
    /// bare paraboloid (the half-space exactly, the wedge to leading order).
    /// Coated scenes (`q ~ (g / A)^(1/beta)` for a soft coating) and other
    /// punch shapes follow no such law.
    fn hertzian(&self) -> bool {
        self.scene.compliance <= 0.0
            && self
                .scene
                .punch
                .as_ref()
                .is_none_or(|p| matches!(p, crate::geometry::punch::Profile::Paraboloid { .. }))
    }

    /// `delta` with `P(delta) = force` at fixed `gamma`: a root of
    /// `phi = P^(2/3) - force^(2/3)`, always inside a bracket `lo < delta <
    /// hi` (`lo` starts at the first contact `dc`, where `P = 0`). Each step is
    /// the secant through the last two points when it falls inside the bracket,
    /// else Illinois regula falsi. Before an upper end is known, the secant
    /// from `dc` is the Hertz step (`phi` is linear in `delta` for `P ~ (delta
    /// - dc)^(3/2)`); where that law does not hold ([`Self::hertzian`]) the
    /// step at most doubles `delta - dc`.
    ///
    /// Warm starts: for a Hertzian scene, `q` extrapolated linearly in `delta`
    /// from the last two solves (on a fixed contact set `q` is affine in
    /// `delta`), or scaled by `sqrt((delta - dc) / (delta_b - dc))` from one;
    /// otherwise the last solve's `q`. A warm start that fails falls back to a
    /// cold start ([`Self::eval_or_cold`]).
    fn delta_for_force(
        &mut self,
        force: f64,
        gamma: f64,
        guess: Option<f64>,
        q0: Option<&[f64]>,
    ) -> Result<(f64, Eval)> {
        // A bare scene needs no search on delta: one force-controlled solve
        // (the search below remains its fallback).
        if self.scene.compliance <= 0.0 && self.opts.method != Method::Picard && force > 0.0 {
            match self.force_direct(force, gamma, guess, q0) {
                Err(SolverError::Convergence { .. }) => {}
                other => return other,
            }
        }
        let target = force.powf(2.0 / 3.0);
        let phi = |p: f64| p.powf(2.0 / 3.0) - target;
        let done = |p: f64| (p / force - 1.0).abs() <= FORCE_TOL;
        let hertz = self.hertzian();
        // Contact starts at delta = dc: below it P = 0 exactly.
        let g0 = self.gap(0.0, gamma);
        let dc = -self.problem(&g0).g_max();
        // Bracket ends (delta, phi): phi(lo) < 0 < phi(hi).
        let mut lo: (f64, f64) = (dc, phi(0.0));
        let mut hi: Option<(f64, f64)> = None;
        // Illinois: which end moved last (-1 lo, 1 hi).
        let mut side = 0;
        // The last two solves (delta, phi, q), newest last.
        let mut prev: Option<(f64, f64, Vec<f64>)> = None;
        let mut last: Option<(f64, f64, Vec<f64>)> = None;
        let mut d = dc + guess.map_or(0.05, |g| (g - dc).max(1e-6));
        // The smallest relative miss of the force so far (the failure's residual).
        let mut miss = f64::INFINITY;
        for _ in 0..MAX_OUTER {
            let warm: Option<Vec<f64>> = match (&prev, &last) {
                (Some((da, _, qa)), Some((db, _, qb))) if hertz && db != da => {
                    let t = (d - db) / (db - da);
                    Some(
                        qa.iter()
                            .zip(qb)
                            .map(|(a, b)| (b + t * (b - a)).max(0.0))
                            .collect(),
                    )
                }
                (_, Some((db, _, qb))) if hertz => {
                    let s = ((d - dc) / (db - dc)).max(0.0).sqrt();
                    Some(qb.iter().map(|b| s * b).collect())
                }
                (_, Some((_, _, qb))) => Some(qb.clone()),
                _ => q0.map(<[f64]>::to_vec),
            };
            let e = self.eval_or_cold(d, gamma, warm.as_deref())?;
            let f = phi(e.force);
            if done(e.force) {
                return Ok((d, e));
            }
            miss = miss.min((e.force / force - 1.0).abs());
            if f < 0.0 {
                if side == -1 {
                    if let Some(h) = hi.as_mut() {
                        h.1 *= 0.5;
                    }
                }
                (lo, side) = ((d, f), -1);
            } else {
                if side == 1 {
                    lo.1 *= 0.5;
                }
                (hi, side) = (Some((d, f)), 1);
            }
            if let Some((dh, _)) = hi {
                if dh - lo.0 <= 1e-15 * dh.abs().max(lo.0.abs()) {
                    // The bracket on delta is down to rounding, yet P misses
                    // FORCE_TOL: the inner iteration's tolerance (relative to
                    // the gap's range over the rectangle) is coarser than
                    // this load. Such a P is never returned as the answer.
                    return Err(SolverError::Convergence {
                        method: "force control (delta)".into(),
                        iterations: self.iterations,
                        residual: (e.force / force - 1.0).abs(),
                        hint: format!(
                            "delta is pinned to rounding, but P misses the given force by {:.1e} \
                             relative (promised {FORCE_TOL:.0e}): the load is small against the gap's \
                             range over the rectangle; use displacement control, or a punch and \
                             rectangle of the contact's size",
                            (e.force / force - 1.0).abs()
                        ),
                        attempts: Vec::new(),
                    });
                }
            }
            prev = last.take();
            last = Some((d, f, e.q));
            let secant = match (&prev, &last) {
                (Some((da, fa, _)), Some((db, fb, _))) if fb != fa => {
                    db - fb * (db - da) / (fb - fa)
                }
                // One point in contact: the secant from (dc, -force^(2/3)).
                (_, Some((db, fb, _))) if e.force > 0.0 => dc + (db - dc) * target / (fb + target),
                _ => f64::NAN,
            };
            d = match hi {
                Some((dh, fh)) => {
                    if secant.is_finite() && secant > lo.0 && secant < dh {
                        secant
                    } else {
                        lo.0 - lo.1 * (dh - lo.0) / (fh - lo.1)
                    }
                }
                // No upper end yet: move up, by the secant if it does (at
                // most doubling delta - dc unless Hertzian), else doubling.
                None => {
                    let double = dc + 2.0 * (d - dc);
                    if secant.is_finite() && secant > d && (hertz || secant < double) {
                        secant
                    } else {
                        double
                    }
                }
            };
        }
        Err(self.outer_failure("delta", MAX_OUTER, miss))
    }

    /// Recompute the residual of `q` from scratch, whatever produced it.
    fn verify(&self, delta: f64, gamma: f64, q: &[f64]) -> Result<()> {
        let g = self.gap(delta, gamma);
        let prob = self.problem(&g);
        let r = prob.residual(q, &self.op.mul(q, self.opts.par));
        if r <= self.opts.residual_tol() {
            Ok(())
        } else {
            Err(SolverError::Convergence {
                method: "final check".into(),
                iterations: self.iterations,
                residual: r,
                hint: "the recomputed residual exceeds the tolerance".into(),
                attempts: Vec::new(),
            })
        }
    }

    /// The outer loop on `what` ran `steps` solves without meeting its target;
    /// `miss` is the closest it came (relative: `|P/force - 1|` for delta,
    /// `|H - center| / eps` for gamma).
    fn outer_failure(&self, what: &str, steps: usize, miss: f64) -> SolverError {
        SolverError::Convergence {
            method: format!("force control ({what})"),
            iterations: steps,
            residual: miss,
            hint: "check that the force and centre are reachable inside the rectangle".into(),
            attempts: Vec::new(),
        }
    }
}

/// The nodes of `grid` on the base of `scene`'s punch, or `None` when every
/// node is (no bounded base there); an error when the base holds no node.
pub fn base_mask(scene: &Scene, grid: &Grid) -> Result<Option<Vec<bool>>> {
    let mask: Vec<bool> = (0..grid.len())
        .map(|p| scene.gap(0.0, 0.0, grid.x[p % grid.nx], grid.y[p / grid.nx]) > f64::NEG_INFINITY)
        .collect();
    if mask.iter().all(|&m| m) {
        return Ok(None);
    }
    if !mask.iter().any(|&m| m) {
        return Err(SolverError::InvalidInput {
            name: "h",
            value: grid.h,
            range: "small enough that the punch's base holds a node".into(),
        });
    }
    Ok(Some(mask))
}

/// Solve `scene` on `grid`, warm-started from `warm`.
pub fn solve_grid(
    scene: &Scene,
    grid: &Grid,
    opts: &SolveOptions,
    warm: Option<Warm>,
) -> Result<GridSolution> {
    let mask = base_mask(scene, grid)?;
    let op = Operator::with_kernel_tol(scene, grid, opts.par, opts.kernel_tol(), &opts.cache)?;
    let (kernel, assembly) = (op.kernel_seconds, op.assembly_seconds);
    let mut inner = Inner {
        scene,
        op,
        mask,
        opts,
        iterations: 0,
        solves: 0,
        seconds: 0.0,
    };
    let q0 = warm.map(|w| grid.transfer(w.grid, w.q));
    let (delta, gamma, e) = match scene.load {
        Load::Displacement { delta, gamma } => {
            let e = inner.eval(delta, gamma, q0.as_deref())?;
            (delta, gamma, e)
        }
        Load::Force {
            force,
            center: None,
        } => {
            let (d, e) = inner.delta_for_force(force, 0.0, warm.map(|w| w.delta), q0.as_deref())?;
            (d, 0.0, e)
        }
        Load::Force {
            force,
            center: Some(c),
        } => {
            // Secant on gamma for the offset Int x q / P; for a paraboloid on a
            // half-space the apex, and so the offset, moves by gamma / (2 A0).
            let target = c - scene.mid();
            let offset = |e: &Eval| e.moment / e.force;
            let g0 = warm.map_or(0.0, |w| w.gamma);
            let (mut d0, mut e0) =
                inner.delta_for_force(force, g0, warm.map(|w| w.delta), q0.as_deref())?;
            let mut gam0 = g0;
            let slope_guess = 2.0 * scene.a0.max(0.1);
            let mut gam1 = g0 + slope_guess * (target - offset(&e0));
            let mut found = None;
            let mut miss = f64::INFINITY;
            for _ in 0..MAX_OUTER {
                miss = miss.min((offset(&e0) - target).abs() / scene.eps);
                if (offset(&e0) - target).abs() <= FORCE_TOL * scene.eps {
                    found = Some((d0, gam0, e0));
                    break;
                }
                let (d1, e1) = inner.delta_for_force(force, gam1, Some(d0), Some(&e0.q))?;
                let (o0, o1) = (offset(&e0), offset(&e1));
                let gam2 = if o1 != o0 {
                    gam1 - (o1 - target) * (gam1 - gam0) / (o1 - o0)
                } else {
                    gam1 + slope_guess * (target - o1)
                };
                (d0, gam0, e0) = (d1, gam1, e1);
                gam1 = gam2;
            }
            let Some(found) = found else {
                return Err(inner.outer_failure("gamma", MAX_OUTER, miss));
            };
            found
        }
    };
    inner.verify(delta, gamma, &e.q)?;
    let rim_factor = inner
        .mask
        .as_deref()
        .and_then(|m| crate::solving::rim::factor(scene, grid, m, &e.q));
    let (force, delta) = match (rim_factor, scene.load) {
        (Some(f), Load::Displacement { .. }) => (e.force * f, delta),
        (Some(f), Load::Force { .. }) => (e.force, delta / f),
        (None, _) => (e.force, delta),
    };
    let method = e.choice.method();
    Ok(GridSolution {
        grid: grid.clone(),
        offset: if e.force > 0.0 {
            e.moment / e.force
        } else {
            0.0
        },
        force,
        q: e.q,
        delta,
        gamma,
        iterations: inner.iterations,
        residuals: e.choice.outcome.residuals,
        method,
        attempts: e.choice.attempts,
        solves: inner.solves,
        timings: Timings {
            kernel,
            assembly,
            iteration: inner.seconds,
            total: 0.0,
        },
        rim_factor,
        products: {
            let (general, mirror) = inner.op.mirror_products();
            Products {
                total: general + mirror,
                mirror,
                skipped_columns: inner.op.skipped_columns(),
            }
        },
    })
}
