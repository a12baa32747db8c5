//! The computational rectangle. The paper (section 2) assumes
//! `Omega within S0 = {g > 0} within S` and nothing checks it; here every
//! grid's solution (coarse ones too: they make the error estimate) is checked
//! to have no pressure on the rectangle's boundary nodes, so a contact is
//! never returned cut off.
//!
//! - [`Domain::Auto`]: each grid's rectangle is the bounding box of `S0`
//!   for the load, its sides rounded outward to multiples of that grid's
//!   `h` (nodes stay at `x = k h`, so Table 1's points stay nodes, and the
//!   boundary nodes have `g <= 0`). It may be smaller than the paper's `S`
//!   (model no more than the scene needs: Table 1's `|x| <= 0.41` becomes
//!   `|x| <= 0.4375` at `h = 1/16`) or larger; the discrete solution is the
//!   same as on any larger rectangle, since the extra nodes carry no
//!   pressure. The region grows where a boundary node carries pressure
//!   (`K q` can be negative near a clamped face; `S0` is unbounded when
//!   `A0 <= 0` or `B0 <= 0`), and the refinement starts again. Under force
//!   control `delta` (and `gamma`) are unknowns, so `S0` is known only after
//!   a solve: start on `S` (at a fixed `h`, on the `S0` of a scout solve on
//!   the coarsest grid), then follow `S0` of the last grid's solved load
//!   (with a 3 % margin) and of every load a grid was once found not to
//!   hold, and start again when a grid did not hold it. Following the last
//!   load, not every load so far, lets the rectangle shrink as `delta`
//!   converges: a coarse grid's `delta` can be many times the limit's (a
//!   contact one cell wide), and its `S0` would otherwise set the finest
//!   grid's rectangle. The side
//!   nearest the edge stops at the last node inside the wedge (`x > -lam`);
//!   a contact reaching it is a [`SolverError::Domain`] naming the edge.
//! - [`Domain::Fixed`] (the paper's `S`) and [`Domain::Given`]: exactly that
//!   rectangle; a contact reaching a side is a [`SolverError::Domain`]
//!   naming the side and an `eps` that would hold it.

use std::cell::Cell;

use crate::base::error::{Result, SolverError};
use crate::geometry::grid::{Grid, Rectangle};
use crate::geometry::punch::Profile;
use crate::model::scene::{Load, Scene};
use crate::operator::Operator;
use crate::report::solution::Solution;
use crate::solving::equilibrium::{solve_grid, GridSolution};
use crate::solving::refine;
use crate::solving::SolveOptions;

// An option of a solve, so it lives with SolveOptions; its public path stays here.
pub use super::options::Domain;

/// Passes (re-solves on a larger rectangle) allowed under [`Domain::Auto`].
const MAX_PASSES: usize = 12;

/// The bounding box of `S0 = {g > 0}`; `None` for a side where `S0` is unbounded.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Box0 {
    x_lo: Option<f64>,
    x_hi: Option<f64>,
    y_half: Option<f64>,
}

/// The bounding box of `S0` for indentation `delta` and rotation `gamma`
/// (`g = c + gamma x - A0 x^2 - B0 y^2`); `None` when `S0` is empty.
fn s0_box(scene: &Scene, delta: f64, gamma: f64) -> Option<Box0> {
    if let Some(punch) = &scene.punch {
        return punch_s0_box(punch, delta + gamma * scene.mid(), gamma);
    }
    quadratic_box(scene.gap(delta, gamma, 0.0, 0.0), gamma, scene.a0, scene.b0)
}

/// The bounding box of `{c + gamma x - a0 x^2 - b0 y^2 > 0}`; `None` when empty.
fn quadratic_box(c: f64, gamma: f64, a0: f64, b0: f64) -> Option<Box0> {
    let open = Box0 {
        x_lo: None,
        x_hi: None,
        y_half: None,
    };
    if b0 < 0.0 || a0 < 0.0 {
        return Some(open);
    }
    // The x range of G(x) = c + gamma x - a0 x^2 > 0, and max G.
    let (x_lo, x_hi, g_max) = if a0 > 0.0 {
        let disc = gamma * gamma + 4.0 * a0 * c;
        if disc <= 0.0 {
            return None;
        }
        let r = disc.sqrt();
        (
            Some((gamma - r) / (2.0 * a0)),
            Some((gamma + r) / (2.0 * a0)),
            disc / (4.0 * a0),
        )
    } else if gamma > 0.0 {
        (Some(-c / gamma), None, f64::INFINITY)
    } else if gamma < 0.0 {
        (None, Some(-c / gamma), f64::INFINITY)
    } else if c > 0.0 {
        (None, None, c)
    } else {
        return None;
    };
    let y_half = (b0 > 0.0 && g_max.is_finite()).then(|| (g_max / b0).sqrt());
    Some(Box0 { x_lo, x_hi, y_half })
}

