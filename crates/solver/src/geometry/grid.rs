//! Collocation nodes every `h` on a computational rectangle
//! `x_lo <= x <= x_hi, |y| <= y_half` (x measured from `lam`, so radii are
//! `lam + x`); the paper's `S = {|x| <= eps, |y| <= 1}` is one such rectangle.

use crate::base::error::{Result, SolverError};
use crate::base::memory;
use crate::report::solution::bilinear;
// Plain report data, below every layer; its public path stays here.
pub use crate::report::Rectangle;

/// Nodes `x_i = x_lo + i h`, `y_j = -y_half + j h` of a [`Rectangle`];
/// pressure is constant on the `h x h` cell centred at each node. Values
/// are stored row-major, index `j * nx + i`.
///
/// ```
/// use wedgecontact_solver::grid::{Grid, Rectangle};
/// let g = Grid::new(0.5, 0.125).unwrap();
/// assert_eq!((g.nx, g.ny), (9, 17));
/// assert_eq!(g.x[3], -0.125); // Table 1 points are nodes
/// assert!(Grid::new(0.5, 0.3).is_err());
/// let r = Rectangle { x_lo: -0.375, x_hi: 0.5, y_half: 1.25 };
/// let g = Grid::on(&r, 0.125).unwrap();
/// assert_eq!((g.nx, g.ny, g.x[0], g.y[0]), (8, 21, -0.375, -1.25));
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    /// Node spacing.
    pub h: f64,
    /// Nodes across the edge (in x).
    pub nx: usize,
    /// Nodes along the edge (in y).
    pub ny: usize,
    /// Node abscissae (offsets from the rectangle's centre line).
    pub x: Vec<f64>,
    /// Node ordinates.
    pub y: Vec<f64>,
    /// The rectangle the nodes span.
    pub rect: Rectangle,
}

/// `n` if `v` is within rounding of the integer `n >= 1`.
fn integer(v: f64) -> Option<f64> {
    let n = v.round();
    (n >= 1.0 && (v - n).abs() <= 1e-9 * n).then_some(n)
}

impl Grid {
    /// The grid of spacing `h` on the paper's `S = {|x| <= eps, |y| <= 1}`;
    /// see [`Grid::on`].
    pub fn new(eps: f64, h: f64) -> Result<Grid> {
        Grid::on(&Rectangle::paper(eps), h)
    }

    /// The grid of spacing `h` on `rect`; `(x_hi - x_lo) / h` and
    /// `2 y_half / h` must be integers, and the operator on it must fit the
    /// memory budget ([`SolverError::TooLarge`] otherwise; the one place the
    /// operator's size is checked, before anything is allocated).
    pub fn on(rect: &Rectangle, h: f64) -> Result<Grid> {
        let bad = |range: String| SolverError::InvalidInput {
            name: "h",
            value: h,
            range,
        };
        if !(h.is_finite() && h > 0.0) {
            return Err(bad("finite and > 0".into()));
        }
        let width = rect.x_hi - rect.x_lo;
        let (Some(cx), Some(cy)) = (integer(width / h), integer(2.0 * rect.y_half / h)) else {
            return Err(bad(if rect.x_lo == -rect.x_hi && rect.y_half == 1.0 {
                format!(
                    "such that 2 eps / h (eps = {}) and 2 / h are positive integers",
                    rect.x_hi
                )
            } else {
                format!("such that the rectangle {rect} is a whole number of cells")
            }));
        };
        // Refuse before allocating anything.
        let (fx, fy) = (cx + 1.0, cy + 1.0);
        let bytes = memory::operator_bytes_f64(fx, fy);
        if bytes > memory::MEMORY_BUDGET as f64 {
            return Err(SolverError::TooLarge {
                nodes: memory::saturate(fx * fy),
                bytes: memory::saturate(bytes),
                budget: memory::MEMORY_BUDGET,
            });
        }
        let (cx, cy) = (cx as usize, cy as usize);
        // Symmetric lines as for the paper's S (bit for bit); otherwise whole
        // multiples of h where x_lo is one, so that x = k/8 stay nodes.
        let line = |cells: usize| -> Vec<f64> {
            (0..=cells)
                .map(|i| (2 * i) as f64 * h / 2.0 - cells as f64 * h / 2.0)
                .collect()
        };
        let x = if rect.x_lo == -rect.x_hi {
            line(cx)
        } else if let Some(k) = integer(rect.x_lo.abs() / h).or((rect.x_lo == 0.0).then_some(0.0)) {
            let k0 = k.copysign(rect.x_lo) as i64;
            (0..=cx as i64).map(|i| (k0 + i) as f64 * h).collect()
        } else {
            (0..=cx).map(|i| rect.x_lo + i as f64 * h).collect()
        };
        Ok(Grid {
            h,
            nx: cx + 1,
            ny: cy + 1,
            x,
            y: line(cy),
            rect: *rect,
        })
    }

    /// Number of nodes.
    pub fn len(&self) -> usize {
        self.nx * self.ny
    }

    /// Never true: a grid has at least 2 x 2 nodes.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Bilinear interpolation of nodal `values` at `(x, y)`; 0 outside the grid.
    pub fn interpolate_at(&self, values: &[f64], x: f64, y: f64) -> f64 {
        bilinear(&self.x, &self.y, self.h, values, x, y)
    }

    /// Nodal `values` on `coarse` carried to this grid (warm start).
    pub fn transfer(&self, coarse: &Grid, values: &[f64]) -> Vec<f64> {
        let mut out = Vec::with_capacity(self.len());
        for &y in &self.y {
            for &x in &self.x {
                out.push(coarse.interpolate_at(values, x, y));
            }
        }
        out
    }
}

/// True when `v` (row-major, `nx x ny`) is even in y bit for bit: row `j`
/// equals row `ny - 1 - j`.
pub(crate) fn is_even_in_y<T: PartialEq>(v: &[T], nx: usize, ny: usize) -> bool {
    (0..ny / 2).all(|j| v[j * nx..(j + 1) * nx] == v[(ny - 1 - j) * nx..(ny - j) * nx])
}

/// Replace rows `j` and `ny - 1 - j` of `v` by their mean: even in y bit
/// for bit (`a + b = b + a`).
pub(crate) fn mirror_mean(v: &mut [f64], nx: usize, ny: usize) {
    for j in 0..ny / 2 {
        let (lo, hi) = v.split_at_mut((ny - 1 - j) * nx);
        for (a, b) in lo[j * nx..(j + 1) * nx].iter_mut().zip(&mut hi[..nx]) {
            let m = 0.5 * (*a + *b);
            (*a, *b) = (m, m);
        }
    }
}
