//! The `s`-quadrature of the Psi line: trapezoid rule in `t = ln s`, or in
//! `tau` with `s = s1 ln(1 + e^tau)` (logarithmic below `s1`, linear above).
//!
//! The integrand `s G(s) cos(dz s)` decays like `s` as `s -> 0`; at large `s` a
//! term of order `u` decays only once `s rho` has passed the turning point
//! `rho s = u` of `K~_{iu}(s rho)`, so the range ends at
//! `s min(r, x) = u_max + (ln(1/tol) + 3) / 2`, with `u_max` the last node of
//! the Psi line (on thin wedges `u_max ~ 1/alpha` is far beyond the
//! `e^{-s (r + x)}` decay of the low orders). A trapezoid rule converges like
//! `e^{-2 pi d / h}` for an integrand analytic in the strip `|Im| < d`:
//!
//! | map | strip | limited by |
//! |---|---|---|
//! | `s = e^t` | `d < b/2`, `d < atan((r + x)/dz)` | log-periodic `K~_{iu}(s x)` at small `s` against the decay of `Q`; `cos(dz s)` outgrowing the Bessel decay at large `s` |
//! | `s = s1 ln(1 + e^tau)` | `d < b/2` | the same at small `s`; `|Im s| <= s1 d`, so `cos(dz s)` grows by at most `e^{dz s1 d}`, paid for by a smaller step |
//!
//! The log map's second bound is not enough: an order `u` does not decay in
//! `s` until `s rho > u`, where `cos(dz s)` has grown by `e^{dz u sin(d) / rho}`
//! against the weight `e^{-b u}` of `Q`. On thin wedges (small `b`) at
//! `dz / rho = 4` this cost the tolerance: 3.8e-8 (B, alpha = 0.1), 1.2e-7
//! (B, 0.5), 3.7e-8 (A, 0.3) at `(0.5, 0.5, 2)`, tol 1e-10 against 1e-12; the
//! softplus map, whose strip bounds `|Im s|` outright, gives <= 3e-10 there.
//! Near the edge (`r + x` small against `dz`) the log map also forces a tiny
//! step over the whole range (17,600 nodes at `r + x = 0.02`, `dz = 2`),
//! while the linear tail needs only `~ dz s_max / pi` nodes (1,640 in all).
//! With `s1 = gamma L / (dz_max d)`, `L = ln(1/tol) + 3`, and the step
//! `h = 2 pi d / ((1 + gamma) L)`, the error stays `e^{-L}`; [`SGrid::new`]
//! takes the `gamma` in [`GAMMAS`] that needs the fewest nodes.
//!
//! The Bessel rows `K~_{iu_i}(s_k rho)` ([`bessel_rows`]) are computed to a
//! per-order budget `eps_i` ([`order_budgets`]: the row norms of `Q` bound
//! what an error in order `i` can do to `K_*`), by region of `(u, x = s rho)`:
//!
//! | region | value |
//! |---|---|
//! | `eps_i >= B_MAX` (the order cannot reach the tolerance) | 0 |
//! | `kseries::covers(u, x)` | the series of `kseries` |
//! | `x <= u`, `x^2/(4u) <= min(ln(eps_i / (SERIES_EPS B_MAX)), 24)` | the same series (its cancellation fits the budget) |
//! | `x > u`, `phi(u, x) > ln(1/eps_i)` (`|K~| <= e^{-phi}`) | 0 |
//! | elsewhere | the order's Chebyshev table in `x` (`ktable`, when it saves Bessel calls) or `crate::bessel` |

use super::fredholm::PsiPart;
use super::kseries::{self, Order};
use super::ktable::{self, OrderTable};
use crate::bessel::k_imag_scaled_unchecked;
use crate::par::dot;
use faer::linalg::matmul::matmul;
use faer::{Accum, MatMut, MatRef};
use std::f64::consts::PI;

/// Nodes per block of the `s` sums (grid and pointwise paths alike).
pub(crate) const S_BLOCK: usize = 128;

