//! The discrete influence operator `C`: `(C q)_p = sum_q C_pq q_q`, the
//! displacement at node `p` due to unit pressure on the cell of node `q`.
//!
//! `C = C_R + C_*`: `C_R` is the exact integral of `1/R` over each cell, `C_*`
//! the midpoint rule `h^2 K_*(lam + x_i, lam + x_k, y_j - y_l)`. Both depend on
//! `y_j - y_l` only, so `C` is a block-Toeplitz matrix in y with `nx x nx`
//! blocks `T_m`, `m = |j - l|`; the matvec embeds each Toeplitz sequence in a
//! circulant and runs in `O(nx^2 ny + nx ny log ny)` (no dense matrix): a
//! symmetric Toeplitz block of order `ny` is the leading block of the
//! circulant of its even extension, of period `L = 2 ny - 2` (a power of two
//! on every `h = 2^-k` grid), whose eigenvalues are real. The spectra of `q`
//! are stored frequency-major so each product runs over contiguous memory.

use rayon::prelude::*;
use std::sync::Arc;
use std::time::Instant;
use wedgecontact_kernel::wedge::{KStarTable, WedgeOptions};
use wedgecontact_kernel::Par;

use crate::cache::KernelCache;
use crate::error::Result;
use crate::fft::{Fft, Work, C64};
use crate::grid::Grid;
use crate::memory;
use crate::scene::Scene;

/// The `K_*` part of an operator on one grid: a pure function of the
/// wedge and the grid, kept in a [`KernelCache`] (scenes differing only in
/// coating or load, and repeated grids, share it).
#[derive(Debug)]
pub(crate) struct KStarPart {
    table: KStarTable,
}

impl KStarPart {
    /// Bytes held.
    pub(crate) fn bytes(&self) -> usize {
        let t = &self.table;
        8 * (t.values.len() + t.radii.len() + t.dz.len())
    }
}

/// `Int_{[x1,x2] x [y1,y2]} dx dy / sqrt(x^2 + y^2)` by the antiderivative
/// `x asinh(y / |x|) + y asinh(x / |y|)` (its limit 0 on the axes); this is
/// `x ln(y + r) + y ln(x + r)` up to terms in one variable, valid in every quadrant.
pub fn rect_integral(x1: f64, x2: f64, y1: f64, y2: f64) -> f64 {
    let f = |x: f64, y: f64| {
        let a = if x == 0.0 {
            0.0
        } else {
            x * (y / x.abs()).asinh()
        };
        let b = if y == 0.0 {
            0.0
        } else {
            y * (x / y.abs()).asinh()
        };
        a + b
    };
    f(x2, y2) - f(x1, y2) - f(x2, y1) + f(x1, y1)
}

/// Run `f(index, chunk)` over `chunk`-sized pieces of `data`, serially or on rayon.
pub(crate) fn chunks<T, F>(par: Par, data: &mut [T], chunk: usize, f: F)
where
    T: Send,
    F: Fn(usize, &mut [T]) + Sync + Send,
{
    match par {
        Par::Seq => data
            .chunks_mut(chunk)
            .enumerate()
            .for_each(|(i, c)| f(i, c)),
        Par::Rayon => data
            .par_chunks_mut(chunk)
            .enumerate()
            .for_each(|(i, c)| f(i, c)),
    }
}

/// [`chunks`] with FFT work buffers made once per thread (results do not
/// depend on which thread ran a chunk: `f` overwrites what it reads).
fn chunks_fft<T, F>(par: Par, fft: &Fft, data: &mut [T], chunk: usize, f: F)
where
    T: Send,
    F: Fn(&mut Work, usize, &mut [T]) + Sync + Send,
{
    match par {
        Par::Seq => {
            let mut w = fft.work();
            data.chunks_mut(chunk)
                .enumerate()
                .for_each(|(i, c)| f(&mut w, i, c))
        }
        Par::Rayon => data
            .par_chunks_mut(chunk)
            .enumerate()
            .for_each_init(|| fft.work(), |w, (i, c)| f(w, i, c)),
    }
}

