//! The influence operator `C` on one grid ([`Operator`]): `C_R` by its 2-D
//! circulant, `C_*` from its `K_*` part (`kstar.rs`) (module docs of [`crate::operator`]).

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;
use std::time::Instant;
use wedgecontact_kernel::par::dot;
use wedgecontact_kernel::wedge::WedgeOptions;
use wedgecontact_kernel::Par;

use super::cache::KernelCache;
use super::fft::{chunks, chunks_fft, dot2, lanes, Fft, Pool, C64};
use super::friction::FrictionPart;
use super::kstar::{Blocks, KStarPart};
use crate::base::error::Result;
use crate::base::memory;
use crate::geometry::grid::{is_even_in_y, mirror_mean, Grid};
use crate::model::scene::Scene;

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

/// `C_R` of a cell at offset `(a h, b h)` on `grid`, at `b * nx + a`: `h`
/// times the unit cell's integral of `1/R`.
pub(super) fn cr_table(grid: &Grid) -> Vec<f64> {
    let (nx, ny, h) = (grid.nx, grid.ny, grid.h);
    let mut cr = vec![0.0; nx * ny];
    for b in 0..ny {
        for a in 0..nx {
            let (x, y) = (a as f64, b as f64);
            cr[b * nx + a] = h * rect_integral(x - 0.5, x + 0.5, y - 0.5, y + 0.5);
        }
    }
    cr
}

/// `Y_f = i^-f Z` of a real `Z` (the inverse of [`Operator::apply`]'s phase).
fn unphase(f: usize, z: f64) -> C64 {
    match f % 4 {
        0 => C64::new(z, 0.0),
        1 => C64::new(0.0, -z),
        2 => C64::new(-z, 0.0),
        _ => C64::new(0.0, z),
    }
}

/// Counters; a clone starts at zero (it is another operator's count).
#[derive(Debug, Default)]
struct Counts([AtomicUsize; 3]);

impl Clone for Counts {
    fn clone(&self) -> Self {
        Counts::default()
    }
}

impl std::ops::Deref for Counts {
    type Target = [AtomicUsize; 3];
    fn deref(&self) -> &Self::Target {
        &self.0
    }
}

/// The buffers of one product: every entry is written before it is read,
/// so reused buffers give the bits of fresh ones.
#[derive(Default)]
struct Buffers {
    /// The column spectra `[k][f]` (re, im interleaved), then the products
    /// along x `[f][re | im][i]`: one buffer, as the first is dead before
    /// the second is written (the five doubles per node of
    /// [`memory::WORK_DOUBLES`]'s product).
    cy: Vec<f64>,
    sre: Vec<f64>,
    sim: Vec<f64>,
    lines: Vec<f64>,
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
    /// The friction part `s mu F` (`friction.rs`), `None` without friction.
    friction: Option<Arc<FrictionPart>>,
    /// Real FFTs along y (period `2 ny - 2`) and along x (`2 nx - 2`).
    fy: Fft,
    fx: Fft,
    norm_inf: f64,
    /// The products' buffers, reused ([`Pool`]).
    buffers: Pool<Buffers>,
    /// Products `[general, mirror-even]`, and the columns of `q` the `K_*`
    /// sums skipped (summed over the products).
    products: Counts,
    /// Seconds spent in the kernel crate (`K_*` table).
    pub kernel_seconds: f64,
    /// Seconds spent assembling `C_R` and the spectra.
    pub assembly_seconds: f64,
}