/// Values of `gamma` tried for the softplus map (growth `e^{gamma L}` of
/// `cos(dz s)` in the strip, step smaller by `1 + gamma`).
const GAMMAS: [f64; 5] = [0.25, 0.5, 1.0, 2.0, 4.0];

/// `ln(1 + e^tau)` without overflow.
fn softplus(tau: f64) -> f64 {
    if tau > 0.0 {
        tau + (-tau).exp().ln_1p()
    } else {
        tau.exp().ln_1p()
    }
}

/// The inverse of [`softplus`] at `v > 0`: `ln(e^v - 1)`.
fn inv_softplus(v: f64) -> f64 {
    if v < 30.0 {
        v.exp_m1().ln()
    } else {
        v + (-(-v).exp()).ln_1p()
    }
}

/// Trapezoid nodes `s_k = s(tau_k)` with weights `h s'(tau_k)`.
#[derive(Debug, Clone)]
pub(crate) struct SGrid {
    s: Vec<f64>,
    w: Vec<f64>,
    /// `(sum_min, dz_max)` bits: with the wedge they determine the nodes.
    key: (u64, u64),
}

/// The trapezoid rule [`SGrid::new`] would build, before anything is
/// allocated: its node count (in `f64`, so that an absurd range cannot wrap a
/// `usize`) and how to make the nodes.
#[derive(Debug, Clone, Copy)]
pub(crate) struct SPlan {
    /// Number of nodes.
    pub(crate) nodes: f64,
    /// `Some((s1, tau_a, tau_b))` for the softplus map, `None` for `s = e^t`
    /// over `[t_min, t_max]`.
    map: Option<(f64, f64, f64)>,
    t_range: (f64, f64),
}

impl SPlan {
    /// The rule for all pairs with `r + x >= sum_min` and `|dz| <= dz_max`,
    /// for a Psi line with orders up to `u_max` (`log_only`: the `s = e^t` map only).
    pub(crate) fn new(
        sum_min: f64,
        dz_max: f64,
        rate: f64,
        tol: f64,
        u_max: f64,
        log_only: bool,
    ) -> Self {
        let lt = (1.0 / tol).ln();
        let t_min = (1e-3 * tol / sum_min).ln();
        let t_max = ((2.0 * u_max + lt + 3.0) / sum_min).ln();
        let d_small = 0.4 * rate.min(PI);
        let d = (0.8 * (sum_min / dz_max.max(1e-300)).atan()).min(d_small);
        let h = 2.0 * PI * d / (lt + 3.0);
        let n_log = ((t_max - t_min) / h).ceil() + 1.0;
        // The log map only where dz_max = 0 (then it is the softplus map's
        // limit) or when asked for (`log_only`, the previous route).
        // The softplus map for each gamma: (nodes, s1, tau range).
        let (s_min, s_max) = (t_min.exp(), t_max.exp());
        // A grid for |dz| <= dz_soft also serves |dz| <= dz_max; the floor keeps
        // s1 finite for subnormal dz (cos(dz s) is then 1 to 1e-12 on the range).
        let dz_soft = dz_max.max(1e-6 / s_max);
        let best = GAMMAS
            .iter()
            .filter(|_| dz_max > 0.0 && !log_only)
            .map(|&gamma| {
                let s1 = gamma * (lt + 3.0) / (dz_soft * d_small);
                let h = 2.0 * PI * d_small / ((1.0 + gamma) * (lt + 3.0));
                let (a, b) = (inv_softplus(s_min / s1), inv_softplus(s_max / s1));
                (((b - a) / h).ceil() + 1.0, s1, a, b)
            })
            .min_by(|p, q| p.0.total_cmp(&q.0));
        match best {
            Some((n, s1, a, b)) => SPlan {
                nodes: n,
                map: Some((s1, a, b)),
                t_range: (t_min, t_max),
            },
            None => SPlan {
                nodes: n_log,
                map: None,
                t_range: (t_min, t_max),
            },
        }
    }
}