/// `sum_k a_k b_k` in four interleaved partial sums (vectorisable; the
/// order is fixed, so every thread gets the same bits).
#[inline]
fn dot(a: &[f64], b: &[f64]) -> f64 {
    let mut s = [0.0; 4];
    let (ca, cb) = (a.chunks_exact(4), b.chunks_exact(4));
    let tail: f64 = ca
        .remainder()
        .iter()
        .zip(cb.remainder())
        .map(|(x, y)| x * y)
        .sum();
    for (x, y) in ca.zip(cb) {
        for l in 0..4 {
            s[l] += x[l] * y[l];
        }
    }
    (s[0] + s[1]) + (s[2] + s[3]) + tail
}

/// The influence operator on one grid.
#[derive(Debug, Clone)]
pub struct Operator {
    grid: Grid,
    /// `C_R` of a cell at offset `(a h, b h)`, at `b * nx + a`.
    cr: Vec<f64>,
    /// `K_*` on the grid, `None` where it is not used.
    kstar: Option<Arc<KStarPart>>,
    /// Circulant eigenvalues `hat T_f[i][k]` at `(i * nf + f) * nx + k`,
    /// `nf = L/2 + 1` (real: the circulant of a symmetric sequence is even).
    hat: Vec<f64>,
    fft: Fft,
    norm_inf: f64,
    /// Seconds spent in the kernel crate (`K_*` table).
    pub kernel_seconds: f64,
    /// Seconds spent assembling blocks and their spectra.
    pub assembly_seconds: f64,
}

impl Operator {
    /// Bytes an operator on `grid` needs at most ([`memory::operator_bytes`]).
    pub fn bytes_needed(grid: &Grid) -> usize {
        memory::operator_bytes(grid.nx, grid.ny)
    }

    /// Assemble `C` for `scene` on `grid` with `K_*` at the kernel's default
    /// tolerance and a cache of its own; `K_*` is skipped for the half-space
    /// and for wedges where it vanishes.
    pub fn new(scene: &Scene, grid: &Grid, par: Par) -> Result<Operator> {
        Self::with_kernel_tol(
            scene,
            grid,
            par,
            WedgeOptions::default().tol,
            &KernelCache::new(),
        )
    }

    /// As [`Operator::new`], with `K_*` to `kernel_tol` relative to
    /// `1/(r + x)`, the wedge and its `K_*` part taken from (and kept in) `cache`.
    /// The grid's size was checked against the memory budget by [`Grid::on`].
    pub fn with_kernel_tol(
        scene: &Scene,
        grid: &Grid,
        par: Par,
        kernel_tol: f64,
        cache: &KernelCache,
    ) -> Result<Operator> {
        let (nx, ny, h) = (grid.nx, grid.ny, grid.h);
        let t0 = Instant::now();
        let kstar = if scene.is_half_space() {
            None
        } else {
            let wedge = cache.wedge(scene, kernel_tol)?;
            if wedge.is_zero() {
                None
            } else {
                let radii: Vec<f64> = grid.x.iter().map(|x| scene.lam + x).collect();
                let dz: Vec<f64> = (0..ny).map(|m| m as f64 * h).collect();
                // Room for the rest of the operator (the spectra) beside the cache.
                let room = memory::operator_bytes(nx, ny) / 2;
                Some(cache.part(&wedge, &radii, &dz, room, || {
                    Ok(KStarPart {
                        table: wedge.k_star_grid(&radii, &dz, par)?,
                    })
                })?)
            }
        };
        let kernel_seconds = t0.elapsed().as_secs_f64();

        let t1 = Instant::now();
        // 1/R on a cell at offset (a h, b h): h times the unit-cell integral.
        let unit = |a: usize, b: usize| {
            let (a, b) = (a as f64, b as f64);
            h * rect_integral(a - 0.5, a + 0.5, b - 0.5, b + 0.5)
        };
        let mut cr = vec![0.0; nx * ny];
        for b in 0..ny {
            for a in 0..nx {
                cr[b * nx + a] = unit(a, b);
            }
        }
        let mut op = Operator {
            grid: grid.clone(),
            cr,
            kstar,
            hat: Vec::new(),
            // A symmetric Toeplitz matrix of order ny is the leading block of
            // the circulant of its even extension, period 2 ny - 2.
            fft: Fft::new((2 * ny).max(4) - 2),
            norm_inf: 0.0,
            kernel_seconds,
            assembly_seconds: 0.0,
        };
        let (l, nf) = (op.fft.len(), op.fft.bins());
        let mut hat = vec![0.0; nx * nf * nx];
        chunks_fft(par, &op.fft, &mut hat, nf * nx, |w, i, row| {
            for k in 0..nx {
                w.x.fill(0.0);
                for m in 0..ny {
                    let t = op.block(m, i, k);
                    w.x[m] = t;
                    if m > 0 {
                        w.x[l - m] = t;
                    }
                }
                op.fft.forward(w);
                for f in 0..nf {
                    row[f * nx + k] = w.spec[f].re;
                }
            }
        });
        op.hat = hat;
        op.norm_inf = op.row_sum_max(par);
        op.assembly_seconds = t1.elapsed().as_secs_f64();
        Ok(op)
    }

