//! Punch profiles: the paper's "known function `f(r, z)`" beyond the elliptic
//! paraboloid, in the dimensionless variables of spec section 4 (`x` across
//! the edge from the rectangle's centre line, `y` along it).
//!
//! With `dx = x - x0`, `dy = y - y0`, `rho = sqrt(dx^2 + dy^2)`:
//!
//! | profile          | `f(x, y)`                         | base (where contact is possible) |
//! |------------------|-----------------------------------|----------------------------------|
//! | `paraboloid`     | `a0 dx^2 + b0 dy^2`               | everywhere                       |
//! | `flat_circle`    | `0`                               | `rho <= radius`                  |
//! | `flat_rectangle` | `0`                               | `|dx| <= half_x, |dy| <= half_y` |
//! | `cone`           | `slope rho`                       | everywhere                       |
//! | `sphere`         | `R - sqrt(R^2 - rho^2)` (exact)   | `rho <= R`                       |
//! | `height_map`     | bilinear in the samples `f[j][i]` at `(x[i], y[j])` (shifted by `x0, y0`) | the map's rectangle |
//!
//! Off the base `f = +inf`: the gap is open whatever the indentation, so the
//! nodes there carry no pressure (see [`crate::method::Problem::mask`]).

use serde::{Deserialize, Serialize};

use crate::base::error::{check, Result, SolverError};

/// The shape `f(x, y)` of the punch's base; the JSON form is externally
/// tagged, e.g. `{"flat_circle": {"radius": 0.3, "x0": 0.0, "y0": 0.0}}`
/// (`x0`, `y0` default to 0).
///
/// ```
/// use wedgecontact_solver::punch::Profile;
/// let p = Profile::FlatCircle { radius: 0.25, x0: 0.1, y0: 0.0 };
/// assert!(p.validate().is_ok());
/// assert_eq!(p.height(0.1, 0.2), 0.0);
/// assert_eq!(p.height(0.1, 0.3), f64::INFINITY); // off the base: no contact
/// let json = serde_json::to_string(&p).unwrap();
/// assert_eq!(serde_json::from_str::<Profile>(&json).unwrap(), p);
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum Profile {
    /// The paper's elliptic paraboloid `a0 dx^2 + b0 dy^2`.
    Paraboloid {
        /// Curvature `A0 = b / (2 R1)` across the edge.
        a0: f64,
        /// Curvature `B0 = b / (2 R2)` along the edge.
        b0: f64,
        /// Centre offset across the edge.
        #[serde(default)]
        x0: f64,
        /// Centre offset along the edge.
        #[serde(default)]
        y0: f64,
    },
    /// A flat end of the given radius.
    FlatCircle {
        /// Radius of the base, `> 0`.
        radius: f64,
        /// Centre offset across the edge.
        #[serde(default)]
        x0: f64,
        /// Centre offset along the edge.
        #[serde(default)]
        y0: f64,
    },
    /// A flat rectangular end, sides parallel to the axes.
    FlatRectangle {
        /// Half-size across the edge, `> 0`.
        half_x: f64,
        /// Half-size along the edge, `> 0`.
        half_y: f64,
        /// Centre offset across the edge.
        #[serde(default)]
        x0: f64,
        /// Centre offset along the edge.
        #[serde(default)]
        y0: f64,
    },
    /// A cone `slope * rho`.
    Cone {
        /// `tan` of the angle between the cone's surface and the face, `> 0`.
        slope: f64,
        /// Apex offset across the edge.
        #[serde(default)]
        x0: f64,
        /// Apex offset along the edge.
        #[serde(default)]
        y0: f64,
    },
    /// The exact sphere `R - sqrt(R^2 - rho^2)` (not its paraboloid).
    Sphere {
        /// Radius `R > 0`.
        radius: f64,
        /// Centre offset across the edge.
        #[serde(default)]
        x0: f64,
        /// Centre offset along the edge.
        #[serde(default)]
        y0: f64,
    },
    /// Measured heights `f[j][i]` at `(x[i] + x0, y[j] + y0)`, bilinear between.
    HeightMap {
        /// Strictly increasing abscissae (at least 2).
        x: Vec<f64>,
        /// Strictly increasing ordinates (at least 2).
        y: Vec<f64>,
        /// Heights, one row per `y[j]`, each of `x.len()` values.
        f: Vec<Vec<f64>>,
        /// Offset of the map across the edge.
        #[serde(default)]
        x0: f64,
        /// Offset of the map along the edge.
        #[serde(default)]
        y0: f64,
    },
}