/// [`s0_box`] for a punch profile: `S0 = {f < c + gamma x}` lies in the
/// profile's sub-level box of `c` when `gamma = 0`, and in its base (when
/// bounded) otherwise; sides left open grow from the paper's `S` as needed.
fn punch_s0_box(punch: &Profile, c: f64, gamma: f64) -> Option<Box0> {
    // A tilted paraboloid's S0 is an ellipse, known in closed form (its base
    // is unbounded: growing from S would take many passes when it is long).
    if let (&Profile::Paraboloid { a0, b0, x0, y0 }, true) = (punch, gamma != 0.0) {
        let b = quadratic_box(c + gamma * x0, gamma, a0, b0)?;
        return Some(Box0 {
            x_lo: b.x_lo.map(|v| v + x0),
            x_hi: b.x_hi.map(|v| v + x0),
            y_half: b.y_half.map(|v| v + y0.abs()),
        });
    }
    let b = if gamma == 0.0 {
        punch.sublevel_box(c)?
    } else {
        match punch.base() {
            Some(b) => b,
            None => {
                return Some(Box0 {
                    x_lo: None,
                    x_hi: None,
                    y_half: None,
                })
            }
        }
    };
    let finite = |v: f64| v.is_finite().then_some(v);
    Some(Box0 {
        x_lo: finite(b.x_min),
        x_hi: finite(b.x_max),
        y_half: finite(b.y_min.abs().max(b.y_max.abs())),
    })
}

/// Largest multiple of `u` that is `<= v` (within rounding).
fn down(v: f64, u: f64) -> f64 {
    u * (v / u + 1e-9).floor()
}

/// Smallest multiple of `u` that is `>= v` (within rounding).
fn up(v: f64, u: f64) -> f64 {
    u * (v / u - 1e-9).ceil()
}

/// The rectangle-choosing state of one [`Domain::Auto`] solve.
struct Auto<'a> {
    scene: &'a Scene,
    /// Sides used where `S0` is unbounded: the paper's `S`.
    fallback: Rectangle,
}

impl Auto<'_> {
    /// The lowest `x_lo` on spacing `h`: the last multiple of `h` inside the wedge.
    fn edge_lo(&self, h: f64) -> f64 {
        if self.scene.is_half_space() {
            f64::NEG_INFINITY
        } else {
            h * ((-self.scene.lam / h + 1e-9).floor() + 1.0)
        }
    }

    /// The grid rectangle for region `r` on spacing `h`: sides rounded
    /// outward to multiples of `h`, at least 2 cells each way, clipped at the edge.
    fn snap(&self, r: Rectangle, h: f64) -> Rectangle {
        let mut x_lo = down(r.x_lo, h).max(self.edge_lo(h));
        let mut x_hi = up(r.x_hi, h);
        if x_hi - x_lo < 2.0 * h * (1.0 - 1e-9) {
            x_hi = x_lo + 2.0 * h;
            if x_hi < r.x_hi {
                x_lo = x_hi - 2.0 * h;
            }
        }
        Rectangle {
            x_lo,
            x_hi,
            y_half: up(r.y_half, h).max(h),
        }
    }

    /// The bounding box of `S0` for `(delta, gamma)`, the fallback's sides
    /// where it is unbounded (all of them when it is empty).
    fn s0(&self, delta: f64, gamma: f64) -> Rectangle {
        let f = self.fallback;
        match s0_box(self.scene, delta, gamma) {
            None => f,
            Some(b) => Rectangle {
                x_lo: b.x_lo.unwrap_or(f.x_lo),
                x_hi: b.x_hi.unwrap_or(f.x_hi),
                y_half: b.y_half.unwrap_or(f.y_half),
            },
        }
    }

    /// The grid rectangle `rect` of a solution that touches its sides `t`,
    /// grown there; an edge error when the side nearest the edge cannot move.
    fn grown(&self, rect: &Rectangle, t: &Touch, h: f64) -> Result<Rectangle> {
        let mut r = *rect;
        if t.x_lo {
            if r.x_lo <= self.edge_lo(h) + 1e-9 * h {
                return Err(edge_error(self.scene, rect));
            }
            r.x_lo -= (0.25 * (r.x_hi - r.x_lo)).max(h);
        }
        if t.x_hi {
            r.x_hi += (0.25 * (r.x_hi - r.x_lo)).max(h);
        }
        if t.y {
            r.y_half += (0.5 * r.y_half).max(h);
        }
        Ok(r)
    }
}

