//! The condition on the face `phi = 0`, and the functions `W_m`, `g_m` of (3.1)-(3.4).

use serde::{Deserialize, Serialize};
use std::str::FromStr;

use crate::error::{check, KernelError};

/// Smallest aperture of Problems A and B (sliding, clamped faces).
pub const ALPHA_MIN: f64 = 0.05;

/// Smallest aperture of Problem C (free face). Its modes decay like
/// `e^{-alpha u}` (A and B: `e^{-2 alpha u}`), so C at `alpha` costs what A
/// and B cost at `alpha / 2`.
pub const FREE_ALPHA_MIN: f64 = 0.15;

/// Check the wedge parameters `(face, alpha, nu)` that every caller (the
/// kernel, the solver's scene, the physical units) accepts: `alpha` in
/// `[ALPHA_MIN, pi]` (sliding, clamped) or `[FREE_ALPHA_MIN, 2 pi)` (free),
/// `nu` in `(-1, 0.5]`.
///
/// ```
/// use wedgecontact_kernel::wedge::{check_wedge, Face, FREE_ALPHA_MIN};
/// assert!(check_wedge(Face::Free, FREE_ALPHA_MIN, 0.3).is_ok());
/// let e = check_wedge(Face::Free, 0.1, 0.3).unwrap_err().to_string();
/// assert!(e.contains("alpha") && e.contains(&FREE_ALPHA_MIN.to_string()));
/// ```
pub fn check_wedge(face: Face, alpha: f64, nu: f64) -> crate::error::Result<()> {
    let (lo, max) = (face.min_alpha(), face.max_alpha());
    // pi is a valid aperture of A and B; 2 pi (a crack) is excluded for C.
    let (hi_ok, hi, faces) = match face {
        Face::Sliding | Face::Clamped => (alpha <= max, "pi]", "sliding and clamped faces"),
        Face::Free => (alpha < max, "2 pi)", "free face"),
    };
    if !(alpha.is_finite() && alpha >= lo && hi_ok) {
        let why = if alpha.is_finite() && alpha > 0.0 && alpha < lo {
            format!(
                " (below {lo} rad the kernel quadratures need Bessel orders \
                 K_(iu) growing like 1 / alpha and a cost growing like alpha^-3: \
                 not supported)"
            )
        } else {
            String::new()
        };
        return Err(KernelError::InvalidInput {
            name: "alpha",
            value: alpha,
            range: format!("in [{lo}, {hi} for the {faces}{why}").into(),
        });
    }
    check("nu", nu, "in (-1, 0.5]", |v| v > -1.0 && v <= 0.5)?;
    Ok(())
}

/// Boundary condition on the face `phi = 0` of the wedge.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Face {
    /// Problem A: normal displacement and shear stresses vanish.
    Sliding,
    /// Problem B: all displacements vanish.
    Clamped,
    /// Problem C: all stresses vanish.
    Free,
}

impl Face {
    /// The paper's letter for the problem: `'A'`, `'B'` or `'C'`.
    pub fn letter(self) -> char {
        match self {
            Face::Sliding => 'A',
            Face::Clamped => 'B',
            Face::Free => 'C',
        }
    }

    /// Smallest supported aperture: [`ALPHA_MIN`] for A and B,
    /// [`FREE_ALPHA_MIN`] for C.
    pub fn min_alpha(self) -> f64 {
        match self {
            Face::Sliding | Face::Clamped => ALPHA_MIN,
            Face::Free => FREE_ALPHA_MIN,
        }
    }

    /// Largest valid aperture: `pi` for A and B, `2 pi` (open) for C.
    pub fn max_alpha(self) -> f64 {
        match self {
            Face::Sliding | Face::Clamped => std::f64::consts::PI,
            Face::Free => 2.0 * std::f64::consts::PI,
        }
    }
}