    /// `T_m[i][k]`: the influence at line `i` of a cell on line `k`, `m` rows away.
    #[inline]
    fn block(&self, m: usize, i: usize, k: usize) -> f64 {
        let nx = self.grid.nx;
        let mut v = self.cr[m * nx + i.abs_diff(k)];
        if let Some(t) = &self.kstar {
            v += self.grid.h * self.grid.h * t.table.get(i, k, m);
        }
        v
    }

    /// `||C||_inf` from the blocks: per line `i`, prefix sums over `m` of the
    /// block row sums give every row sum at once.
    fn row_sum_max(&self, par: Par) -> f64 {
        let (nx, ny) = (self.grid.nx, self.grid.ny);
        let mut best = vec![0.0; nx];
        chunks(par, &mut best, 1, |i, b| {
            // prefix[m] = sum_{m' < m} sum_k |T_m'[i][k]|
            let mut prefix = vec![0.0; ny + 1];
            for m in 0..ny {
                let s: f64 = (0..nx).map(|k| self.block(m, i, k).abs()).sum();
                prefix[m + 1] = prefix[m] + s;
            }
            b[0] = (0..ny)
                .map(|j| prefix[j + 1] + prefix[ny - j] - prefix[1])
                .fold(0.0, f64::max);
        });
        best.into_iter().fold(0.0, f64::max)
    }

    /// The grid this operator lives on.
    pub fn grid(&self) -> &Grid {
        &self.grid
    }

    /// One matrix entry `C_pq` (node indices `j * nx + i`).
    pub fn entry(&self, p: usize, q: usize) -> f64 {
        let nx = self.grid.nx;
        let (i, j, k, l) = (p % nx, p / nx, q % nx, q / nx);
        self.block(j.abs_diff(l), i, k)
    }

    /// Diagonal entry at node `p`.
    pub fn diag(&self, p: usize) -> f64 {
        self.entry(p, p)
    }

    /// Largest absolute row sum `||C||_inf`.
    pub fn norm_inf(&self) -> f64 {
        self.norm_inf
    }

    /// `out = C q` (both row-major on the grid). `Par::Seq` and `Par::Rayon`
    /// give identical results: the same scalar code computes each value.
    pub fn apply(&self, q: &[f64], out: &mut [f64], par: Par) {
        let (nx, ny) = (self.grid.nx, self.grid.ny);
        let (l, nf) = (self.fft.len(), self.fft.bins());
        // Spectra of the columns x = x_k along y, [k][f] ...
        let mut cols = vec![C64::default(); nx * nf];
        chunks_fft(par, &self.fft, &mut cols, nf, |w, k, s| {
            w.x.fill(0.0);
            for j in 0..ny {
                w.x[j] = q[j * nx + k];
            }
            self.fft.forward(w);
            s.copy_from_slice(&w.spec);
        });
        // ... stored frequency-major, [f][k], for contiguous products.
        let (mut sre, mut sim) = (vec![0.0; nf * nx], vec![0.0; nf * nx]);
        for k in 0..nx {
            for f in 0..nf {
                let c = cols[k * nf + f];
                sre[f * nx + k] = c.re;
                sim[f * nx + k] = c.im;
            }
        }
        // Per line i: Y_f = sum_k hat T_f[i][k] Q_f[k], then back to y.
        let mut lines = vec![0.0; nx * ny];
        chunks_fft(par, &self.fft, &mut lines, ny, |w, i, line| {
            for f in 0..nf {
                let t = &self.hat[(i * nf + f) * nx..(i * nf + f + 1) * nx];
                let s = f * nx..(f + 1) * nx;
                w.spec[f] = C64::new(dot(t, &sre[s.clone()]), dot(t, &sim[s]));
            }
            self.fft.inverse(w);
            for j in 0..ny {
                line[j] = w.x[j] / l as f64;
            }
        });
        for i in 0..nx {
            for j in 0..ny {
                out[j * nx + i] = lines[i * ny + j];
            }
        }
    }