/// An axis-parallel box `[x_min, x_max] x [y_min, y_max]`; extents may be infinite.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct BoundingBox {
    /// Smallest `x`.
    pub x_min: f64,
    /// Largest `x`.
    pub x_max: f64,
    /// Smallest `y`.
    pub y_min: f64,
    /// Largest `y`.
    pub y_max: f64,
}

impl BoundingBox {
    /// The box `|x - x0| <= rx, |y - y0| <= ry`.
    fn around(x0: f64, y0: f64, rx: f64, ry: f64) -> BoundingBox {
        BoundingBox {
            x_min: x0 - rx,
            x_max: x0 + rx,
            y_min: y0 - ry,
            y_max: y0 + ry,
        }
    }
}

fn increasing(name: &'static str, v: &[f64]) -> Result<()> {
    if v.len() < 2 {
        return Err(SolverError::InvalidInput {
            name,
            value: v.len() as f64,
            range: "at least 2 values".into(),
        });
    }
    for (k, &a) in v.iter().enumerate() {
        check(name, a, "finite", |_| true)?;
        if k > 0 && a <= v[k - 1] {
            return Err(SolverError::InvalidInput {
                name,
                value: a,
                range: format!(
                    "strictly increasing (value {k} is not above value {})",
                    k - 1
                ),
            });
        }
    }
    Ok(())
}

/// Index `i` with `v[i] <= t <= v[i + 1]` and the weight of `v[i + 1]`, or `None` outside.
fn locate(v: &[f64], t: f64) -> Option<(usize, f64)> {
    let n = v.len();
    if !(t >= v[0] && t <= v[n - 1]) {
        return None;
    }
    let i = v.partition_point(|&a| a <= t).clamp(1, n - 1) - 1;
    Some((i, (t - v[i]) / (v[i + 1] - v[i])))
}

impl Profile {
    /// The paper's paraboloid `a0 x^2 + b0 y^2`, centred.
    pub fn paraboloid(a0: f64, b0: f64) -> Profile {
        Profile::Paraboloid {
            a0,
            b0,
            x0: 0.0,
            y0: 0.0,
        }
    }

    /// The centre offset `(x0, y0)`.
    pub fn offset(&self) -> (f64, f64) {
        match *self {
            Profile::Paraboloid { x0, y0, .. }
            | Profile::FlatCircle { x0, y0, .. }
            | Profile::FlatRectangle { x0, y0, .. }
            | Profile::Cone { x0, y0, .. }
            | Profile::Sphere { x0, y0, .. }
            | Profile::HeightMap { x0, y0, .. } => (x0, y0),
        }
    }

    /// Check every parameter; the error names the field (`punch.radius`, ...).
    pub fn validate(&self) -> Result<()> {
        let (x0, y0) = self.offset();
        check("punch.x0", x0, "finite", |_| true)?;
        check("punch.y0", y0, "finite", |_| true)?;
        let positive = "finite and > 0";
        match self {
            Profile::Paraboloid { a0, b0, .. } => {
                check("punch.a0", *a0, "finite", |_| true)?;
                check("punch.b0", *b0, "finite", |_| true)?;
            }
            Profile::FlatCircle { radius, .. } | Profile::Sphere { radius, .. } => {
                check("punch.radius", *radius, positive, |v| v > 0.0)?;
            }
            Profile::FlatRectangle { half_x, half_y, .. } => {
                check("punch.half_x", *half_x, positive, |v| v > 0.0)?;
                check("punch.half_y", *half_y, positive, |v| v > 0.0)?;
            }
            Profile::Cone { slope, .. } => {
                check("punch.slope", *slope, positive, |v| v > 0.0)?;
            }
            Profile::HeightMap { x, y, f, .. } => {
                increasing("punch.x", x)?;
                increasing("punch.y", y)?;
                if f.len() != y.len() {
                    return Err(SolverError::InvalidInput {
                        name: "punch.f",
                        value: f.len() as f64,
                        range: format!("{} rows, one per y (f[j][i] at (x[i], y[j]))", y.len()),
                    });
                }
                for row in f {
                    if row.len() != x.len() {
                        return Err(SolverError::InvalidInput {
                            name: "punch.f",
                            value: row.len() as f64,
                            range: format!("rows of {} values, one per x", x.len()),
                        });
                    }
                    for &v in row {
                        check("punch.f", v, "finite", |_| true)?;
                    }
                }
            }
        }
        Ok(())
    }