impl FromStr for Face {
    type Err = KernelError;
    /// Accepts `sliding`/`clamped`/`free` (any case) and `A`/`B`/`C`.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.to_ascii_lowercase().as_str() {
            "sliding" | "a" => Ok(Face::Sliding),
            "clamped" | "b" => Ok(Face::Clamped),
            "free" | "c" => Ok(Face::Free),
            _ => Err(KernelError::InvalidInput {
                name: "face",
                value: f64::NAN,
                range: "one of \"sliding\" (A), \"clamped\" (B), \"free\" (C)".into(),
            }),
        }
    }
}

impl std::fmt::Display for Face {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let s = match self {
            Face::Sliding => "sliding",
            Face::Clamped => "clamped",
            Face::Free => "free",
        };
        f.write_str(s)
    }
}

/// One of the four `(W_m, g_m)` pairs of (3.1)-(3.4): `m = 1` (Problem A),
/// `m = 2` (Problem B), `m = 3, 4` (Problem C combines both).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Mode {
    m: u8,
    alpha: f64,
    kappa: f64,
    nu: f64,
}

impl Mode {
    /// The modes of a face: one for A and B, two (m = 3 and m = 4) for C.
    pub(crate) fn of(face: Face, alpha: f64, nu: f64) -> Vec<Mode> {
        let mk = |m| Mode {
            m,
            alpha,
            kappa: 3.0 - 4.0 * nu,
            nu,
        };
        match face {
            Face::Sliding => vec![mk(1)],
            Face::Clamped => vec![mk(2)],
            Face::Free => vec![mk(3), mk(4)],
        }
    }

    /// Rate `b` of the exponential approach `W_m(u) -> 1` (and of the decay of
    /// `g_m`): `2 alpha` for m = 1, 2 and `alpha` for m = 3, 4.
    pub(crate) fn rate(&self) -> f64 {
        if self.m <= 2 {
            2.0 * self.alpha
        } else {
            self.alpha
        }
    }

    /// `W_m(u, alpha)` for `u > 0` (odd in `u`, `~ 1/u` or `~ u` at 0, `-> +-1` at infinity).
    pub(crate) fn w(&self, u: f64) -> f64 {
        let a = self.alpha;
        match self.m {
            1 => w_plus(u, 2.0 * a),
            2 => {
                let k = self.kappa;
                let b = 2.0 * a;
                let bu = b * u;
                if bu > 40.0 {
                    // Divide through by ch(bu) to avoid overflow; sh/ch -> th.
                    let e = (-bu).exp();
                    let sech = 2.0 * e / (1.0 + e * e);
                    let th = (1.0 - e * e) / (1.0 + e * e);
                    (2.0 * k * th - 2.0 * u * b.sin() * sech)
                        / (2.0 * k + (2.0 * u * u * (1.0 - b.cos()) + k * k + 1.0) * sech)
                } else {
                    (2.0 * k * bu.sinh() - 2.0 * u * b.sin())
                        / (2.0 * k * bu.cosh() + 2.0 * u * u * (1.0 - b.cos()) + k * k + 1.0)
                }
            }
            3 => w_plus(u, a),
            _ => w_minus(u, a),
        }
    }

    /// `g_m(t, alpha)` for `t > 0` (may behave like `1/t` at 0; `sh(pi t) g_m` is finite).
    pub(crate) fn g(&self, t: f64) -> f64 {
        let a = self.alpha;
        match self.m {
            1 => g_plus(t, 2.0 * a),
            2 => g2(t, a, self.kappa, self.nu),
            3 => g_plus(t, a),
            _ => g_minus(t, a),
        }
    }
}