/// Which sides of the grid carry pressure.
struct Touch {
    x_lo: bool,
    x_hi: bool,
    y: bool,
}

fn touched(gs: &GridSolution) -> Touch {
    let (nx, ny) = (gs.grid.nx, gs.grid.ny);
    let q = |i: usize, j: usize| gs.q[j * nx + i] > 0.0;
    Touch {
        x_lo: (0..ny).any(|j| q(0, j)),
        x_hi: (0..ny).any(|j| q(nx - 1, j)),
        y: (0..nx).any(|i| q(i, 0) || q(i, ny - 1)),
    }
}

fn edge_error(scene: &Scene, rect: &Rectangle) -> SolverError {
    SolverError::Domain {
        rectangle: *rect,
        side: "edge",
        suggested_eps: f64::NAN,
        detail: format!(
            "the contact reaches x = {}, the side of the rectangle {rect} nearest the edge of \
             the wedge (x = -lam = {}, lam - eps = {}): a rectangle holding it would reach the \
             edge, which the formulation excludes (lam > eps); move the punch away from the \
             edge (larger lam) or press less",
            rect.x_lo,
            -scene.lam,
            scene.lam - scene.eps
        ),
    }
}

/// A grid too large for the memory budget because the contact region of the
/// load is large, not because `h` is small (the paper's `S` on this `h`
/// fits): an error naming the load, as [`edge_error`] names the edge. Any
/// other error is returned as it is.
fn load_too_large(scene: &Scene, rect: &Rectangle, h: f64, e: SolverError) -> SolverError {
    let SolverError::TooLarge {
        nodes,
        bytes,
        budget,
    } = e
    else {
        return e;
    };
    if matches!(Grid::new(scene.eps, h), Err(SolverError::TooLarge { .. })) {
        return e;
    }
    let (name, value, solved) = match scene.load {
        Load::Force { force, .. } => ("force", force, " (at the delta solved for it)"),
        Load::Displacement { delta, .. } => ("delta", delta, ""),
    };
    let shape = match &scene.punch {
        None => format!("a0 = {}, b0 = {}", scene.a0, scene.b0),
        Some(_) => "the punch's shape".to_string(),
    };
    let gib = |b: usize| b as f64 / (1u64 << 30) as f64;
    SolverError::InvalidInput {
        name,
        value,
        range: format!(
            "small enough for the contact to fit the memory budget: the region \
             S0 = {{g > 0}} of this load{solved} with {shape} needs the rectangle {rect}, \
             whose grid at h = {h} has {nodes} nodes and needs {:.1} GiB, more than the \
             budget of {:.1} GiB; press less, or take a larger length unit b (spec section 4)",
            gib(bytes),
            gib(budget)
        ),
    }
}

