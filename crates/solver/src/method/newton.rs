//! Newton methods.
//!
//! * Coated (`A > 0`): Newton on the Hammerstein form `F(v) = v + C q(v) - g`,
//!   `q(v) = (max(v, 0) / A)^(1/beta)`, which is `C^1` because `1/beta > 1`.
//!   The Jacobian `I + C D`, `D = diag q'(v)`, is solved on the active set
//!   `{v > 0}` only: with `s = D dv` there, `(C_AA + D_A^{-1}) s = -F_A` (SPD,
//!   preconditioned CG), then `dv = -F - C s` everywhere. A backtracking line
//!   search on `||F||_2` globalises it. The CG's preconditioner is the
//!   diagonal, or for a stiff coating (`L` above `Params::spectral_above`,
//!   where `C` dominates) `T M T`, `M` the square root of the grid Laplacian
//!   below, `T = diag(sqrt(c_pp / (c_pp + 1 / d_p)))` fading it out where
//!   the coating term dominates (the contact edge): CG iterations per Newton
//!   step on the clamped scene at `h = 1/128`, `A = 3e-3`: 16-51 -> 7-16;
//!   `A = 1e-5`: 54-75 -> 12-18; the diagonal stays for soft coatings (`A =
//!   0.3`: 5-8 against 18-48). A warm start lifts `q0` into `v` (`Coated`'s
//!   `init`).
//! * Bare (`A = 0`): the quadratic program `min q.Cq/2 - g.q, q >= 0` by
//!   Polonsky-Keer projected conjugate gradients: CG on the contact nodes,
//!   restarted whenever nodes enter contact, and nodes whose pressure goes
//!   negative leave it. Once the contact set is fixed it is plain CG on
//!   `C_AA q = g_A`, so it converges to the tolerance like a Newton step.
//!   The CG is preconditioned by the square root of the grid Laplacian
//!   (`precond.rs`, spectrally close to `C^{-1}`): measured on the bare
//!   clamped Table 1 scene, 57 -> 16 iterations at `h = 1/64` and 74 -> 17 at
//!   `h = 1/128`, nearly independent of `h`. A node entering contact then
//!   starts at `-u_p / ||C||_inf`, the cold start's safe under-estimate (the
//!   unpreconditioned step length `tau` has other units). The local estimate
//!   `-u_p / c_pp` over-estimates by the number of neighbours entering with
//!   it: from a warm start at a much smaller `delta` (force control's bracket
//!   search) the contact set then oscillated, and at `h = 1/128` the method
//!   stagnated (996 iterations; cold: 27). While the contact set holds, `C q` is
//!   updated by `-tau C t` (one matvec per step, not two); a state is judged
//!   converged only on a freshly computed `C q`.
//! * Bare under force control ([`run_force`]): the same iteration with the
//!   constraint `sum q = P / h^2`, as Polonsky and Keer posed it: the
//!   direction has zero mean on the contact set, pressures are rescaled to
//!   the load when the set changes, and `delta` is the mean of `C q - g` over
//!   the contact set. One run replaces force control's search on `delta`:
//!   half-space Hertz at `h = 1/64`, 11 iterations on the finest grid against
//!   20 in 3 solves (and 13 under displacement control).

use wedgecontact_kernel::Par;

use super::driver::{drive, Iteration};
use super::precond::SqrtLaplacian;
use super::{pcg, pcg_with, Control, NewtonParams, Outcome, Params, Problem};
use crate::base::error::Result;

/// Newton for `prob` from the pressure `q0` (or a cold start): coated for
/// `A > 0`, the bare active-set method for `A = 0`.
pub fn run(prob: &Problem, ctl: &Control, params: &Params, q0: Option<&[f64]>) -> Result<Outcome> {
    if prob.compliance > 0.0 {
        let l = super::contraction_estimate(prob);
        let method = Coated {
            prob,
            par: ctl.par,
            params: &params.newton,
            spectral: (l > params.spectral_above).then(|| SqrtLaplacian::new(prob.op.grid())),
            either_lift: l > params.spectral_above,
        };
        drive(&method, ctl, q0)
    } else {
        drive(&ActiveSet::new(prob, ctl, params, None), ctl, q0)
    }
}