/// `W_+(u, b) = (ch(bu) - cos b) / (sh(bu) + u sin b)`.
fn w_plus(u: f64, b: f64) -> f64 {
    let bu = b * u;
    if bu > 40.0 {
        let e = (-bu).exp();
        // (1 + e^2 - 2 e cos b) / (1 - e^2 + 4 e u sin b / 2): divide by e^{bu}/2.
        (1.0 + e * e - 2.0 * e * b.cos()) / (1.0 - e * e + 2.0 * e * u * b.sin())
    } else {
        // ch(bu) - cos b = 2 sh^2(bu/2) + (1 - cos b), both terms >= 0: no cancellation.
        let s = (0.5 * bu).sinh();
        (2.0 * s * s + 2.0 * (0.5 * b).sin().powi(2)) / (bu.sinh() + u * b.sin())
    }
}

/// `W_-(u, b) = -(ch(bu) + cos b) / (sh(bu) - u sin b)`.
fn w_minus(u: f64, b: f64) -> f64 {
    let bu = b * u;
    if bu > 40.0 {
        let e = (-bu).exp();
        -(1.0 + e * e + 2.0 * e * b.cos()) / (1.0 - e * e - 2.0 * e * u * b.sin())
    } else {
        // ch(bu) + cos b = 2 ch^2(bu/2) - 2 sin^2(b/2) ... written without cancellation:
        // 2 sh^2(bu/2) + 2 cos^2(b/2).
        let s = (0.5 * bu).sinh();
        // sh(bu) - u sin b >= u (b - sin b) > 0; for small bu use the series of sh.
        let den = if bu < 1e-2 {
            u * (b - b.sin()) + u * bu * bu * b / 6.0 * (1.0 + bu * bu / 20.0)
        } else {
            bu.sinh() - u * b.sin()
        };
        -(2.0 * s * s + 2.0 * (0.5 * b).cos().powi(2)) / den
    }
}

/// `g_+(t, b) = cth(bt/2) sin^2 b / (ch(bt) - cos 2b)`, with
/// `ch(bt) - cos 2b = 2 sh^2(bt/2) + 2 sin^2 b` (no cancellation near `b = pi`).
fn g_plus(t: f64, b: f64) -> f64 {
    let s2 = b.sin().powi(2);
    if s2 == 0.0 {
        return 0.0;
    }
    let h = 0.5 * b * t;
    if h > 40.0 {
        // sin^2 b / (e^{bt}/2) asymptotically; cth -> 1.
        let e = (-2.0 * h).exp();
        return 2.0 * s2 * e / (1.0 - 2.0 * e * (2.0 * b).cos() + e * e) * (1.0 + e) / (1.0 - e);
    }
    let sh = h.sinh();
    (h.cosh() / sh) * s2 / (2.0 * sh * sh + 2.0 * s2)
}

/// `g_-(t, b) = th(bt/2) sin^2 b / (ch(bt) + cos 2b)`, with
/// `ch(bt) + cos 2b = 2 sh^2(bt/2) + 2 cos^2 b`.
fn g_minus(t: f64, b: f64) -> f64 {
    let s2 = b.sin().powi(2);
    if s2 == 0.0 {
        return 0.0;
    }
    let h = 0.5 * b * t;
    if h > 40.0 {
        let e = (-2.0 * h).exp();
        return 2.0 * s2 * e / (1.0 + 2.0 * e * (2.0 * b).cos() + e * e) * (1.0 - e) / (1.0 + e);
    }
    let sh = h.sinh();
    h.tanh() * s2 / (2.0 * sh * sh + 2.0 * b.cos().powi(2))
}

