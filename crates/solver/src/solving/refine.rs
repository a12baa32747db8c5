//! Tolerance-driven choice of `h`, and the error estimate of `P`.
//!
//! Grids `h0, h0/2, h0/4, ...` are solved in turn, each warm-started from the
//! last; `P_k` is the force on grid `k`, `d_k = P_k - P_{k-1}`. The estimate
//! of the relative error of the finest `P` ([`estimate`]) follows from theory
//! and the last two differences:
//!
//! * Theory bounds the order. The coated pressure is smooth on the scale of
//!   the coating's boundary layer at the contact edge ([`edge_layer`]), and `P`
//!   converges like `h^2` (midpoint cells) once `h` resolves that layer; a
//!   layer much thinner than `h` (a stiff coating, `A -> 0`) leaves the bare
//!   edge on that grid, and the order falls continuously to the bare 1.5
//!   ([`Kind::order_at`]). The bare pressure has a square-root edge: the
//!   cells cut by the contact boundary give an error like `h^1.5` whose
//!   coefficient depends on where the boundary falls between the nodes, so it
//!   changes from grid to grid and may change sign. Measured: bare `P(h)` is
//!   often pre-asymptotic down to `h = 1/32`, with near-constant or alternating
//!   differences, so no fitted order can be trusted there.
//! * `d_{k-1}, d_k` of the same sign: observed order `p = log2(d_{k-1} / d_k)`,
//!   clipped to `[P_MIN, theory]` (a faster observed decay is luck, not a rate;
//!   below `P_MIN` the sequence is not yet asymptotic), and the estimate is the
//!   tail of the geometric series of ratio `2^-p` started from the larger of
//!   `|d_k|` and `|d_{k-1}| 2^-p`, times [`SAFETY`] for the higher-order terms:
//!   `SAFETY max(|d_k|, |d_{k-1}| 2^-p) / (2^p - 1)`. The
//!   second term keeps one difference made small by cancellation from ending
//!   the refinement.
//! * Opposite signs (the error oscillates about the limit, or `P_{k-1}` is an
//!   extremum of the sequence): `max(|d_{k-1}|, |d_k|)`, the larger of the two
//!   differences unscaled (the error of `P_k` is at most the swing around it).
//! * One difference (two grids): `|d_k|`, which bounds the tail for any order `>= 1`.
//! * A flat punch ([`Kind::Flat`]): the values are the rim-corrected forces of
//!   [`crate::solving::rim`], first order (theory 1); when a grid's correction does not
//!   apply there is no estimate (NaN), and a tolerance cannot be promised.
//!
//! The refinement stops at the first grid with at least [`MIN_GRIDS`] grids
//! solved, the coarsest of the last three resolving the contact
//! ([`RESOLVED_CELLS`]), and the estimate below `tol`. The returned `P` is the finest grid's
//! ([`ForceValue::FinestGrid`]), consistent with the returned pressure. Before
//! each finer grid, the grids still needed are predicted from the estimate
//! falling at the fastest rate it can: when the grid that
//! would reach `tol` (or the next one) exceeds the memory budget, the solve
//! stops at once with [`SolverError::Unreachable`] and the best solution so far.
//! The prediction assumes the fastest of theory's order and the measured
//! rates, and is made only for a resolved contact: until then the refinement
//! goes on while the next grid fits.
//!
//! What the estimate is of: under displacement control the relative error of
//! `P` (the rim-corrected `P` of a flat punch); under force control, where `P`
//! is given, the relative error of `delta`.

use std::time::Instant;

use serde::Serialize;

use crate::base::error::{Result, SolverError};
use crate::geometry::grid::Grid;
use crate::model::scene::{Load, Scene};
use crate::operator::Operator;
use crate::report::solution::{ForceValue, Solution, Timings};
use crate::solving::equilibrium::{solve_grid, GridSolution, Warm};
use crate::solving::SolveOptions;

// Plain report data, below every layer; its public path stays here.
pub use crate::report::EstimateRule;

/// Grids solved before a tolerance-driven refinement may stop.
pub const MIN_GRIDS: usize = 3;
/// Smallest order the estimate extrapolates with (pre-asymptotic below).
pub const P_MIN: f64 = 0.5;
/// Factor on an extrapolated tail (rules `Fitted`, `Clipped`,
/// `Preasymptotic`): the geometric tail is exact only for a pure power of `h`;
/// the higher-order terms left it at 0.83 and 0.96 of the actual error on
/// Hertz's scene coated with `A = 1` and `0.3` at `h = 1/64` (references on
/// grids four times finer).
pub const SAFETY: f64 = 1.25;

