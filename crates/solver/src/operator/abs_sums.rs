//! The block row sums `sum_k |C_R(|i - k|, m) + h^2 K_*(r_i, r_k, m h)|`
//! of a factored `K_*` part, which give `||C||_inf` (`Operator::norm_inf`).
//!
//! Every entry of the interpolated table costs `O(n)` (`n` Chebyshev
//! radii), so all `nx^2 ny` of them cost `O(nx^2 ny n)`: half the wall
//! time of a bare solve at `h = 1/1024`. Most entries need not be formed:
//! on line `i` at offset `m` the table is, in `r_k`, the degree `n - 1`
//! polynomial `p` with the values `e_q = sum_p L[i][p] D_m[p][q]` at the
//! Chebyshev radii, and its Chebyshev coefficients bound `|p'|`
//! (`|T_j'| <= j^2` on the interval). On a block of radii where this bound
//! and `C_R`'s range (monotone in `|i - k|`) prove one sign for every entry,
//! `sum |t| = |sum t|`, and `sum t` is the block's sum of `C_R` (prefix
//! sums) plus `h^2 e . (sum_k L[k])`: `O(n)` for the whole block. Blocks
//! that may change sign are halved down to four radii, whose entries are
//! formed. The result is the direct sum's to rounding (a sign proved wrong
//! by rounding costs `2 |t|` with `t` itself at rounding level).

use faer::linalg::matmul::matmul;
use faer::{Accum, MatMut, MatRef};
use rayon::prelude::*;
use std::f64::consts::PI;
use wedgecontact_kernel::par::dot;
use wedgecontact_kernel::Par;

/// Radii per block at the top level (then halved).
const TOP: usize = 64;
/// Blocks of at most this many radii have their entries formed.
const LEAF: usize = 4;

/// The factored table on a line: what one `(i, m)` needs.
struct Line<'a> {
    /// `e_q` at offset `m`.
    e: &'a [f64],
    /// Bound of `|h^2 p'|` per unit of radius.
    slope: f64,
    /// `C_R(a, m)` for `a = 0..nx`, and its prefix sums (`nx + 1`).
    cr: &'a [f64],
    cr_prefix: &'a [f64],
    i: usize,
    /// The top level's centre values `e . L[k_c]` then block sums `e . sum_k L[k]`.
    top: &'a [f64],
}

/// The shared factors: Lagrange rows, block sums of them per level.
pub(super) struct Factors<'a> {
    n: usize,
    /// `L[k][q]` at `k * n + q`.
    lag: &'a [f64],
    /// `D_m[p][q]` at `(p * n + q) * ny + m`.
    d: &'a [f64],
    radii: &'a [f64],
    h2: f64,
    /// Per level (block sizes `TOP, TOP/2, ..`): `sum_{k in b} L[k][q]` at `b * n + q`.
    sums: Vec<Vec<f64>>,
    /// `cos(pi j (2 q + 1) / 2 n)`, `[j][q]`, times `2/n` (`j = 0`: `1/n`).
    cosines: Vec<f64>,
    /// `2 / (hi - lo)`: Chebyshev variable per unit radius.
    scale: f64,
    /// The top level's centre rows `L[k_c]`, then its block sums, `[row][q]`
    /// (one matrix product per line gives all of their values).
    top: Vec<f64>,
}

impl<'a> Factors<'a> {
    pub(super) fn new(lag: &'a [f64], d: &'a [f64], radii: &'a [f64], n: usize, h2: f64) -> Self {
        let nx = radii.len();
        let mut sums = Vec::new();
        let mut size = TOP;
        while size >= LEAF {
            let nb = nx.div_ceil(size);
            let mut s = vec![0.0; nb * n];
            for (b, sb) in s.chunks_mut(n).enumerate() {
                for k in b * size..((b + 1) * size).min(nx) {
                    for (o, l) in sb.iter_mut().zip(&lag[k * n..(k + 1) * n]) {
                        *o += l;
                    }
                }
            }
            sums.push(s);
            size /= 2;
        }
        let mut cosines = vec![0.0; n * n];
        for j in 0..n {
            let w = if j == 0 { 1.0 } else { 2.0 } / n as f64;
            for q in 0..n {
                cosines[j * n + q] = w * (PI * (j * (2 * q + 1)) as f64 / (2 * n) as f64).cos();
            }
        }
        let nb = nx.div_ceil(TOP);
        let mut top = vec![0.0; 2 * nb * n];
        for b in 0..nb {
            let kc = (b * TOP + ((b + 1) * TOP).min(nx) - 1) / 2;
            top[b * n..(b + 1) * n].copy_from_slice(&lag[kc * n..(kc + 1) * n]);
        }
        top[nb * n..].copy_from_slice(&sums[0]);
        let lo = radii.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = radii.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        Factors {
            n,
            lag,
            d,
            radii,
            h2,
            sums,
            cosines,
            scale: 2.0 / (hi - lo),
            top,
        }
    }