impl Operator {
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
    /// The grid's size was checked against the memory budget by [`Grid::on`];
    /// a dense `K_*` part beyond the budget is refused here, before its
    /// table is allocated.
    pub fn with_kernel_tol(
        scene: &Scene,
        grid: &Grid,
        par: Par,
        kernel_tol: f64,
        cache: &KernelCache,
    ) -> Result<Operator> {
        let (nx, ny) = (grid.nx, grid.ny);
        let t0 = Instant::now();
        let cr = cr_table(grid);
        let fy = Fft::new(2 * ny - 2);
        // Kernel time: the wedge and its K_* table (not their transform).
        let t1 = Instant::now();
        let kstar = if scene.is_half_space() {
            None
        } else {
            let wedge = cache.wedge(scene, kernel_tol)?;
            if wedge.is_zero() {
                None
            } else {
                let (radii, dz) = Self::radii(scene, grid, 0.0);
                let work = memory::working_bytes(nx, ny, scene.compliance > 0.0);
                match Self::factored(&wedge, grid, (&radii, &dz), cache, par, (work, Some(&cr)))? {
                    Some(p) => Some(p),
                    None => {
                        let peak = Self::dense_need(&wedge, grid, (&radii, &dz), work);
                        if peak > memory::MEMORY_BUDGET {
                            return Err(Self::refusal(scene, grid, kernel_tol, cache, peak));
                        }
                        let room = memory::cr_bytes(nx, ny, false) + work;
                        cache.part(&wedge, (true, &radii, &dz), (room, peak), || {
                            let table = wedge.k_star_grid_dense(&radii, &dz, par)?;
                            Ok(Some(KStarPart::dense(table, &cr, grid, &fy, par)))
                        })?
                    }
                }
            }
        };
        let kernel_seconds = t1.elapsed().as_secs_f64();
        let mut op = Operator {
            grid: grid.clone(),
            cr,
            cr_hat: Vec::new(),
            kstar,
            friction: None,
            fy,
            fx: Fft::new(2 * nx - 2),
            norm_inf: 0.0,
            buffers: Pool::default(),
            products: Counts::default(),
            kernel_seconds,
            assembly_seconds: 0.0,
        };
        if !op.kstar.as_ref().is_some_and(|k| k.holds_cr()) {
            op.cr_hat = op.cr_spectrum(par);
        }
        op.norm_inf = op.row_sum_max(par);
        if scene.friction > 0.0 {
            let tangential = scene.tangential()?;
            let coef = scene.motion.sign() * scene.friction;
            let part = FrictionPart::new(coef, scene.nu, scene.lam, tangential.as_ref(), grid);
            op.norm_inf += part.norm_bound();
            op.friction = Some(Arc::new(part));
        }
        op.assembly_seconds = t0.elapsed().as_secs_f64() - kernel_seconds;
        Ok(op)
    }

    /// False when the operator carries friction (`C + s mu F` is not symmetric).
    pub fn is_symmetric(&self) -> bool {
        self.friction.is_none()
    }

    /// `s mu` of the friction part (0 without friction).
    pub fn friction_coef(&self) -> f64 {
        self.friction.as_ref().map_or(0.0, |f| f.coef())
    }

    /// `s mu F q` alone (zeros without friction).
    pub fn friction_mul(&self, q: &[f64], _par: Par) -> Vec<f64> {
        let mut out = vec![0.0; q.len()];
        if let Some(f) = &self.friction {
            f.add_product(q, &mut out);
        }
        out
    }

    /// The operator without its friction part: `C` alone (symmetric).
    pub fn without_friction(&self) -> Operator {
        let mut op = self.clone();
        if let Some(f) = op.friction.take() {
            op.norm_inf -= f.norm_bound();
        }
        op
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
        let c = match &self.kstar {
            Some(t) if m == 0 && i == k => t.diag[i],
            Some(t) => t.value(&self.cr, nx, ny, self.grid.h * self.grid.h, (i, k, m)),
            None => self.cr[m * nx + i.abs_diff(k)],
        };
        match &self.friction {
            Some(f) => c + f.entry((i, j), (k, l)),
            None => c,
        }
    }

    /// Diagonal entry at node `p`.
    pub fn diag(&self, p: usize) -> f64 {
        let i = p % self.grid.nx;
        let c = self.kstar.as_ref().map_or(self.cr[0], |t| t.diag[i]);
        match &self.friction {
            Some(f) => c + f.diag(i),
            None => c,
        }
    }

    /// Largest absolute row sum `||C||_inf` (with friction: `||C||_inf +
    /// |s mu| ||F||_inf`'s upper bound, which bounds `||C + s mu F||_inf`).
    pub fn norm_inf(&self) -> f64 {
        self.norm_inf
    }

    /// `out = C q` (both row-major on the grid). `Par::Seq` and `Par::Rayon`
    /// give identical results: the same scalar code computes each value.
    ///
    /// A `q` even in y bit for bit (`q(x, y_j) = q(x, y_{ny-1-j})`, a
    /// centred punch's iterate) takes half the transforms along x and half
    /// the `K_*` products: on the period `2 ny - 2` the column spectra of an
    /// even column are `i^-f R_f` with `R_f` real (the phase of its centre
    /// `(ny - 1) / 2` is exactly `pi f / 2`), and `C`'s action per bin is
    /// real-linear, so it acts on `R_f` once. The result differs from the
    /// general path by rounding and is made even bit for bit (the mean of
    /// the two mirror values), so the iterates stay even. Counted by
    /// [`Operator::mirror_products`].
    pub fn apply(&self, q: &[f64], out: &mut [f64], par: Par) {
        self.apply_with(q, out, par, true)
    }

