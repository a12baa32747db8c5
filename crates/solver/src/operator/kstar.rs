//! The `K_*` part of the operator on one grid, in the frequency domain along y.

use rayon::prelude::*;
use wedgecontact_kernel::wedge::{ChebyshevTable, KStarTable};
use wedgecontact_kernel::Par;

use super::abs_sums::Factors;
use super::fft::{chunks_fft, dot2, Fft, Work};
use crate::geometry::grid::Grid;
use wedgecontact_kernel::par::dot;

/// The `K_*` part of an operator on one grid, in the frequency domain along
/// y: a pure function of the wedge and the grid, kept in a [`KernelCache`]
/// (scenes differing only in coating or load, and repeated grids, share it).
#[derive(Debug)]
pub(crate) struct KStarPart {
    pub(super) blocks: Blocks,
    /// The diagonal `C_R(0, 0) + h^2 K_*(r_i, r_i, 0)`.
    pub(super) diag: Vec<f64>,
    /// `sum_k |C_R + C_*|` of block `m` on line `i`, at `i * ny + m`.
    pub(super) abs_sums: Vec<f64>,
}

/// How the blocks are held.
#[derive(Debug)]
pub(super) enum Blocks {
    /// The circulant eigenvalues of `C_R + h^2 K_*` along y, `hat T_f[i][k]`
    /// at `(i * ny + f) * nx + k` (`ny` bins: the period is `2 ny - 2`).
    Dense(Vec<f64>),
    /// `h^2 K_*` through the radial Chebyshev proxy, `C_R` apart (its 2-D FFT).
    LowRank(LowRank),
}

/// `h^2 K_*(r_i, r_k, m h) = h^2 sum_pq L[i][p] D_m[p][q] L[k][q]`: the FFT
/// along y commutes with the interpolation, so per bin `f` the block is
/// `L (h^2 hat D_f) L^T`, an `O(nx n)` product instead of `O(nx^2)`.
#[derive(Debug)]
pub(super) struct LowRank {
    /// Number `n` of Chebyshev radii.
    pub(super) n: usize,
    /// `L[k][p]` at `k * n + p`.
    pub(super) lag: Vec<f64>,
    /// `h^2 hat D_f[p][q]` at `(f * n + p) * n + q`.
    pub(super) dhat: Vec<f64>,
    /// `D_m[p][q]` at `(p * n + q) * ny + m` (for single entries).
    pub(super) d: Vec<f64>,
}

impl KStarPart {
    /// Bytes held.
    pub(crate) fn bytes(&self) -> usize {
        let blocks = match &self.blocks {
            Blocks::Dense(hat) => hat.len(),
            Blocks::LowRank(l) => l.lag.len() + l.dhat.len() + l.d.len(),
        };
        8 * (blocks + self.diag.len() + self.abs_sums.len())
    }

    /// Number of Chebyshev radii of a factored part (`None`: dense).
    pub(crate) fn degree(&self) -> Option<usize> {
        match &self.blocks {
            Blocks::Dense(_) => None,
            Blocks::LowRank(l) => Some(l.n),
        }
    }

    /// True when the blocks hold `C_R` too (no 2-D FFT of `C_R` is needed).
    pub(super) fn holds_cr(&self) -> bool {
        matches!(self.blocks, Blocks::Dense(_))
    }