    /// `f(x, y)`; `+inf` off the base (no contact possible there).
    pub fn height(&self, x: f64, y: f64) -> f64 {
        let (x0, y0) = self.offset();
        let (dx, dy) = (x - x0, y - y0);
        let rho = || dx.hypot(dy);
        match self {
            Profile::Paraboloid { a0, b0, .. } => a0 * dx * dx + b0 * dy * dy,
            Profile::FlatCircle { radius, .. } => {
                if rho() <= *radius {
                    0.0
                } else {
                    f64::INFINITY
                }
            }
            Profile::FlatRectangle { half_x, half_y, .. } => {
                if dx.abs() <= *half_x && dy.abs() <= *half_y {
                    0.0
                } else {
                    f64::INFINITY
                }
            }
            Profile::Cone { slope, .. } => slope * rho(),
            Profile::Sphere { radius, .. } => {
                let r = rho();
                if r <= *radius {
                    // R - sqrt(R^2 - r^2) without cancellation at small r
                    r * r / (radius + ((radius - r) * (radius + r)).sqrt())
                } else {
                    f64::INFINITY
                }
            }
            Profile::HeightMap { x, y, f, .. } => {
                let (Some((i, tx)), Some((j, ty))) = (locate(x, dx), locate(y, dy)) else {
                    return f64::INFINITY;
                };
                let lerp = |a: f64, b: f64, t: f64| a + t * (b - a);
                lerp(
                    lerp(f[j][i], f[j][i + 1], tx),
                    lerp(f[j + 1][i], f[j + 1][i + 1], tx),
                    ty,
                )
            }
        }
    }

    /// The box holding the base, or `None` when the base is the whole plane.
    pub fn base(&self) -> Option<BoundingBox> {
        let (x0, y0) = self.offset();
        match self {
            Profile::Paraboloid { .. } | Profile::Cone { .. } => None,
            Profile::FlatCircle { radius, .. } | Profile::Sphere { radius, .. } => {
                Some(BoundingBox::around(x0, y0, *radius, *radius))
            }
            Profile::FlatRectangle { half_x, half_y, .. } => {
                Some(BoundingBox::around(x0, y0, *half_x, *half_y))
            }
            Profile::HeightMap { x, y, .. } => Some(BoundingBox {
                x_min: x0 + x[0],
                x_max: x0 + x[x.len() - 1],
                y_min: y0 + y[0],
                y_max: y0 + y[y.len() - 1],
            }),
        }
    }