/// The bare problem under force control: the active-set method with the
/// constraint `sum q = load` (pressures in the units of `q`, so `load` is the
/// force over the cell area). `prob.g` is the gap at `delta = 0`; `delta`,
/// the multiplier of the constraint, is returned with the outcome: on the
/// contact set `C q - g = delta` (Polonsky & Keer, Wear 243 (2000) 101,
/// force-controlled form). One run replaces the outer search on `delta`.
/// The start `q0` (any non-negative pressure with a positive sum on the
/// allowed nodes) is rescaled to the load.
pub fn run_force(
    prob: &Problem,
    ctl: &Control,
    params: &Params,
    q0: &[f64],
    load: f64,
) -> Result<(Outcome, f64)> {
    let method = ActiveSet::new(prob, ctl, params, Some(load));
    let out = drive(&method, ctl, Some(q0))?;
    Ok((out, method.delta.get()))
}

fn norm2(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// Newton with line search on `F(v) = v + C q(v) - g`.
struct Coated<'a> {
    prob: &'a Problem<'a>,
    par: Par,
    params: &'a NewtonParams,
    /// For a stiff coating: the inner CG is preconditioned by `T M T`
    /// (`M` the square root of the grid Laplacian, `T = diag(sqrt(c_pp / (c_pp
    /// + 1/d_p)))`) instead of the diagonal.
    spectral: Option<SqrtLaplacian>,
    /// A warm start may take the coating lift (`L` above `spectral_above`).
    either_lift: bool,
}

/// The Hammerstein variable, its pressure, `C q` and `F(v)`.
struct CoatedState {
    v: Vec<f64>,
    q: Vec<f64>,
    cq: Vec<f64>,
    f: Vec<f64>,
    /// Residual of the state (it sets the inner CG's tolerance).
    r: f64,
}

impl Coated<'_> {
    /// The state at `v`, its residual left for [`Coated::scored`] (a
    /// rejected trial of the line search needs none).
    fn state(&self, v: Vec<f64>) -> CoatedState {
        let prob = self.prob;
        let q = prob.pressure_of(&v);
        let cq = prob.op.mul(&q, self.par);
        let f: Vec<f64> = (0..v.len()).map(|p| v[p] + cq[p] - prob.g[p]).collect();
        CoatedState {
            v,
            q,
            cq,
            f,
            r: f64::NAN,
        }
    }

    fn scored(&self, mut s: CoatedState) -> CoatedState {
        s.r = self.prob.residual(&s.q, &s.cq);
        s
    }
}