    /// `sum_k |t|` over block `b` of level `level` (`k` in `k0..k1`).
    fn block(&self, line: &Line, level: usize, b: usize, (k0, k1): (usize, usize)) -> f64 {
        let (n, h2, i) = (self.n, self.h2, line.i);
        if k1 - k0 <= LEAF {
            return (k0..k1)
                .map(|k| {
                    let t =
                        line.cr[i.abs_diff(k)] + h2 * dot(line.e, &self.lag[k * n..(k + 1) * n]);
                    t.abs()
                })
                .sum();
        }
        let kc = (k0 + k1 - 1) / 2;
        let nb = line.top.len() / 2;
        let centre = h2
            * match level {
                0 => line.top[b],
                _ => dot(line.e, &self.lag[kc * n..(kc + 1) * n]),
            };
        let reach = (self.radii[k0] - self.radii[kc])
            .abs()
            .max((self.radii[k1 - 1] - self.radii[kc]).abs());
        let var = line.slope * reach;
        let (amin, amax) = if (k0..k1).contains(&i) {
            (0, (i - k0).max(k1 - 1 - i))
        } else {
            let (a, c) = (i.abs_diff(k0), i.abs_diff(k1 - 1));
            (a.min(c), a.max(c))
        };
        let (cmax, cmin) = (line.cr[amin], line.cr[amax]);
        // A relative slack for the bound's own rounding.
        let slack = 1e-12 * (cmax + centre.abs() + var);
        if cmin + centre - var > slack || cmax + centre + var < -slack {
            let p = line.cr_prefix;
            let cr_sum = if k0 >= i {
                p[k1 - i] - p[k0 - i]
            } else if k1 <= i {
                p[i - k0 + 1] - p[i + 1 - k1]
            } else {
                (p[i - k0 + 1] - p[1]) + p[k1 - i]
            };
            let star = h2
                * match level {
                    0 => line.top[nb + b],
                    _ => dot(line.e, &self.sums[level][b * n..(b + 1) * n]),
                };
            return (cr_sum + star).abs();
        }
        // Children of the next level: blocks 2b and 2b + 1 (sizes halve).
        let mid = (k0 + (TOP >> (level + 1))).min(k1);
        self.block(line, level + 1, 2 * b, (k0, mid))
            + if mid < k1 {
                self.block(line, level + 1, 2 * b + 1, (mid, k1))
            } else {
                0.0
            }
    }

    /// The sums of line `i` for every offset `m`, into `sums` (`ny`), with
    /// the scratch of [`Factors::abs_sums`].
    fn line(
        &self,
        cr: &[f64],
        cr_prefix: &[f64],
        i: usize,
        sums: &mut [f64],
        scratch: &mut [Vec<f64>; 4],
    ) {
        let (n, nx, ny) = (self.n, self.radii.len(), sums.len());
        let [eq, e, coef, top] = scratch;
        // e[m][q] = sum_p L[i][p] D_m[p][q]: D_m[p][q] sits at (p n + q) ny + m,
        // so the product runs as (n ny) x ... with e laid out [q][m] first.
        matmul(
            MatMut::from_row_major_slice_mut(eq, 1, n * ny),
            Accum::Replace,
            MatRef::from_row_major_slice(&self.lag[i * n..(i + 1) * n], 1, n),
            MatRef::from_row_major_slice(self.d, n, n * ny),
            1.0,
            faer::Par::Seq,
        );
        for q in 0..n {
            for m in 0..ny {
                e[m * n + q] = eq[q * ny + m];
            }
        }
        // Chebyshev coefficients per m: coef[m][j] = sum_q cos[j][q] e[m][q].
        matmul(
            MatMut::from_row_major_slice_mut(coef, ny, n),
            Accum::Replace,
            MatRef::from_row_major_slice(e, ny, n),
            MatRef::from_row_major_slice(&self.cosines, n, n).transpose(),
            1.0,
            faer::Par::Seq,
        );
        // The top level's centre values and block sums: top[m][row].
        let rows = self.top.len() / n;
        matmul(
            MatMut::from_row_major_slice_mut(top, ny, rows),
            Accum::Replace,
            MatRef::from_row_major_slice(e, ny, n),
            MatRef::from_row_major_slice(&self.top, rows, n).transpose(),
            1.0,
            faer::Par::Seq,
        );
        for (m, sum) in sums.iter_mut().enumerate() {
            let c = &coef[m * n..(m + 1) * n];
            let deriv: f64 = c
                .iter()
                .enumerate()
                .map(|(j, v)| (j * j) as f64 * v.abs())
                .sum();
            let line = Line {
                e: &e[m * n..(m + 1) * n],
                slope: self.h2 * deriv * self.scale,
                cr: &cr[m * nx..(m + 1) * nx],
                cr_prefix: &cr_prefix[m * (nx + 1)..(m + 1) * (nx + 1)],
                i,
                top: &top[m * rows..(m + 1) * rows],
            };
            *sum = (0..nx.div_ceil(TOP))
                .map(|b| self.block(&line, 0, b, (b * TOP, ((b + 1) * TOP).min(nx))))
                .sum();
        }
    }

