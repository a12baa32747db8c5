//! `Wedge`: evaluation of `K_*(r, x, dz)` by (3.1)/(3.4), single points and grids.

use serde::{Deserialize, Serialize};
use std::collections::HashMap;
use std::sync::{Arc, Mutex};

use super::conical::ConicalPart;
use super::face::{check_wedge, Face, Mode};
use super::fredholm::{psi_nodes, PsiPart};
use super::proxy;
use super::reach::{
    self, in_range, mirror, pow2, scale_exponent, zeta_minus_one, DZ, KSTAR_BYTES_MAX, RADII,
    RADIUS_MAX,
};
use super::sgrid::{
    bessel_rows, order_budgets, table_plan, RowShared, Rows, SGrid, SPlan, S_BLOCK,
};
use super::table::{ChebyshevTable, KStarGrid, KStarTable};
use crate::error::{check, KernelError, Result};
use crate::par::dot;
use crate::par::{fill, Par};
use rayon::prelude::*;

/// Accuracy knobs of the `K_*` quadratures.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct WedgeOptions {
    /// Target absolute accuracy of `K_*` relative to `1/(r + x)` (default 1e-10).
    pub tol: f64,
}

impl Default for WedgeOptions {
    fn default() -> Self {
        WedgeOptions { tol: 1e-10 }
    }
}

/// How `K_*` is computed for this wedge (chosen once in [`Wedge::new`]).
#[derive(Debug, Clone)]
enum Route {
    /// Problem A at `alpha = pi/2`: the mirror image `1/sqrt((r+x)^2+dz^2)`, exactly.
    Mirror,
    /// Problem C at `alpha = pi`: the wedge is a half-space, `K_* = 0`.
    Zero,
    /// Any other wedge: (3.1)/(3.4) with the first line by identity I1
    /// (a function of `zeta`) and the Psi line by the Nystrom matrix `Q` and an
    /// `s`-quadrature; `psi` is `None` when `nu = 1/2` (the Psi terms vanish).
    General {
        conical: Box<ConicalPart>,
        psi: Option<Box<PsiPart>>,
        rate: f64,
    },
}

/// An elastic wedge of aperture `alpha`, Poisson ratio `nu` and condition
/// `face` on `phi = 0`; evaluates the regular kernel `K_*`.
///
/// Supported (see [`check_wedge`]): `alpha` in `[ALPHA_MIN, pi]` for the
/// sliding and clamped faces, `[FREE_ALPHA_MIN, 2 pi)` for the free face,
/// `nu` in `(-1, 0.5]`. At every supported aperture `K_*` is within the
/// tolerance `tol` (relative to `1/(r + x)`) of its converged value (measured
/// between tol 1e-10 and 1e-12: at most 3e-10 down to the limits). The cost
/// grows like `alpha^-3` on thin wedges: the quadrature in `u` reaches
/// `u ~ 12 / alpha` (C: `25 / alpha`) and the step of the `s`-quadrature
/// (in `ln s` at small `s`) shrinks like `alpha`.
///
/// ```
/// use wedgecontact_kernel::wedge::{Face, Wedge, ALPHA_MIN};
/// let w = Wedge::new(std::f64::consts::FRAC_PI_2, 0.3, Face::Sliding).unwrap();
/// let k = w.k_star(0.6, 1.4, 0.5).unwrap();
/// assert!((k - 0.48507125).abs() < 1e-8);
/// assert!(Wedge::new(4.0, 0.3, Face::Clamped).is_err()); // alpha > pi
/// assert!(Wedge::new(0.5 * ALPHA_MIN, 0.3, Face::Clamped).is_err()); // too thin
/// ```
#[derive(Debug, Clone)]
pub struct Wedge {
    alpha: f64,
    nu: f64,
    face: Face,
    options: WedgeOptions,
    route: Route,
    /// Bessel rows already computed, by (radius, s-grid): refinement levels
    /// and repeated grids (force control, sweeps) reuse them. Shared by clones.
    rows_cache: Arc<Mutex<HashMap<RowsKey, Arc<Rows>>>>,
    /// Only the `s = e^t` map of the `s`-quadrature (the route before the
    /// softplus map), for benchmarks and comparisons.
    log_s_map: bool,
}

/// `(radius, sum_min, dz_max, rho_max, plan)` bit patterns: they fix the Bessel
/// rows exactly (`rho_max`, the largest radius of the grid, sets their budgets;
/// `plan`, the hash of the table plan, which orders are interpolated).
type RowsKey = (u64, u64, u64, u64, u64);

