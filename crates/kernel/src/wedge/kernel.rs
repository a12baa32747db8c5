//! `Wedge`: evaluation of `K_*(r, x, dz)` by (3.1)/(3.4), single points and grids.

use serde::{Deserialize, Serialize};
use std::collections::HashMap;
use std::f64::consts::PI;
use std::sync::{Arc, Mutex};

use super::conical::ConicalPart;
use super::face::{check_wedge, Face, Mode};
use super::fredholm::PsiPart;
use super::proxy;
use super::sgrid::{bessel_rows, order_budgets, table_plan, RowShared, Rows, SGrid, S_BLOCK};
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
    pub fn k_star(&self, r: f64, x: f64, dz: f64) -> Result<f64> {
        check("r", r, "finite and > 0", |v| v > 0.0)?;
        check("x", x, "finite and > 0", |v| v > 0.0)?;
        check("dz", dz, "finite", |_| true)?;
        Ok(self.k_star_unchecked(r, x, dz))
    }

    /// `K_*` without validation (inputs finite, `r, x > 0`).
    pub fn k_star_unchecked(&self, r: f64, x: f64, dz: f64) -> f64 {
        match &self.route {
            Route::Mirror => mirror(r, x, dz),
            Route::Zero => 0.0,
            Route::General { .. } => self.general_points(&[r], &[x], &[dz], Par::Seq)[0],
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
                SGrid::new(
                    sum_min,
                    dz_max,
                    *rate,
                    self.options.tol,
                    p.u_max,
                    self.log_s_map,
                )
                .len()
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
        let sg = SGrid::new(
            sum_min,
            dz_max,
            *rate,
            self.options.tol,
            psi.u_max,
            self.log_s_map,
        );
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

    /// `1/R + K_*`, the full kernel `K` of (2.1) (infinite where `R = 0`).
    pub fn green(&self, r: f64, x: f64, dz: f64) -> Result<f64> {
        let ks = self.k_star(r, x, dz)?;
        Ok(1.0 / ((r - x).powi(2) + dz * dz).sqrt() + ks)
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
            *o += 1.0 / ((r[i] - x[i]).powi(2) + dz[i] * dz[i]).sqrt();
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
            check("r", r[i], "finite and > 0", |v| v > 0.0)?;
            check("x", x[i], "finite and > 0", |v| v > 0.0)?;
            check("dz", dz[i], "finite", |_| true)?;
        }
        if matches!(self.route, Route::General { .. }) {
            return Ok(self.general_points(r, x, dz, par));
        }
        let mut out = vec![0.0; r.len()];
        fill(par, &mut out, |i| self.k_star_unchecked(r[i], x[i], dz[i]));
        Ok(out)
    }

    /// `K_*` on a grid: every pair of radii `(radii[i], radii[j])` and every
    /// `dz[l]`. This is what the contact solver assembles from.
    pub fn k_star_grid(&self, radii: &[f64], dz: &[f64], par: Par) -> Result<KStarTable> {
        Ok(match self.k_star_grid_factored(radii, dz, par)? {
            KStarGrid::Dense(t) => t,
            KStarGrid::Chebyshev(c) => c.to_table(par),
        })
    }

    /// [`Wedge::k_star_grid`] in the form it is computed: on grids with many
    /// radii `K_*` is evaluated at Chebyshev radii only (error checked, as
    /// for the table) and kept factored, `L D_l L^T` per `dz[l]`; elsewhere
    /// the dense table. [`ChebyshevTable::to_table`] gives `k_star_grid`'s
    /// values bit for bit.
    ///
    /// ```
    /// use wedgecontact_kernel::wedge::{Face, KStarGrid, Wedge};
    /// use wedgecontact_kernel::Par;
    /// let w = Wedge::new(1.4, 0.3, Face::Clamped).unwrap();
    /// let radii: Vec<f64> = (0..65).map(|i| 0.5 + i as f64 / 64.0).collect();
    /// let dz = [0.0, 0.25];
    /// let KStarGrid::Chebyshev(c) = w.k_star_grid_factored(&radii, &dz, Par::Seq).unwrap() else {
    ///     panic!("65 radii away from the edge: the proxy applies");
    /// };
    /// assert_eq!(c.degree(), 32);
    /// assert_eq!(c.to_table(Par::Seq), w.k_star_grid(&radii, &dz, Par::Seq).unwrap());
    /// ```
    pub fn k_star_grid_factored(&self, radii: &[f64], dz: &[f64], par: Par) -> Result<KStarGrid> {
        for &r in radii {
            check("r", r, "finite and > 0", |v| v > 0.0)?;
        }
        for &d in dz {
            check("dz", d, "finite", |_| true)?;
        }
        // The mirror image `1/sqrt((r + x)^2 + dz^2)` is as smooth as the
        // general kernel: its proxy too keeps the operator low-rank.
        let smooth = !matches!(self.route, Route::Zero);
        if smooth && radii.len() > proxy::MIN_RADII && !dz.is_empty() {
            // Many radial nodes: K_* is smooth in r and x away from the edge, so
            // evaluate it at Chebyshev radii only and interpolate (error checked).
            let tol = self.options.tol;
            if let Some(proxy) =
                proxy::radial_chebyshev(radii, tol, |nodes| self.direct_grid(nodes, dz, par))
            {
                return Ok(KStarGrid::Chebyshev(ChebyshevTable {
                    radii: radii.to_vec(),
                    dz: dz.to_vec(),
                    proxy,
                }));
            }
        }
        Ok(KStarGrid::Dense(KStarTable {
            radii: radii.to_vec(),
            dz: dz.to_vec(),
            values: self.direct_grid(radii, dz, par),
        }))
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
        let sg = SGrid::new(
            sum_min,
            dz_max,
            rate,
            self.options.tol,
            psi.u_max,
            self.log_s_map,
        );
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

/// Mirror image `1/sqrt((r + x)^2 + dz^2)` (Problem A at 90 degrees).
fn mirror(r: f64, x: f64, dz: f64) -> f64 {
    1.0 / ((r + x).powi(2) + dz * dz).sqrt()
}

/// `zeta - 1 = ((r - x)^2 + dz^2) / (2 r x)`, exact near `zeta = 1`.
fn zeta_minus_one(r: f64, x: f64, dz: f64) -> f64 {
    ((r - x).powi(2) + dz * dz) / (2.0 * r * x)
}

/// Nystrom nodes for the Psi line: the integrand decays like `e^{-min(pi/2, b) u}`.
fn psi_nodes(rate: f64, tol: f64) -> (usize, f64) {
    let decay = rate.min(0.5 * PI);
    let u_max = ((1.0 / tol).ln() + 2.0) / decay;
    // Four nodes per unit of u resolve the log-periodic oscillation of
    // K~_{iu}(s x) at the small s that still carry weight above tol: at the
    // default tol (u_max = 16, 64 nodes) the Psi line is within ~5e-12 of its
    // converged value for the spec's checkpoints (3 per unit gave ~1e-9; on
    // thin wedges, alpha = 0.2 clamped, 3 per unit gave 1.3e-8, 4 gave 1.5e-10).
    // No cap: u_max ~ 12 / alpha, 1000 nodes at ALPHA_MIN.
    let n = ((PSI_NODES_PER_UNIT * u_max).ceil() as usize).max(24);
    (n, u_max)
}

/// Gauss nodes per unit of `u` in the Psi line.
const PSI_NODES_PER_UNIT: f64 = 4.0;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bessel::k_imag_scaled_unchecked;
    use crate::quadrature::gauss_legendre;

    /// The first line of (3.1)/(3.4) the long way: the double integral over
    /// `u` and `s` of the Bessel products, with no use of identity I1.
    fn first_line_by_bessel_route(w: &Wedge, r: f64, x: f64, dz: f64) -> f64 {
        let modes = Mode::of(w.face(), w.alpha(), w.nu());
        // The u integrand decays like e^{-b u}: to b u = 30 (at least 16), 25 nodes per unit.
        let u_max = (30.0 / modes[0].rate()).max(16.0);
        let (u, wu) = gauss_legendre((25.0 * u_max) as usize, 0.0, u_max);
        let sg = SGrid::new(r + x, dz, modes[0].rate(), 1e-11, u_max, false);
        let mut total = 0.0;
        for (&u, &wu) in u.iter().zip(&wu) {
            let wm = if modes.len() == 1 {
                modes[0].w(u)
            } else {
                0.5 * (modes[0].w(u) - modes[1].w(u))
            };
            // sh(pi u) [W - cth(pi u)] K K  =  (1 - e^{-2 pi u})/2 [W - cth] K~ K~.
            let c = 0.5 * (1.0 - (-2.0 * PI * u).exp()) * (wm - 1.0 / (PI * u).tanh());
            let s_int = sg.integrate(
                |k| {
                    let s = sg.node(k);
                    k_imag_scaled_unchecked(u, s * x) * k_imag_scaled_unchecked(u, s * r)
                },
                dz,
            );
            total += wu * c * s_int;
        }
        4.0 / (PI * PI) * total
    }

    #[test]
    fn bessel_route_and_conical_route_agree() {
        for (face, alpha) in [
            (Face::Clamped, PI / 2.0),
            (Face::Free, PI / 2.0),
            (Face::Sliding, 1.2),
        ] {
            let w = Wedge::new(alpha, 0.3, face).unwrap();
            for (r, x, dz) in [(1.0, 1.0, 0.0), (0.6, 1.4, 0.5), (0.8, 1.1, 1.5)] {
                let a = w.k_star_first_line(r, x, dz);
                let b = first_line_by_bessel_route(&w, r, x, dz);
                assert!((a - b).abs() < 2e-12, "{face:?} ({r},{x},{dz}): {a} vs {b}");
            }
        }
    }

    #[test]
    fn bessel_route_and_conical_route_agree_on_thin_wedges() {
        // Thin wedges: h(u) varies on the scale 1/b, omega and F1 on the scale b.
        for (face, alpha) in [
            (Face::Sliding, 0.3),
            (Face::Clamped, 0.2),
            (Face::Free, 0.4),
        ] {
            let w = Wedge::new(alpha, 0.3, face).unwrap();
            for (r, x, dz) in [(1.0, 1.0, 0.0), (0.6, 1.4, 0.3), (0.5, 0.5, 0.2)] {
                let a = w.k_star_first_line(r, x, dz);
                let b = first_line_by_bessel_route(&w, r, x, dz);
                let err = (a - b).abs() * (r + x);
                assert!(err < 1e-9, "{face:?} {alpha} ({r},{x},{dz}): {a} vs {b}");
            }
        }
    }
}
