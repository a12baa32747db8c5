//! `K_*` on a grid: its forms (the radial proxy, the dense table) and the
//! bytes each takes, counted before anything is allocated.

use super::*;

impl Wedge {
    /// Peak bytes of [`Wedge::k_star_grid_factored`] on `radii` and `dz` at
    /// most: the radial proxy's attempts or the dense table with its Bessel
    /// rows, whichever is larger (whether the proxy holds is known only once
    /// its values are computed). [`Wedge::proxy_bytes`] and
    /// [`Wedge::dense_bytes`] give the two; each is checked against
    /// [`KSTAR_BYTES_MAX`] before it is allocated. A caller with a budget of
    /// its own checks it with these first.
    ///
    /// ```
    /// use wedgecontact_kernel::wedge::{Face, Wedge, KSTAR_BYTES_MAX};
    /// let w = Wedge::new(1.4, 0.3, Face::Clamped).unwrap();
    /// let dz: Vec<f64> = (0..33).map(|k| k as f64 / 16.0).collect();
    /// let near = |gap: f64| -> Vec<f64> { (0..17).map(|i| gap + i as f64 / 16.0).collect() };
    /// assert!(w.grid_bytes(&near(0.5), &dz) < 1 << 26);
    /// assert!(w.grid_bytes(&near(1e-9), &dz) > KSTAR_BYTES_MAX);
    /// assert!(w.k_star_grid(&near(1e-9), &dz, Default::default()).is_err());
    /// ```
    pub fn grid_bytes(&self, radii: &[f64], dz: &[f64]) -> usize {
        let proxy = self.proxy_need(radii, dz).unwrap_or(0.0);
        reach::saturate(self.dense_need(radii, dz).max(proxy))
    }

    /// Peak bytes of [`Wedge::k_star_grid_factored`] where it computes the
    /// dense table: the table and the Bessel rows of its Psi line.
    ///
    /// ```
    /// use wedgecontact_kernel::wedge::{Face, Wedge};
    /// let w = Wedge::new(1.4, 0.3, Face::Clamped).unwrap();
    /// let radii: Vec<f64> = (0..1025).map(|i| 0.5 + i as f64 / 1024.0).collect();
    /// let dz: Vec<f64> = (0..2049).map(|k| k as f64 / 1024.0).collect();
    /// // h = 1/1024 on Table 1's rectangle: the dense table alone is 17 GB ...
    /// assert!(w.dense_bytes(&radii, &dz) > 8 * 1025 * 1025 * 2049);
    /// // ... the proxy's attempts (64 Chebyshev radii at most) 0.1 GB.
    /// assert!(w.proxy_bytes(&radii, &dz).unwrap() < 1 << 28);
    /// ```
    pub fn dense_bytes(&self, radii: &[f64], dz: &[f64]) -> usize {
        reach::saturate(self.dense_need(radii, dz))
    }

    /// Peak bytes of the radial proxy's attempts in
    /// [`Wedge::k_star_grid_factored`] (the values at the Chebyshev radii,
    /// their Lagrange basis and the Bessel rows), `None` where no proxy is
    /// tried (at most 48 radii, or `K_*` vanishes): there the dense table is
    /// computed.
    pub fn proxy_bytes(&self, radii: &[f64], dz: &[f64]) -> Option<usize> {
        self.proxy_need(radii, dz).map(reach::saturate)
    }

    fn dense_need(&self, radii: &[f64], dz: &[f64]) -> f64 {
        let (nr, m) = (radii.len(), dz.len());
        if nr == 0 || m == 0 {
            return 0.0;
        }
        let (lo, _, dz_max) = extent(radii, dz);
        8.0 * (nr * nr * m) as f64 + self.psi_need(nr, m, 2.0 * lo, dz_max, true)
    }

    fn proxy_need(&self, radii: &[f64], dz: &[f64]) -> Option<f64> {
        self.proxy_need_to(radii, dz, usize::MAX)
    }

    /// [`Wedge::proxy_bytes`] of the attempts up to degree `n` (those made
    /// when the proxy held at degree `n`).
    pub fn proxy_bytes_to(&self, radii: &[f64], dz: &[f64], n: usize) -> Option<usize> {
        self.proxy_need_to(radii, dz, n).map(reach::saturate)
    }

    fn proxy_need_to(&self, radii: &[f64], dz: &[f64], upto: usize) -> Option<f64> {
        let (nr, m) = (radii.len(), dz.len());
        if matches!(self.route, Route::Zero) || nr <= proxy::MIN_RADII || m == 0 {
            return None;
        }
        let (lo, hi, dz_max) = extent(radii, dz);
        let attempt = |n: usize| {
            let node = proxy::node_min(n, lo, hi);
            // values at the nodes, the Lagrange basis
            8.0 * (n * n * m + nr * n) as f64 + self.psi_need(n, m, 2.0 * node, dz_max, true)
        };
        Some(
            proxy::degrees(nr)
                .filter(|&n| n <= upto)
                .map(attempt)
                .fold(0.0, f64::max),
        )
    }

