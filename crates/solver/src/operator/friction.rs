//! The friction part `s mu F` of the influence operator (issue 23): `F` is the
//! discrete tangential-load kernel `L = kappa1 (r - x) / rho^2 + L_*` of
//! `wedgecontact_kernel::wedge::Tangential`, `s mu` the friction coefficient
//! times the direction of sliding (`+1` away from the edge).
//!
//! - The half-space part is integrated exactly over each cell (the
//!   antiderivative `y ln(x^2 + y^2) / 2 - y + x atan(y / x)` of `x / rho^2`):
//!   `H(i - k, j - l) = h kappa1 G(i - k, j - l)`, odd in `i - k` (0 on its own
//!   cell, the principal value), even in `j - l`. It is two-level Toeplitz.
//! - `L_*` (where derived: the mirror image of Problem A at 90 degrees) by the
//!   midpoint rule, as `C_*`: `M(i + k, j - l) = h^2 L_*(lam + x_i, lam + x_k,
//!   y_j - y_l)` depends on `x_i + x_k`, a Hankel matrix in x: with `q'_k =
//!   q_{nx - 1 - k}` it is the Toeplitz product `M~(i - k') q'_k'`.
//!
//! Both are linear convolutions, done by one zero-padded complex 2-D FFT of
//! period `(2 nx) x (2 ny)` each way: `O(N log N)` per product, `O(N)` memory.

use std::sync::Arc;

use realfft::num_complex::Complex;
use rustfft::{Fft, FftPlanner};
use wedgecontact_kernel::wedge::{kappa1, Tangential};

use crate::geometry::grid::Grid;

type C64 = Complex<f64>;

/// `Int_{[x1,x2] x [y1,y2]} x / (x^2 + y^2) dx dy` (no corner at the origin).
fn cell_integral(x1: f64, x2: f64, y1: f64, y2: f64) -> f64 {
    let f = |x: f64, y: f64| {
        let t = if x == 0.0 { 0.0 } else { x * (y / x).atan() };
        0.5 * y * (x * x + y * y).ln() - y + t
    };
    f(x2, y2) - f(x1, y2) - f(x2, y1) + f(x1, y1)
}

/// `s mu F` on one grid.
#[derive(Clone)]
pub(crate) struct FrictionPart {
    /// `s mu`.
    coef: f64,
    nx: usize,
    ny: usize,
    /// FFT periods along x and y.
    px: usize,
    py: usize,
    /// `H(a, b)` at `(b + ny - 1) * (2 nx - 1) + a + nx - 1`.
    h_tab: Vec<f64>,
    /// `M(n, |b|)` at `|b| * (2 nx - 1) + n`, `n = i + k`; empty when `L_* = 0`.
    m_tab: Vec<f64>,
    /// Spectra of `H` and `M~`, divided by `px py`.
    h_hat: Vec<C64>,
    m_hat: Vec<C64>,
    fx: Arc<dyn Fft<f64>>,
    fy: Arc<dyn Fft<f64>>,
    ix: Arc<dyn Fft<f64>>,
    iy: Arc<dyn Fft<f64>>,
    /// An upper bound of `||F||_inf` (half-space and `L_*` row sums apart).
    norm_bound: f64,
}

impl std::fmt::Debug for FrictionPart {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("FrictionPart")
            .field("coef", &self.coef)
            .field("nx", &self.nx)
            .field("ny", &self.ny)
            .finish()
    }
}