    /// [`Operator::apply`], the mirror path allowed or not.
    fn apply_with(&self, q: &[f64], out: &mut [f64], par: Par, mirror: bool) {
        let (nx, ny) = (self.grid.nx, self.grid.ny);
        let even = mirror && self.friction.is_none() && is_even_in_y(q, nx, ny);
        self.products[usize::from(even)].fetch_add(1, Ordering::Relaxed);
        let ly = self.fy.len();
        // One decision for the whole product: coarse grids run serially.
        let dense = if self.kstar.is_some() { 4 * nx } else { 0 };
        let par = par.for_work(nx * ny * (dense + 100));
        let mut b = self.buffers.take(Buffers::default);
        let Buffers {
            cy,
            sre,
            sim,
            lines,
        } = &mut b;
        // Spectra of the columns x = x_k along y, [k][f] ...
        cy.resize(2 * nx * ny, 0.0);
        chunks_fft(par, &self.fy, cy, 2 * ny, |w, k, s| {
            w.x.fill(0.0);
            for j in 0..ny {
                w.x[j] = q[j * nx + k];
            }
            self.fy.forward(w);
            for (s, c) in s.chunks_exact_mut(2).zip(&w.spec) {
                (s[0], s[1]) = (c.re, c.im);
            }
        });
        // ... stored frequency-major, [f][k], for contiguous products.
        sre.resize(ny * nx, 0.0);
        sim.resize(ny * nx, 0.0);
        for k in 0..nx {
            for f in 0..ny {
                let c = 2 * (k * ny + f);
                sre[f * nx + k] = cy[c];
                sim[f * nx + k] = cy[c + 1];
            }
        }
        if even {
            // R_f = Re(i^f Q_f), exactly (no rounding): sre now holds R.
            for f in 0..ny {
                let (r, i) = (&mut sre[f * nx..(f + 1) * nx], &sim[f * nx..(f + 1) * nx]);
                match f % 4 {
                    0 => {}
                    1 => r.iter_mut().zip(i).for_each(|(r, i)| *r = -i),
                    2 => r.iter_mut().for_each(|r| *r = -*r),
                    _ => r.copy_from_slice(i),
                }
            }
        }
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
        if self.kstar.is_some() {
            self.products[2].fetch_add(nx - (khi - klo), Ordering::Relaxed);
        }
        let yr = &mut cy[..if dense.is_none() { ny * 2 * nx } else { 0 }];
        let (sre, sim) = (&*sre, &*sim);
        chunks_fft(par, &self.fx, yr, 2 * nx, |w, f, out| {
            let c = &self.cr_hat[f * nx..(f + 1) * nx];
            let parts = if even { 1 } else { 2 };
            for (part, src) in [sre, sim].into_iter().enumerate().take(parts) {
                w.x.fill(0.0);
                w.x[..nx].copy_from_slice(&src[f * nx..(f + 1) * nx]);
                self.fx.forward(w);
                for (s, c) in w.spec.iter_mut().zip(c) {
                    *s *= *c;
                }
                self.fx.inverse(w);
                out[part * nx..(part + 1) * nx].copy_from_slice(&w.x[..nx]);
            }
            match low_rank {
                Some(lr) if even => {
                    lr.add_product_one(f, &sre[f * nx..(f + 1) * nx], (klo, khi), &mut out[..nx])
                }
                Some(lr) => {
                    let s = f * nx..(f + 1) * nx;
                    lr.add_product(f, &sre[s.clone()], &sim[s], (klo, khi), out);
                }
                None => {}
            }
        });
        // Per line i: Y_f = sum_k hat T_f[i][k] Q_f[k] (or the products
        // above), then back to y.
        lines.resize(nx * ny, 0.0);
        let yr = &*yr;
        chunks_fft(par, &self.fy, lines, ny, |w, i, line| {
            for f in 0..ny {
                w.spec[f] = match dense {
                    Some(hat) if even => {
                        let row = (i * ny + f) * nx;
                        let t = &hat[row + klo..row + khi];
                        unphase(f, dot(t, &sre[f * nx + klo..f * nx + khi]))
                    }
                    None if even => unphase(f, yr[f * 2 * nx + i]),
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
        if even {
            mirror_mean(out, nx, ny);
        }
        self.buffers.give(b);
        if let Some(f) = &self.friction {
            f.add_product(q, out);
        }
    }

    /// Products so far `(general, mirror-even)` (see [`Operator::apply`]);
    /// a clone starts at zero.
    pub fn mirror_products(&self) -> (usize, usize) {
        let [a, b, _] = &*self.products;
        (a.load(Ordering::Relaxed), b.load(Ordering::Relaxed))
    }

    /// Columns `x = x_k` of `q` skipped by the `K_*` sums so far, summed over
    /// the products: where `q` vanishes on whole columns (beyond the
    /// contact's reach along x, in lanes of four) their spectra are exact
    /// zeros, and so is their contribution. 0 without `K_*`; a clone starts
    /// at zero.
    pub fn skipped_columns(&self) -> usize {
        self.products[2].load(Ordering::Relaxed)
    }

    /// `C q` as a new vector.
    pub fn mul(&self, q: &[f64], par: Par) -> Vec<f64> {
        let mut out = vec![0.0; q.len()];
        self.apply(q, &mut out, par);
        out
    }
}

#[cfg(test)]
mod tests;
