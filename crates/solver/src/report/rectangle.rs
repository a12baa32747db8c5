//! The computational rectangle a solution lives on.

use serde::Serialize;

/// A computational rectangle `x_lo <= x <= x_hi, |y| <= y_half` in the
/// dimensionless variables of spec section 4 (x is the offset from `lam`).
///
/// ```
/// use wedgecontact_solver::grid::Rectangle;
/// let s = Rectangle::paper(0.5);
/// assert_eq!((s.x_lo, s.x_hi, s.y_half), (-0.5, 0.5, 1.0));
/// assert!(s.contains(&Rectangle { x_lo: -0.25, x_hi: 0.5, y_half: 1.0 }));
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Rectangle {
    /// Side nearest the edge of the wedge (`x_lo > -lam`).
    pub x_lo: f64,
    /// Side farthest from the edge.
    pub x_hi: f64,
    /// Half-length along the edge.
    pub y_half: f64,
}

impl Rectangle {
    /// The paper's `S = {|x| <= eps, |y| <= 1}`.
    pub fn paper(eps: f64) -> Rectangle {
        Rectangle {
            x_lo: -eps,
            x_hi: eps,
            y_half: 1.0,
        }
    }

    /// True when `other` lies inside this rectangle (sides may coincide).
    pub fn contains(&self, other: &Rectangle) -> bool {
        let tiny = 1e-12 * (1.0 + self.x_hi.abs().max(self.x_lo.abs()).max(self.y_half));
        other.x_lo >= self.x_lo - tiny
            && other.x_hi <= self.x_hi + tiny
            && other.y_half <= self.y_half + tiny
    }

    /// The smallest rectangle holding both.
    pub fn union(&self, other: &Rectangle) -> Rectangle {
        Rectangle {
            x_lo: self.x_lo.min(other.x_lo),
            x_hi: self.x_hi.max(other.x_hi),
            y_half: self.y_half.max(other.y_half),
        }
    }
}

impl std::fmt::Display for Rectangle {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "[{}, {}] x [{}, {}]",
            self.x_lo, self.x_hi, -self.y_half, self.y_half
        )
    }
}
