//! Chebyshev tables of `K~_{iu}(x) = e^{pi u/2} K_{iu}(x)` in `x`, one per
//! order `u` of the Psi line, shared by every radius and `s`-node of a grid.
//!
//! | region | method |
//! |---|---|
//! | `x` in panel `[j H, (j + 1) H]` of the lattice, `H` = [`H`] | degree-`P - 1` Chebyshev interpolant from `P` = 32 values at first-kind points |
//! | a panel whose last three coefficients exceed its tolerance | `crate::bessel::k_imag_scaled_unchecked` |
//!
//! A grid's Bessel rows need `K~_{iu}(s_k rho_a)` for every node and radius:
//! past the series region (`x > 4 sqrt(u)` or `x > u`, see `kseries`) and
//! before the cut-off beyond the turning point, that is ~300 general calls
//! per node and radius on a thin wedge (~5e6 for the Table 1 grid at
//! `alpha = 0.1`). As a function of `x` alone, `K~_{iu}(x)` is smooth there:
//! below the turning point its phase `u acosh(u/x) - sqrt(u^2 - x^2)` turns at
//! the rate `sqrt(u^2 - x^2) / x <= sqrt(u) / 4` (`<= 2.8` for `u <= 125`), beyond
//! it the function decays without oscillating. For a rate `omega` the degree-31
//! interpolant on a panel of width 4 leaves ~`(2 omega)^32 / (32! 2^31)`
//! (4e-23 at `omega = 2.5`, 2e-18 at 3.5); the last coefficients measure
//! what is left and a panel that fails its tolerance is evaluated directly.
//! Panels sit on a fixed lattice, so a value depends on `(u, x)` only, never
//! on which radii asked for it.

use crate::bessel::k_imag_scaled_unchecked;
use std::f64::consts::PI;

/// Panel width in `x`.
pub(crate) const H: f64 = 4.0;
/// Chebyshev points per panel.
const P: usize = 32;
/// Bessel calls per unit of `x` for a table (the comparison with direct calls).
pub(crate) const CALLS_PER_UNIT: f64 = P as f64 / H;

/// Chebyshev interpolants of `K~_{iu}` on the lattice panels `j0, j0 + 1, ...`
/// (`None`: evaluated directly).
#[derive(Debug, Clone)]
pub(crate) struct OrderTable {
    u: f64,
    j0: usize,
    panels: Vec<Option<Box<[f64; P]>>>,
}

impl OrderTable {
    /// Panels covering `[x_lo, x_hi]` (`x_lo >= 0`); a panel is kept when
    /// its last three Chebyshev coefficients are below `tail_tol`.
    pub(crate) fn new(u: f64, x_lo: f64, x_hi: f64, tail_tol: f64) -> Self {
        let j0 = (x_lo / H).floor() as usize;
        let j1 = ((x_hi / H).floor() as usize).max(j0);
        let t: Vec<f64> = (0..P)
            .map(|m| (PI * (m as f64 + 0.5) / P as f64).cos())
            .collect();
        let panels = (j0..=j1)
            .map(|j| {
                let a = j as f64 * H;
                let f: Vec<f64> = t
                    .iter()
                    .map(|&tm| k_imag_scaled_unchecked(u, a + 0.5 * H * (1.0 + tm)))
                    .collect();
                // c_k = (2/P) sum_m f_m cos(pi k (m + 1/2) / P), c_0 halved.
                let mut c = [0.0; P];
                for (k, ck) in c.iter_mut().enumerate() {
                    let s: f64 = f
                        .iter()
                        .enumerate()
                        .map(|(m, fm)| fm * (PI * (k * (2 * m + 1)) as f64 / (2 * P) as f64).cos())
                        .sum();
                    *ck = 2.0 * s / P as f64;
                }
                c[0] *= 0.5;
                let tail = c[P - 3..].iter().fold(0.0f64, |m, v| m.max(v.abs()));
                (tail <= tail_tol && c.iter().all(|v| v.is_finite())).then(|| Box::new(c))
            })
            .collect();
        OrderTable { u, j0, panels }
    }

    /// `K~_{iu}(x)`: the panel's interpolant, or the Bessel routine where
    /// there is none.
    #[inline]
    pub(crate) fn eval(&self, x: f64) -> f64 {
        let j = (x / H).floor() as usize;
        match j.checked_sub(self.j0).and_then(|p| self.panels.get(p)) {
            Some(Some(c)) => {
                let t = 2.0 * (x - j as f64 * H) / H - 1.0;
                clenshaw(c, t)
            }
            _ => k_imag_scaled_unchecked(self.u, x),
        }
    }

    /// Panels with an interpolant, and all panels.
    #[cfg(test)]
    fn counts(&self) -> (usize, usize) {
        let kept = self.panels.iter().filter(|p| p.is_some()).count();
        (kept, self.panels.len())
    }
}

/// `sum_k c_k T_k(t)`.
#[inline]
fn clenshaw(c: &[f64; P], t: f64) -> f64 {
    let (mut b1, mut b2) = (0.0, 0.0);
    let t2 = 2.0 * t;
    for &ck in c[1..].iter().rev() {
        let b0 = ck + t2 * b1 - b2;
        b2 = b1;
        b1 = b0;
    }
    c[0] + t * b1 - b2
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tables_agree_with_the_bessel_module() {
        // Orders and ranges of a thin wedge's general region: below the
        // turning point from 4 sqrt(u), beyond it to where K~ ~ e^{-40}.
        let mut worst = 0.0f64;
        for u in [0.3f64, 2.0, 15.0, 40.0, 80.0, 124.0] {
            let x_lo = 1.0f64.max((4.0 * u.sqrt()).min(u));
            let x_hi = u + 60.0;
            let t = OrderTable::new(u, x_lo, x_hi, 1e-14);
            // Only the panel [0, H] may stay unresolved (K~ is singular at x = 0).
            let (kept, all) = t.counts();
            let ok = kept == all || (t.j0 == 0 && kept + 1 == all && t.panels[0].is_none());
            assert!(ok, "u = {u}: {kept} of {all} panels resolved");
            for i in 0..997 {
                let x = x_lo + (x_hi - x_lo) * i as f64 / 996.0;
                let (a, b) = (t.eval(x), k_imag_scaled_unchecked(u, x));
                // Relative to the envelope sqrt(2 pi) / max(1, u^2 - x^2)^{1/4}.
                let env = (2.0 * PI).sqrt() / (u * u - x * x).abs().max(1.0).powf(0.25);
                worst = worst.max((a - b).abs() / env);
            }
        }
        assert!(worst < 5e-14, "worst {worst:e} of the envelope");
    }

    #[test]
    fn unresolved_panels_fall_back_to_the_bessel_routine() {
        // A tolerance below the coefficients' rounding keeps no panel: every
        // value is then the direct one, bit for bit.
        let t = OrderTable::new(30.0, 22.0, 40.0, 0.0);
        assert_eq!(t.counts().0, 0);
        for x in [22.0, 25.5, 39.9, 3.0, 200.0] {
            assert_eq!(t.eval(x), k_imag_scaled_unchecked(30.0, x));
        }
    }
}