impl SGrid {
    /// Nodes for all pairs with `r + x >= sum_min` and `|dz| <= dz_max`,
    /// for a Psi line with orders up to `u_max` (`log_only`: the `s = e^t` map only).
    /// Callers bound [`SPlan::nodes`] first (see `Wedge::psi_cost`).
    #[cfg(test)]
    pub(crate) fn new(
        sum_min: f64,
        dz_max: f64,
        rate: f64,
        tol: f64,
        u_max: f64,
        log_only: bool,
    ) -> Self {
        let plan = SPlan::new(sum_min, dz_max, rate, tol, u_max, log_only);
        Self::from_plan(&plan, sum_min, dz_max)
    }

    /// The nodes of `plan` (made for `sum_min`, `dz_max`).
    pub(crate) fn from_plan(plan: &SPlan, sum_min: f64, dz_max: f64) -> Self {
        let n = plan.nodes as usize;
        let (s, w): (Vec<f64>, Vec<f64>) = match plan.map {
            Some((s1, a, b)) => {
                let h = (b - a) / (n - 1) as f64;
                (0..n)
                    .map(|k| {
                        let tau = a + k as f64 * h;
                        (s1 * softplus(tau), h * s1 / (1.0 + (-tau).exp()))
                    })
                    .unzip()
            }
            None => {
                let (t_min, t_max) = plan.t_range;
                let h = (t_max - t_min) / (n - 1) as f64;
                (0..n)
                    .map(|k| {
                        let s = (t_min + k as f64 * h).exp();
                        (s, h * s)
                    })
                    .unzip()
            }
        };
        SGrid {
            s,
            w,
            key: (sum_min.to_bits(), dz_max.to_bits()),
        }
    }

    pub(crate) fn key(&self) -> (u64, u64) {
        self.key
    }
    pub(crate) fn len(&self) -> usize {
        self.s.len()
    }
    #[cfg(test)]
    pub(crate) fn node(&self, k: usize) -> f64 {
        self.s[k]
    }

    /// `out[q] = w_k cos(dz s_k)` for `k = k0 + q`.
    pub(crate) fn cos_weights(&self, k0: usize, dz: f64, out: &mut [f64]) {
        for (q, o) in out.iter_mut().enumerate() {
            let k = k0 + q;
            *o = self.w[k] * (dz * self.s[k]).cos();
        }
    }

    /// `Int_0^inf G(s) cos(dz s) ds` for `G` given at the nodes: partial sums
    /// over blocks of `S_BLOCK` nodes (the grid path sums in the same order).
    pub(crate) fn integrate(&self, g: impl Fn(usize) -> f64, dz: f64) -> f64 {
        let mut acc = 0.0;
        let mut c = vec![0.0; S_BLOCK.min(self.len())];
        for k0 in (0..self.len()).step_by(S_BLOCK) {
            let len = S_BLOCK.min(self.len() - k0);
            self.cos_weights(k0, dz, &mut c[..len]);
            let gv: Vec<f64> = (k0..k0 + len).map(&g).collect();
            acc += dot(&c[..len], &gv);
        }
        acc
    }
}

/// For one radius `rho`: `b[k][i] = K~_{i u_i}(s_k rho)` and `y[k] = Q b[k]`.
#[derive(Debug, Clone)]
pub(crate) struct Rows {
    n: usize,
    b: Vec<f64>,
    y: Vec<f64>,
}

impl Rows {
    /// Bytes held by these rows.
    pub(crate) fn bytes(&self) -> usize {
        8 * (self.b.len() + self.y.len())
    }

    /// `K~(s_k r)^T Q K~(s_k x)` with `self` at `r` and `other` at `x`.
    #[inline]
    pub(crate) fn dot_bq(&self, other: &Rows, k: usize) -> f64 {
        let n = self.n;
        dot(&self.b[k * n..(k + 1) * n], &other.y[k * n..(k + 1) * n])
    }
}