/// At most this many cached radii (each ~2 * 64 * 400 doubles, ~0.4 MB, on
/// wide wedges) ...
const ROWS_CACHE_MAX: usize = 256;
/// ... and at most this many bytes: on thin wedges a radius' rows take ~20 MB
/// (about 500 orders), so the count alone would let one wedge hold ~5 GB.
const ROWS_CACHE_BYTES: usize = 512 << 20;

impl Wedge {
    /// A wedge with default [`WedgeOptions`].
    pub fn new(alpha: f64, nu: f64, face: Face) -> Result<Self> {
        Self::with_options(alpha, nu, face, WedgeOptions::default())
    }

    /// A wedge with explicit accuracy options.
    pub fn with_options(alpha: f64, nu: f64, face: Face, options: WedgeOptions) -> Result<Self> {
        check_wedge(face, alpha, nu)?;
        check("tol", options.tol, "in (0, 1)", |t| t > 0.0 && t < 1.0)?;
        let route = if face == Face::Sliding && alpha == std::f64::consts::FRAC_PI_2 {
            Route::Mirror
        } else if face == Face::Free && alpha == std::f64::consts::PI {
            Route::Zero
        } else {
            let modes = Mode::of(face, alpha, nu);
            let rate = modes[0].rate();
            let conical = Box::new(ConicalPart::new(&modes, options.tol));
            let psi = if nu == 0.5 {
                None
            } else {
                let (n, u_max) = psi_nodes(rate, options.tol);
                Some(Box::new(PsiPart::new(&modes, nu, n, u_max)?))
            };
            Route::General { conical, psi, rate }
        };
        Ok(Wedge {
            alpha,
            nu,
            face,
            options,
            route,
            rows_cache: Arc::default(),
            log_s_map: false,
        })
    }

    /// The same wedge with the `s`-quadrature restricted to the `s = e^t` map
    /// (the previous route: many more nodes near the edge), for benchmarks and
    /// comparisons. Starts an empty row cache.
    #[doc(hidden)]
    pub fn with_log_s_map(self) -> Self {
        Wedge {
            log_s_map: true,
            rows_cache: Arc::default(),
            ..self
        }
    }

    /// Aperture `alpha` (radians).
    pub fn alpha(&self) -> f64 {
        self.alpha
    }
    /// Poisson ratio `nu`.
    pub fn nu(&self) -> f64 {
        self.nu
    }
    /// Condition on the face `phi = 0`.
    pub fn face(&self) -> Face {
        self.face
    }
    /// The accuracy options in force.
    pub fn options(&self) -> WedgeOptions {
        self.options
    }
    /// Bytes held by the Bessel-row cache (shared by clones): an owner that
    /// keeps wedges alive counts them in its memory budget with this.
    ///
    /// ```
    /// use wedgecontact_kernel::wedge::{Face, Wedge};
    /// let w = Wedge::new(1.4, 0.3, Face::Clamped).unwrap();
    /// assert_eq!(w.cache_bytes(), 0);
    /// w.k_star_grid(&[0.4, 0.5, 0.6], &[0.0, 0.1], Default::default()).unwrap();
    /// assert!(w.cache_bytes() > 0);
    /// ```
    pub fn cache_bytes(&self) -> usize {
        let cache = self.rows_cache.lock().unwrap_or_else(|e| e.into_inner());
        cache.values().map(|r| r.bytes()).sum()
    }

    /// True when `K_*` vanishes identically (Problem C at `alpha = pi`).
    pub fn is_zero(&self) -> bool {
        matches!(self.route, Route::Zero)
    }