/// Kind of scene, for the theoretical convergence order of `P`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Kind {
    /// `A = 0`: square-root pressure edge, `P` converges like `h^1.5`.
    Bare,
    /// `A > 0`: smooth pressure, `P` converges like `h^2`.
    Coated,
    /// A flat punch: square-root rim on the base's edge; the rim-corrected
    /// `P` ([`crate::solving::rim`]) converges like `h`.
    Flat,
}

impl Kind {
    /// The kind of `scene`.
    pub fn of(scene: &Scene) -> Kind {
        if scene.punch.as_ref().is_some_and(|p| p.is_flat()) {
            Kind::Flat
        } else if scene.compliance > 0.0 {
            Kind::Coated
        } else {
            Kind::Bare
        }
    }

    /// The order theory allows once the grid resolves the pressure's edge:
    /// 1.5 (bare), 2 (coated), 1 (flat).
    pub fn theory_order(self) -> f64 {
        match self {
            Kind::Flat => 1.0,
            Kind::Bare => 1.5,
            Kind::Coated => 2.0,
        }
    }

    /// The order theory allows on spacing `h` when the coating's boundary
    /// layer at the contact edge is `layer` wide ([`edge_layer`]): a layer
    /// much thinner than `h` leaves the bare square-root edge (1.5), one much
    /// wider smooths it (2), continuously in between:
    /// `1.5 + 0.5 x^2 / (1 + x^2)`, `x = layer / h`. A bare scene (`layer = 0`)
    /// and a flat punch keep their [`Kind::theory_order`].
    ///
    /// ```
    /// use wedgecontact_solver::refine::Kind;
    /// assert_eq!(Kind::Coated.order_at(0.0, 0.1), 1.5);
    /// assert_eq!(Kind::Coated.order_at(0.1, 0.1), 1.75);
    /// assert!(Kind::Coated.order_at(10.0, 0.1) > 1.999);
    /// assert_eq!(Kind::Flat.order_at(1.0, 0.1), 1.0);
    /// ```
    pub fn order_at(self, layer: f64, h: f64) -> f64 {
        match self {
            Kind::Coated => {
                let x2 = (layer / h).powi(2);
                if x2.is_finite() {
                    1.5 + 0.5 * x2 / (1.0 + x2)
                } else {
                    2.0
                }
            }
            k => k.theory_order(),
        }
    }
}

/// Width of the coating's boundary layer at the contact edge of `sol`: the
/// distance `s` from the edge within which the coating's displacement
/// `A q^beta` outweighs the change of the elastic one. Near a bare edge
/// `q = c s^(1/2)` and the elastic displacement of pressure varying on the
/// scale `s` is about `2 pi q s` (the half-space symbol `2 pi / |k|`), so the
/// two balance at `s = (A c^(beta - 1) / (2 pi))^(2 / (3 - beta))`
/// (`A / (2 pi)` for a linear coating). `c` is taken as `2 q_max / sqrt(a)`,
/// `a` the radius of the disc of the contact's area: above Hertz's
/// `sqrt(2) q_max / sqrt(a)`, so the layer is, if anything, underrated
/// (`beta < 1`) and the order with it. 0 without coating or contact.
///
/// ```
/// use wedgecontact_solver::refine::edge_layer;
/// assert_eq!(edge_layer(0.0, 0.4, 1.0, 0.1), 0.0);
/// let l = edge_layer(0.3, 1.0, 1.0, 0.25); // linear: A / (2 pi)
/// assert!((l - 0.3 / std::f64::consts::TAU).abs() < 1e-15);
/// assert!(edge_layer(1e-300, 0.4, 1.0, 0.1) < 1e-200);
/// ```
pub fn edge_layer(compliance: f64, beta: f64, q_max: f64, area: f64) -> f64 {
    if !(compliance > 0.0 && q_max > 0.0 && area > 0.0) {
        return 0.0;
    }
    let a = (area / std::f64::consts::PI).sqrt();
    let c = 2.0 * q_max / a.sqrt();
    let l = (compliance * c.powf(beta - 1.0) / std::f64::consts::TAU).powf(2.0 / (3.0 - beta));
    if l.is_nan() {
        0.0
    } else {
        l
    }
}