/// Bound on `|K~_{iu}(x)|` at the grid's arguments: the envelope
/// `sqrt(2 pi / u)` for `u >= 1`, `~ln(2/x) + 1 <= 40` for small `u` at
/// `x >= 1e-16` (`K~_{iu} -> K_0`).
const B_MAX: f64 = 64.0;

/// Absolute error of [`kseries::Order::eval_with_phase`] relative to `B_MAX`, per unit
/// of the peak `e^{x^2 / (4u)}` of its terms (the cancellation it suffers).
const SERIES_EPS: f64 = 1e-14;

/// Largest `x^2 / (4u)` for the series past its default region (its terms,
/// ~`e x^2 / (4u)` of them, stay cheaper than the general routine).
const SERIES_PEAK_MAX: f64 = 24.0;

/// Per-order error budgets `eps_i` for [`bessel_rows`]: an entry of a row
/// known to be below `eps_i` in size may be left at 0, and an entry computed
/// to `eps_i` is good enough.
///
/// Changing the rows of radius `rho` by `delta_i(s)` changes `K_*(rho, x, dz)`
/// by at most `sum_i sum_k w_k |delta_i(s_k)| sum_j |Q_ij| B_MAX` (and the
/// same for the rows of `x`, `Q` is symmetric). With `|delta_i| <= eps_i`,
/// `sum_k w_k <= S` (the whole `s` range) and
/// `eps_i = 0.01 tol / (4 n B_MAX S rho_max ||Q_i||_1)` the total is below
/// `0.01 tol / (r + x)` for every pair with `r, x <= rho_max`. The weight
/// `||Q_i||_1` falls like `e^{-b u_i}` (to 1e-25 at the top of a thin free
/// wedge's Psi line), so most orders need far less than full precision.
pub(crate) fn order_budgets(psi: &PsiPart, sg: &SGrid, rho_max: f64, tol: f64) -> Vec<f64> {
    let n = psi.u.len();
    let range: f64 = sg.w.iter().sum();
    let scale = 0.01 * tol / (4.0 * n as f64 * B_MAX * range * rho_max);
    (0..n)
        .map(|i| {
            let norm: f64 = psi.q[i * n..(i + 1) * n].iter().map(|v| v.abs()).sum();
            scale / norm
        })
        .collect()
}

/// Largest `x^2 / (4u)` of the series for an order with budget `eps`.
fn series_peak(eps: f64) -> f64 {
    (eps / (SERIES_EPS * B_MAX)).ln().min(SERIES_PEAK_MAX)
}

/// `phi` beyond which an order with budget `eps` is left at 0.
fn zero_cut(eps: f64) -> f64 {
    -(eps.min(1.0)).ln()
}

/// `phi(u, x) = sqrt(x^2 - u^2) - u acos(u / x)` for `x > u`: `|K~_{iu}(x)| <= e^{-phi}`.
fn phi(u: f64, x: f64) -> f64 {
    (x * x - u * u).sqrt() - u * (u / x).acos()
}

/// Interpolation tolerance of the tables: the budget, but never below the
/// accuracy of the Bessel routine itself (~1e-14 of the envelope), which a
/// tighter tail test would only measure.
const TABLE_TOL_MIN: f64 = 1e-14;