    /// Transform `table` in place into the spectra of `C_R + h^2 K_*` along y.
    pub(super) fn dense(
        table: KStarTable,
        cr: &[f64],
        grid: &Grid,
        fy: &Fft,
        par: Par,
    ) -> KStarPart {
        let (nx, ny, h2) = (grid.nx, grid.ny, grid.h * grid.h);
        debug_assert_eq!((table.radii.len(), table.dz.len()), (nx, ny));
        let l = fy.len();
        let mut hat = table.values;
        let mut abs_sums = vec![0.0; nx * ny];
        let mut diag = vec![0.0; nx];
        for (i, d) in diag.iter_mut().enumerate() {
            *d = cr[0] + h2 * hat[(i * nx + i) * ny];
        }
        // Slab i holds [k][m]: per k, the row sums and the even extension's
        // spectrum (ny real bins), written frequency-major [f][k] via `tmp`.
        let slab = |(w, tmp): &mut (Work, Vec<f64>), i: usize, s: &mut [f64], sums: &mut [f64]| {
            for k in 0..nx {
                let row = &s[k * ny..(k + 1) * ny];
                w.x.fill(0.0);
                for m in 0..ny {
                    let t = cr[m * nx + i.abs_diff(k)] + h2 * row[m];
                    sums[m] += t.abs();
                    w.x[m] = t;
                    if m > 0 {
                        w.x[l - m] = t;
                    }
                }
                fy.forward(w);
                for f in 0..ny {
                    tmp[f * nx + k] = w.spec[f].re;
                }
            }
            s.copy_from_slice(tmp);
        };
        let init = || (fy.work(), vec![0.0; nx * ny]);
        match par.for_work(nx * nx * ny * 64) {
            Par::Seq => {
                let mut w = init();
                hat.chunks_mut(nx * ny)
                    .zip(abs_sums.chunks_mut(ny))
                    .enumerate()
                    .for_each(|(i, (s, sums))| slab(&mut w, i, s, sums));
            }
            Par::Rayon => hat
                .par_chunks_mut(nx * ny)
                .zip(abs_sums.par_chunks_mut(ny))
                .enumerate()
                .for_each_init(init, |w, (i, (s, sums))| slab(w, i, s, sums)),
        }
        KStarPart {
            blocks: Blocks::Dense(hat),
            diag,
            abs_sums,
        }
    }

    /// Keep the proxy's factors and the spectra of `h^2 D_m[p][q]` along y.
    /// The row sums come from the factors by blocks of one proven sign
    /// (`abs_sums.rs`, serial per line, so the bits do not depend on the
    /// threads); the diagonal is summed in the kernel's order (bit for bit
    /// the dense part's).
    pub(super) fn low_rank(
        c: ChebyshevTable,
        cr: &[f64],
        grid: &Grid,
        fy: &Fft,
        par: Par,
    ) -> KStarPart {
        let (nx, ny, h2) = (grid.nx, grid.ny, grid.h * grid.h);
        debug_assert_eq!((c.radii.len(), c.dz.len()), (nx, ny));
        let (n, l) = (c.degree(), fy.len());
        let (lag, d) = (c.lagrange(), c.values());
        let diag: Vec<f64> = (0..nx)
            .map(|i| {
                let li = &lag[i * n..(i + 1) * n];
                let mut e = vec![0.0; n];
                for (p, &lp) in li.iter().enumerate() {
                    for (q, eq) in e.iter_mut().enumerate() {
                        *eq += lp * d[(p * n + q) * ny];
                    }
                }
                let mut k = 0.0;
                for (lq, eq) in li.iter().zip(&e) {
                    k += lq * eq;
                }
                cr[0] + h2 * k
            })
            .collect();
        let abs_sums = Factors::new(lag, d, &c.radii, n, h2).abs_sums(cr, ny, par);
        // Spectra per pair (p, q), [pq][f], then frequency-major [f][pq].
        let mut spec = vec![0.0; n * n * ny];
        chunks_fft(par, fy, &mut spec, ny, |w, pq, out| {
            let row = &d[pq * ny..(pq + 1) * ny];
            w.x.fill(0.0);
            for m in 0..ny {
                let t = h2 * row[m];
                w.x[m] = t;
                if m > 0 {
                    w.x[l - m] = t;
                }
            }
            fy.forward(w);
            for (o, s) in out.iter_mut().zip(&w.spec) {
                *o = s.re;
            }
        });
        let mut dhat = vec![0.0; n * n * ny];
        for pq in 0..n * n {
            for f in 0..ny {
                dhat[f * n * n + pq] = spec[pq * ny + f];
            }
        }
        KStarPart {
            blocks: Blocks::LowRank(LowRank {
                n,
                lag: c.lagrange().to_vec(),
                dhat,
                d: d.to_vec(),
            }),
            diag,
            abs_sums,
        }
    }

