//! The paper's successive approximations `v_{n+1} = g - C q(v_n)` (spec section 5),
//! optionally damped: `v_{n+1} = (1 - omega) v_n + omega (g - C q(v_n))`.

use wedgecontact_kernel::Par;

use super::driver::{drive, Iteration};
use super::{Control, Outcome, PicardParams, Problem};
use crate::base::error::Result;

/// Run Picard from the pressure `q0` (or a cold start) with damping `omega` in (0, 1].
///
/// ```
/// use wedgecontact_solver::{grid::Grid, operator::Operator, Scene, Face};
/// use wedgecontact_solver::method::{picard, Control, Params, Problem, Termination};
/// use wedgecontact_kernel::Par;
/// let mut s = Scene::table1(Face::Sliding, 2.0);
/// s.lam = f64::INFINITY;
/// let grid = Grid::new(0.5, 0.25).unwrap();
/// let op = Operator::new(&s, &grid, Par::Seq).unwrap();
/// let g: Vec<f64> = (0..grid.len()).map(|p| s.gap(0.05, 0.0, grid.x[p % grid.nx], grid.y[p / grid.nx])).collect();
/// let prob = Problem { op: &op, g: &g, mask: None, compliance: 2.0, beta: 0.4 };
/// let ctl = Control { max_iter: 200, residual_tol: 1e-10, par: Par::Seq, cancel: None };
/// let out = picard::run(&prob, &ctl, &Params::default().picard, None, 1.0).unwrap();
/// assert_eq!(out.termination, Termination::Converged);
/// ```
pub fn run(
    prob: &Problem,
    ctl: &Control,
    params: &PicardParams,
    q0: Option<&[f64]>,
    omega: f64,
) -> Result<Outcome> {
    let method = Picard {
        prob,
        par: ctl.par,
        params,
        omega,
    };
    drive(&method, ctl, q0)
}

struct Picard<'a> {
    prob: &'a Problem<'a>,
    par: Par,
    params: &'a PicardParams,
    omega: f64,
}

/// The Hammerstein variable, its pressure and `C q`.
struct State {
    v: Vec<f64>,
    q: Vec<f64>,
    cq: Vec<f64>,
}

impl Picard<'_> {
    fn state(&self, v: Vec<f64>) -> State {
        let q = self.prob.pressure_of(&v);
        let cq = self.prob.op.mul(&q, self.par);
        State { v, q, cq }
    }
}

impl Iteration for Picard<'_> {
    type State = State;

    fn init(&self, q0: Option<&[f64]>) -> State {
        self.state(self.prob.v_from_pressure(q0, self.par))
    }

    fn residual(&self, s: &State) -> f64 {
        self.prob.residual(&s.q, &s.cq)
    }

    fn step(&self, s: &mut State) -> bool {
        let (omega, g) = (self.omega, self.prob.g);
        let mut v = std::mem::take(&mut s.v);
        for p in 0..v.len() {
            v[p] = (1.0 - omega) * v[p] + omega * (g[p] - s.cq[p]);
        }
        *s = self.state(v);
        true
    }

    fn pressure(&self, s: State) -> Vec<f64> {
        s.q
    }

    fn patience(&self) -> usize {
        self.params.patience
    }

    fn blew_up(&self, r: f64, best: f64, rises: usize) -> bool {
        r > self.params.blow_up * best || rises >= self.params.rises
    }
}