impl FrictionPart {
    /// `coef F` on `grid` at distance `lam` from the edge (`inf`: the
    /// half-space), `tangential` the wedge's `L_*` (`None`: `L_* = 0`).
    pub(crate) fn new(
        coef: f64,
        nu: f64,
        lam: f64,
        tangential: Option<&Tangential>,
        grid: &Grid,
    ) -> FrictionPart {
        let (nx, ny, h) = (grid.nx, grid.ny, grid.h);
        let (wx, wy) = (2 * nx - 1, 2 * ny - 1);
        let k1 = kappa1(nu);
        // H, odd in a by construction (exact 0 on a = 0).
        let mut h_tab = vec![0.0; wx * wy];
        for b in 0..wy {
            let bb = b as f64 - (ny - 1) as f64;
            for a in 1..nx {
                let af = a as f64;
                let v = h * k1 * cell_integral(af - 0.5, af + 0.5, bb - 0.5, bb + 0.5);
                h_tab[b * wx + nx - 1 + a] = v;
                h_tab[b * wx + nx - 1 - a] = -v;
            }
        }
        let m_tab = match tangential {
            Some(t) if !t.is_zero() && lam.is_finite() => {
                let mut m = vec![0.0; wx * ny];
                let x0 = grid.x[0];
                for b in 0..ny {
                    for n in 0..wx {
                        // x_i + x_k = 2 x_0 + n h
                        let (r, x) = (lam + x0 + 0.5 * n as f64 * h, lam + x0 + 0.5 * n as f64 * h);
                        m[b * wx + n] = h * h * t.l_star_unchecked(r, x, b as f64 * h);
                    }
                }
                m
            }
            _ => Vec::new(),
        };
        let (px, py) = (2 * nx, 2 * ny);
        let mut planner = FftPlanner::new();
        let (fx, fy) = (planner.plan_fft_forward(px), planner.plan_fft_forward(py));
        let (ix, iy) = (planner.plan_fft_inverse(px), planner.plan_fft_inverse(py));
        let mut part = FrictionPart {
            coef,
            nx,
            ny,
            px,
            py,
            h_tab,
            m_tab,
            h_hat: Vec::new(),
            m_hat: Vec::new(),
            fx,
            fy,
            ix,
            iy,
            norm_bound: 0.0,
        };
        let scale = 1.0 / (px * py) as f64;
        let mut hk = vec![C64::default(); px * py];
        for b in 0..wy {
            for a in 0..wx {
                let (da, db) = (
                    a as isize - (nx - 1) as isize,
                    b as isize - (ny - 1) as isize,
                );
                let (ua, ub) = (da.rem_euclid(px as isize), db.rem_euclid(py as isize));
                hk[ub as usize * px + ua as usize] = C64::new(part.h_tab[b * wx + a] * scale, 0.0);
            }
        }
        part.fft2(&mut hk, false);
        part.h_hat = hk;
        if !part.m_tab.is_empty() {
            let mut mk = vec![C64::default(); px * py];
            for b in 0..wy {
                for a in 0..wx {
                    // M~(d) = M(d + nx - 1), d = a - (nx - 1): n = a.
                    let db = b as isize - (ny - 1) as isize;
                    let da = a as isize - (nx - 1) as isize;
                    let (ua, ub) = (da.rem_euclid(px as isize), db.rem_euclid(py as isize));
                    let v = part.m_tab[db.unsigned_abs() * wx + a];
                    mk[ub as usize * px + ua as usize] = C64::new(v * scale, 0.0);
                }
            }
            part.fft2(&mut mk, false);
            part.m_hat = mk;
        }
        let hsum: f64 = part.h_tab.iter().map(|v| v.abs()).sum();
        let msum = (0..nx)
            .map(|i| {
                (0..nx)
                    .map(|k| {
                        (0..wy)
                            .map(|b| part.m(i + k, b.abs_diff(ny - 1)).abs())
                            .sum::<f64>()
                    })
                    .sum::<f64>()
            })
            .fold(0.0, f64::max);
        part.norm_bound = hsum + msum;
        part
    }

    fn m(&self, n: usize, b: usize) -> f64 {
        if self.m_tab.is_empty() {
            0.0
        } else {
            self.m_tab[b * (2 * self.nx - 1) + n]
        }
    }

    /// `s mu`.
    pub(crate) fn coef(&self) -> f64 {
        self.coef
    }

    /// In-place 2-D FFT of a `py x px` row-major array (unnormalised).
    fn fft2(&self, a: &mut [C64], inverse: bool) {
        let (px, py) = (self.px, self.py);
        let (fx, fy) = if inverse {
            (&self.ix, &self.iy)
        } else {
            (&self.fx, &self.fy)
        };
        for row in a.chunks_exact_mut(px) {
            fx.process(row);
        }
        let mut col = vec![C64::default(); py];
        for c in 0..px {
            for r in 0..py {
                col[r] = a[r * px + c];
            }
            fy.process(&mut col);
            for r in 0..py {
                a[r * px + c] = col[r];
            }
        }
    }

    /// `out += s mu F q` (grid row-major, `j * nx + i`).
    pub(crate) fn add_product(&self, q: &[f64], out: &mut [f64]) {
        let (nx, ny, px, py) = (self.nx, self.ny, self.px, self.py);
        let mut qa = vec![C64::default(); px * py];
        for j in 0..ny {
            for i in 0..nx {
                qa[j * px + i] = C64::new(q[j * nx + i], 0.0);
            }
        }
        self.fft2(&mut qa, false);
        let mut y: Vec<C64> = qa.iter().zip(&self.h_hat).map(|(a, b)| a * b).collect();
        if !self.m_hat.is_empty() {
            let mut qr = vec![C64::default(); px * py];
            for j in 0..ny {
                for i in 0..nx {
                    qr[j * px + i] = C64::new(q[j * nx + nx - 1 - i], 0.0);
                }
            }
            self.fft2(&mut qr, false);
            for ((y, a), b) in y.iter_mut().zip(&qr).zip(&self.m_hat) {
                *y += a * b;
            }
        }
        self.fft2(&mut y, true);
        for j in 0..ny {
            for i in 0..nx {
                out[j * nx + i] += self.coef * y[j * px + i].re;
            }
        }
    }