/// The error for a contact reaching a side of a rectangle that may not grow.
fn side_error(scene: &Scene, rect: &Rectangle, gs: &GridSolution) -> Option<SolverError> {
    let t = touched(gs);
    if !(t.x_lo || t.x_hi || t.y) {
        return None;
    }
    let b = s0_box(scene, gs.delta, gs.gamma);
    let half = rect.x_hi.abs().max(rect.x_lo.abs());
    // What would hold the contact: S0's extent, or half as much again when
    // S0 does not bound it.
    let s0_x = b.map_or(0.0, |b| match (b.x_lo, b.x_hi) {
        (Some(lo), Some(hi)) => lo.abs().max(hi.abs()),
        _ => f64::INFINITY,
    });
    let s0_y = b.map_or(0.0, |b| b.y_half.unwrap_or(f64::INFINITY));
    let grow = |now: f64, s0: f64, hit: bool| {
        if s0.is_finite() && s0 > now {
            s0
        } else if hit {
            1.5 * now
        } else {
            now
        }
    };
    let x_need = grow(half, s0_x, t.x_lo || t.x_hi);
    let y_need = grow(rect.y_half, s0_y, t.y);
    let what = "domain \"fixed\" keeps it; use domain \"auto\"";
    if t.y {
        // Along the edge the rectangle is the length unit b: rescale it.
        let s = y_need / rect.y_half;
        let eps = x_need / s;
        return Some(SolverError::Domain {
            rectangle: *rect,
            side: "y",
            suggested_eps: eps,
            detail: format!(
                "the contact reaches the sides y = +-{} of the rectangle {rect}, so it would \
                 be truncated ({what}, or a larger length unit: b times {s:.4}, i.e. lam, eps, \
                 delta and compliance divided by {s:.4}, a0 and b0 times it, P divided by its \
                 square (spec section 4), with eps = {eps:.4})",
                rect.y_half
            ),
        });
    }
    let side = if t.x_lo { "x_lo" } else { "x_hi" };
    let at = if t.x_lo { rect.x_lo } else { rect.x_hi };
    if t.x_lo && x_need >= scene.lam {
        return Some(edge_error(scene, rect));
    }
    Some(SolverError::Domain {
        rectangle: *rect,
        side,
        suggested_eps: x_need,
        detail: format!(
            "the contact reaches the side x = {at} of the rectangle {rect}, so it would be \
             truncated ({what}, or eps = {x_need:.4})"
        ),
    })
}

/// Solve `scene` on the rectangle `opts.domain` asks for.
pub fn solve(scene: &Scene, opts: &SolveOptions) -> Result<Solution> {
    solve_from(scene, opts, &[], &mut Vec::new())
}

/// [`solve`], warm-started from the grids `start` of an earlier solve and
/// leaving its own grids in `levels` ([`refine::run_from`]).
pub fn solve_from(
    scene: &Scene,
    opts: &SolveOptions,
    start: &[GridSolution],
    levels: &mut Vec<GridSolution>,
) -> Result<Solution> {
    match opts.domain {
        Domain::Fixed => given(scene, opts, Rectangle::paper(scene.eps), start, levels),
        Domain::Given(r) => {
            let ok = [r.x_lo, r.x_hi, r.y_half].iter().all(|v| v.is_finite())
                && r.x_lo < r.x_hi
                && r.y_half > 0.0
                && r.x_lo > -scene.lam;
            if !ok {
                return Err(SolverError::InvalidInput {
                    name: "domain",
                    value: r.x_lo,
                    range: format!(
                        "a finite rectangle with x_lo < x_hi, y_half > 0 and x_lo > -lam = {} \
                         (got {r})",
                        -scene.lam
                    ),
                });
            }
            given(scene, opts, r, start, levels)
        }
        Domain::Auto => auto(scene, opts, start, levels),
    }
}

/// The first grid a solve of `scene` at fixed spacing `h` builds (its
/// finest): on the paper's `S`, the given rectangle, or the automatic one
/// (the bounding box of `S0`; under force control the paper's `S`).
pub fn first_grid(scene: &Scene, opts: &SolveOptions, h: f64) -> Result<Grid> {
    match opts.domain {
        Domain::Fixed => Grid::new(scene.eps, h),
        Domain::Given(rect) => Grid::on(&rect, h),
        Domain::Auto => {
            let a = Auto {
                scene,
                fallback: Rectangle::paper(scene.eps),
            };
            let start = match scene.load {
                Load::Displacement { delta, gamma } => a.s0(delta, gamma),
                Load::Force { .. } => a.fallback,
            };
            Grid::on(&a.snap(start, h), h)
        }
    }
}

/// Bytes a solve of `scene` at fixed spacing `h` needs at its peak, on its
/// finest grid: there [`Operator::bytes_for`] (`C_R`, the `K_*` part in its
/// form and the iteration's working set), beside what the coarser grids of
/// the error estimate left (their `K_*` parts, kept in `opts.cache`, and
/// their pressures, two vectors each). The `K_*` parts are built into
/// `opts.cache` where the kernel's proxy may hold (as the solve would).
///
/// ```
/// use wedgecontact_solver::{domain::grid_bytes, Domain, Face, Scene, SolveOptions};
/// let opts = SolveOptions { domain: Domain::Fixed, ..Default::default() };
/// let b = grid_bytes(&Scene::table1(Face::Clamped, 0.0), &opts, 1.0 / 64.0).unwrap();
/// assert!(b > 65 * 129 * 8 * 18 && b < 16 << 20);
/// ```
pub fn grid_bytes(scene: &Scene, opts: &SolveOptions, h: f64) -> Result<usize> {
    scene.validate()?;
    let grid_for = |h: f64| first_grid(scene, opts, h);
    let tol = opts.kernel_tol();
    let mut held = 0usize;
    let mut peak = 0usize;
    for hl in refine::fixed_levels(scene.eps, h, &grid_for)? {
        let grid = grid_for(hl)?;
        let need = Operator::bytes_for(scene, &grid, tol, &opts.cache)?;
        peak = peak.max(held.saturating_add(need));
        held += Operator::cached_part_bytes(scene, &grid, tol, &opts.cache)? + 16 * grid.len();
    }
    Ok(peak)
}