/// [`edge_layer`] of a grid solution.
fn layer_of(scene: &Scene, sol: &GridSolution) -> f64 {
    let q_max = sol.q.iter().fold(0.0f64, |m, &q| m.max(q));
    let cells = sol.q.iter().filter(|&&q| q > 0.0).count();
    let h = sol.grid.h;
    edge_layer(scene.compliance, scene.beta, q_max, cells as f64 * h * h)
}

/// Contact cells across (the square root of their number) the coarsest of
/// the last [`MIN_GRIDS`] grids must have before their estimate may stop a
/// refinement or predict the grid a `tol` needs. Coarser, `P(h)` is
/// pre-asymptotic: the estimate from `1/8 ... 1/32` was 0.79 of the error on
/// Hertz's contact (`a0 = b0 = 0.3`, `delta = 0.08`, 5.4 cells across at
/// `h = 1/8`) and 0.74 on Table 1's clamped `A = 0.5` (9.0 cells), and a
/// small contact (`delta = 0.02`) falls far faster than theory for a few grids.
pub const RESOLVED_CELLS: f64 = 10.0;

/// An estimate of the relative error of the last of a sequence of values.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Estimate {
    /// Estimated relative error of the last value.
    pub error: f64,
    /// Order used (NaN when the rule uses none).
    pub order: f64,
    /// The branch of the rule.
    pub rule: EstimateRule,
}

/// The rule of the module docs: estimate of the relative error of the last of
/// `values`, computed on spacings halving each time, whose theory allows
/// convergence of order at most `theory` ([`Kind::order_at`]).
///
/// ```
/// use wedgecontact_solver::refine::{estimate, EstimateRule, SAFETY};
/// // P(h) = 1 + h^2 on h = 1/8, 1/16, 1/32: the exact tail, times SAFETY
/// let p: Vec<f64> = [8.0f64, 16.0, 32.0].iter().map(|n| 1.0 + 1.0 / (n * n)).collect();
/// let e = estimate(&p, 2.0);
/// assert_eq!(e.rule, EstimateRule::Fitted);
/// assert!((e.error - SAFETY * (p[2] - 1.0) / p[2]).abs() < 1e-12);
/// // alternating errors: the larger swing
/// let e = estimate(&[1.001, 0.999, 1.0005], 1.5);
/// assert_eq!(e.rule, EstimateRule::Oscillating);
/// assert!((e.error - 0.002 / 1.0005).abs() < 1e-12);
/// ```
pub fn estimate(values: &[f64], theory: f64) -> Estimate {
    let k = values.len();
    let make = |error: f64, order: f64, rule| Estimate { error, order, rule };
    if k < 2 {
        return make(f64::NAN, f64::NAN, EstimateRule::Unavailable);
    }
    let scale = values[k - 1].abs();
    let rel = |abs: f64| {
        if abs == 0.0 {
            0.0
        } else {
            abs / scale
        }
    };
    let d2 = values[k - 1] - values[k - 2];
    if k == 2 {
        return make(rel(d2.abs()), f64::NAN, EstimateRule::OneDifference);
    }
    let d1 = values[k - 2] - values[k - 3];
    if d1 == 0.0 && d2 == 0.0 {
        return make(0.0, f64::NAN, EstimateRule::Unchanged);
    }
    if d1 * d2 <= 0.0 || !(d1 * d2).is_finite() {
        return make(
            rel(d1.abs().max(d2.abs())),
            f64::NAN,
            EstimateRule::Oscillating,
        );
    }
    let observed = (d1 / d2).log2();
    let (p, rule) = if observed > theory + 1e-9 {
        (theory, EstimateRule::Clipped)
    } else if observed < P_MIN {
        (P_MIN, EstimateRule::Preasymptotic)
    } else {
        (observed, EstimateRule::Fitted)
    };
    let r = p.exp2();
    let tail = SAFETY * d2.abs().max(d1.abs() / r) / (r - 1.0);
    make(rel(tail), p, rule)
}

/// Halvings of `h` after which an estimate `error` falling like `h^order`
/// is below `tol` (at least 1).
fn halvings_needed(error: f64, tol: f64, order: f64) -> u32 {
    if !(error.is_finite() && error > tol) {
        return 1;
    }
    ((error / tol).log2() / order).floor() as u32 + 1
}