/// For each order, `(x_lo, x_hi, tail_tol)` of a Chebyshev table of
/// `K~_{iu}` over its general region (past the series, before the zero
/// cut-off) when that costs fewer Bessel calls than the rows of `radii` would
/// make directly (`None` otherwise); build them with [`TablePlan::build_one`].
pub(crate) fn table_plan(psi: &PsiPart, sg: &SGrid, radii: &[f64], eps: &[f64]) -> TablePlan {
    let s_last = sg.s.last().copied().unwrap_or(0.0);
    let rho_max = radii.iter().cloned().fold(0.0, f64::max);
    let count = |lo: f64, hi: f64| -> usize {
        radii
            .iter()
            .map(|&rho| {
                let a = sg.s.partition_point(|&s| s * rho <= lo);
                let b = sg.s.partition_point(|&s| s * rho <= hi);
                b - a
            })
            .sum()
    };
    psi.u
        .iter()
        .zip(eps)
        .map(|(&u, &e)| {
            if e >= B_MAX {
                return None;
            }
            let x_lo = if u >= kseries::U_MIN {
                let top = 2.0 * (series_peak(e).max(4.0) * u).sqrt();
                kseries::X_MAX.max(u.min(top))
            } else {
                kseries::X_MAX
            };
            // First x past u with phi > cut (phi grows with x there).
            let cut = zero_cut(e);
            let (mut a, mut b) = (u, u + cut + 2.0);
            while phi(u, b) <= cut {
                b = u + 2.0 * (b - u);
            }
            for _ in 0..60 {
                let m = 0.5 * (a + b);
                if phi(u, m) > cut {
                    b = m;
                } else {
                    a = m;
                }
            }
            let x_hi = b.min(s_last * rho_max);
            if x_hi <= x_lo {
                return None;
            }
            let panels = ((x_hi / ktable::H).floor() - (x_lo / ktable::H).floor() + 1.0).max(1.0);
            let calls = panels * ktable::H * ktable::CALLS_PER_UNIT;
            let direct = count(x_lo, x_hi) as f64;
            (direct > 2.0 * calls).then_some((x_lo, x_hi, (0.1 * e).max(TABLE_TOL_MIN)))
        })
        .collect::<Vec<_>>()
        .into()
}

/// Which orders get a table, over which range (see [`table_plan`]).
#[derive(Debug, Clone)]
pub(crate) struct TablePlan(Vec<Option<(f64, f64, f64)>>);

impl From<Vec<Option<(f64, f64, f64)>>> for TablePlan {
    fn from(v: Vec<Option<(f64, f64, f64)>>) -> Self {
        TablePlan(v)
    }
}

impl TablePlan {
    /// A hash of the plan's bits (FNV-1a): with the row key it fixes the rows.
    pub(crate) fn key(&self) -> u64 {
        let mut h = 0xcbf2_9ce4_8422_2325u64;
        for (i, p) in self.0.iter().enumerate() {
            let (a, b, c) = p.unwrap_or((-1.0, -1.0, -1.0));
            for v in [i as u64, a.to_bits(), b.to_bits(), c.to_bits()] {
                h = (h ^ v).wrapping_mul(0x0100_0000_01b3);
            }
        }
        h
    }

    /// True when no order gets a table.
    pub(crate) fn is_empty(&self) -> bool {
        self.0.iter().all(Option::is_none)
    }

    /// The table of order `i` (`None` if the plan has none): a pure function
    /// of the plan, so the caller may build the orders on any thread.
    pub(crate) fn build_one(&self, psi: &PsiPart, i: usize) -> Option<OrderTable> {
        self.0[i].map(|(lo, hi, tol)| OrderTable::new(psi.u[i], lo, hi, tol))
    }
}

/// What the rows of every radius of a grid share: the orders' budgets, their
/// Chebyshev tables and the `ln s` part of the series phases.
#[derive(Debug)]
pub(crate) struct RowShared {
    eps: Vec<f64>,
    tables: Vec<Option<OrderTable>>,
    /// `(sin, cos)(u_i ln(s_k / 2) + phi_i)` at `k * n + i`, for `k < k_phase`.
    phase: Vec<(f64, f64)>,
    k_phase: usize,
}