fn given(
    scene: &Scene,
    opts: &SolveOptions,
    rect: Rectangle,
    start: &[GridSolution],
    levels: &mut Vec<GridSolution>,
) -> Result<Solution> {
    refine::run_from(
        scene,
        opts,
        &|h| Grid::on(&rect, h),
        &mut |gs| side_error(scene, &rect, gs).map_or(Ok(()), Err),
        start,
        levels,
    )
}

fn auto(
    scene: &Scene,
    opts: &SolveOptions,
    seeds: &[GridSolution],
    levels: &mut Vec<GridSolution>,
) -> Result<Solution> {
    let a = Auto {
        scene,
        fallback: Rectangle::paper(scene.eps),
    };
    // Under force control S0 moves with the solved delta, gamma: keep a
    // margin so that the small changes from grid to grid need no re-solve.
    let (start, force) = match scene.load {
        Load::Displacement { delta, gamma } => (a.s0(delta, gamma), false),
        Load::Force { .. } => (a.fallback, true),
    };
    let widen = |r: Rectangle| {
        let (dx, dy) = (0.03 * (r.x_hi - r.x_lo), 0.03 * r.y_half);
        Rectangle {
            x_lo: r.x_lo - dx,
            x_hi: r.x_hi + dx,
            y_half: r.y_half + dy,
        }
    };
    // The region the grids must hold: S0 (under force control, of the last
    // solve and of every load once found missing) and what the contact was
    // seen to need beyond it.
    let s0 = Cell::new(start);
    let missed: Cell<Option<Rectangle>> = Cell::new(None);
    if force && opts.h.is_some() {
        if let Some(r) = scout(scene, opts, &a) {
            s0.set(widen(r));
        }
    }
    let beyond: Cell<Option<Rectangle>> = Cell::new(None);
    let region = || beyond.get().map_or(s0.get(), |b| b.union(&s0.get()));
    for _ in 0..MAX_PASSES {
        let mut again = false;
        let result = refine::run_from(
            scene,
            opts,
            &|h| {
                let rect = a.snap(region(), h);
                Grid::on(&rect, h).map_err(|e| load_too_large(scene, &rect, h, e))
            },
            &mut |gs| {
                let (rect, h) = (gs.grid.rect, gs.grid.h);
                let need = a.s0(gs.delta, gs.gamma);
                if force {
                    // Follow this load's S0; keep what a grid once missed,
                    // so that the passes end.
                    let w = widen(need);
                    s0.set(missed.get().map_or(w, |m| m.union(&w)));
                }
                let t = touched(gs);
                if t.x_lo || t.x_hi || t.y {
                    let g = a.grown(&rect, &t, h)?;
                    beyond.set(Some(beyond.get().map_or(g, |b| b.union(&g))));
                    again = true;
                } else {
                    let mut need = need;
                    need.x_lo = need.x_lo.max(a.edge_lo(h));
                    again = !rect.contains(&need);
                    if again && force {
                        let w = widen(need);
                        missed.set(Some(missed.get().map_or(w, |m| m.union(&w))));
                    }
                }
                if again {
                    Err(SolverError::Interrupted) // a marker: the loop below re-solves
                } else {
                    Ok(())
                }
            },
            seeds,
            levels,
        );
        if !again {
            return result;
        }
    }
    let rect = region();
    Err(SolverError::Domain {
        rectangle: rect,
        side: "y",
        suggested_eps: f64::NAN,
        detail: format!(
            "the contact kept reaching the side of the computational rectangle after \
             {MAX_PASSES} enlargements (last {rect}): is S0 = {{g > 0}} bounded (a0, b0 > 0)?"
        ),
    })
}