/// The coarsest spacing `1/n`, `n >= 8`, for which `2 eps / h` is an integer.
/// When even that grid exceeds the memory budget, the error names `eps`.
pub fn coarsest_h(eps: f64) -> Result<f64> {
    for n in 8..=4096 {
        let h = 1.0 / n as f64;
        match Grid::new(eps, h) {
            Ok(_) => return Ok(h),
            Err(SolverError::TooLarge {
                nodes,
                bytes,
                budget,
            }) => {
                let gib = |b: usize| b as f64 / (1u64 << 30) as f64;
                return Err(SolverError::InvalidInput {
                    name: "eps",
                    value: eps,
                    range: format!(
                        "small enough for the memory budget: the rectangle S = {{|x| <= eps, \
                         |y| <= 1}} on its coarsest grid, h = {h}, has {nodes} nodes and needs \
                         {:.1} GiB, more than the budget of {:.1} GiB",
                        gib(bytes),
                        gib(budget)
                    ),
                });
            }
            Err(_) => {}
        }
    }
    Err(SolverError::InvalidInput {
        name: "eps",
        value: eps,
        range: "a multiple of 1/(2n) for some n in 8..=4096 (or pass h explicitly)".into(),
    })
}

/// Spacings of a fixed-`h` solve: up to two coarser grids `4 h, 2 h` for the
/// estimate, then `h`. A coarser grid must be valid and no coarser than the
/// first grid of the refinement ([`coarsest_h`], 1/8 for `eps = 1/2`): coarser
/// ones are far from the asymptotic range and would only inflate the estimate.
pub(crate) fn fixed_levels(
    eps: f64,
    h: f64,
    grid_for: &dyn Fn(f64) -> Result<Grid>,
) -> Result<Vec<f64>> {
    grid_for(h)?;
    let coarsest = coarsest_h(eps).unwrap_or(h);
    let mut hs = vec![h];
    for _ in 1..MIN_GRIDS {
        let c = 2.0 * hs[0];
        if c > coarsest * (1.0 + 1e-9) || grid_for(c).is_err() {
            break;
        }
        hs.insert(0, c);
    }
    Ok(hs)
}

fn add(t: &mut Timings, s: &Timings) {
    t.kernel += s.kernel;
    t.assembly += s.assembly;
    t.iteration += s.iteration;
}

/// What the grids so far add up to.
struct History {
    start: Instant,
    timings: Timings,
    attempts: Vec<crate::method::Attempt>,
    levels: Vec<(f64, f64)>,
    /// A flat punch's grid without the rim correction was solved: its `P(h)`
    /// is irregular, so no estimate holds.
    uncorrected: bool,
    /// The order theory allows for the last two differences: that of the
    /// coarsest of the last three grids ([`Kind::order_at`]).
    theory: f64,
    /// The estimate after each grid.
    estimates: Vec<f64>,
    /// Contact cells across on each grid (`sqrt` of their number).
    cells: Vec<f64>,
}

impl History {
    /// The last [`MIN_GRIDS`] grids resolve the contact ([`RESOLVED_CELLS`]).
    fn resolved(&self) -> bool {
        let k = self.cells.len();
        k >= MIN_GRIDS && self.cells[k - MIN_GRIDS] >= RESOLVED_CELLS
    }

    fn estimate(&self) -> Estimate {
        let values: Vec<f64> = self.levels.iter().map(|l| l.1).collect();
        let est = estimate(&values, self.theory);
        if self.uncorrected {
            Estimate {
                error: f64::NAN,
                ..est
            }
        } else {
            est
        }
    }

    fn solution(&self, scene: &Scene, opts: &SolveOptions, sol: GridSolution) -> Solution {
        let est = self.estimate();
        let mut timings = self.timings;
        timings.total = self.start.elapsed().as_secs_f64();
        Solution {
            tangential_force: scene.friction * sol.force,
            force: sol.force,
            force_value: if sol.rim_factor.is_some() {
                ForceValue::RimCorrected
            } else {
                ForceValue::FinestGrid
            },
            center: scene.mid() + sol.offset,
            delta: sol.delta,
            gamma: sol.gamma,
            h: sol.grid.h,
            rectangle: sol.grid.rect,
            x: sol.grid.x.clone(),
            y: sol.grid.y.clone(),
            contact: sol.q.iter().map(|&q| q > 0.0).collect(),
            no_contact: sol.force == 0.0,
            pressure: sol.q,
            iterations: sol.iterations,
            residuals: sol.residuals,
            method: sol.method,
            attempts: self.attempts.clone(),
            solves: sol.solves,
            error_estimate: est.error,
            estimate_rule: est.rule,
            estimate_order: est.order,
            levels: self.levels.clone(),
            kernel_tol: opts.kernel_tol(),
            residual_tol: opts.residual_tol(),
            timings,
            products: sol.products,
        }
    }
}