impl Iteration for Coated<'_> {
    type State = CoatedState;

    /// Cold, or warm for a soft coating: [`Problem::v_from_pressure`]. Warm
    /// for a firmer one (`either_lift`): of the elastic lift `g - C q0` and
    /// the coating lift ([`Problem::coating_lift`]), the one with the smaller
    /// `||F||_2` (one more matvec). The coating lift wins from a bare start,
    /// and from a coarser grid's pressure where the elastic misfit is large
    /// against `A q^beta` (clamped, `beta = 0.99`, `A = 3e-4`: with the
    /// elastic lift Newton stagnated from `h = 1/16` on). For soft coatings
    /// the elastic lift is kept: the merit picked the coating lift at
    /// `A = 3e-2` and cost a Newton step on two grids.
    fn init(&self, q0: Option<&[f64]>) -> CoatedState {
        let prob = self.prob;
        let q0 = match q0 {
            Some(q0) if self.either_lift => q0,
            q0 => return self.scored(self.state(prob.v_from_pressure(q0, self.par))),
        };
        let cq0 = prob.op.mul(q0, self.par);
        let elastic = self.state((0..q0.len()).map(|p| prob.g[p] - cq0[p]).collect());
        let coating = self.state(prob.coating_lift(q0, &cq0));
        // A lift whose q(v) overflows has a NaN merit: it loses.
        let merit = |s: &CoatedState| {
            let m = norm2(&s.f);
            if m.is_nan() {
                f64::INFINITY
            } else {
                m
            }
        };
        if merit(&coating) < merit(&elastic) {
            self.scored(coating)
        } else {
            self.scored(elastic)
        }
    }

    fn residual(&self, s: &CoatedState) -> f64 {
        s.r
    }

    fn step(&self, s: &mut CoatedState) -> bool {
        let prob = self.prob;
        let (a, b0) = (prob.compliance, 1.0 / prob.beta);
        let n = prob.g.len();
        // dq/dv on the active set
        let d: Vec<f64> =
            s.v.iter()
                .enumerate()
                .map(|(p, &v)| {
                    if v > 0.0 && prob.allowed(p) {
                        b0 * (v / a).powf(b0 - 1.0) / a
                    } else {
                        0.0
                    }
                })
                .collect();
        let mask: Vec<bool> = d.iter().map(|&d| d > 0.0).collect();
        let precond: Vec<f64> = (0..n)
            .map(|p| {
                if mask[p] {
                    prob.op.diag(p) + 1.0 / d[p]
                } else {
                    1.0
                }
            })
            .collect();
        let apply = |x: &[f64], out: &mut [f64]| {
            prob.op.apply(x, out, self.par);
            for p in 0..n {
                if mask[p] {
                    out[p] += x[p] / d[p];
                }
            }
        };
        let rhs: Vec<f64> = s.f.iter().map(|f| -f).collect();
        let mut ds = vec![0.0; n];
        let rtol = (1e-2 * s.r).clamp(1e-14, 1e-3);
        let its = match &self.spectral {
            None => pcg(&apply, &precond, &mask, &rhs, &mut ds, rtol, 20 * n.max(50)),
            Some(m) => {
                let t: Vec<f64> = (0..n)
                    .map(|p| {
                        if mask[p] {
                            (prob.op.diag(p) / precond[p]).sqrt()
                        } else {
                            0.0
                        }
                    })
                    .collect();
                let tmt = |r: &[f64], z: &mut [f64]| {
                    let tr: Vec<f64> = (0..n).map(|p| t[p] * r[p]).collect();
                    m.apply(&tr, z, self.par);
                    for p in 0..n {
                        z[p] *= t[p];
                    }
                };
                pcg_with(&apply, &tmt, &mask, &rhs, &mut ds, rtol, 20 * n.max(50))
            }
        };
        if its.is_none() {
            return false;
        }
        let cs = prob.op.mul(&ds, self.par);
        let dv: Vec<f64> = (0..n).map(|p| -s.f[p] - cs[p]).collect();
        let merit = norm2(&s.f);
        let mut t = 1.0;
        for _ in 0..self.params.max_halvings {
            let vt: Vec<f64> = (0..n).map(|p| s.v[p] + t * dv[p]).collect();
            let trial = self.state(vt);
            if norm2(&trial.f) <= (1.0 - 1e-4 * t) * merit {
                *s = self.scored(trial);
                return true;
            }
            t *= 0.5;
        }
        false
    }

    fn pressure(&self, s: CoatedState) -> Vec<f64> {
        s.q
    }

    fn patience(&self) -> usize {
        self.params.patience
    }
}