    /// A box holding the sub-level set `{(x, y) on the base: f(x, y) <= c}`
    /// (the contact area lies in it when `delta + gamma (lam + x) <= c` on the
    /// base), or `None` when the set is empty. Paraboloid: the ellipse's box
    /// (infinite along an axis of zero or negative curvature); cone and
    /// sphere: the disk's box; flat punches: their base; height map: the
    /// cells with a sample `<= c`.
    ///
    /// ```
    /// use wedgecontact_solver::punch::Profile;
    /// let b = Profile::paraboloid(0.25, 0.04).sublevel_box(0.01).unwrap();
    /// assert_eq!((b.x_max, b.y_max), (0.2, 0.5));
    /// let cone = Profile::Cone { slope: 2.0, x0: 0.1, y0: 0.0 };
    /// assert_eq!(cone.sublevel_box(0.5).unwrap().x_min, 0.1 - 0.25);
    /// assert!(cone.sublevel_box(-1.0).is_none());
    /// ```
    pub fn sublevel_box(&self, c: f64) -> Option<BoundingBox> {
        let (x0, y0) = self.offset();
        // radius of {a t^2 <= c}: infinite when the curvature is not positive
        let semi = |a: f64| {
            if a > 0.0 {
                (c / a).sqrt()
            } else {
                f64::INFINITY
            }
        };
        match self {
            Profile::Paraboloid { a0, b0, .. } => {
                let empty = c < 0.0 && *a0 >= 0.0 && *b0 >= 0.0;
                (!empty).then(|| BoundingBox::around(x0, y0, semi(*a0), semi(*b0)))
            }
            Profile::Cone { slope, .. } => {
                (c >= 0.0).then(|| BoundingBox::around(x0, y0, c / slope, c / slope))
            }
            Profile::Sphere { radius, .. } => (c >= 0.0).then(|| {
                // R - sqrt(R^2 - r^2) <= c  <=>  r^2 <= c (2 R - c)
                let r = if c >= *radius {
                    *radius
                } else {
                    (c * (2.0 * radius - c)).sqrt()
                };
                BoundingBox::around(x0, y0, r, r)
            }),
            Profile::FlatCircle { .. } | Profile::FlatRectangle { .. } => {
                (c >= 0.0).then(|| self.base().expect("bounded"))
            }
            Profile::HeightMap { x, y, f, .. } => {
                let mut bb: Option<BoundingBox> = None;
                for j in 0..y.len() - 1 {
                    for i in 0..x.len() - 1 {
                        let low = f[j][i]
                            .min(f[j][i + 1])
                            .min(f[j + 1][i])
                            .min(f[j + 1][i + 1]);
                        if low > c {
                            continue;
                        }
                        let cell = BoundingBox {
                            x_min: x0 + x[i],
                            x_max: x0 + x[i + 1],
                            y_min: y0 + y[j],
                            y_max: y0 + y[j + 1],
                        };
                        bb = Some(match bb {
                            None => cell,
                            Some(b) => BoundingBox {
                                x_min: b.x_min.min(cell.x_min),
                                x_max: b.x_max.max(cell.x_max),
                                y_min: b.y_min.min(cell.y_min),
                                y_max: b.y_max.max(cell.y_max),
                            },
                        });
                    }
                }
                bb
            }
        }
    }

    /// True when the punch is flat-ended (a rim of square-root singular pressure).
    pub fn is_flat(&self) -> bool {
        matches!(
            self,
            Profile::FlatCircle { .. } | Profile::FlatRectangle { .. }
        )
    }

    /// Area of a flat punch's base (`pi radius^2`, `4 half_x half_y`), `None` for other shapes.
    ///
    /// ```
    /// use wedgecontact_solver::punch::Profile;
    /// let r = Profile::FlatRectangle { half_x: 0.1, half_y: 0.3, x0: 0.0, y0: 0.0 };
    /// assert!((r.flat_area().unwrap() - 0.12).abs() < 1e-15);
    /// assert!(Profile::paraboloid(0.3, 0.05).flat_area().is_none());
    /// ```
    pub fn flat_area(&self) -> Option<f64> {
        match *self {
            Profile::FlatCircle { radius, .. } => Some(std::f64::consts::PI * radius * radius),
            Profile::FlatRectangle { half_x, half_y, .. } => Some(4.0 * half_x * half_y),
            _ => None,
        }
    }