impl RowShared {
    /// For rows of radii down to `rho_min` (`tables` from [`TablePlan::build_one`]).
    pub(crate) fn new(
        psi: &PsiPart,
        sg: &SGrid,
        rho_min: f64,
        eps: Vec<f64>,
        tables: Vec<Option<OrderTable>>,
    ) -> Self {
        // The series reaches x = 2 sqrt(peak u) at most (peak >= 4), or X_MAX.
        let top = psi
            .u
            .iter()
            .zip(&eps)
            .map(|(&u, &e)| 2.0 * (series_peak(e).max(4.0) * u).sqrt())
            .fold(kseries::X_MAX, f64::max);
        let k_phase = sg.s.partition_point(|&s| s * rho_min <= top);
        let consts: Vec<f64> = psi
            .u
            .iter()
            .map(|&u| {
                if u >= kseries::U_MIN {
                    Order::new(u).phase()
                } else {
                    0.0
                }
            })
            .collect();
        let phase = (0..k_phase)
            .flat_map(|k| {
                let l = (0.5 * sg.s[k]).ln();
                psi.u
                    .iter()
                    .zip(&consts)
                    .map(move |(&u, &c)| (u * l + c).sin_cos())
            })
            .collect();
        RowShared {
            eps,
            tables,
            phase,
            k_phase,
        }
    }
}

