//! The discrete influence operator `C`: `(C q)_p = sum_q C_pq q_q`, the
//! displacement at node `p` due to unit pressure on the cell of node `q`.
//!
//! `C = C_R + C_*`: `C_R` is the exact integral of `1/R` over each cell, `C_*`
//! the midpoint rule `h^2 K_*(lam + x_i, lam + x_k, y_j - y_l)`. Both depend on
//! `y_j - y_l` only, so `C` is block-Toeplitz in y with `nx x nx` blocks
//! `T_m`, `m = |j - l|`; no dense matrix is formed. A symmetric Toeplitz
//! sequence of order `n` is the leading block of the circulant of its even
//! extension, of period `2 n - 2` (a power of two on every `h = 2^-k` grid
//! of the paper's rectangle), whose eigenvalues are real.
//!
//! - `C_R` depends on `|x_i - x_k|` too: it is two-level Toeplitz, so one 2-D
//!   circulant of size `(2 nx - 2) x (2 ny - 2)` holds it: `O(N)` memory
//!   (its real spectrum, `nx ny` values) and `O(N log N)` per product
//!   (real FFTs along y, then along x for the real and imaginary parts).
//! - `C_*` is not Toeplitz in x. Where the kernel's radial Chebyshev proxy
//!   holds `K_*` (many radii, away from the edge) the table is `L D_m L^T`
//!   (`L`: `nx x n` Lagrange matrix, `n` = 32 or 64 Chebyshev radii) and the
//!   FFT along y commutes with `L`: per frequency `f` the block is
//!   `L hat D_f L^T`, `O(n^2 ny + nx n)` memory and `O(N n)` per product;
//!   `C_R` then goes through its 2-D FFT. Elsewhere (few radii, or the proxy
//!   falls back) a dense `nx x nx` block `hat T_f` per frequency, `nx^2 ny`
//!   values (the `K_*` table transformed in place, so the table and its
//!   spectra are never held together), `O(nx^2 ny)` per product, with `C_R`
//!   added in (free, as the blocks are dense anyway). Either form is what a
//!   [`KernelCache`] keeps.
//!
//! The spectra of `q` are stored frequency-major so each product runs over
//! contiguous memory.

use faer::linalg::matmul::matmul;
use faer::{Accum, MatMut, MatRef};
use rayon::prelude::*;
use std::sync::Arc;
use std::time::Instant;
use wedgecontact_kernel::wedge::{ChebyshevTable, KStarGrid, KStarTable, WedgeOptions};
use wedgecontact_kernel::Par;

use crate::cache::KernelCache;
use crate::error::{Result, SolverError};
use crate::fft::{Fft, Work, C64};
use crate::grid::Grid;
use crate::memory;
use crate::scene::Scene;

/// The `K_*` part of an operator on one grid, in the frequency domain along
/// y: a pure function of the wedge and the grid, kept in a [`KernelCache`]
/// (scenes differing only in coating or load, and repeated grids, share it).
#[derive(Debug)]
pub(crate) struct KStarPart {
    blocks: Blocks,
    /// The diagonal `C_R(0, 0) + h^2 K_*(r_i, r_i, 0)`.
    diag: Vec<f64>,
    /// `sum_k |C_R + C_*|` of block `m` on line `i`, at `i * ny + m`.
    abs_sums: Vec<f64>,
}

/// How the blocks are held.
#[derive(Debug)]
enum Blocks {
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
struct LowRank {
    /// Number `n` of Chebyshev radii.
    n: usize,
    /// `L[k][p]` at `k * n + p`.
    lag: Vec<f64>,
    /// `h^2 hat D_f[p][q]` at `(f * n + p) * n + q`.
    dhat: Vec<f64>,
    /// `D_m[p][q]` at `(p * n + q) * ny + m` (for single entries).
    d: Vec<f64>,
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

    /// True when the blocks hold `C_R` too (no 2-D FFT of `C_R` is needed).
    fn holds_cr(&self) -> bool {
        matches!(self.blocks, Blocks::Dense(_))
    }