    /// `K_*(r, x, dz)` at one point: `r, x > 0` distances from the edge, `dz = z - y`.
    ///
    /// Accepted: `r, x` in `[RADIUS_MIN, RADIUS_MAX]`, `|dz| <= RADIUS_MAX` and,
    /// where the Psi line is used, `min(r, x) / max(r, x) >=`
    /// [`RADIUS_RATIO_MIN`](super::RADIUS_RATIO_MIN) and an `s`-rule within
    /// [`KSTAR_BYTES_MAX`] (about `|dz| / min(r, x) <= 5e5`); outside, an
    /// `InvalidInput` naming the range. Tiny and huge scales are evaluated by
    /// homogeneity, `K_*(r, x, dz) = t K_*(t r, t x, t dz)`.
    ///
    /// ```
    /// use wedgecontact_kernel::wedge::{Face, Wedge};
    /// let w = Wedge::new(std::f64::consts::FRAC_PI_2, 0.3, Face::Clamped).unwrap();
    /// let k = w.k_star(1e-200, 1e-200, 0.0).unwrap();
    /// let one = w.k_star(1.0, 1.0, 0.0).unwrap();
    /// assert!((k * 1e-200 - one).abs() < 1e-10 * one.abs());
    /// let e = w.k_star(1e-9, 1e-9, 1.0).unwrap_err().to_string();
    /// assert!(e.contains("dz") && e.contains("min(r, x)"));
    /// ```
    pub fn k_star(&self, r: f64, x: f64, dz: f64) -> Result<f64> {
        Ok(self.k_star_batch(&[r], &[x], &[dz], Par::Seq)?[0])
    }

    /// `K_*` without validation (inputs finite, `r, x > 0`, within the range
    /// [`Wedge::k_star`] accepts) and without its cost check.
    pub fn k_star_unchecked(&self, r: f64, x: f64, dz: f64) -> f64 {
        match &self.route {
            Route::Mirror => mirror(r, x, dz),
            Route::Zero => 0.0,
            Route::General { .. } => {
                let k = scale_exponent(r.max(x));
                let (rs, xs, ds) = (pow2(r, k), pow2(x, k), pow2(dz, k));
                pow2(self.general_points(&[rs], &[xs], &[ds], Par::Seq)[0], k)
            }
        }
    }

    /// First line of (3.1)/(3.4) only (identity I1), for tests and diagnostics.
    #[doc(hidden)]
    pub fn k_star_first_line(&self, r: f64, x: f64, dz: f64) -> f64 {
        match &self.route {
            Route::Mirror => mirror(r, x, dz),
            Route::Zero => 0.0,
            Route::General { conical, .. } => conical.f1(zeta_minus_one(r, x, dz)) / (r * x).sqrt(),
        }
    }

    /// Number of `s` nodes of the Psi line on a grid of `radii` and `dz` (0 if
    /// it vanishes), for diagnostics and benchmarks.
    #[doc(hidden)]
    pub fn s_nodes(&self, radii: &[f64], dz: &[f64]) -> usize {
        match &self.route {
            Route::General {
                psi: Some(p), rate, ..
            } if !radii.is_empty() => {
                let sum_min = 2.0 * radii.iter().cloned().fold(f64::INFINITY, f64::min);
                let dz_max = dz.iter().fold(0.0f64, |a, d| a.max(d.abs()));
                SPlan::new(
                    sum_min,
                    dz_max,
                    *rate,
                    self.options.tol,
                    p.u_max,
                    self.log_s_map,
                )
                .nodes as usize
            }
            _ => 0,
        }
    }

    /// The `u` nodes and the matrix `Q` of the Psi line (None if it vanishes).
    #[doc(hidden)]
    pub fn psi_matrix(&self) -> Option<(&[f64], &[f64])> {
        match &self.route {
            Route::General { psi: Some(p), .. } => Some((&p.u, &p.q)),
            _ => None,
        }
    }

    /// The `s`-rule of the Psi line for pairs with `r + x >= sum_min`, `|dz| <= dz_max`.
    fn s_grid(&self, psi: &PsiPart, rate: f64, sum_min: f64, dz_max: f64) -> SGrid {
        let tol = self.options.tol;
        let plan = SPlan::new(sum_min, dz_max, rate, tol, psi.u_max, self.log_s_map);
        SGrid::from_plan(&plan, sum_min, dz_max)
    }