/// Bessel table and its image under `Q` for one radius, each entry to its
/// order's budget ([`order_budgets`]); where an order has a Chebyshev table
/// ([`table_plan`]) its general region is read from it.
pub(crate) fn bessel_rows(psi: &PsiPart, sg: &SGrid, rho: f64, shared: &RowShared) -> Rows {
    let n = psi.u.len();
    let (eps, tables) = (&shared.eps, &shared.tables);
    let mut b = vec![0.0; n * sg.len()];
    // Orders u >= U_MIN where `kseries::covers`: the series with its phase
    // split off; beyond, up to the peak its budget allows (`peak`, in x^2/(4u)).
    let orders: Vec<Option<Order>> = psi
        .u
        .iter()
        .map(|&u| (u >= kseries::U_MIN).then(|| Order::new(u)))
        .collect();
    let peak: Vec<f64> = eps.iter().map(|&e| series_peak(e)).collect();
    // Past the turning point |K~_{iu}(x)| <= e^{-phi}: below eps_i (phi >
    // cut_i) it is left at 0 (no Bessel call). An order whose budget exceeds
    // B_MAX is left at 0 everywhere.
    let cut: Vec<f64> = eps.iter().map(|&e| zero_cut(e)).collect();
    // The series phase u ln(s rho / 2) + phi_u: the shared (sin, cos) at s_k
    // turned by u ln(rho) (one sin_cos per order, not per entry).
    let ln_rho = rho.ln();
    let turn: Vec<(f64, f64)> = psi.u.iter().map(|&u| (u * ln_rho).sin_cos()).collect();
    for k in 0..sg.len() {
        let x = sg.s[k] * rho;
        let phase = |i: usize| -> (f64, f64) {
            if k < shared.k_phase {
                let ((sa, ca), (sb, cb)) = (shared.phase[k * n + i], turn[i]);
                (sa * cb + ca * sb, ca * cb - sa * sb)
            } else {
                let o = orders[i].as_ref().expect("series orders have u >= U_MIN");
                (psi.u[i] * (0.5 * x).ln() + o.phase()).sin_cos()
            }
        };
        for (i, (&u, o)) in psi.u.iter().zip(&orders).enumerate() {
            b[k * n + i] = match o {
                _ if eps[i] >= B_MAX => 0.0,
                Some(o) if kseries::covers(u, x) => o.eval_with_phase(x, phase(i)),
                Some(o) if x <= u && 0.25 * x * x <= peak[i] * u => o.eval_with_phase(x, phase(i)),
                _ if x > u && phi(u, x) > cut[i] => 0.0,
                _ => match &tables[i] {
                    Some(t) => t.eval(x),
                    None => k_imag_scaled_unchecked(u, x),
                },
            };
        }
    }
    // y[k] = Q b[k] for every node at once: Y = B Q^T, one matrix product
    // (serial: the callers parallelise over radii, and a fixed schedule keeps
    // the bits independent of the thread count). The row-by-row loop was 60 %
    // of a thin-wedge grid (n = 500 orders at alpha = 0.1).
    let ns = sg.len();
    let mut y = vec![0.0; n * ns];
    matmul(
        MatMut::from_row_major_slice_mut(&mut y, ns, n),
        Accum::Replace,
        MatRef::from_row_major_slice(&b, ns, n),
        MatRef::from_row_major_slice(&psi.q, n, n).transpose(),
        1.0,
        faer::Par::Seq,
    );
    Rows { n, b, y }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `Int_0^inf e^{-a s} cos(dz s) ds = a / (a^2 + dz^2)` on the grid for `r + x = a`.
    fn laplace_cosine(sg: &SGrid, a: f64, dz: f64) -> f64 {
        sg.integrate(|k| (-a * sg.s[k]).exp(), dz) - a / (a * a + dz * dz)
    }

    #[test]
    fn softplus_map_near_the_edge_is_small_and_exact() {
        // r + x = 0.02 against dz = 2 (a punch 0.01 from the edge).
        let (tol, rate, u_max) = (1e-10, 1.2, 16.0);
        let log = SGrid::new(0.02, 2.0, rate, tol, u_max, true);
        let new = SGrid::new(0.02, 2.0, rate, tol, u_max, false);
        assert!(
            log.len() > 15_000 && new.len() < 2_500,
            "{} {}",
            log.len(),
            new.len()
        );
        for sg in [&log, &new] {
            for (a, dz) in [
                (0.02, 2.0),
                (0.02, 0.0),
                (0.05, 1.3),
                (1.0, 2.0),
                (0.3, 0.01),
            ] {
                // Error relative to 1/a, like K_* relative to 1/(r + x).
                let e = laplace_cosine(sg, a, dz).abs() * a;
                assert!(e < tol, "{} nodes, a = {a}, dz = {dz}: {e:e}", sg.len());
            }
        }
    }

    #[test]
    fn series_past_its_default_region_meets_its_error_claim() {
        // Below the turning point with x^2/(4u) up to SERIES_PEAK_MAX the
        // series loses ~e^{x^2/(4u)} of its precision: bessel_rows uses it
        // only where SERIES_EPS B_MAX e^{x^2/(4u)} is within the budget.
        let mut worst = 0.0f64;
        for u in [20.0, 45.5, 80.0, 124.3] {
            let o = Order::new(u);
            let top = u.min(2.0 * (SERIES_PEAK_MAX * u).sqrt());
            for i in 0..200 {
                let x = 4.0 * u.sqrt() + (top - 4.0 * u.sqrt()) * i as f64 / 199.0;
                let a = o.eval(x, (0.5 * x).ln());
                let b = k_imag_scaled_unchecked(u, x);
                let claim = SERIES_EPS * B_MAX * (0.25 * x * x / u).exp();
                worst = worst.max((a - b).abs() / claim);
            }
        }
        assert!(worst < 1.0, "worst {worst:e} of the claimed error");
    }

    #[test]
    fn tiny_dz_gives_finite_nodes() {
        // A subnormal dz once overflowed s1 and left a single NaN node.
        for dz in [f64::from_bits(1), 2.2250738585e-313, 1e-300, 1e-30] {
            let sg = SGrid::new(2.0, dz, 1.2, 1e-10, 16.0, false);
            assert!(sg.len() > 10 && sg.s.iter().chain(&sg.w).all(|v| v.is_finite()));
            let e = laplace_cosine(&sg, 2.0, dz).abs() * 2.0;
            assert!(e < 1e-10, "dz = {dz:e}: {e:e}");
        }
    }

    #[test]
    fn log_map_is_the_limit_without_dz() {
        // dz_max = 0: no cos(dz s) growth, the log map with the strip of the
        // small-s bound (what the softplus map tends to as gamma -> infinity).
        for rate in [0.2, 1.2, 3.0] {
            let a = SGrid::new(1.0, 0.0, rate, 1e-10, 16.0, true);
            let b = SGrid::new(1.0, 0.0, rate, 1e-10, 16.0, false);
            assert_eq!((a.s, a.w), (b.s, b.w));
            let c = SGrid::new(1.0, 2.0, rate, 1e-10, 16.0, false);
            assert!(laplace_cosine(&c, 1.0, 2.0).abs() < 1e-10);
        }
    }
}