    /// Bytes the Psi line takes on `nr` radii and `m` points or offsets for
    /// pairs with `r + x >= sum_min`, `|dz| <= dz_max` (0 where it vanishes),
    /// with the rows this wedge's cache keeps meanwhile.
    pub(super) fn psi_need(
        &self,
        nr: usize,
        m: usize,
        sum_min: f64,
        dz_max: f64,
        grid: bool,
    ) -> f64 {
        let Route::General {
            psi: Some(psi),
            rate,
            ..
        } = &self.route
        else {
            return 0.0;
        };
        // The rule's node count depends on dz_max / sum_min only: plan it at
        // the scale the evaluation uses.
        let k = scale_exponent(0.5 * sum_min);
        let plan = SPlan::new(
            pow2(sum_min, k),
            pow2(dz_max, k),
            *rate,
            self.options.tol,
            psi.u_max,
            self.log_s_map,
        );
        let bytes = reach::psi_bytes(nr as f64, m as f64, psi.u.len() as f64, plan.nodes, grid);
        let held = self.cache_bytes() as f64;
        bytes
            + if held + bytes <= ROWS_CACHE_BYTES as f64 {
                held
            } else {
                0.0
            }
    }

    /// The range check of the general route: the ratio of the radii and the
    /// bytes of the Psi line (`bytes`, from [`Wedge::psi_need`]).
    pub(super) fn check_reach(&self, lo: f64, hi: f64, dz_max: f64, bytes: f64) -> Result<()> {
        if matches!(self.route, Route::General { .. }) && lo < reach::RADIUS_RATIO_MIN * hi {
            return Err(KernelError::InvalidInput {
                name: "r",
                value: lo,
                range: format!(
                    "min(r, x) >= {:e} max(r, x) = {:e} (K_* of a pair this unequal \
                     leaves the range of f64)",
                    reach::RADIUS_RATIO_MIN,
                    reach::RADIUS_RATIO_MIN * hi
                )
                .into(),
            });
        }
        if bytes > KSTAR_BYTES_MAX as f64 {
            // The need grows like dz_max / lo: the largest |dz| that fits.
            let fit = dz_max * KSTAR_BYTES_MAX as f64 / bytes;
            return Err(KernelError::InvalidInput {
                name: "dz",
                value: dz_max,
                range: format!(
                    "at most about {fit:.3e} for min(r, x) = {lo:e}: near the edge the Psi \
                     line's s-rule grows like |dz| / min(r, x) ({:.3e} here) and would \
                     need {:.1} GiB, above the kernel's limit of {:.1} GiB",
                    dz_max / lo,
                    reach::gib(bytes),
                    reach::gib(KSTAR_BYTES_MAX as f64)
                )
                .into(),
            });
        }
        Ok(())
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
        let grid = self.grid_form(radii, dz, par, true, true)?;
        // With the dense table allowed a form is always returned.
        Ok(grid.unwrap_or(KStarGrid::Dense(KStarTable {
            radii: radii.to_vec(),
            dz: dz.to_vec(),
            values: Vec::new(),
        })))
    }

    /// The radial proxy of [`Wedge::k_star_grid_factored`] alone: `None`
    /// where it is not tried ([`Wedge::proxy_bytes`] is `None`) or does not
    /// reach the tolerance, and nothing dense is computed (a caller with a
    /// budget checks [`Wedge::dense_bytes`] before asking for the table).
    ///
    /// ```
    /// use wedgecontact_kernel::wedge::{Face, Wedge};
    /// use wedgecontact_kernel::Par;
    /// let w = Wedge::new(1.4, 0.3, Face::Clamped).unwrap();
    /// let radii: Vec<f64> = (0..65).map(|i| 0.5 + i as f64 / 64.0).collect();
    /// let c = w.k_star_grid_proxy(&radii, &[0.0, 0.25], Par::Seq).unwrap().unwrap();
    /// assert_eq!(c.degree(), 32);
    /// assert!(w.k_star_grid_proxy(&radii[..17], &[0.0], Par::Seq).unwrap().is_none());
    /// ```
    pub fn k_star_grid_proxy(
        &self,
        radii: &[f64],
        dz: &[f64],
        par: Par,
    ) -> Result<Option<ChebyshevTable>> {
        if self.proxy_need(radii, dz).is_none() {
            return Ok(None);
        }
        Ok(match self.grid_form(radii, dz, par, true, false)? {
            Some(KStarGrid::Chebyshev(c)) => Some(c),
            _ => None,
        })
    }