    /// General route at arbitrary points: Bessel tables once per distinct radius.
    fn general_points(&self, r: &[f64], x: &[f64], dz: &[f64], par: Par) -> Vec<f64> {
        let Route::General { conical, psi, rate } = &self.route else {
            unreachable!("general_points is only called on the general route")
        };
        let mut out = vec![0.0; r.len()];
        fill(par, &mut out, |i| {
            conical.f1(zeta_minus_one(r[i], x[i], dz[i])) / (r[i] * x[i]).sqrt()
        });
        let Some(psi) = psi else { return out };
        // Distinct radii (exact f64 equality) index the Bessel tables.
        let mut radii: Vec<f64> = r.iter().chain(x).cloned().collect();
        radii.sort_by(f64::total_cmp);
        radii.dedup();
        let pos = |v: f64| radii.binary_search_by(|p| p.total_cmp(&v)).unwrap();
        let sum_min = 2.0 * radii[0];
        let dz_max = dz.iter().fold(0.0f64, |m, d| m.max(d.abs()));
        let sg = self.s_grid(psi, *rate, sum_min, dz_max);
        let rows = self.tables(psi, &sg, &radii, par);
        let t2 = |i: usize| -> f64 {
            // The pair in index order: G is symmetric, the grid computes each once.
            let (p, q) = (pos(r[i]), pos(x[i]));
            let (a, b) = (&rows[p.min(q)], &rows[p.max(q)]);
            sg.integrate(|k| a.dot_bq(b, k), dz[i])
        };
        let mut t2v = vec![0.0; r.len()];
        fill(par, &mut t2v, t2);
        out.iter_mut().zip(t2v).for_each(|(o, t)| *o += t);
        out
    }

    /// `1/R + K_*`, the full kernel `K` of (2.1) (infinite where `R = 0`);
    /// accepted as for [`Wedge::k_star`].
    pub fn green(&self, r: f64, x: f64, dz: f64) -> Result<f64> {
        Ok(self.green_batch(&[r], &[x], &[dz], Par::Seq)?[0])
    }

    /// `1/R + K_*` at many points (see [`Wedge::k_star_batch`]); infinite where `R = 0`.
    ///
    /// ```
    /// use wedgecontact_kernel::{wedge::{Face, Wedge}, Par};
    /// let w = Wedge::new(std::f64::consts::FRAC_PI_2, 0.3, Face::Sliding).unwrap();
    /// let g = w.green_batch(&[1.0], &[2.0], &[0.0], Par::Seq).unwrap();
    /// assert!((g[0] - (1.0 + 1.0 / 3.0)).abs() < 1e-15);
    /// ```
    pub fn green_batch(&self, r: &[f64], x: &[f64], dz: &[f64], par: Par) -> Result<Vec<f64>> {
        let mut out = self.k_star_batch(r, x, dz, par)?;
        for (i, o) in out.iter_mut().enumerate() {
            *o += 1.0 / (r[i] - x[i]).hypot(dz[i]);
        }
        Ok(out)
    }

    /// `K_*` at many points `(r[i], x[i], dz[i])`; `Par::Seq` and `Par::Rayon` agree exactly.
    pub fn k_star_batch(&self, r: &[f64], x: &[f64], dz: &[f64], par: Par) -> Result<Vec<f64>> {
        if r.len() != x.len() || r.len() != dz.len() {
            return Err(KernelError::LengthMismatch {
                what: "r, x and dz",
                left: r.len(),
                right: x.len().max(dz.len()),
            });
        }
        for i in 0..r.len() {
            check("r", r[i], RADII, in_range)?;
            check("x", x[i], RADII, in_range)?;
            check("dz", dz[i], DZ, |v| v.abs() <= RADIUS_MAX)?;
        }
        if r.is_empty() {
            return Ok(Vec::new());
        }
        let Route::General { .. } = self.route else {
            let mut out = vec![0.0; r.len()];
            fill(par, &mut out, |i| self.k_star_unchecked(r[i], x[i], dz[i]));
            return Ok(out);
        };
        let (lo, hi) = r
            .iter()
            .chain(x)
            .fold((f64::INFINITY, 0.0f64), |(a, b), &v| (a.min(v), b.max(v)));
        let dz_max = dz.iter().fold(0.0f64, |m, d| m.max(d.abs()));
        let mut radii: Vec<f64> = r.iter().chain(x).cloned().collect();
        radii.sort_by(f64::total_cmp);
        radii.dedup();
        let bytes = self.psi_need(radii.len(), r.len(), 2.0 * lo, dz_max, false);
        self.check_reach(lo, hi, dz_max, bytes)?;
        let k = scale_exponent(hi);
        if k == 0 {
            return Ok(self.general_points(r, x, dz, par));
        }
        let scaled = |v: &[f64]| v.iter().map(|&a| pow2(a, k)).collect::<Vec<f64>>();
        let out = self.general_points(&scaled(r), &scaled(x), &scaled(dz), par);
        Ok(out.into_iter().map(|v| pow2(v, k)).collect())
    }
}