    /// The same shape with every length multiplied by `s` (heights too, so
    /// `f(x, y) -> s f(x / s, y / s)`: the cone's slope is unchanged, the
    /// paraboloid's curvatures divide by `s`). `s = 1 / b` makes an SI
    /// profile dimensionless.
    pub fn scaled(&self, s: f64) -> Profile {
        let sc = |v: &[f64]| v.iter().map(|a| a * s).collect::<Vec<f64>>();
        match self {
            Profile::Paraboloid { a0, b0, x0, y0 } => Profile::Paraboloid {
                a0: a0 / s,
                b0: b0 / s,
                x0: x0 * s,
                y0: y0 * s,
            },
            Profile::FlatCircle { radius, x0, y0 } => Profile::FlatCircle {
                radius: radius * s,
                x0: x0 * s,
                y0: y0 * s,
            },
            Profile::FlatRectangle {
                half_x,
                half_y,
                x0,
                y0,
            } => Profile::FlatRectangle {
                half_x: half_x * s,
                half_y: half_y * s,
                x0: x0 * s,
                y0: y0 * s,
            },
            Profile::Cone { slope, x0, y0 } => Profile::Cone {
                slope: *slope,
                x0: x0 * s,
                y0: y0 * s,
            },
            Profile::Sphere { radius, x0, y0 } => Profile::Sphere {
                radius: radius * s,
                x0: x0 * s,
                y0: y0 * s,
            },
            Profile::HeightMap { x, y, f, x0, y0 } => Profile::HeightMap {
                x: sc(x),
                y: sc(y),
                f: f.iter().map(|row| sc(row)).collect(),
                x0: x0 * s,
                y0: y0 * s,
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn name(p: &Profile) -> &'static str {
        match p.validate() {
            Err(SolverError::InvalidInput { name, .. }) => name,
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn heights_and_bases() {
        let s = Profile::Sphere {
            radius: 2.0,
            x0: 0.0,
            y0: 0.0,
        };
        // exact sphere, against the naive formula where it is accurate
        assert!((s.height(1.2, 0.0) - (2.0 - (4.0f64 - 1.44).sqrt())).abs() < 1e-15);
        // series r^2 / (2 R) + r^4 / (8 R^3) at r = 1e-4, R = 2: no cancellation
        let series = 1e-8 / 4.0 + 1e-16 / 64.0;
        assert!((s.height(1e-4, 0.0) / series - 1.0).abs() < 1e-15);
        assert_eq!(s.height(2.5, 0.0), f64::INFINITY);
        let r = Profile::FlatRectangle {
            half_x: 0.1,
            half_y: 0.3,
            x0: -0.1,
            y0: 0.2,
        };
        assert_eq!(r.height(-0.2, 0.5), 0.0);
        assert_eq!(r.height(-0.21, 0.5), f64::INFINITY);
        let m = Profile::HeightMap {
            x: vec![-1.0, 0.0, 2.0],
            y: vec![0.0, 1.0],
            f: vec![vec![1.0, 0.0, 2.0], vec![3.0, 2.0, 4.0]],
            x0: 0.5,
            y0: 0.0,
        };
        assert!(m.validate().is_ok());
        assert_eq!(m.height(0.5, 0.0), 0.0); // a sample, exactly
        assert_eq!(m.height(2.5, 1.0), 4.0); // the far corner
        assert!((m.height(1.5, 0.5) - 2.0).abs() < 1e-15); // (0 + 2 + 2 + 4) / 4
        assert_eq!(m.height(-0.51, 0.5), f64::INFINITY);
        let b = m.sublevel_box(0.5).unwrap();
        assert_eq!((b.x_min, b.x_max, b.y_min, b.y_max), (-0.5, 2.5, 0.0, 1.0));
        assert!(m.sublevel_box(-0.1).is_none());
    }

    #[test]
    fn sublevel_boxes_hold_the_sublevel_sets() {
        let profiles = [
            Profile::Paraboloid {
                a0: 0.3,
                b0: 0.05,
                x0: 0.1,
                y0: -0.2,
            },
            Profile::Cone {
                slope: 0.7,
                x0: 0.0,
                y0: 0.3,
            },
            Profile::Sphere {
                radius: 0.4,
                x0: -0.1,
                y0: 0.0,
            },
            Profile::FlatCircle {
                radius: 0.2,
                x0: 0.1,
                y0: 0.1,
            },
            Profile::HeightMap {
                x: vec![-0.5, 0.0, 0.3, 0.5],
                y: vec![-1.0, -0.2, 0.6],
                f: vec![
                    vec![0.3, 0.2, 0.4, 0.5],
                    vec![0.2, 0.0, 0.1, 0.3],
                    vec![0.5, 0.3, 0.3, 0.6],
                ],
                x0: 0.0,
                y0: 0.0,
            },
        ];
        for p in &profiles {
            for c in [0.01, 0.05, 0.25, 1.0] {
                let b = p.sublevel_box(c).unwrap();
                let mut hit = [false; 4];
                for i in 0..=400 {
                    for j in 0..=400 {
                        let (x, y) = (-1.5 + 3.0 * i as f64 / 400.0, -1.5 + 3.0 * j as f64 / 400.0);
                        if p.height(x, y) <= c {
                            assert!(
                                x >= b.x_min && x <= b.x_max && y >= b.y_min && y <= b.y_max,
                                "{p:?} c = {c}: ({x}, {y}) outside {b:?}"
                            );
                            let tight = 3.0 / 400.0 * 1.5;
                            hit[0] |= x - b.x_min < tight;
                            hit[1] |= b.x_max - x < tight;
                            hit[2] |= y - b.y_min < tight;
                            hit[3] |= b.y_max - y < tight;
                        }
                    }
                }
                // tight where the box is finite and within the sampled square
                let inside = b.x_min > -1.5 && b.x_max < 1.5 && b.y_min > -1.5 && b.y_max < 1.5;
                if inside && !matches!(p, Profile::HeightMap { .. }) {
                    assert!(hit.iter().all(|&h| h), "{p:?} c = {c}: box {b:?} not tight");
                }
            }
        }
        // zero curvature: unbounded along that axis
        let b = Profile::paraboloid(0.3, 0.0).sublevel_box(0.1).unwrap();
        assert!(b.y_max == f64::INFINITY && b.x_max.is_finite());
    }

    #[test]
    fn bad_fields_are_named() {
        let c = |radius| Profile::FlatCircle {
            radius,
            x0: 0.0,
            y0: 0.0,
        };
        assert_eq!(name(&c(0.0)), "punch.radius");
        assert_eq!(name(&c(f64::NAN)), "punch.radius");
        assert_eq!(
            name(&Profile::Cone {
                slope: -1.0,
                x0: 0.0,
                y0: 0.0
            }),
            "punch.slope"
        );
        assert_eq!(
            name(&Profile::Sphere {
                radius: f64::INFINITY,
                x0: 0.0,
                y0: 0.0
            }),
            "punch.radius"
        );
        assert_eq!(
            name(&Profile::FlatCircle {
                radius: 1.0,
                x0: f64::NAN,
                y0: 0.0
            }),
            "punch.x0"
        );
        let map = |x: Vec<f64>, y: Vec<f64>, f: Vec<Vec<f64>>| Profile::HeightMap {
            x,
            y,
            f,
            x0: 0.0,
            y0: 0.0,
        };
        let ok = map(vec![0.0, 1.0], vec![0.0, 1.0], vec![vec![0.0; 2]; 2]);
        assert!(ok.validate().is_ok());
        assert_eq!(
            name(&map(vec![0.0, 0.0], vec![0.0, 1.0], vec![vec![0.0; 2]; 2])),
            "punch.x"
        );
        assert_eq!(
            name(&map(vec![0.0, 1.0], vec![1.0, 0.0], vec![vec![0.0; 2]; 2])),
            "punch.y"
        );
        assert_eq!(
            name(&map(vec![0.0, 1.0], vec![0.0, 1.0], vec![vec![0.0; 3]; 2])),
            "punch.f"
        );
        assert_eq!(
            name(&map(vec![0.0, 1.0], vec![0.0, 1.0], vec![vec![0.0; 2]; 3])),
            "punch.f"
        );
        assert_eq!(
            name(&map(
                vec![0.0, 1.0],
                vec![0.0, 1.0],
                vec![vec![0.0, f64::NAN], vec![0.0; 2]]
            )),
            "punch.f"
        );
    }

    #[test]
    fn serde_form_and_scaling() {
        let p: Profile = serde_json::from_str(r#"{"cone": {"slope": 0.5}}"#).unwrap();
        assert_eq!(
            p,
            Profile::Cone {
                slope: 0.5,
                x0: 0.0,
                y0: 0.0
            }
        );
        assert!(serde_json::from_str::<Profile>(r#"{"cone": {"slop": 0.5}}"#).is_err());
        assert!(serde_json::from_str::<Profile>(r#"{"pyramid": {"slope": 0.5}}"#).is_err());
        // s f(x / s, y / s)
        let m = Profile::Sphere {
            radius: 0.01,
            x0: 0.002,
            y0: 0.0,
        };
        let d = m.scaled(1.0 / 0.005);
        assert!((d.height(0.6, 0.3) - m.height(0.003, 0.0015) / 0.005).abs() < 1e-12);
        let q = Profile::paraboloid(0.3, 0.05).scaled(4.0);
        assert!((q.height(2.0, 1.0) - 4.0 * (0.3 * 0.25 + 0.05 * 0.0625)).abs() < 1e-15);
    }
}