    /// `s mu F_pq` for nodes `(i, j)` and `(k, l)`.
    pub(crate) fn entry(&self, (i, j): (usize, usize), (k, l): (usize, usize)) -> f64 {
        let (nx, ny) = (self.nx, self.ny);
        let wx = 2 * nx - 1;
        let a = i + nx - 1 - k;
        let b = j + ny - 1 - l;
        self.coef * (self.h_tab[b * wx + a] + self.m(i + k, j.abs_diff(l)))
    }

    /// `s mu F_pp` at x index `i` (the half-space part vanishes on its cell).
    pub(crate) fn diag(&self, i: usize) -> f64 {
        self.coef * self.m(2 * i, 0)
    }

    /// `|s mu|` times an upper bound of `||F||_inf`.
    pub(crate) fn norm_bound(&self) -> f64 {
        self.coef.abs() * self.norm_bound
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::FRAC_PI_2;
    use wedgecontact_kernel::wedge::{l_half_space, Face};

    #[test]
    fn cell_integral_is_odd_and_matches_the_midpoint_rule_far_away() {
        assert!((cell_integral(-0.5, 0.5, 2.5, 3.5)).abs() < 1e-15);
        let v = cell_integral(7.5, 8.5, 2.5, 3.5);
        let mid = 8.0 / (64.0 + 9.0);
        assert!((v - mid).abs() < 2e-3 * mid, "{v} {mid}");
        // against a fine midpoint sum on a near cell
        let n = 400;
        let mut s = 0.0;
        for a in 0..n {
            for b in 0..n {
                let x = 0.5 + (a as f64 + 0.5) / n as f64;
                let y = -0.5 + (b as f64 + 0.5) / n as f64;
                s += x / (x * x + y * y) / (n * n) as f64;
            }
        }
        let e = cell_integral(0.5, 1.5, -0.5, 0.5);
        assert!((e - s).abs() < 1e-5, "{e} {s}");
    }

    #[test]
    fn product_equals_the_dense_sum_of_its_entries() {
        let grid = Grid::new(0.5, 0.125).unwrap();
        let t = Tangential::new(FRAC_PI_2, 0.3, Face::Sliding)
            .unwrap()
            .unwrap();
        for (lam, tan) in [(1.0, Some(&t)), (f64::INFINITY, None)] {
            let f = FrictionPart::new(-0.4, 0.3, lam, tan, &grid);
            let (nx, n) = (grid.nx, grid.len());
            let q: Vec<f64> = (0..n).map(|p| ((p * 7 % 11) as f64 - 3.0) / 5.0).collect();
            let mut fast = vec![0.0; n];
            f.add_product(&q, &mut fast);
            for p in 0..n {
                let (i, j) = (p % nx, p / nx);
                let mut slow = 0.0;
                let mut scale = 0.0;
                for s in 0..n {
                    let (k, l) = (s % nx, s / nx);
                    let e = f.entry((i, j), (k, l));
                    // the entries from their definition
                    let (dx, dy) = (grid.x[i] - grid.x[k], grid.y[j] - grid.y[l]);
                    let want_h = if i == k {
                        0.0
                    } else {
                        grid.h * grid.h * l_half_space(0.3, dx, dy)
                    };
                    let want_m = tan.map_or(0.0, |t| {
                        grid.h * grid.h * t.l_star(lam + grid.x[i], lam + grid.x[k], dy).unwrap()
                    });
                    // midpoint vs the exact cell integral: close off the near cells
                    if i.abs_diff(k) + j.abs_diff(l) > 6 {
                        // (the two parts may cancel: scale by their sizes)
                        let w = -0.4 * (want_h + want_m);
                        let size = 0.4 * (want_h.abs() + want_m.abs());
                        assert!((e - w).abs() <= 2e-3 * size, "{p} {s}: {e} {w}");
                    }
                    slow += e * q[s];
                    scale += (e * q[s]).abs();
                }
                assert!(
                    (fast[p] - slow).abs() <= 1e-13 * scale,
                    "{p}: {} {slow}",
                    fast[p]
                );
            }
        }
    }
}