impl Wedge {
    /// `K_*` at every radial pair and `dz`, by the formulas (no interpolation).
    fn direct_grid(&self, radii: &[f64], dz: &[f64], par: Par) -> Vec<f64> {
        let (n, m) = (radii.len(), dz.len());
        let mut values = vec![0.0; n * n * m];
        match &self.route {
            Route::General { conical, psi, rate } if n > 0 && m > 0 => {
                fill(par, &mut values, |k| {
                    let (ij, l) = (k / m, k % m);
                    let (a, b) = (radii[ij / n], radii[ij % n]);
                    conical.f1(zeta_minus_one(a, b, dz[l])) / (a * b).sqrt()
                });
                if let Some(psi) = psi {
                    self.add_psi_grid(psi, *rate, radii, dz, par, &mut values);
                }
            }
            _ => fill(par, &mut values, |k| {
                let (ij, l) = (k / m, k % m);
                self.k_star_unchecked(radii[ij / n], radii[ij % n], dz[l])
            }),
        }
        values
    }

    /// Add the Psi line on a grid: `G(s_k; a, b) = K~(s_k r_a)^T Q K~(s_k r_b)` for
    /// every radial pair, then one cosine sum per `dz` (Toeplitz in `z`).
    fn add_psi_grid(
        &self,
        psi: &PsiPart,
        rate: f64,
        radii: &[f64],
        dz: &[f64],
        par: Par,
        values: &mut [f64],
    ) {
        let (n, m) = (radii.len(), dz.len());
        let sum_min = 2.0 * radii.iter().cloned().fold(f64::INFINITY, f64::min);
        let dz_max = dz.iter().fold(0.0f64, |a, d| a.max(d.abs()));
        let sg = self.s_grid(psi, rate, sum_min, dz_max);
        let rows = self.tables(psi, &sg, radii, par);
        let (ns, np) = (sg.len(), n * n);
        // Blocks of S_BLOCK s-nodes: first G(s_k) for every pair, node by node
        // (the rows of all radii at one node stay in cache; pair by pair over
        // all nodes streamed them from memory for each pair), then the cosine
        // sums of the block. Same arithmetic as the pointwise path
        // (`Rows::dot_bq`, `SGrid::integrate`), so the two agree bit for bit.
        let kb = S_BLOCK.min(ns);
        let mut g = vec![0.0; np * kb];
        let mut c = vec![0.0; m * kb];
        // Zeros written, not calloc'd: the sums below read before they write
        // (see `proxy::interpolate` for why that matters on fresh pages).
        let mut acc = Vec::with_capacity(np * m);
        acc.resize(np * m, 0.0);
        for k0 in (0..ns).step_by(kb) {
            let len = kb.min(ns - k0);
            // G(s; a, b) = G(s; b, a) (Q is symmetric): each pair once, a <= b.
            let node = |q: usize| -> Vec<f64> {
                let mut gk = vec![0.0; np];
                for a in 0..n {
                    for b in a..n {
                        let v = rows[a].dot_bq(&rows[b], k0 + q);
                        gk[a * n + b] = v;
                        gk[b * n + a] = v;
                    }
                }
                gk
            };
            let gks: Vec<Vec<f64>> = match par {
                Par::Seq => (0..len).map(node).collect(),
                Par::Rayon => (0..len).into_par_iter().map(node).collect(),
            };
            for (q, gk) in gks.iter().enumerate() {
                for (p, v) in gk.iter().enumerate() {
                    g[p * kb + q] = *v;
                }
            }
            for l in 0..m {
                sg.cos_weights(k0, dz[l], &mut c[l * kb..l * kb + len]);
            }
            let (g, c) = (&g, &c);
            let cosines = |(p, out): (usize, &mut [f64])| {
                for (l, o) in out.iter_mut().enumerate() {
                    *o += dot(&c[l * kb..l * kb + len], &g[p * kb..p * kb + len]);
                }
            };
            match par {
                Par::Seq => acc.chunks_mut(m).enumerate().for_each(cosines),
                Par::Rayon => acc.par_chunks_mut(m).enumerate().for_each(cosines),
            }
        }
        values.iter_mut().zip(&acc).for_each(|(v, a)| *v += a);
    }
}