/// `g_2(t, alpha)` of Problem B (spec section 3), evaluated as printed.
fn g2(t: f64, a: f64, kappa: f64, nu: f64) -> f64 {
    let (s1, c1) = a.sin_cos();
    let (s2a, c2a) = (2.0 * a).sin_cos();
    let at2 = 2.0 * a * t;
    if at2 > 200.0 {
        // Both parts decay like e^{-2 alpha t}; below 1e-80 they no longer matter.
        return 0.0;
    }
    let (sh2, ch2) = (at2.sinh(), at2.cosh());
    let f0 = kappa * sh2 * c2a - t * s2a;
    let f1 = c2a + s2a * s2a - ch2;
    let f2 = s2a * (a * t).tanh() * (1.0 + c2a);
    let f3 = (kappa * ch2 - 1.0) * s2a;
    let f4 = (f0 * f0 + f3 * f3) * ((a * t).sinh().powi(2) + c2a * c2a);
    let num = s1 * s1 * (f0 * (2.0 * f1 - t * f2) - f3 * (2.0 * f2 + t * f1))
        - 2.0 * (1.0 - nu) * s1 * (f0 * ((3.0 * a).sin() - s1 * ch2) - f3 * c1 * sh2);
    -g_minus(t, 2.0 * a) + num / f4
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// Direct transcriptions of the printed formulas, for comparison.
    fn w_plus_direct(u: f64, b: f64) -> f64 {
        ((b * u).cosh() - b.cos()) / ((b * u).sinh() + u * b.sin())
    }
    fn w_minus_direct(u: f64, b: f64) -> f64 {
        -((b * u).cosh() + b.cos()) / ((b * u).sinh() - u * b.sin())
    }
    fn g_plus_direct(t: f64, b: f64) -> f64 {
        (1.0 / (0.5 * b * t).tanh()) * b.sin().powi(2) / ((b * t).cosh() - (2.0 * b).cos())
    }
    fn g_minus_direct(t: f64, b: f64) -> f64 {
        (0.5 * b * t).tanh() * b.sin().powi(2) / ((b * t).cosh() + (2.0 * b).cos())
    }

    #[test]
    fn stable_forms_match_printed_formulas() {
        for &b in &[0.3, 1.0, 2.0, PI / 2.0 + 0.1, 3.0, 4.0, 5.5] {
            for &u in &[0.05, 0.3, 1.0, 3.0, 7.0, 15.0, 30.0] {
                let (a, e) = (w_plus(u, b), w_plus_direct(u, b));
                assert!((a - e).abs() <= 1e-12 * e.abs(), "W+ {u} {b}: {a} {e}");
                let (a, e) = (w_minus(u, b), w_minus_direct(u, b));
                assert!((a - e).abs() <= 1e-12 * e.abs(), "W- {u} {b}: {a} {e}");
                let (a, e) = (g_plus(u, b), g_plus_direct(u, b));
                assert!((a - e).abs() <= 1e-11 * e.abs(), "g+ {u} {b}: {a} {e}");
                let (a, e) = (g_minus(u, b), g_minus_direct(u, b));
                assert!((a - e).abs() <= 1e-11 * e.abs(), "g- {u} {b}: {a} {e}");
            }
        }
    }

    #[test]
    fn exact_limits_of_the_functions() {
        // Problem A at 90 degrees: W_1 = cth(pi u / 2), g_1 = 0.
        let m = Mode::of(Face::Sliding, PI / 2.0, 0.3)[0];
        for &u in &[0.1, 1.0, 5.0] {
            assert!((m.w(u) - 1.0 / (PI * u / 2.0).tanh()).abs() < 1e-14);
            // sin(2 alpha) rounds to ~1e-16, so g_1 is ~1e-30, not 0.
            assert!(m.g(u).abs() < 1e-27);
        }
        // Problem C at 180 degrees: (W_3 - W_4)/2 = cth(pi u), g_3 = g_4 = 0.
        let c = Mode::of(Face::Free, PI, 0.3);
        for &u in &[0.1, 1.0, 5.0] {
            let half = 0.5 * (c[0].w(u) - c[1].w(u));
            assert!((half - 1.0 / (PI * u).tanh()).abs() < 1e-14);
        }
        // W_2 -> 1 at infinity, and sh(pi t) g_2 bounded near 0.
        let b = Mode::of(Face::Clamped, 1.0, 0.3)[0];
        assert!((b.w(60.0) - 1.0).abs() < 1e-12);
        let near0 = (PI * 1e-4).sinh() * b.g(1e-4);
        assert!(near0.is_finite() && near0.abs() < 10.0);
    }
}