    /// The dense table of [`Wedge::k_star_grid`] by the formulas, without
    /// trying the radial proxy.
    pub fn k_star_grid_dense(&self, radii: &[f64], dz: &[f64], par: Par) -> Result<KStarTable> {
        match self.grid_form(radii, dz, par, false, true)? {
            Some(KStarGrid::Dense(t)) => Ok(t),
            Some(KStarGrid::Chebyshev(c)) => Ok(c.to_table(par)),
            None => Ok(KStarTable {
                radii: radii.to_vec(),
                dz: dz.to_vec(),
                values: Vec::new(),
            }),
        }
    }

    /// [`Wedge::k_star_grid_factored`] with the proxy tried (`proxy`) and the
    /// dense table allowed (`dense`); `None` when neither gives a table.
    fn grid_form(
        &self,
        radii: &[f64],
        dz: &[f64],
        par: Par,
        proxy: bool,
        dense: bool,
    ) -> Result<Option<KStarGrid>> {
        for &r in radii {
            check("r", r, RADII, in_range)?;
        }
        for &d in dz {
            check("dz", d, DZ, |v| v.abs() <= RADIUS_MAX)?;
        }
        if radii.is_empty() {
            return self.grid_scaled(radii, dz, par, proxy, dense);
        }
        let (lo, hi, dz_max) = extent(radii, dz);
        // The proxy's attempts first; the dense table is checked once it is
        // known to be needed (`grid_scaled`).
        let first = match self.proxy_need(radii, dz).filter(|_| proxy) {
            Some(b) => b,
            None => self.dense_need(radii, dz),
        };
        self.check_reach(lo, hi, dz_max, first)?;
        let k = scale_exponent(hi);
        if k == 0 {
            return self.grid_scaled(radii, dz, par, proxy, dense);
        }
        let scaled = |v: &[f64]| v.iter().map(|&a| pow2(a, k)).collect::<Vec<f64>>();
        let grid = self.grid_scaled(&scaled(radii), &scaled(dz), par, proxy, dense)?;
        Ok(grid.map(|g| match g {
            KStarGrid::Dense(t) => KStarGrid::Dense(KStarTable {
                radii: radii.to_vec(),
                dz: dz.to_vec(),
                values: t.values.into_iter().map(|v| pow2(v, k)).collect(),
            }),
            KStarGrid::Chebyshev(c) => {
                let mut proxy = c.proxy;
                proxy.nodes.iter_mut().for_each(|v| *v = pow2(*v, -k));
                proxy.values.iter_mut().for_each(|v| *v = pow2(*v, k));
                KStarGrid::Chebyshev(ChebyshevTable {
                    radii: radii.to_vec(),
                    dz: dz.to_vec(),
                    proxy,
                })
            }
        }))
    }

    /// [`Wedge::grid_form`] on checked inputs at the scale given.
    fn grid_scaled(
        &self,
        radii: &[f64],
        dz: &[f64],
        par: Par,
        proxy: bool,
        dense: bool,
    ) -> Result<Option<KStarGrid>> {
        // The mirror image `1/sqrt((r + x)^2 + dz^2)` is as smooth as the
        // general kernel: its proxy too keeps the operator low-rank.
        let smooth = !matches!(self.route, Route::Zero);
        if proxy && smooth && radii.len() > proxy::MIN_RADII && !dz.is_empty() {
            // Many radial nodes: K_* is smooth in r and x away from the edge, so
            // evaluate it at Chebyshev radii only and interpolate (error checked).
            let tol = self.options.tol;
            if let Some(proxy) =
                proxy::radial_chebyshev(radii, tol, |nodes| self.direct_grid(nodes, dz, par))
            {
                return Ok(Some(KStarGrid::Chebyshev(ChebyshevTable {
                    radii: radii.to_vec(),
                    dz: dz.to_vec(),
                    proxy,
                })));
            }
        }
        if !dense {
            return Ok(None);
        }
        // Refused before the dense table is allocated (at this scale: the
        // need depends on the ratios only).
        let (lo, hi, dz_max) = extent(radii, dz);
        self.check_reach(lo, hi, dz_max, self.dense_need(radii, dz))?;
        Ok(Some(KStarGrid::Dense(KStarTable {
            radii: radii.to_vec(),
            dz: dz.to_vec(),
            values: self.direct_grid(radii, dz, par),
        })))
    }
}

/// `(min radii, max radii, max |dz|)`.
fn extent(radii: &[f64], dz: &[f64]) -> (f64, f64, f64) {
    let (lo, hi) = radii
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(a, b), &v| (a.min(v), b.max(v)));
    (lo, hi, dz.iter().fold(0.0f64, |a, d| a.max(d.abs())))
}
