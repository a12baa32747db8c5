//! A spectral preconditioner for the bare active-set method: the square root
//! of the five-point Dirichlet Laplacian on the rectangle,
//! `M = S diag(sqrt(lx_i + ly_j)) S` with `S` the orthonormal sine transform
//! (DST-I) in x and y, `l_k = (2 - 2 cos(k pi / (n + 1))) / h^2`. `1/R` has
//! the symbol `2 pi / |k|`, so `M ~ 2 pi C^{-1}` up to the smooth `K_*`
//! part: CG on `C_AA` preconditioned by `M_AA` needs iterations nearly
//! independent of `h`.

use realfft::num_complex::Complex;
use realfft::{RealFftPlanner, RealToComplex};
use std::sync::Arc;

use crate::geometry::grid::{is_even_in_y, mirror_mean, Grid};
use crate::operator::chunks;
use wedgecontact_kernel::Par;

/// `M` on one grid, with its transforms planned once.
pub(crate) struct SqrtLaplacian {
    nx: usize,
    ny: usize,
    fx: Arc<dyn RealToComplex<f64>>,
    fy: Arc<dyn RealToComplex<f64>>,
    /// `sqrt(lx_i + ly_j)`, index `j * nx + i`.
    symbol: Vec<f64>,
}

impl SqrtLaplacian {
    pub(crate) fn new(grid: &Grid) -> Self {
        let (nx, ny, h) = (grid.nx, grid.ny, grid.h);
        let mut planner = RealFftPlanner::<f64>::new();
        let l = |k: usize, n: usize| {
            (2.0 - 2.0 * (k as f64 * std::f64::consts::PI / (n + 1) as f64).cos()) / (h * h)
        };
        let mut symbol = Vec::with_capacity(nx * ny);
        for j in 1..=ny {
            for i in 1..=nx {
                symbol.push((l(i, nx) + l(j, ny)).sqrt());
            }
        }
        SqrtLaplacian {
            nx,
            ny,
            fx: planner.plan_fft_forward(2 * (nx + 1)),
            fy: planner.plan_fft_forward(2 * (ny + 1)),
            symbol,
        }
    }

    /// `out = M x`; each line's transform is the same serial code on any
    /// thread, so `Par::Seq` and `Par::Rayon` agree bit for bit.
    pub(crate) fn apply(&self, x: &[f64], out: &mut [f64], par: Par) {
        // About as much work as a product with C: below the grain, serial.
        let par = par.for_work(self.nx * self.ny * 200);
        out.copy_from_slice(x);
        self.dst2(out, par);
        for (o, s) in out.iter_mut().zip(&self.symbol) {
            *o *= s;
        }
        self.dst2(out, par);
        // `M` commutes with y -> -y: an input even in y bit for bit gets an
        // output even bit for bit (the mean of the mirror values, which
        // differ by rounding), so a centred punch's iterates stay even.
        if is_even_in_y(x, self.nx, self.ny) {
            mirror_mean(out, self.nx, self.ny);
        }
    }

    /// Orthonormal DST-I along x, then along y (on the transpose), in place.
    fn dst2(&self, a: &mut [f64], par: Par) {
        let (nx, ny) = (self.nx, self.ny);
        chunks(par, a, nx, |_, row| dst1(&*self.fx, row));
        let mut cols = vec![0.0; nx * ny];
        for j in 0..ny {
            for i in 0..nx {
                cols[i * ny + j] = a[j * nx + i];
            }
        }
        chunks(par, &mut cols, ny, |_, col| dst1(&*self.fy, col));
        for j in 0..ny {
            for i in 0..nx {
                a[j * nx + i] = cols[i * ny + j];
            }
        }
    }
}

/// Orthonormal DST-I of `x` (length `n`) through a real FFT of length
/// `2 (n + 1)` of the odd extension: `Y_k = -2 i sum_j x_j sin(pi j k / (n + 1))`.
fn dst1(fft: &dyn RealToComplex<f64>, x: &mut [f64]) {
    let n = x.len();
    let m = 2 * (n + 1);
    let mut y = vec![0.0; m];
    for j in 0..n {
        y[j + 1] = x[j];
        y[m - 1 - j] = -x[j];
    }
    let mut spec = vec![Complex::new(0.0, 0.0); m / 2 + 1];
    // The lengths are those planned: the transform cannot fail.
    let planned = fft.process(&mut y, &mut spec).is_ok();
    debug_assert!(planned);
    let scale = -0.5 * (2.0 / (n + 1) as f64).sqrt();
    for k in 0..n {
        x[k] = scale * spec[k + 1].im;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_sine_transform_is_its_own_inverse_and_m_squared_is_the_laplacian() {
        let grid = Grid::new(0.5, 0.125).unwrap();
        let m = SqrtLaplacian::new(&grid);
        let n = grid.len();
        let x: Vec<f64> = (0..n)
            .map(|p| ((p * 7919) % 101) as f64 / 101.0 - 0.5)
            .collect();
        let mut a = x.clone();
        m.dst2(&mut a, Par::Seq);
        m.dst2(&mut a, Par::Seq);
        for (a, x) in a.iter().zip(&x) {
            assert!((a - x).abs() < 1e-12, "{a} vs {x}");
        }
        // M M x = -Laplacian x (five-point, zero outside the rectangle)
        let (mut mx, mut mmx) = (vec![0.0; n], vec![0.0; n]);
        m.apply(&x, &mut mx, Par::Seq);
        m.apply(&mx, &mut mmx, Par::Seq);
        let (nx, ny, h2) = (grid.nx, grid.ny, grid.h * grid.h);
        let at = |i: isize, j: isize| {
            if i < 0 || j < 0 || i >= nx as isize || j >= ny as isize {
                0.0
            } else {
                x[j as usize * nx + i as usize]
            }
        };
        for j in 0..ny as isize {
            for i in 0..nx as isize {
                let lap =
                    (4.0 * at(i, j) - at(i - 1, j) - at(i + 1, j) - at(i, j - 1) - at(i, j + 1))
                        / h2;
                let got = mmx[j as usize * nx + i as usize];
                assert!(
                    (got - lap).abs() < 1e-9 * lap.abs().max(1.0 / h2),
                    "{got} vs {lap}"
                );
            }
        }
    }

    #[test]
    fn threads_do_not_change_the_bits() {
        // h = 1/32: above the work threshold, so the lines run on rayon.
        let grid = Grid::new(0.5, 1.0 / 32.0).unwrap();
        let m = SqrtLaplacian::new(&grid);
        assert_eq!(Par::Rayon.for_work(grid.nx * grid.ny * 200), Par::Rayon);
        let x: Vec<f64> = (0..grid.len())
            .map(|p| ((p * 7919) % 101) as f64 / 101.0 - 0.5)
            .collect();
        let run = |par: Par| {
            let mut out = vec![0.0; x.len()];
            rayon::ThreadPoolBuilder::new()
                .num_threads(2)
                .build()
                .unwrap()
                .install(|| m.apply(&x, &mut out, par));
            out
        };
        let seq = run(Par::Seq);
        assert!(seq.iter().any(|&v| v != 0.0));
        assert_eq!(seq, run(Par::Rayon));
    }
}
