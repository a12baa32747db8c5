//! Typed reports of method runs: which method, which scheme, why it stopped.

use serde::{Deserialize, Serialize};

/// Which iteration to run.
///
/// ```
/// use wedgecontact_solver::Method;
/// assert_eq!("newton".parse::<Method>().unwrap(), Method::Newton);
/// assert!("gauss".parse::<Method>().is_err());
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Method {
    /// Bare method for `A = 0`; otherwise a contraction estimate picks, with fallback.
    #[default]
    Auto,
    /// Successive approximations `v <- g - C q(v)` (needs `A > 0`).
    Picard,
    /// Newton on `v + C q(v) = g` (`A > 0`), active-set Newton (`A = 0`).
    Newton,
}

impl std::fmt::Display for Method {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.pad(match self {
            Method::Auto => "auto",
            Method::Picard => "picard",
            Method::Newton => "newton",
        })
    }
}

/// Why an iteration stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Termination {
    /// The residual reached the problem's `residual_tol`.
    Converged,
    /// The iteration budget ran out while the residual still fell.
    MaxIter,
    /// The residual grew: the map is not a contraction here.
    Diverged,
    /// No progress (no descent direction, or the residual stopped falling).
    Stagnated,
}

/// The iteration one attempt ran.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Scheme {
    /// Successive approximations `v <- g - C q(v)`.
    Picard,
    /// Picard damped by `omega = 2 / (2 + L)` (`L`: [`Attempt::contraction`]).
    DampedPicard,
    /// Newton with line search on the Hammerstein form (`A > 0`).
    Newton,
    /// Polonsky-Keer projected CG on the contact set (`A = 0`).
    ActiveSet,
    /// The bare problem (`A = 0`, [`Scheme::ActiveSet`]) solved as the start
    /// of the coated Newton run after it (continuation from `A = 0`, for a
    /// stiff coating). Converged, its residual is the coated problem's at the
    /// bare pressure, and the bare pressure is the result when that meets the
    /// tolerance (a coating below rounding); else the bare problem's.
    BareStart,
}

impl Scheme {
    /// The user-facing [`Method`] this scheme belongs to.
    pub fn method(self) -> Method {
        match self {
            Scheme::Picard | Scheme::DampedPicard => Method::Picard,
            Scheme::Newton | Scheme::ActiveSet | Scheme::BareStart => Method::Newton,
        }
    }
}

/// One run of one method on one grid, as data.
///
/// ```
/// use wedgecontact_solver::method::{Attempt, Scheme, Termination};
/// let a = Attempt { method: Scheme::Newton, termination: Termination::Converged,
///                   iterations: 3, residual: 7.4e-12, contraction: Some(3.677), h: 0.125 };
/// assert_eq!(a.to_string(), "h = 0.125: newton: Converged after 3 iterations, residual 7.40e-12 (L = 3.677)");
/// let back: Attempt = serde_json::from_str(&serde_json::to_string(&a).unwrap()).unwrap();
/// assert_eq!(back, a);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Attempt {
    /// The iteration run.
    pub method: Scheme,
    /// Why it stopped.
    pub termination: Termination,
    /// Steps done.
    pub iterations: usize,
    /// Last relative residual (`null` in JSON when not finite, read back as infinity).
    #[serde(with = "finite_or_none")]
    pub residual: f64,
    /// The contraction estimate `L` of the Picard map (`None` for `A = 0`).
    pub contraction: Option<f64>,
    /// Node spacing of the grid.
    pub h: f64,
}

impl Attempt {
    /// The attempt without its grid: `"newton: Converged after 3 iterations,
    /// residual 7.40e-12 (L = 3.677)"`.
    pub fn describe(&self) -> String {
        let label = match self.method {
            Scheme::Picard => "picard".to_string(),
            Scheme::DampedPicard => {
                let l = self.contraction.unwrap_or(f64::INFINITY);
                format!("picard (omega {:.3})", 2.0 / (2.0 + l))
            }
            Scheme::Newton => "newton".to_string(),
            Scheme::ActiveSet => "newton (bare: projected CG active set)".to_string(),
            Scheme::BareStart => "bare start (projected CG active set at A = 0)".to_string(),
        };
        format!(
            "{label}: {:?} after {} iterations, residual {:.2e} (L = {:.3})",
            self.termination,
            self.iterations,
            self.residual,
            self.contraction.unwrap_or(f64::INFINITY)
        )
    }
}

impl std::fmt::Display for Attempt {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "h = {}: {}", self.h, self.describe())
    }
}

/// A residual that may be infinite or NaN (a diverged run): JSON has no such
/// numbers, so they are written as `null` and read back as infinity.
mod finite_or_none {
    use serde::{Deserialize, Deserializer, Serializer};

    pub fn serialize<S: Serializer>(v: &f64, s: S) -> Result<S::Ok, S::Error> {
        if v.is_finite() {
            s.serialize_some(v)
        } else {
            s.serialize_none()
        }
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
        Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::INFINITY))
    }
}