    /// `C q` as a new vector.
    pub fn mul(&self, q: &[f64], par: Par) -> Vec<f64> {
        let mut out = vec![0.0; q.len()];
        self.apply(q, &mut out, par);
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::error::SolverError;
    use wedgecontact_kernel::wedge::Face;

    #[test]
    fn unit_cell_self_influence_is_4_asinh_1() {
        // Int over [-1/2,1/2]^2 of 1/R = 4 ln(1 + sqrt 2).
        let v = rect_integral(-0.5, 0.5, -0.5, 0.5);
        assert!((v - 4.0 * (1.0 + 2f64.sqrt()).ln()).abs() < 1e-14);
        // additive over a split straddling an axis
        let parts = rect_integral(-0.5, 0.0, 0.5, 1.5) + rect_integral(0.0, 0.5, 0.5, 1.5);
        assert!((rect_integral(-0.5, 0.5, 0.5, 1.5) - parts).abs() < 1e-14);
        assert!(
            (rect_integral(-0.5, 0.5, 0.5, 1.5) - 2.0 * rect_integral(0.0, 0.5, 0.5, 1.5)).abs()
                < 1e-14
        );
    }

    #[test]
    fn fft_matvec_equals_dense_sum() {
        let scene = Scene::table1(Face::Sliding, 0.0);
        let grid = Grid::new(0.5, 0.25).unwrap();
        let op = Operator::new(&scene, &grid, Par::Seq).unwrap();
        let n = grid.len();
        let q: Vec<f64> = (0..n).map(|p| ((p * 13 % 7) as f64 - 2.5) / 3.0).collect();
        let fast = op.mul(&q, Par::Seq);
        for p in 0..n {
            let slow: f64 = (0..n).map(|s| op.entry(p, s) * q[s]).sum();
            assert!((fast[p] - slow).abs() < 1e-12 * (1.0 + slow.abs()), "{p}");
        }
        // symmetric, mirror term included
        let (x, y) = (&grid.x, &grid.y);
        let (p, s) = (2 * grid.nx + 1, 5 * grid.nx + 4);
        let mirror = grid.h * grid.h / ((2.0 + x[1] + x[4]).powi(2) + (y[2] - y[5]).powi(2)).sqrt();
        let r = grid.h * rect_integral(2.5, 3.5, 2.5, 3.5);
        assert!((op.entry(p, s) - op.entry(s, p)).abs() < 1e-15);
        assert!((op.entry(p, s) - r - mirror).abs() < 1e-14);
    }

    #[test]
    fn matvec_equals_dense_sum_on_any_length_with_k_star() {
        // ny = 7: the circulant has length 12 (not a power of two); a
        // general-route wedge, so K_* enters every block.
        let mut scene = Scene::table1(Face::Clamped, 0.0);
        scene.alpha = 1.4;
        let grid = Grid::new(0.5, 1.0 / 3.0).unwrap();
        assert_eq!((grid.nx, grid.ny), (4, 7));
        let op = Operator::new(&scene, &grid, Par::Seq).unwrap();
        let n = grid.len();
        let q: Vec<f64> = (0..n).map(|p| ((p * 5 % 11) as f64 - 4.0) / 3.0).collect();
        let fast = op.mul(&q, Par::Seq);
        let mut norm: f64 = 0.0;
        for p in 0..n {
            let slow: f64 = (0..n).map(|s| op.entry(p, s) * q[s]).sum();
            assert!((fast[p] - slow).abs() < 1e-13 * (1.0 + slow.abs()), "{p}");
            norm = norm.max((0..n).map(|s| op.entry(p, s).abs()).sum());
        }
        assert!((op.norm_inf() - norm).abs() < 1e-14 * norm);
        let par = Operator::new(&scene, &grid, Par::Rayon).unwrap();
        assert_eq!(par.mul(&q, Par::Rayon), fast);
    }

    #[test]
    fn too_large_grids_are_refused() {
        for h in [1.0 / 512.0, 1.0 / 2048.0, 1e-12] {
            assert!(matches!(
                Grid::new(0.5, h),
                Err(SolverError::TooLarge { budget, .. }) if budget == memory::MEMORY_BUDGET
            ));
        }
        let fits = Grid::new(0.5, 1.0 / 256.0).unwrap();
        assert!(Operator::bytes_needed(&fits) <= memory::MEMORY_BUDGET);
    }
}