    /// All block row sums, `sum_k |T_m[i][k]|` at `i * ny + m`; `Par::Seq`
    /// and `Par::Rayon` agree bit for bit (each line is computed serially).
    pub(super) fn abs_sums(&self, cr: &[f64], ny: usize, par: Par) -> Vec<f64> {
        let (n, nx) = (self.n, self.radii.len());
        let mut cr_prefix = vec![0.0; ny * (nx + 1)];
        for m in 0..ny {
            for a in 0..nx {
                cr_prefix[m * (nx + 1) + a + 1] = cr_prefix[m * (nx + 1) + a] + cr[m * nx + a];
            }
        }
        let mut out = vec![0.0; nx * ny];
        let init = || {
            let top = vec![0.0; self.top.len() / n * ny];
            [vec![0.0; n * ny], vec![0.0; n * ny], vec![0.0; n * ny], top]
        };
        match par {
            Par::Seq => {
                let mut w = init();
                out.chunks_mut(ny)
                    .enumerate()
                    .for_each(|(i, s)| self.line(cr, &cr_prefix, i, s, &mut w));
            }
            Par::Rayon => out
                .par_chunks_mut(ny)
                .enumerate()
                .for_each_init(init, |w, (i, s)| self.line(cr, &cr_prefix, i, s, w)),
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::grid::{Grid, Rectangle};
    use crate::model::scene::Scene;
    use wedgecontact_kernel::wedge::{Face, KStarGrid, Wedge};

    /// The sums as before: every entry of the interpolated table formed by
    /// two matrix products per line, then `sum_k |C_R + h^2 K|`.
    fn direct(
        lag: &[f64],
        d: &[f64],
        n: usize,
        cr: &[f64],
        (nx, ny): (usize, usize),
        h2: f64,
    ) -> (Vec<f64>, usize) {
        let lmat = MatRef::from_row_major_slice(lag, nx, n);
        let (mut e, mut row) = (vec![0.0; n * ny], vec![0.0; nx * ny]);
        let (mut out, mut negative) = (vec![0.0; nx * ny], 0);
        for (i, sums) in out.chunks_mut(ny).enumerate() {
            matmul(
                MatMut::from_row_major_slice_mut(&mut e, 1, n * ny),
                Accum::Replace,
                MatRef::from_row_major_slice(&lag[i * n..(i + 1) * n], 1, n),
                MatRef::from_row_major_slice(d, n, n * ny),
                1.0,
                faer::Par::Seq,
            );
            matmul(
                MatMut::from_row_major_slice_mut(&mut row, ny, nx),
                Accum::Replace,
                MatRef::from_column_major_slice(&e, ny, n),
                lmat.transpose(),
                1.0,
                faer::Par::Seq,
            );
            for (m, sum) in sums.iter_mut().enumerate() {
                let t = (0..nx).map(|k| cr[m * nx + i.abs_diff(k)] + h2 * row[m * nx + k]);
                negative += t.clone().filter(|&t| t < 0.0).count();
                *sum = t.map(f64::abs).sum();
            }
        }
        (out, negative)
    }

    #[test]
    fn block_sums_equal_the_direct_sums_to_rounding() {
        // Clamped (K_* < 0: sums cancel, signs change), free and a thin
        // sliding wedge off centre; 65 to 129 radii (blocks of 64 and a tail).
        let mut thin = Scene::table1(Face::Sliding, 0.0);
        thin.alpha = 1.2;
        let off = Rectangle {
            x_lo: -0.2,
            x_hi: 0.3,
            y_half: 0.25,
        };
        let mut mixed = 0;
        for (scene, grid) in [
            (
                Scene::table1(Face::Clamped, 0.0),
                Grid::new(0.5, 1.0 / 64.0).unwrap(),
            ),
            (
                Scene::table1(Face::Clamped, 0.0),
                Grid::new(0.5, 1.0 / 128.0).unwrap(),
            ),
            (
                Scene::table1(Face::Free, 0.0),
                Grid::new(0.5, 1.0 / 64.0).unwrap(),
            ),
            (thin, Grid::on(&off, 1.0 / 128.0).unwrap()),
        ] {
            let (nx, ny, h2) = (grid.nx, grid.ny, grid.h * grid.h);
            let w = Wedge::new(scene.alpha, scene.nu, scene.face).unwrap();
            let radii: Vec<f64> = grid.x.iter().map(|x| scene.lam + x).collect();
            let dz: Vec<f64> = (0..ny).map(|m| m as f64 * grid.h).collect();
            let KStarGrid::Chebyshev(c) = w.k_star_grid_factored(&radii, &dz, Par::Seq).unwrap()
            else {
                panic!("the proxy applies on {nx} radii");
            };
            let cr = super::super::influence::cr_table(&grid);
            let n = c.degree();
            let f = Factors::new(c.lagrange(), c.values(), &c.radii, n, h2);
            let fast = f.abs_sums(&cr, ny, Par::Seq);
            let (slow, _) = direct(c.lagrange(), c.values(), n, &cr, (nx, ny), h2);
            assert_eq!(f.abs_sums(&cr, ny, Par::Rayon), fast);
            for (p, (a, b)) in fast.iter().zip(&slow).enumerate() {
                assert!(
                    (a - b).abs() <= 1e-12 * b,
                    "{:?} {p}: {a} vs {b}",
                    scene.face
                );
            }
        }
        // Those scenes have no entry of negative sign at these sizes: a
        // made-up factored table whose sum with C_R changes sign along k and m.
        let grid = Grid::on(
            &Rectangle {
                x_lo: -0.5,
                x_hi: 0.6875,
                y_half: 0.25,
            },
            1.0 / 128.0,
        )
        .unwrap();
        let (nx, ny, h) = (grid.nx, grid.ny, grid.h);
        let radii: Vec<f64> = grid.x.iter().map(|x| 1.0 + x).collect();
        let n = 32;
        let (lo, hi) = (radii[0], radii[nx - 1]);
        let theta = |j: usize| PI * (2 * j + 1) as f64 / (2 * n) as f64;
        let nodes: Vec<f64> = (0..n)
            .map(|j| 0.5 * (lo + hi) + 0.5 * (hi - lo) * theta(j).cos())
            .collect();
        let weight = |j: usize| {
            if j.is_multiple_of(2) {
                theta(j).sin()
            } else {
                -theta(j).sin()
            }
        };
        let mut lag = vec![0.0; nx * n];
        for (k, &r) in radii.iter().enumerate() {
            let t: Vec<f64> = (0..n).map(|j| weight(j) / (r - nodes[j])).collect();
            let sum: f64 = t.iter().sum();
            for j in 0..n {
                lag[k * n + j] = t[j] / sum;
            }
        }
        let mut d = vec![0.0; n * n * ny];
        for p in 0..n {
            for q in 0..n {
                for m in 0..ny {
                    d[(p * n + q) * ny + m] =
                        0.05 / h * (3.0 * nodes[p] - 2.0 * nodes[q] + 0.05 * m as f64).cos();
                }
            }
        }
        let cr = super::super::influence::cr_table(&grid);
        let f = Factors::new(&lag, &d, &radii, n, h * h);
        let fast = f.abs_sums(&cr, ny, Par::Seq);
        let (slow, negative) = direct(&lag, &d, n, &cr, (nx, ny), h * h);
        for (p, (a, b)) in fast.iter().zip(&slow).enumerate() {
            assert!((a - b).abs() <= 1e-12 * b, "made up {p}: {a} vs {b}");
        }
        assert_eq!(f.abs_sums(&cr, ny, Par::Rayon), fast);
        mixed += negative;
        assert!(
            negative > nx * ny && negative < nx * nx * ny / 2,
            "{negative}"
        );
        assert!(
            mixed > 0,
            "no negative entry: the test would not see a split block"
        );
    }
}