/// Bessel rows for every radius, in parallel over radii.
impl Wedge {
    /// Bessel rows for every radius (from the cache where possible). Cached
    /// rows are bit-identical to recomputed ones, so caching never changes a
    /// result.
    fn tables(&self, psi: &PsiPart, sg: &SGrid, radii: &[f64], par: Par) -> Vec<Arc<Rows>> {
        let rho_max = radii.iter().cloned().fold(0.0, f64::max);
        let eps = order_budgets(psi, sg, rho_max, self.options.tol);
        let plan = table_plan(psi, sg, radii, &eps);
        let pk = plan.key();
        let key = |r: f64| (r.to_bits(), sg.key().0, sg.key().1, rho_max.to_bits(), pk);
        let cached: Vec<Option<Arc<Rows>>> = {
            let cache = self.rows_cache.lock().unwrap_or_else(|e| e.into_inner());
            radii.iter().map(|&r| cache.get(&key(r)).cloned()).collect()
        };
        // Chebyshev tables in x of the orders the plan names, shared by the radii.
        let n = psi.u.len();
        let build = |i: usize| {
            clean_upper_avx_state();
            plan.build_one(psi, i)
        };
        // Rows the cache would have to drop anyway are dropped before the new
        // ones are made, so that the two never coexist (what `psi_need` counts).
        {
            let mut cache = self.rows_cache.lock().unwrap_or_else(|e| e.into_inner());
            let held: usize = cache.values().map(|r| r.bytes()).sum();
            let per_row = 8 * 2 * psi.u.len() * sg.len();
            let new = per_row * cached.iter().filter(|c| c.is_none()).count();
            if held + new > ROWS_CACHE_BYTES {
                cache.clear();
            }
        }
        let shared = if cached.iter().all(Option::is_some) {
            None
        } else {
            let order_tables: Vec<_> = if plan.is_empty() {
                vec![None; n]
            } else {
                match par {
                    Par::Seq => (0..n).map(build).collect(),
                    Par::Rayon => (0..n).into_par_iter().map(build).collect(),
                }
            };
            let rho_min = radii.iter().cloned().fold(f64::INFINITY, f64::min);
            Some(RowShared::new(psi, sg, rho_min, eps, order_tables))
        };
        let compute = |(i, c): (usize, &Option<Arc<Rows>>)| match (c, &shared) {
            (Some(rows), _) => rows.clone(),
            (None, Some(shared)) => {
                clean_upper_avx_state();
                Arc::new(bessel_rows(psi, sg, radii[i], shared))
            }
            (None, None) => unreachable!("shared parts exist when a row is missing"),
        };
        // Each row is a pure function of (psi, sg, radius, plan): the threads only
        // change who computes it, never its bits (see clean_upper_avx_state
        // for why two workers were once slower than one). One row per task:
        // a row costs milliseconds, and small radii cost more (fewer of their
        // Bessel values vanish), so the halves of the sorted radii rayon
        // would otherwise hand out are unequal.
        let rows: Vec<Arc<Rows>> = match par {
            Par::Seq => cached.iter().enumerate().map(compute).collect(),
            Par::Rayon => cached
                .par_iter()
                .with_max_len(1)
                .enumerate()
                .map(compute)
                .collect(),
        };
        let mut cache = self.rows_cache.lock().unwrap_or_else(|e| e.into_inner());
        let mut held: usize = cache.values().map(|r| r.bytes()).sum();
        let new: usize = rows.iter().map(|r| r.bytes()).sum();
        if cache.len() + radii.len() > ROWS_CACHE_MAX || held + new > ROWS_CACHE_BYTES {
            cache.clear();
            held = 0;
        }
        for (&r, rows) in radii.iter().zip(&rows) {
            if cache.len() >= ROWS_CACHE_MAX || held + rows.bytes() > ROWS_CACHE_BYTES {
                break;
            }
            if let std::collections::hash_map::Entry::Vacant(e) = cache.entry(key(r)) {
                held += rows.bytes();
                e.insert(rows.clone());
            }
        }
        rows
    }
}

/// `vzeroupper` where AVX exists. The Bessel code is plain SSE2; on rayon
/// workers it ran 10x slower than on the calling thread (Table 1 grid, clamped:
/// 3.6 s on two workers against 0.34 s serial) because the workers' upper
/// AVX register halves were dirty (left so by AVX code in libraries), which
/// gives every SSE instruction a false dependency. Clearing them once per row
/// removes that (0.33 s); it changes no value.
#[inline]
fn clean_upper_avx_state() {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx") {
        // SAFETY: the CPU has AVX (checked just above).
        unsafe { zero_upper() }
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
unsafe fn zero_upper() {
    std::arch::x86_64::_mm256_zeroupper();
}

mod grid;

#[cfg(test)]
mod tests;