    /// `T_m[i][k]` (`cr` gives `C_R`): from the dense spectra by the inverse
    /// of the even extension's real DFT (`O(ny)`), or from the factors (`O(n^2)`).
    pub(super) fn value(
        &self,
        cr: &[f64],
        nx: usize,
        ny: usize,
        h2: f64,
        (i, k, m): (usize, usize, usize),
    ) -> f64 {
        match &self.blocks {
            Blocks::Dense(hat) => {
                let l = (2 * ny - 2) as f64;
                let at = |f: usize| hat[(i * ny + f) * nx + k];
                let sign = if m.is_multiple_of(2) { 1.0 } else { -1.0 };
                let inner: f64 = (1..ny - 1)
                    .map(|f| at(f) * (2.0 * std::f64::consts::PI * (f * m) as f64 / l).cos())
                    .sum();
                (at(0) + sign * at(ny - 1) + 2.0 * inner) / l
            }
            Blocks::LowRank(lr) => {
                let n = lr.n;
                let (li, lk) = (&lr.lag[i * n..(i + 1) * n], &lr.lag[k * n..(k + 1) * n]);
                let star: f64 = (0..n)
                    .map(|p| {
                        li[p]
                            * (0..n)
                                .map(|q| lr.d[(p * n + q) * ny + m] * lk[q])
                                .sum::<f64>()
                    })
                    .sum();
                cr[m * nx + i.abs_diff(k)] + h2 * star
            }
        }
    }
}

impl LowRank {
    /// `out[i] += sum_k (L hat D_f L^T)[i][k] (re, im)[k]` over `k` in
    /// `klo..khi` (elsewhere `re`, `im` vanish); `out` is `[re | im][i]`.
    pub(super) fn add_product(
        &self,
        f: usize,
        re: &[f64],
        im: &[f64],
        (klo, khi): (usize, usize),
        out: &mut [f64],
    ) {
        let n = self.n;
        let nx = re.len();
        // u = L^T Q_f
        let (mut ur, mut ui) = (vec![0.0; n], vec![0.0; n]);
        for k in klo..khi {
            let lk = &self.lag[k * n..(k + 1) * n];
            let (a, b) = (re[k], im[k]);
            for p in 0..n {
                ur[p] += lk[p] * a;
                ui[p] += lk[p] * b;
            }
        }
        // v = hat D_f u
        let dh = &self.dhat[f * n * n..(f + 1) * n * n];
        let (mut vr, mut vi) = (vec![0.0; n], vec![0.0; n]);
        for p in 0..n {
            (vr[p], vi[p]) = dot2(&dh[p * n..(p + 1) * n], &ur, &ui);
        }
        // out += L v
        let (or, oi) = out.split_at_mut(nx);
        for i in 0..nx {
            let (a, b) = dot2(&self.lag[i * n..(i + 1) * n], &vr, &vi);
            or[i] += a;
            oi[i] += b;
        }
    }

    /// [`LowRank::add_product`] of one real vector (the mirror-even
    /// products of `influence.rs`): `out[i] += sum_k (L hat D_f L^T)[i][k] r[k]`.
    pub(super) fn add_product_one(
        &self,
        f: usize,
        r: &[f64],
        (klo, khi): (usize, usize),
        out: &mut [f64],
    ) {
        let n = self.n;
        let mut u = vec![0.0; n];
        for k in klo..khi {
            let lk = &self.lag[k * n..(k + 1) * n];
            let a = r[k];
            for p in 0..n {
                u[p] += lk[p] * a;
            }
        }
        let dh = &self.dhat[f * n * n..(f + 1) * n * n];
        let v: Vec<f64> = (0..n).map(|p| dot(&dh[p * n..(p + 1) * n], &u)).collect();
        for (i, o) in out.iter_mut().enumerate() {
            *o += dot(&self.lag[i * n..(i + 1) * n], &v);
        }
    }
}