/// Why the refinement cannot go on from spacing `h` with estimate `est`:
/// `None` if the next grid fits and no rate the sequence might follow rules
/// out the grid that reaches `tol`. The prediction is made only once
/// [`MIN_GRIDS`] grids resolve the contact ([`RESOLVED_CELLS`]: less resolved
/// contacts are pre-asymptotic and often converge much faster than theory for
/// a few grids), and it assumes
/// the fastest of theory's order, the order of the last two differences and
/// that of the last two estimates: never a rate the measured sequence beats.
/// `grid_for` checks the next grid exactly (building the `K_*` part its solve
/// then takes from the cache); `may_fit` the target, building nothing.
fn unreachable(
    grid_for: &dyn Fn(f64) -> Result<Grid>,
    may_fit: &dyn Fn(f64) -> Result<Grid>,
    h: f64,
    hist: &History,
    kind: Kind,
    tol: f64,
) -> Option<String> {
    let next = h / 2.0;
    if let Err(e) = grid_for(next) {
        return Some(format!("the next grid, h = {next}, does not fit ({e})"));
    }
    let k = hist.levels.len();
    if !hist.resolved() {
        return None;
    }
    let est = hist.estimate();
    let v = |i: usize| hist.levels[i].1;
    let (d1, d2) = (v(k - 2) - v(k - 3), v(k - 1) - v(k - 2));
    let rate = |a: f64, b: f64| {
        let r = (a.abs() / b.abs()).log2();
        if r.is_finite() {
            r
        } else {
            0.0
        }
    };
    let measured = rate(d1, d2).max(rate(hist.estimates[k - 2], hist.estimates[k - 1]));
    let order = kind.theory_order().max(hist.theory).max(measured);
    let j = halvings_needed(est.error, tol, order);
    let target = h / f64::from(j).exp2();
    match may_fit(target) {
        Ok(_) => None,
        Err(e) => Some(format!(
            "even falling like h^{order:.2} (the fastest of theory's order and the measured \
             rates), the estimate {:.2e} at h = {h} needs h = {target} ({e})",
            est.error
        )),
    }
}

/// A start value on a grid (owned, unlike [`Warm`]).
struct Seed<'a> {
    grid: &'a Grid,
    q: Vec<f64>,
    delta: f64,
    gamma: f64,
}

/// The start of the solve on `grid` from the coarser grid just solved
/// (`coarse`) and the grids of a nearby earlier solve (`start`):
/// * both: the coarse solution interpolated, plus the earlier solve's change
///   from its coarse grid to this `h` (its pressure minus its coarse pressure
///   interpolated; likewise `delta`, `gamma`). The interpolation error is
///   mostly a matter of the grid, not of the load, so this carries over.
/// * only the earlier solve's grid of this `h` (the first grid): that one.
/// * only `coarse`: it (the cascade).
fn seed<'a>(
    grid: &'a Grid,
    coarse: Option<&'a GridSolution>,
    start: &'a [GridSolution],
) -> Option<Seed<'a>> {
    let same = |h: f64| move |s: &&GridSolution| (s.grid.h / h - 1.0).abs() < 1e-9;
    let earlier = start.iter().find(same(grid.h));
    match (coarse, earlier) {
        (Some(c), Some(e)) => match start.iter().find(same(c.grid.h)) {
            Some(ec) => {
                let change: Vec<f64> =
                    e.q.iter()
                        .zip(e.grid.transfer(&ec.grid, &ec.q))
                        .map(|(a, b)| a - b)
                        .collect();
                let q = grid
                    .transfer(&c.grid, &c.q)
                    .into_iter()
                    .zip(grid.transfer(&e.grid, &change))
                    .map(|(a, b)| (a + b).max(0.0))
                    .collect();
                Some(Seed {
                    grid,
                    q,
                    delta: c.delta + (e.delta - ec.delta),
                    gamma: c.gamma + (e.gamma - ec.gamma),
                })
            }
            None => Some(Seed {
                grid: &c.grid,
                q: c.q.clone(),
                delta: c.delta,
                gamma: c.gamma,
            }),
        },
        (Some(s), None) | (None, Some(s)) => Some(Seed {
            grid: &s.grid,
            q: s.q.clone(),
            delta: s.delta,
            gamma: s.gamma,
        }),
        (None, None) => None,
    }
}