/// `S0` of the load solved on the coarsest grid of the paper's `S`, where a
/// force-controlled solve at a fixed fine `h` would otherwise start: the
/// finest grid's rectangle then fits the load instead of `S` (a small contact
/// solved at `h = 1/2048` took 13 s on `S`). `None` when the scout is no
/// coarser than `h` or does not solve: the solve then starts on `S`.
fn scout(scene: &Scene, opts: &SolveOptions, a: &Auto) -> Option<Rectangle> {
    let h0 = refine::coarsest_h(scene.eps).ok()?;
    if opts.h.is_some_and(|h| h * 4.0 >= h0) {
        return None;
    }
    let grid = Grid::on(&a.snap(a.fallback, h0), h0).ok()?;
    let gs = solve_grid(scene, &grid, opts, None).ok()?;
    Some(a.s0(gs.delta, gs.gamma))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Face;

    #[test]
    fn s0_box_of_table1_and_of_a_tilted_punch() {
        let s = Scene::table1(Face::Sliding, 0.3);
        let b = s0_box(&s, 0.05, 0.0).unwrap();
        let x = (0.05f64 / 0.3).sqrt();
        assert!((b.x_lo.unwrap() + x).abs() < 1e-15 && (b.x_hi.unwrap() - x).abs() < 1e-15);
        assert!((b.y_half.unwrap() - 1.0).abs() < 1e-15);
        // g = 0.05 + 0.1 (1 + x) - 0.3 x^2 - 0.05 y^2: apex at x = 1/6
        let b = s0_box(&s, 0.05, 0.1).unwrap();
        let (lo, hi) = (b.x_lo.unwrap(), b.x_hi.unwrap());
        assert!((0.5 * (lo + hi) - 1.0 / 6.0).abs() < 1e-15);
        for x in [lo, hi] {
            assert!(s.gap(0.05, 0.1, x, 0.0).abs() < 1e-15);
        }
        let gmax = s.gap(0.05, 0.1, 1.0 / 6.0, 0.0);
        assert!((b.y_half.unwrap() - (gmax / 0.05).sqrt()).abs() < 1e-15);
        assert_eq!(s0_box(&s, -0.01, 0.0), None);
        let mut flat = s.clone();
        flat.b0 = 0.0;
        assert_eq!(s0_box(&flat, 0.05, 0.0).unwrap().y_half, None);
    }

    #[test]
    fn auto_rectangle_is_s0_rounded_outward_and_stops_before_the_edge() {
        let s = Scene::table1(Face::Sliding, 0.3);
        let a = Auto {
            scene: &s,
            fallback: Rectangle::paper(0.5),
        };
        let at = |delta: f64, h: f64| a.snap(a.s0(delta, 0.0), h);
        // Table 1: S0 = |x| < 0.41, |y| < 1 -> the paper's S at h = 1/8, smaller at 1/16
        assert_eq!(at(0.05, 0.125), Rectangle::paper(0.5));
        assert_eq!(
            at(0.05, 0.0625),
            Rectangle {
                x_lo: -0.4375,
                x_hi: 0.4375,
                y_half: 1.0
            }
        );
        // delta = 0.2: |x| < 0.816, |y| < 2
        assert_eq!(
            at(0.2, 0.125),
            Rectangle {
                x_lo: -0.875,
                x_hi: 0.875,
                y_half: 2.0
            }
        );
        // delta = 0.4: |x| < 1.15 is clipped before the edge x = -1
        let r = at(0.4, 0.125);
        assert_eq!((r.x_lo, r.x_hi), (-0.875, 1.25));
        assert_eq!(at(0.4, 1.0 / 64.0).x_lo, -63.0 / 64.0);
        // a small S0 gives a small rectangle (at least 2 cells)
        assert_eq!(
            at(0.003, 0.125),
            Rectangle {
                x_lo: -0.125,
                x_hi: 0.125,
                y_half: 0.25
            }
        );
        // no contact possible: the paper's S
        assert_eq!(at(-0.01, 0.125), Rectangle::paper(0.5));
    }

    #[test]
    fn domain_parses_two_words() {
        assert_eq!("auto".parse::<Domain>().unwrap(), Domain::Auto);
        assert_eq!("fixed".parse::<Domain>().unwrap(), Domain::Fixed);
        let e = "Fixed".parse::<Domain>().unwrap_err().to_string();
        assert!(e.contains("domain"), "{e}");
    }
}