/// Polonsky-Keer projected CG for the bare contact problem.
struct ActiveSet<'a> {
    prob: &'a Problem<'a>,
    par: Par,
    /// The stopping residual: a state judged against it has a fresh `C q`.
    tol: f64,
    patience: usize,
    /// Preconditioner of the CG on the contact set (`None`: plain PK).
    precond: Option<SqrtLaplacian>,
    /// Force control: `sum q` held at this value, `delta` an unknown and
    /// `prob.g` the gap at `delta = 0` ([`run_force`]).
    load: Option<f64>,
    /// `delta` of the last state handed out ([`Iteration::pressure`]).
    delta: std::cell::Cell<f64>,
}

/// Pressure, `C q`, the conjugate direction and its memory, the residual.
struct ActiveState {
    q: Vec<f64>,
    cq: Vec<f64>,
    t: Vec<f64>,
    g_old: f64,
    conjugate: bool,
    r: f64,
    /// The indentation under force control (0 otherwise).
    delta: f64,
}

impl<'a> ActiveSet<'a> {
    fn new(prob: &'a Problem<'a>, ctl: &Control, params: &Params, load: Option<f64>) -> Self {
        ActiveSet {
            prob,
            par: ctl.par,
            tol: ctl.residual_tol,
            patience: params.active_set_patience,
            precond: params
                .active_set_precond
                .then(|| SqrtLaplacian::new(prob.op.grid())),
            load,
            delta: std::cell::Cell::new(0.0),
        }
    }

    /// `C q` afresh, `delta` (under force control) and the residual.
    fn fresh(&self, s: &mut ActiveState) {
        s.cq = self.prob.op.mul(&s.q, self.par);
        self.rescore(s);
    }

    /// `delta` and the residual from `q` and `C q`. Under force control
    /// `delta` is the mean of `C q - g` over the contact set (where the
    /// solution has it constant), and the residual is that of the gap
    /// `g + delta`.
    fn rescore(&self, s: &mut ActiveState) {
        if self.load.is_none() {
            s.r = self.prob.residual(&s.q, &s.cq);
            return;
        }
        let prob = self.prob;
        let (sum, count) = (0..s.q.len())
            .filter(|&p| s.q[p] > 0.0)
            .fold((0.0, 0usize), |(a, c), p| (a + s.cq[p] - prob.g[p], c + 1));
        s.delta = if count > 0 { sum / count as f64 } else { 0.0 };
        let g: Vec<f64> = prob.g.iter().map(|g| g + s.delta).collect();
        s.r = Problem { g: &g, ..*prob }.residual(&s.q, &s.cq);
    }

    /// Scale the allowed pressures to the load (force control; else no-op).
    /// `false` when none is positive.
    fn to_load(&self, q: &mut [f64]) -> bool {
        let Some(load) = self.load else {
            return true;
        };
        let sum: f64 = q.iter().sum();
        if sum.is_nan() || sum <= 0.0 {
            return false;
        }
        let f = load / sum;
        q.iter_mut().for_each(|v| *v *= f);
        true
    }
}

