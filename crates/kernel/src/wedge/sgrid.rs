//! The `s`-quadrature of the Psi line: trapezoid rule in `t = ln s`.
//!
//! The integrand `s G(s) cos(dz s)` is analytic in a strip `|Im t| < d` with
//! `d < atan((r + x)/dz)` (where `cos` starts to outgrow the Bessel decay) and
//! `d < b/2` (where the log-periodic `K~_{iu}(s x)` at small `s` outgrow the
//! decay of `Q`), so the rule converges like `e^{-2 pi d / h}`. It decays like
//! `s` as `s -> 0`; at large `s` a term of order `u` decays only once `s rho`
//! has passed the turning point `rho s = u` of `K~_{iu}(s rho)`, so the range
//! ends at `s min(r, x) = u_max + (ln(1/tol) + 3) / 2`, with `u_max` the last
//! node of the Psi line (on thin wedges `u_max ~ 1/alpha` is far beyond the
//! `e^{-s (r + x)}` decay of the low orders).

use super::fredholm::PsiPart;
use super::kseries::{self, Order};
use crate::bessel::k_imag_scaled_unchecked;
use faer::linalg::matmul::matmul;
use faer::{Accum, MatMut, MatRef};

/// Nodes per block of the `s` sums (grid and pointwise paths alike).
pub(crate) const S_BLOCK: usize = 128;

/// Trapezoid nodes `s_k = e^{t_k}` with weights `h s_k`.
#[derive(Debug, Clone)]
pub(crate) struct SGrid {
    s: Vec<f64>,
    w: Vec<f64>,
    /// `(sum_min, dz_max)` bits: with the wedge they determine the nodes.
    key: (u64, u64),
}

impl SGrid {
    /// Nodes for all pairs with `r + x >= sum_min` and `|dz| <= dz_max`,
    /// for a Psi line with orders up to `u_max`.
    pub(crate) fn new(sum_min: f64, dz_max: f64, rate: f64, tol: f64, u_max: f64) -> Self {
        let lt = (1.0 / tol).ln();
        let t_min = (1e-3 * tol / sum_min).ln();
        let t_max = ((2.0 * u_max + lt + 3.0) / sum_min).ln();
        let d =
            (0.8 * (sum_min / dz_max.max(1e-300)).atan()).min(0.4 * rate.min(std::f64::consts::PI));
        let h = 2.0 * std::f64::consts::PI * d / (lt + 3.0);
        let n = ((t_max - t_min) / h).ceil() as usize + 1;
        let h = (t_max - t_min) / (n - 1) as f64;
        let s: Vec<f64> = (0..n).map(|k| (t_min + k as f64 * h).exp()).collect();
        let w = s.iter().map(|s| h * s).collect();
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
    /// `K~(s_k r)^T Q K~(s_k x)` with `self` at `r` and `other` at `x`.
    #[inline]
    pub(crate) fn dot_bq(&self, other: &Rows, k: usize) -> f64 {
        let n = self.n;
        dot(&self.b[k * n..(k + 1) * n], &other.y[k * n..(k + 1) * n])
    }
}

/// `sum a_i b_i` with four independent partial sums (a single running sum is
/// bound by the latency of one add per term); a fixed order, so deterministic.
#[inline]
pub(crate) fn dot(a: &[f64], b: &[f64]) -> f64 {
    let (ca, cb) = (a.chunks_exact(4), b.chunks_exact(4));
    let tail: f64 = ca
        .remainder()
        .iter()
        .zip(cb.remainder())
        .map(|(x, y)| x * y)
        .sum();
    let mut acc = [0.0f64; 4];
    for (x, y) in ca.zip(cb) {
        for l in 0..4 {
            acc[l] += x[l] * y[l];
        }
    }
    (acc[0] + acc[1]) + (acc[2] + acc[3]) + tail
}

/// Bessel table and its image under `Q` for one radius.
pub(crate) fn bessel_rows(psi: &PsiPart, sg: &SGrid, rho: f64) -> Rows {
    let n = psi.u.len();
    let mut b = vec![0.0; n * sg.len()];
    // Orders u >= U_MIN where `kseries::covers`: the series with its phase split off.
    let orders: Vec<Option<Order>> = psi
        .u
        .iter()
        .map(|&u| (u >= kseries::U_MIN).then(|| Order::new(u)))
        .collect();
    for k in 0..sg.len() {
        let x = sg.s[k] * rho;
        let ln_half_x = (0.5 * x).ln();
        for (i, (&u, o)) in psi.u.iter().zip(&orders).enumerate() {
            // Past the turning point |K~_{iu}(x)| <= e^{-phi}, phi = sqrt(x^2 - u^2)
            // - u acos(u / x): below e^{-60} it is left at 0 (no Bessel call).
            b[k * n + i] = match o {
                Some(o) if kseries::covers(u, x) => o.eval(x, ln_half_x),
                _ if x > u && (x * x - u * u).sqrt() - u * (u / x).acos() > 60.0 => 0.0,
                _ => k_imag_scaled_unchecked(u, x),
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
