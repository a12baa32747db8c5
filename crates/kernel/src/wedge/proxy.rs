//! Radial Chebyshev proxy of `K_*` for fine grids.
//!
//! `K_*(r, x, dz)` is analytic in `r` and `x` away from the edge (its nearest
//! singularities sit at `r = 0` and at complex images `r = -x +- i dz`), so on
//! a grid with many radial nodes it is evaluated at `n` Chebyshev radii only and
//! interpolated (barycentric Lagrange) in both radial arguments; `dz` stays exact.
//! The degree doubles (32, 64) until the last Chebyshev coefficients of the
//! proxy fall below the kernel tolerance; if even 64 are not enough (a sharp
//! wedge, radii near the edge), the caller evaluates directly.

use crate::par::Par;
use rayon::prelude::*;
use std::f64::consts::PI;

/// Grids with at most this many radii are evaluated directly.
pub(crate) const MIN_RADII: usize = 48;

/// Chebyshev points of the first kind on `[lo, hi]` and their barycentric weights.
fn nodes(n: usize, lo: f64, hi: f64) -> (Vec<f64>, Vec<f64>) {
    let x = (0..n)
        .map(|j| {
            let t = (PI * (2 * j + 1) as f64 / (2 * n) as f64).cos();
            0.5 * (lo + hi) + 0.5 * (hi - lo) * t
        })
        .collect();
    let w = (0..n)
        .map(|j| {
            let s = (PI * (2 * j + 1) as f64 / (2 * n) as f64).sin();
            if j % 2 == 0 {
                s
            } else {
                -s
            }
        })
        .collect();
    (x, w)
}

/// Lagrange basis values `L_j(r)` at the nodes (exact where `r` is a node).
fn lagrange(r: f64, x: &[f64], w: &[f64]) -> Vec<f64> {
    if let Some(j) = x.iter().position(|&xj| xj == r) {
        let mut l = vec![0.0; x.len()];
        l[j] = 1.0;
        return l;
    }
    let t: Vec<f64> = x.iter().zip(w).map(|(xj, wj)| wj / (r - xj)).collect();
    let s: f64 = t.iter().sum();
    t.into_iter().map(|v| v / s).collect()
}

/// Largest of the last two Chebyshev coefficients in the first radial index,
/// over all `(q, l)`: the size of what the degree-`n` proxy leaves out.
fn tail(d: &[f64], n: usize, m: usize) -> f64 {
    // cos(pi k (2 j + 1) / 2 n) for the two k, once (not per (q, l)).
    let cosines: Vec<Vec<f64>> = [n - 2, n - 1]
        .iter()
        .map(|&k| {
            (0..n)
                .map(|j| (PI * k as f64 * (2 * j + 1) as f64 / (2 * n) as f64).cos())
                .collect()
        })
        .collect();
    let mut worst = 0.0f64;
    for q in 0..n {
        for l in 0..m {
            for cos_k in &cosines {
                let c: f64 = (0..n)
                    .map(|j| d[(j * n + q) * m + l] * cos_k[j])
                    .sum::<f64>()
                    * 2.0
                    / n as f64;
                worst = worst.max(c.abs());
            }
        }
    }
    worst
}

/// Degrees [`radial_chebyshev`] tries on `nr` radii, in order.
pub(crate) fn degrees(nr: usize) -> impl Iterator<Item = usize> {
    [32, 64].into_iter().filter(move |&n| n < nr)
}

/// The smallest of the `n` Chebyshev radii on `[lo, hi]` (what sets their `s`-grid).
pub(crate) fn node_min(n: usize, lo: f64, hi: f64) -> f64 {
    nodes(n, lo, hi).0.into_iter().fold(f64::INFINITY, f64::min)
}

/// The proxy on the Chebyshev radii, `None` when no degree up to 64 reaches
/// `tol` relative to `1/(r + x)`: `direct(cheb_radii)` returns the values on
/// the Chebyshev radii in the layout `(p n + q) m + l`.
pub(crate) fn radial_chebyshev(
    radii: &[f64],
    tol: f64,
    direct: impl Fn(&[f64]) -> Vec<f64>,
) -> Option<Proxy> {
    let lo = radii.iter().cloned().fold(f64::INFINITY, f64::min);
    let hi = radii.iter().cloned().fold(0.0, f64::max);
    let nr = radii.len();
    // Degree 16 leaves ~2e-10 for the Table-1 wedges (radii in [0.5, 1.5]),
    // 32 leaves ~1e-13: start at 32.
    for n in degrees(nr) {
        let (x, w) = nodes(n, lo, hi);
        let d = direct(&x);
        let m = d.len() / (n * n);
        if tail(&d, n, m) < 0.1 * tol / (2.0 * hi) {
            let lagrange = radii.iter().flat_map(|&r| lagrange(r, &x, &w)).collect();
            return Some(Proxy {
                nodes: x,
                lagrange,
                values: d,
            });
        }
    }
    None
}

/// `K_*` on a grid as the radial proxy holds it: the values at `n` Chebyshev
/// radii and the Lagrange basis at the grid's radii; the table is
/// `L D_l L^T` per `dz[l]`.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Proxy {
    pub(crate) nodes: Vec<f64>,
    /// `L_p(radii[a])` at `a n + p`.
    pub(crate) lagrange: Vec<f64>,
    /// `K_*(nodes[p], nodes[q], dz[l])` at `(p n + q) m + l`.
    pub(crate) values: Vec<f64>,
}

impl Proxy {
    /// Number of dz offsets.
    fn m(&self) -> usize {
        self.values.len() / (self.nodes.len() * self.nodes.len())
    }

    /// Row `a` of the interpolated table: `sum_p sum_q L[a][p] L[b][q]
    /// d[p][q][l]` at `b m + l`, added to `row` (zeroed by the caller),
    /// separably (first over `p`, then over `q`).
    pub(crate) fn add_row(&self, a: usize, row: &mut [f64]) {
        let (n, m) = (self.nodes.len(), self.m());
        let (d, l) = (&self.values, &self.lagrange);
        // e[q][l] = sum_p L[a][p] d[p][q][l]
        let mut e = vec![0.0; n * m];
        for (p, &lp) in l[a * n..(a + 1) * n].iter().enumerate() {
            for (ev, dv) in e.iter_mut().zip(&d[p * n * m..(p + 1) * n * m]) {
                *ev += lp * dv;
            }
        }
        for (b, out) in row.chunks_mut(m).enumerate() {
            for (q, &lq) in l[b * n..(b + 1) * n].iter().enumerate() {
                for (o, ev) in out.iter_mut().zip(&e[q * m..(q + 1) * m]) {
                    *o += lq * ev;
                }
            }
        }
    }

    /// The whole interpolated table, layout `(a nr + b) m + l`.
    pub(crate) fn interpolate(&self, par: Par) -> Vec<f64> {
        let (nr, m) = (self.lagrange.len() / self.nodes.len(), self.m());
        let mut values = vec![0.0; nr * nr * m];
        // Write each fresh (calloc'd) row before reading it: a first read maps
        // the shared zero page and the write after it must then flush the
        // other threads' TLBs (an interrupt per page: 17 % of a two-thread
        // Table 1 run went to those). The same zeros, so the same bits.
        let row = |(a, row): (usize, &mut [f64])| {
            row.fill(0.0);
            self.add_row(a, row)
        };
        match par {
            Par::Seq => values.chunks_mut(nr * m).enumerate().for_each(row),
            Par::Rayon => values.par_chunks_mut(nr * m).enumerate().for_each(row),
        }
        values
    }
}