    /// The part for `grid` from the kernel's grid of `K_*` (on the grid's
    /// radii and `dz = m h`; `cr` gives `C_R`).
    fn new(table: KStarGrid, cr: &[f64], grid: &Grid, fy: &Fft, par: Par) -> KStarPart {
        match table {
            KStarGrid::Dense(t) => Self::dense(t, cr, grid, fy, par),
            KStarGrid::Chebyshev(c) => Self::low_rank(c, cr, grid, fy, par),
        }
    }

    /// Transform `table` in place into the spectra of `C_R + h^2 K_*` along y.
    fn dense(table: KStarTable, cr: &[f64], grid: &Grid, fy: &Fft, par: Par) -> KStarPart {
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
    /// The row sums need the interpolated table, one line at a time by two
    /// matrix products (serial each, so the bits do not depend on the
    /// threads); the diagonal is summed in the kernel's order (bit for bit
    /// the dense part's).
    fn low_rank(c: ChebyshevTable, cr: &[f64], grid: &Grid, fy: &Fft, par: Par) -> KStarPart {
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
        // Line i: e[q][m] = sum_p L[i][p] D_m[p][q], then the block row
        // K[k][m] = sum_q L[k][q] e[q][m] and its sums over k.
        let lmat = MatRef::from_row_major_slice(lag, nx, n);
        let line = |(e, row): &mut (Vec<f64>, Vec<f64>), i: usize, sums: &mut [f64]| {
            matmul(
                MatMut::from_row_major_slice_mut(e, 1, n * ny),
                Accum::Replace,
                MatRef::from_row_major_slice(&lag[i * n..(i + 1) * n], 1, n),
                MatRef::from_row_major_slice(d, n, n * ny),
                1.0,
                faer::Par::Seq,
            );
            matmul(
                MatMut::from_row_major_slice_mut(row, nx, ny),
                Accum::Replace,
                lmat,
                MatRef::from_row_major_slice(e, n, ny),
                1.0,
                faer::Par::Seq,
            );
            for k in 0..nx {
                for m in 0..ny {
                    sums[m] += (cr[m * nx + i.abs_diff(k)] + h2 * row[k * ny + m]).abs();
                }
            }
        };
        let mut abs_sums = vec![0.0; nx * ny];
        let init = || (vec![0.0; n * ny], vec![0.0; nx * ny]);
        match par {
            Par::Seq => {
                let mut w = init();
                abs_sums
                    .chunks_mut(ny)
                    .enumerate()
                    .for_each(|(i, sums)| line(&mut w, i, sums));
            }
            Par::Rayon => abs_sums
                .par_chunks_mut(ny)
                .enumerate()
                .for_each_init(init, |w, (i, sums)| line(w, i, sums)),
        }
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
    fn value(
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
    fn add_product(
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

/// `(dot(t, a), dot(t, b))` in one pass over `t`, bit for bit
/// [`wedgecontact_kernel::par::dot`]'s
/// order (four lanes, then the tail): the products' hot loop reads each
/// block once for the real and imaginary parts and has eight independent sums.
#[inline]
fn dot2(t: &[f64], a: &[f64], b: &[f64]) -> (f64, f64) {
    let n = t.len();
    debug_assert!(a.len() == n && b.len() == n);
    let full = n - n % 4;
    let (mut sa, mut sb) = ([0.0f64; 4], [0.0f64; 4]);
    for ((x, y), z) in t[..full]
        .chunks_exact(4)
        .zip(a[..full].chunks_exact(4))
        .zip(b[..full].chunks_exact(4))
    {
        for l in 0..4 {
            sa[l] += x[l] * y[l];
            sb[l] += x[l] * z[l];
        }
    }
    let tail = |v: &[f64]| -> f64 { t[full..].iter().zip(&v[full..]).map(|(x, y)| x * y).sum() };
    (
        (sa[0] + sa[1]) + (sa[2] + sa[3]) + tail(a),
        (sb[0] + sb[1]) + (sb[2] + sb[3]) + tail(b),
    )
}

/// The range `klo..khi` of `0..n` holding every `k` with `nonzero(k)`, widened
/// so that [`dot2`] on it groups the products in the same lanes as on `0..n`:
/// `klo` a multiple of 4, `khi` a multiple of 4 or `n` (empty: `0..0`).
fn lanes(n: usize, nonzero: impl Fn(usize) -> bool) -> (usize, usize) {
    let Some(first) = (0..n).find(|&k| nonzero(k)) else {
        return (0, 0);
    };
    let last = (first..n).rev().find(|&k| nonzero(k)).unwrap_or(first);
    let full = n - n % 4;
    let hi = (last + 1).next_multiple_of(4);
    (first - first % 4, if hi > full { n } else { hi })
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

/// The influence operator on one grid.
#[derive(Debug, Clone)]
pub struct Operator {
    grid: Grid,
    /// `C_R` of a cell at offset `(a h, b h)`, at `b * nx + a`.
    cr: Vec<f64>,
    /// Real 2-D spectrum of `C_R`'s even extension, divided by the period in
    /// x: bin `(f, g)` (f along y, g along x) at `f * nx + g`; empty when
    /// `kstar` holds `C_R` too.
    cr_hat: Vec<f64>,
    /// The blocks with `K_*` on the grid, `None` where `K_*` is not used.
    kstar: Option<Arc<KStarPart>>,
    /// Real FFTs along y (period `2 ny - 2`) and along x (`2 nx - 2`).
    fy: Fft,
    fx: Fft,
    norm_inf: f64,
    /// Seconds spent in the kernel crate (`K_*` table).
    pub kernel_seconds: f64,
    /// Seconds spent assembling `C_R` and the spectra.
    pub assembly_seconds: f64,
}

impl Operator {
    /// Bytes an operator on `grid` needs at most ([`memory::operator_bytes`]).
    pub fn bytes_needed(grid: &Grid) -> usize {
        memory::operator_bytes(grid.nx, grid.ny)
    }

    /// Bytes an operator for `scene` on `grid` needs at most while it is
    /// built: [`memory::operator_bytes`] with the `K_*` table's transient
    /// (`Wedge::grid_bytes`: the Bessel rows of the Psi line, which grow like
    /// `1 / (lam + x_lo)` near the edge) in place of the table alone.
    pub fn bytes_for(
        scene: &Scene,
        grid: &Grid,
        kernel_tol: f64,
        cache: &KernelCache,
    ) -> Result<usize> {
        Ok(Self::need(scene, grid, kernel_tol, cache, 0.0)?)
    }

    /// [`Operator::bytes_for`] with the rectangle moved `shift` away from the edge.
    fn need(
        scene: &Scene,
        grid: &Grid,
        kernel_tol: f64,
        cache: &KernelCache,
        shift: f64,
    ) -> Result<usize> {
        let (nx, ny) = (grid.nx, grid.ny);
        let all = memory::operator_bytes(nx, ny);
        if scene.is_half_space() {
            return Ok(all);
        }
        let wedge = cache.wedge(scene, kernel_tol)?;
        if wedge.is_zero() {
            return Ok(all);
        }
        let radii: Vec<f64> = grid.x.iter().map(|x| scene.lam + x + shift).collect();
        let dz: Vec<f64> = (0..ny).map(|m| m as f64 * grid.h).collect();
        let table = memory::kstar_bytes(nx, ny);
        Ok((all - table).saturating_add(table.max(wedge.grid_bytes(&radii, &dz))))
    }

    /// Refuse, before anything is allocated, an operator whose build would
    /// exceed [`memory::MEMORY_BUDGET`] ([`SolverError::NearEdge`], naming
    /// `lam - eps` and the smallest one that fits at this `h`).
    pub fn check_fits(
        scene: &Scene,
        grid: &Grid,
        kernel_tol: f64,
        cache: &KernelCache,
    ) -> Result<()> {
        let budget = memory::MEMORY_BUDGET;
        let bytes = Self::need(scene, grid, kernel_tol, cache, 0.0)?;
        if bytes <= budget {
            return Ok(());
        }
        let nearest = scene.lam + grid.rect.x_lo;
        // The smallest shift of the rectangle away from the edge that fits
        // (the need falls as the nearest node moves out): doubling, then bisection.
        let fits =
            |d: f64| Self::need(scene, grid, kernel_tol, cache, d).is_ok_and(|b| b <= budget);
        let mut hi = nearest.max(1e-12);
        while !fits(hi) && hi < 1e6 {
            hi *= 2.0;
        }
        let mut lo = 0.0;
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if fits(mid) {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        let gap = scene.lam - scene.eps;
        Err(SolverError::NearEdge {
            gap,
            nearest,
            h: grid.h,
            bytes,
            budget,
            fits: gap + hi,
        })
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
        let fy = Fft::new(2 * ny - 2);
        // Kernel time: the wedge and its K_* table (not their transform).
        let (t1, mut transform) = (Instant::now(), 0.0);
        let kstar = if scene.is_half_space() {
            None
        } else {
            let wedge = cache.wedge(scene, kernel_tol)?;
            if wedge.is_zero() {
                None
            } else {
                let radii: Vec<f64> = grid.x.iter().map(|x| scene.lam + x).collect();
                let dz: Vec<f64> = (0..ny).map(|m| m as f64 * h).collect();
                let room = memory::operator_bytes(nx, ny) - memory::kstar_bytes(nx, ny);
                let peak = Self::need(scene, grid, kernel_tol, cache, 0.0)?;
                Some(cache.part(&wedge, &radii, &dz, (room, peak), || {
                    let table = wedge.k_star_grid_factored(&radii, &dz, par)?;
                    let t = Instant::now();
                    let part = KStarPart::new(table, &cr, grid, &fy, par);
                    transform = t.elapsed().as_secs_f64();
                    Ok(part)
                })?)
            }
        };
        let kernel_seconds = t1.elapsed().as_secs_f64() - transform;
        let mut op = Operator {
            grid: grid.clone(),
            cr,
            cr_hat: Vec::new(),
            kstar,
            fy,
            fx: Fft::new(2 * nx - 2),
            norm_inf: 0.0,
            kernel_seconds,
            assembly_seconds: 0.0,
        };
        if !op.kstar.as_ref().is_some_and(|k| k.holds_cr()) {
            op.cr_hat = op.cr_spectrum(par);
        }
        op.norm_inf = op.row_sum_max(par);
        op.assembly_seconds = t0.elapsed().as_secs_f64() - kernel_seconds;
        Ok(op)
    }

    /// The real 2-D spectrum of `C_R`'s even extension: along y for each
    /// offset `a`, then along x for each bin `f`; divided by the x period.
    fn cr_spectrum(&self, par: Par) -> Vec<f64> {
        let (nx, ny) = (self.grid.nx, self.grid.ny);
        let (ly, lx) = (self.fy.len(), self.fx.len());
        let par = par.for_work(nx * ny * 128);
        let mut along_y = vec![0.0; nx * ny];
        chunks_fft(par, &self.fy, &mut along_y, ny, |w, a, r| {
            w.x.fill(0.0);
            for b in 0..ny {
                let t = self.cr[b * nx + a];
                w.x[b] = t;
                if b > 0 {
                    w.x[ly - b] = t;
                }
            }
            self.fy.forward(w);
            for f in 0..ny {
                r[f] = w.spec[f].re;
            }
        });
        let mut hat = vec![0.0; ny * nx];
        chunks_fft(par, &self.fx, &mut hat, nx, |w, f, c| {
            w.x.fill(0.0);
            for a in 0..nx {
                let t = along_y[a * ny + f];
                w.x[a] = t;
                if a > 0 {
                    w.x[lx - a] = t;
                }
            }
            self.fx.forward(w);
            for g in 0..nx {
                c[g] = w.spec[g].re / lx as f64;
            }
        });
        hat
    }

    /// `||C||_inf` from the blocks: per line `i`, prefix sums over `m` of the
    /// block row sums `sum_k |T_m[i][k]|` give every row sum at once.
    fn row_sum_max(&self, par: Par) -> f64 {
        let (nx, ny) = (self.grid.nx, self.grid.ny);
        let mut best = vec![0.0; nx];
        let per_line = if self.kstar.is_some() { ny } else { nx * ny };
        chunks(par.for_work(nx * per_line), &mut best, 1, |i, b| {
            // prefix[m] = sum_{m' < m} sum_k |T_m'[i][k]|
            let mut prefix = vec![0.0; ny + 1];
            for m in 0..ny {
                let s = match &self.kstar {
                    Some(p) => p.abs_sums[i * ny + m],
                    None => (0..nx).map(|k| self.cr[m * nx + i.abs_diff(k)].abs()).sum(),
                };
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

    /// One matrix entry `C_pq` (node indices `j * nx + i`); `O(ny)` where
    /// `K_*` is present (it is held as spectra).
    pub fn entry(&self, p: usize, q: usize) -> f64 {
        let (nx, ny) = (self.grid.nx, self.grid.ny);
        let (i, j, k, l) = (p % nx, p / nx, q % nx, q / nx);
        let m = j.abs_diff(l);
        match &self.kstar {
            Some(t) if m == 0 && i == k => t.diag[i],
            Some(t) => t.value(&self.cr, nx, ny, self.grid.h * self.grid.h, (i, k, m)),
            None => self.cr[m * nx + i.abs_diff(k)],
        }
    }

    /// Diagonal entry at node `p`.
    pub fn diag(&self, p: usize) -> f64 {
        let i = p % self.grid.nx;
        self.kstar.as_ref().map_or(self.cr[0], |t| t.diag[i])
    }

    /// Largest absolute row sum `||C||_inf`.
    pub fn norm_inf(&self) -> f64 {
        self.norm_inf
    }

    /// `out = C q` (both row-major on the grid). `Par::Seq` and `Par::Rayon`
    /// give identical results: the same scalar code computes each value.
    pub fn apply(&self, q: &[f64], out: &mut [f64], par: Par) {
        let (nx, ny) = (self.grid.nx, self.grid.ny);
        let ly = self.fy.len();
        // One decision for the whole product: coarse grids run serially.
        let dense = if self.kstar.is_some() { 4 * nx } else { 0 };
        let par = par.for_work(nx * ny * (dense + 100));
        // Spectra of the columns x = x_k along y, [k][f] ...
        let mut cols = vec![C64::default(); nx * ny];
        chunks_fft(par, &self.fy, &mut cols, ny, |w, k, s| {
            w.x.fill(0.0);
            for j in 0..ny {
                w.x[j] = q[j * nx + k];
            }
            self.fy.forward(w);
            s.copy_from_slice(&w.spec);
        });
        // ... stored frequency-major, [f][k], for contiguous products.
        let (mut sre, mut sim) = (vec![0.0; ny * nx], vec![0.0; ny * nx]);
        for k in 0..nx {
            for f in 0..ny {
                let c = cols[k * ny + f];
                sre[f * nx + k] = c.re;
                sim[f * nx + k] = c.im;
            }
        }
        drop(cols);
        // Without K_*, C_R per bin f: the circulant along x, on the real and
        // imaginary parts separately (its spectrum is real); [f][re | im][i].
        let dense = match self.kstar.as_deref() {
            Some(KStarPart {
                blocks: Blocks::Dense(hat),
                ..
            }) => Some(hat),
            _ => None,
        };
        let low_rank = match self.kstar.as_deref() {
            Some(KStarPart {
                blocks: Blocks::LowRank(lr),
                ..
            }) => Some(lr),
            _ => None,
        };
        // Columns of q that vanish have zero spectra: the sums skip them in
        // whole lanes of four ([`dot2`]), adding only exact zeros less.
        let (klo, khi) = lanes(nx, |k| (0..ny).any(|j| q[j * nx + k] != 0.0));
        let mut yr = vec![0.0; if dense.is_none() { ny * 2 * nx } else { 0 }];
        chunks_fft(par, &self.fx, &mut yr, 2 * nx, |w, f, out| {
            let c = &self.cr_hat[f * nx..(f + 1) * nx];
            for (part, src) in [&sre, &sim].into_iter().enumerate() {
                w.x.fill(0.0);
                w.x[..nx].copy_from_slice(&src[f * nx..(f + 1) * nx]);
                self.fx.forward(w);
                for (s, c) in w.spec.iter_mut().zip(c) {
                    *s *= *c;
                }
                self.fx.inverse(w);
                out[part * nx..(part + 1) * nx].copy_from_slice(&w.x[..nx]);
            }
            if let Some(lr) = low_rank {
                let s = f * nx..(f + 1) * nx;
                lr.add_product(f, &sre[s.clone()], &sim[s], (klo, khi), out);
            }
        });
        // Per line i: Y_f = sum_k hat T_f[i][k] Q_f[k] (or the products
        // above), then back to y.
        let mut lines = vec![0.0; nx * ny];
        chunks_fft(par, &self.fy, &mut lines, ny, |w, i, line| {
            for f in 0..ny {
                w.spec[f] = match dense {
                    Some(hat) => {
                        let row = (i * ny + f) * nx;
                        let t = &hat[row + klo..row + khi];
                        let s = f * nx + klo..f * nx + khi;
                        let (re, im) = dot2(t, &sre[s.clone()], &sim[s]);
                        C64::new(re, im)
                    }
                    None => C64::new(yr[f * 2 * nx + i], yr[f * 2 * nx + nx + i]),
                };
            }
            self.fy.inverse(w);
            for j in 0..ny {
                line[j] = w.x[j] / ly as f64;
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
    use wedgecontact_kernel::par::dot;
    use wedgecontact_kernel::wedge::{Face, Wedge};

    #[test]
    fn fused_dot_is_dot_bit_for_bit() {
        for n in [0, 1, 3, 4, 7, 97, 129] {
            let v = |s: usize| -> Vec<f64> {
                (0..n)
                    .map(|i| (((i * s) % 13) as f64 - 6.0).exp() / 3.0)
                    .collect()
            };
            let (t, a, b) = (v(5), v(7), v(11));
            let (re, im) = dot2(&t, &a, &b);
            assert_eq!(
                (re.to_bits(), im.to_bits()),
                (dot(&t, &a).to_bits(), dot(&t, &b).to_bits())
            );
        }
    }

    #[test]
    fn skipped_zero_lanes_leave_the_sums_bit_for_bit() {
        let n = 23;
        let t: Vec<f64> = (0..n).map(|i| 1.0 / (1.0 + i as f64)).collect();
        for (lo, hi) in [(0, 0), (5, 6), (4, 8), (9, 21), (21, 23), (0, 23)] {
            let a: Vec<f64> = (0..n)
                .map(|k| {
                    if (lo..hi).contains(&k) {
                        (k as f64).sin()
                    } else {
                        0.0
                    }
                })
                .collect();
            let (klo, khi) = lanes(n, |k| a[k] != 0.0);
            assert!(klo % 4 == 0 && (khi % 4 == 0 || khi == n) && klo <= khi);
            let (re, im) = dot2(&t[klo..khi], &a[klo..khi], &a[klo..khi]);
            assert_eq!(
                (re.to_bits(), im.to_bits()),
                (dot(&t, &a).to_bits(), dot(&t, &a).to_bits()),
                "{lo} {hi}"
            );
        }
    }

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

    /// The dense `C` built from its definition: `h rect_integral` of the
    /// offset and `h^2 K_*` from the kernel's own grid table (no FFT).
    fn dense(scene: &Scene, grid: &Grid) -> Vec<f64> {
        let (nx, ny, h) = (grid.nx, grid.ny, grid.h);
        let n = grid.len();
        let table = if scene.is_half_space() {
            None
        } else {
            let w = Wedge::new(scene.alpha, scene.nu, scene.face).unwrap();
            let radii: Vec<f64> = grid.x.iter().map(|x| scene.lam + x).collect();
            let dz: Vec<f64> = (0..ny).map(|m| m as f64 * h).collect();
            Some(w.k_star_grid(&radii, &dz, Par::Seq).unwrap())
        };
        let mut c = vec![0.0; n * n];
        for p in 0..n {
            for s in 0..n {
                let (i, j, k, l) = (p % nx, p / nx, s % nx, s / nx);
                let (a, b) = (i.abs_diff(k) as f64, j.abs_diff(l) as f64);
                let star = table.as_ref().map_or(0.0, |t| t.get(i, k, j.abs_diff(l)));
                c[p * n + s] = h * rect_integral(a - 0.5, a + 0.5, b - 0.5, b + 0.5) + h * h * star;
            }
        }
        c
    }

    /// The product, every entry, the diagonal and `||C||_inf` against the dense `C`.
    fn check_against_dense(scene: &Scene, grid: &Grid, tol: f64) {
        let op = Operator::new(scene, grid, Par::Seq).unwrap();
        let n = grid.len();
        let c = dense(scene, grid);
        let q: Vec<f64> = (0..n).map(|p| ((p * 5 % 11) as f64 - 4.0) / 3.0).collect();
        let fast = op.mul(&q, Par::Seq);
        let mut norm: f64 = 0.0;
        for p in 0..n {
            let row = &c[p * n..(p + 1) * n];
            let slow: f64 = row.iter().zip(&q).map(|(c, q)| c * q).sum();
            let scale: f64 = row.iter().zip(&q).map(|(c, q)| (c * q).abs()).sum();
            assert!(
                (fast[p] - slow).abs() <= tol * scale,
                "p {p}: {} vs {slow}",
                fast[p]
            );
            for s in 0..n {
                assert!(
                    (op.entry(p, s) - row[s]).abs() <= tol * row[s].abs(),
                    "{p} {s}"
                );
            }
            assert!((op.diag(p) - row[p]).abs() <= tol * row[p]);
            norm = norm.max(row.iter().map(|c| c.abs()).sum());
        }
        assert!((op.norm_inf() - norm).abs() <= tol * norm);
        let par = Operator::new(scene, grid, Par::Rayon).unwrap();
        assert_eq!(par.mul(&q, Par::Rayon), fast);
        assert_eq!(op.mul(&q, Par::Rayon), fast);
    }

    #[test]
    fn half_space_matvec_equals_dense_sum() {
        // 2-D circulant only; nx = 5, ny = 9: periods 8 x 16, and nx = 4,
        // ny = 7: periods 6 x 12 (not powers of two); a rectangle off centre.
        let mut scene = Scene::table1(Face::Sliding, 0.0);
        scene.lam = f64::INFINITY;
        check_against_dense(&scene, &Grid::new(0.5, 0.25).unwrap(), 1e-13);
        check_against_dense(&scene, &Grid::new(0.5, 1.0 / 3.0).unwrap(), 1e-13);
        let r = crate::grid::Rectangle {
            x_lo: -0.25,
            x_hi: 1.0,
            y_half: 0.75,
        };
        check_against_dense(&scene, &Grid::on(&r, 0.125).unwrap(), 1e-13);
    }

    #[test]
    fn matvec_equals_dense_sum_with_k_star() {
        // The mirror wedge (closed form) and a general-route wedge, so K_*
        // enters every block; ny = 7 gives a period 12.
        let mirror = Scene::table1(Face::Sliding, 0.0);
        check_against_dense(&mirror, &Grid::new(0.5, 0.25).unwrap(), 1e-13);
        let mut scene = Scene::table1(Face::Clamped, 0.0);
        scene.alpha = 1.4;
        check_against_dense(&scene, &Grid::new(0.5, 1.0 / 3.0).unwrap(), 1e-13);
        // symmetric, mirror term included
        let grid = Grid::new(0.5, 0.25).unwrap();
        let op = Operator::new(&mirror, &grid, Par::Seq).unwrap();
        let (x, y) = (&grid.x, &grid.y);
        let (p, s) = (2 * grid.nx + 1, 5 * grid.nx + 4);
        let image = grid.h * grid.h / ((2.0 + x[1] + x[4]).powi(2) + (y[2] - y[5]).powi(2)).sqrt();
        let r = grid.h * rect_integral(2.5, 3.5, 2.5, 3.5);
        assert!((op.entry(p, s) - op.entry(s, p)).abs() < 1e-15);
        assert!((op.entry(p, s) - r - image).abs() < 1e-14);
    }

    /// Whether the operator holds its `K_*` part factored.
    fn is_low_rank(op: &Operator) -> bool {
        matches!(
            op.kstar.as_deref(),
            Some(KStarPart {
                blocks: Blocks::LowRank(_),
                ..
            })
        )
    }

    #[test]
    fn factored_matvec_equals_dense_sum() {
        // 65 radii: the proxy applies (degree 32), K_* enters factored.
        let mut scene = Scene::table1(Face::Clamped, 0.0);
        scene.alpha = 1.4;
        let r = crate::grid::Rectangle {
            x_lo: -0.25,
            x_hi: 0.25,
            y_half: 1.0 / 32.0,
        };
        let grid = Grid::on(&r, 1.0 / 128.0).unwrap();
        assert!(is_low_rank(
            &Operator::new(&scene, &grid, Par::Seq).unwrap()
        ));
        check_against_dense(&scene, &grid, 1e-13);
    }

    #[test]
    fn factored_product_equals_the_dense_product_of_the_interpolated_table() {
        // The factored part against the dense spectra of the same (interpolated)
        // table: equal but for rounding; the diagonal bit for bit.
        let mut thin = Scene::table1(Face::Sliding, 0.0);
        thin.alpha = 1.2;
        let off = crate::grid::Rectangle {
            x_lo: -0.2,
            x_hi: 0.3,
            y_half: 0.25,
        };
        for (scene, grid) in [
            (
                Scene::table1(Face::Clamped, 0.0),
                Grid::new(0.5, 1.0 / 64.0).unwrap(),
            ),
            (
                Scene::table1(Face::Free, 0.0),
                Grid::new(0.5, 1.0 / 64.0).unwrap(),
            ),
            (thin, Grid::on(&off, 1.0 / 128.0).unwrap()),
        ] {
            let op = Operator::new(&scene, &grid, Par::Seq).unwrap();
            assert!(is_low_rank(&op), "{:?}", scene.face);
            let w = Wedge::new(scene.alpha, scene.nu, scene.face).unwrap();
            let radii: Vec<f64> = grid.x.iter().map(|x| scene.lam + x).collect();
            let dz: Vec<f64> = (0..grid.ny).map(|m| m as f64 * grid.h).collect();
            let KStarGrid::Chebyshev(c) = w.k_star_grid_factored(&radii, &dz, Par::Seq).unwrap()
            else {
                panic!("the proxy applies on {} radii", radii.len());
            };
            let mut dense = op.clone();
            let part = KStarPart::dense(c.to_table(Par::Seq), &op.cr, &grid, &op.fy, Par::Seq);
            dense.kstar = Some(Arc::new(part));
            dense.cr_hat = Vec::new();
            dense.norm_inf = dense.row_sum_max(Par::Seq);
            let norm = (op.norm_inf() - dense.norm_inf()).abs() / dense.norm_inf();
            assert!(norm < 1e-14, "{norm:e}");
            for p in 0..grid.nx {
                assert_eq!(op.diag(p).to_bits(), dense.diag(p).to_bits());
            }
            let n = grid.len();
            // a full vector, and one with zero columns (the skipped lanes)
            let full: Vec<f64> = (0..n).map(|p| ((p * 7 % 13) as f64 - 5.0) / 4.0).collect();
            let patch: Vec<f64> = (0..n)
                .map(|p| {
                    if (9..30).contains(&(p % grid.nx)) {
                        full[p]
                    } else {
                        0.0
                    }
                })
                .collect();
            let mut worst: f64 = 0.0;
            for q in [full, patch] {
                let (a, b) = (op.mul(&q, Par::Seq), dense.mul(&q, Par::Seq));
                let scale = op.norm_inf() * q.iter().fold(0.0f64, |m, v| m.max(v.abs()));
                let err = a
                    .iter()
                    .zip(&b)
                    .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
                worst = worst.max(err / scale);
                assert_eq!(op.mul(&q, Par::Rayon), a);
            }
            assert!(worst < 1e-13, "{:?}: {worst:e}", scene.face);
            for (p, s) in [(0, 1), (3, 5 * grid.nx + 40), (17 * grid.nx + 2, 60)] {
                let (a, b) = (op.entry(p, s), dense.entry(p, s));
                assert!((a - b).abs() <= 1e-13 * b.abs(), "{p} {s}: {a} vs {b}");
            }
            // assembly on rayon: the same part
            let par = Operator::new(&scene, &grid, Par::Rayon).unwrap();
            let q: Vec<f64> = (0..n).map(|p| (p % 5) as f64).collect();
            assert_eq!(par.mul(&q, Par::Seq), op.mul(&q, Par::Seq));
            assert_eq!(par.norm_inf().to_bits(), op.norm_inf().to_bits());
        }
    }

    #[test]
    fn too_large_grids_are_refused() {
        for h in [1.0 / 1024.0, 1.0 / 2048.0, 1e-12] {
            assert!(matches!(
                Grid::new(0.5, h),
                Err(SolverError::TooLarge { budget, .. }) if budget == memory::MEMORY_BUDGET
            ));
        }
        let fits = Grid::new(0.5, 1.0 / 512.0).unwrap();
        assert!(Operator::bytes_needed(&fits) <= memory::MEMORY_BUDGET);
    }
}