/// Solve `scene` as [`crate::solve`] documents, on the grids `grid_for(h)`;
/// `check` sees each grid's solution and may stop the refinement with an error.
pub fn run(
    scene: &Scene,
    opts: &SolveOptions,
    grid_for: &dyn Fn(f64) -> Result<Grid>,
    check: &mut dyn FnMut(&GridSolution) -> Result<()>,
) -> Result<Solution> {
    run_from(scene, opts, grid_for, check, &[], &mut Vec::new())
}

/// [`run`], with each grid warm-started from the coarser grid just solved
/// and the grids of `start` (the previous point of a curve: its pressures,
/// interpolated when the rectangle differs, and its `delta`, `gamma`), as
/// `seed` describes. The grids solved are left in `levels` (coarsest first)
/// for the next point. A warm start changes only where the iteration starts:
/// the result meets the same tolerances.
pub fn run_from(
    scene: &Scene,
    opts: &SolveOptions,
    grid_for: &dyn Fn(f64) -> Result<Grid>,
    check: &mut dyn FnMut(&GridSolution) -> Result<()>,
    start: &[GridSolution],
    levels: &mut Vec<GridSolution>,
) -> Result<Solution> {
    levels.clear();
    // Every grid the refinement considers is checked against the memory
    // budget with its K_* table's transient, before anything is built.
    // The check builds the factored K_* part into the cache (the solve then
    // takes it from there): its seconds are the kernel's.
    let checking = std::cell::Cell::new(0.0);
    let checked = |h: f64| -> Result<Grid> {
        let grid = grid_for(h)?;
        let t = Instant::now();
        let fits = Operator::check_fits(scene, &grid, opts.kernel_tol(), &opts.cache);
        checking.set(checking.get() + t.elapsed().as_secs_f64());
        fits?;
        Ok(grid)
    };
    let considered = |h: f64| -> Result<Grid> {
        let grid = grid_for(h)?;
        Operator::may_fit(scene, &grid, opts.kernel_tol(), &opts.cache)?;
        Ok(grid)
    };
    let grid_for: &dyn Fn(f64) -> Result<Grid> = &checked;
    let kind = Kind::of(scene);
    let mut hist = History {
        start: Instant::now(),
        timings: Timings::default(),
        attempts: Vec::new(),
        levels: Vec::new(),
        uncorrected: false,
        theory: kind.theory_order(),
        estimates: Vec::new(),
        cells: Vec::new(),
    };
    let fixed = opts
        .h
        .map(|h| fixed_levels(scene.eps, h, grid_for))
        .transpose()?;
    let mut h = match &fixed {
        Some(hs) => hs[0],
        None => coarsest_h(scene.eps)?,
    };
    let mut last: Option<GridSolution> = None;
    loop {
        let grid = grid_for(h)?;
        let seed = seed(&grid, last.as_ref(), start);
        let warm = seed.as_ref().map(|s| Warm {
            grid: s.grid,
            q: &s.q,
            delta: s.delta,
            gamma: s.gamma,
        });
        let sol = solve_grid(scene, &grid, opts, warm)?;
        check(&sol)?;
        levels.push(sol.clone());
        add(&mut hist.timings, &sol.timings);
        hist.timings.kernel += checking.replace(0.0);
        hist.attempts.extend(sol.attempts.iter().cloned());
        // The unknown of the load: P under displacement control, delta under force control.
        let value = match scene.load {
            Load::Displacement { .. } => sol.force,
            Load::Force { .. } => sol.delta,
        };
        hist.levels.push((grid.h, value));
        hist.uncorrected |= kind == Kind::Flat && sol.rim_factor.is_none();
        let grids = hist.levels.len();
        // the coarsest grid of the last two differences decides the order
        let coarse = hist.levels[grids.saturating_sub(3)].0;
        hist.theory = kind.order_at(layer_of(scene, &sol), coarse);
        hist.cells
            .push((sol.q.iter().filter(|&&q| q > 0.0).count() as f64).sqrt());
        let est = hist.estimate();
        hist.estimates.push(est.error);
        match &fixed {
            Some(hs) if grids == hs.len() => return Ok(hist.solution(scene, opts, sol)),
            Some(hs) => h = hs[grids],
            // no contact (all P = 0) needs no resolution
            None if grids >= MIN_GRIDS
                && est.error < opts.tol
                && (hist.resolved() || est.rule == EstimateRule::Unchanged) =>
            {
                return Ok(hist.solution(scene, opts, sol))
            }
            None if hist.uncorrected => {
                return Err(SolverError::Unreachable {
                    tol: opts.tol,
                    reason: format!(
                        "the flat punch's base is not all in contact at h = {h}, so its rim \
                         correction, and with it the error estimate, does not hold"
                    ),
                    best: Box::new(hist.solution(scene, opts, sol)),
                });
            }
            None => {
                if let Some(reason) = unreachable(grid_for, &considered, h, &hist, kind, opts.tol) {
                    return Err(SolverError::Unreachable {
                        tol: opts.tol,
                        reason,
                        best: Box::new(hist.solution(scene, opts, sol)),
                    });
                }
                h /= 2.0;
            }
        }
        last = Some(sol);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn seq(f: impl Fn(f64) -> f64, ns: &[f64]) -> Vec<f64> {
        ns.iter().map(|&n| f(1.0 / n)).collect()
    }

    #[test]
    fn smooth_sequences_get_their_exact_tail() {
        for (p, kind) in [(2.0, Kind::Coated), (1.5, Kind::Bare), (1.0, Kind::Bare)] {
            let v = seq(|h| 2.0 - 3.0 * h.powf(p), &[8.0, 16.0, 32.0, 64.0]);
            let e = estimate(&v, kind.theory_order());
            assert_eq!(e.rule, EstimateRule::Fitted, "p = {p}");
            assert!((e.order - p).abs() < 1e-9);
            let actual = (v[3] - 2.0).abs() / v[3];
            assert!((e.error / actual - SAFETY).abs() < 1e-9, "p = {p}: {e:?}");
        }
    }

    #[test]
    fn fast_decay_is_clipped_to_theory_and_stays_an_upper_bound() {
        // order 3 observed on a coated scene: extrapolate with 2, from the older difference
        let v = seq(|h| 1.0 + h.powi(3), &[8.0, 16.0, 32.0]);
        let e = estimate(&v, Kind::Coated.theory_order());
        assert_eq!(e.rule, EstimateRule::Clipped);
        assert_eq!(e.order, 2.0);
        let d1 = v[1] - v[0];
        assert!((e.error - SAFETY * d1.abs() / 4.0 / 3.0 / v[2]).abs() < 1e-15);
        assert!(e.error > (v[2] - 1.0) / v[2]);
        // a bare scene clips at 1.5
        assert_eq!(estimate(&v, Kind::Bare.theory_order()).order, 1.5);
    }

    #[test]
    fn sign_changes_take_the_larger_difference() {
        // the issue's bare Problem A: errors -9.0e-4, +9.3e-4, +5.2e-4
        let v = [1.0 - 9.0e-4, 1.0 + 9.3e-4, 1.0 + 5.2e-4];
        let e = estimate(&v, Kind::Bare.theory_order());
        assert_eq!(e.rule, EstimateRule::Oscillating);
        assert!((e.error - 1.83e-3 / v[2]).abs() < 1e-12);
        assert!(e.error > 5.2e-4);
        assert!(e.order.is_nan());
    }

    #[test]
    fn near_constant_differences_are_preasymptotic() {
        // the issue's bare free face: differences -5.1e-7, -6.6e-7 on P of about 2e-3
        let v = [2.0e-3, 2.0e-3 - 5.1e-7, 2.0e-3 - 11.7e-7];
        let e = estimate(&v, Kind::Bare.theory_order());
        assert_eq!(e.rule, EstimateRule::Preasymptotic);
        assert_eq!(e.order, P_MIN);
        let want = SAFETY * 6.6e-7 / (P_MIN.exp2() - 1.0) / v[2];
        assert!((e.error / want - 1.0).abs() < 1e-6, "{e:?}");
        // differences that grow are pre-asymptotic too
        let grow = [1.0, 1.001, 1.003];
        assert_eq!(
            estimate(&grow, Kind::Coated.theory_order()).rule,
            EstimateRule::Preasymptotic
        );
    }

    #[test]
    fn few_values_and_degenerate_sequences() {
        let e = estimate(&[1.0], Kind::Coated.theory_order());
        assert!(e.error.is_nan() && e.rule == EstimateRule::Unavailable);
        let e = estimate(&[1.0, 1.01], Kind::Coated.theory_order());
        assert_eq!(e.rule, EstimateRule::OneDifference);
        assert!((e.error - 0.01 / 1.01).abs() < 1e-15);
        let e = estimate(&[0.0, 0.0, 0.0], Kind::Bare.theory_order());
        assert_eq!((e.error, e.rule), (0.0, EstimateRule::Unchanged));
        // a zero difference after a non-zero one is no proof of convergence
        let e = estimate(&[1.0, 1.01, 1.01], Kind::Bare.theory_order());
        assert_eq!(e.rule, EstimateRule::Oscillating);
        assert!((e.error - 0.01 / 1.01).abs() < 1e-15);
        assert!(estimate(&[1.0, 2.0, f64::NAN], Kind::Bare.theory_order())
            .error
            .is_nan());
    }

    #[test]
    fn flat_punches_use_order_one() {
        let mut s = Scene::table1(crate::Face::Sliding, 0.0);
        assert_eq!(Kind::of(&s), Kind::Bare);
        s.punch = Some(crate::Profile::FlatCircle {
            radius: 0.2,
            x0: 0.0,
            y0: 0.0,
        });
        assert_eq!((Kind::of(&s), Kind::Flat.theory_order()), (Kind::Flat, 1.0));
        // first order: the exact tail; faster decay is clipped to 1
        let v = seq(|h| 1.0 - h, &[16.0, 32.0, 64.0]);
        let e = estimate(&v, Kind::Flat.theory_order());
        assert!(
            (e.error - SAFETY * (1.0 - v[2]) / v[2]).abs() < 1e-12,
            "{e:?}"
        );
        assert_eq!(
            estimate(
                &seq(|h| 1.0 - h * h, &[8.0, 16.0, 32.0]),
                Kind::Flat.theory_order()
            )
            .order,
            1.0
        );
        // rim-corrected Boussinesq P (a = 0.3, delta = 0.05) on h = 1/64, 1/128, 1/256
        let v = [9.4969030467e-3, 9.5207644290e-3, 9.5346348943e-3];
        let actual = 1.0 - v[2] / (0.03 / std::f64::consts::PI);
        let e = estimate(&v, Kind::Flat.theory_order());
        assert_eq!(e.rule, EstimateRule::Fitted);
        assert!(
            e.error >= actual && e.error < 1.5 * SAFETY * actual,
            "{e:?} vs {actual:e}"
        );
    }

    #[test]
    fn halvings_needed_follow_the_order() {
        assert_eq!(halvings_needed(1e-3, 1e-4, 2.0), 2); // 2.5e-4, then 6.25e-5
        assert_eq!(halvings_needed(4e-4, 1e-4, 2.0), 2); // 1e-4 is not below 1e-4
        assert_eq!(halvings_needed(3.9e-4, 1e-4, 2.0), 1);
        assert_eq!(halvings_needed(1e-3, 1e-4, 1.5), 3);
        assert_eq!(halvings_needed(f64::NAN, 1e-4, 1.5), 1);
    }

    #[test]
    fn fixed_h_uses_up_to_two_coarser_grids() {
        let paper = |h| Grid::new(0.5, h);
        assert_eq!(
            fixed_levels(0.5, 1.0 / 64.0, &paper).unwrap(),
            [1.0 / 16.0, 1.0 / 32.0, 1.0 / 64.0]
        );
        assert_eq!(
            fixed_levels(0.5, 1.0 / 32.0, &paper).unwrap(),
            [0.125, 0.0625, 0.03125]
        );
        // never coarser than the refinement's first grid, 1/8
        assert_eq!(
            fixed_levels(0.5, 1.0 / 16.0, &paper).unwrap(),
            [0.125, 0.0625]
        );
        assert_eq!(fixed_levels(0.5, 0.25, &paper).unwrap(), [0.25]);
        // eps = 0.3: 2 eps / h integer needs h = 1/10, 1/20, ...
        assert_eq!(
            fixed_levels(0.3, 0.025, &|h| Grid::new(0.3, h)).unwrap(),
            [0.1, 0.05, 0.025]
        );
    }
}