impl Iteration for ActiveSet<'_> {
    type State = ActiveState;

    fn init(&self, q0: Option<&[f64]>) -> ActiveState {
        let prob = self.prob;
        let n = prob.g.len();
        let q: Vec<f64> = match q0 {
            Some(q0) => (0..n)
                .map(|p| if prob.allowed(p) { q0[p].max(0.0) } else { 0.0 })
                .collect(),
            None => vec![0.0; n],
        };
        let mut q = q;
        if !self.to_load(&mut q) {
            // Force control from nothing: the load spread over the allowed nodes.
            q = (0..n)
                .map(|p| f64::from(u8::from(prob.allowed(p))))
                .collect();
            self.to_load(&mut q);
        }
        let mut s = ActiveState {
            q,
            cq: Vec::new(),
            t: vec![0.0; n],
            g_old: 1.0,
            conjugate: false,
            r: f64::NAN,
            delta: 0.0,
        };
        self.fresh(&mut s);
        s
    }

    fn residual(&self, s: &ActiveState) -> f64 {
        s.r
    }

    fn step(&self, s: &mut ActiveState) -> bool {
        let prob = self.prob;
        let n = prob.g.len();
        let q = &mut s.q;
        // u: the gap C q - g (the gradient of the energy); under force
        // control of the gap g + delta, which sums to 0 over the contact set.
        let u: Vec<f64> = (0..n).map(|p| s.cq[p] - prob.g[p] - s.delta).collect();
        if q.iter().all(|&v| v <= 0.0) {
            // Nothing in contact: a safe under-estimate where the gap is closed.
            let c = prob.op.norm_inf();
            for p in (0..n).filter(|&p| prob.allowed(p)) {
                q[p] = (-u[p]).max(0.0) / c;
            }
            s.conjugate = false;
            self.fresh(s);
            return true;
        }
        // z: the (preconditioned) gradient on the contact set
        let z: Vec<f64> = match &self.precond {
            None => u.clone(),
            Some(m) => {
                let ua: Vec<f64> = (0..n)
                    .map(|p| if q[p] > 0.0 { u[p] } else { 0.0 })
                    .collect();
                let mut z = vec![0.0; n];
                m.apply(&ua, &mut z, self.par);
                z
            }
        };
        // Force control: the direction keeps sum q (zero mean on the contact set).
        let z = if self.load.is_some() {
            let (sum, count) = (0..n)
                .filter(|&p| q[p] > 0.0)
                .fold((0.0, 0usize), |(a, c), p| (a + z[p], c + 1));
            let mean = sum / count.max(1) as f64;
            z.iter().map(|v| v - mean).collect()
        } else {
            z
        };
        let g_new: f64 = (0..n).filter(|&p| q[p] > 0.0).map(|p| u[p] * z[p]).sum();
        let ratio = if s.conjugate { g_new / s.g_old } else { 0.0 };
        let t = &mut s.t;
        for p in 0..n {
            t[p] = if q[p] > 0.0 { z[p] + ratio * t[p] } else { 0.0 };
        }
        s.g_old = g_new;
        let rt = prob.op.mul(t, self.par);
        let (num, den) = (0..n)
            .filter(|&p| q[p] > 0.0)
            .fold((0.0, 0.0), |(a, b), p| (a + u[p] * t[p], b + rt[p] * t[p]));
        if den.is_nan() || den <= 0.0 {
            return false;
        }
        let tau = num / den;
        // `unclipped`: q moved by exactly `-tau t`, so `C q` by `-tau C t`.
        let mut unclipped = true;
        for p in 0..n {
            if q[p] > 0.0 {
                let v = q[p] - tau * t[p];
                unclipped &= v > 0.0;
                q[p] = v.max(0.0);
            }
        }
        // Nodes with a closed gap and no pressure enter contact.
        s.conjugate = true;
        for p in (0..n).filter(|&p| prob.allowed(p)) {
            if q[p] == 0.0 && u[p] < 0.0 {
                q[p] = match self.precond {
                    None => -tau * u[p],
                    Some(_) => -u[p] / prob.op.norm_inf(),
                };
                s.conjugate = false;
            }
        }
        if unclipped && s.conjugate {
            // The contact set held (and with it sum q): update `C q` without
            // a matvec; a state that meets the tolerance is judged on a fresh one.
            for (c, r) in s.cq.iter_mut().zip(&rt) {
                *c -= tau * r;
            }
            self.rescore(s);
            if s.r <= self.tol {
                self.fresh(s);
            }
        } else {
            // Clipped or entering nodes changed sum q: back to the load
            // (which restarts the CG, as the changed set already does).
            s.conjugate &= self.load.is_none();
            if !self.to_load(&mut s.q) {
                return false;
            }
            self.fresh(s);
        }
        true
    }

    fn pressure(&self, s: ActiveState) -> Vec<f64> {
        self.delta.set(s.delta);
        s.q
    }

    fn patience(&self) -> usize {
        self.patience
    }
}
