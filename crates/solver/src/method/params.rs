//! Thresholds of the methods, with documented defaults (`Params::default()`).

use serde::{Deserialize, Serialize};

/// Thresholds of every method; `Params::default()` is what [`crate::solve`] uses.
///
/// ```
/// use wedgecontact_solver::method::Params;
/// let p = Params::default();
/// assert_eq!((p.picard.patience, p.newton.patience, p.active_set_patience), (50, 50, 300));
/// assert_eq!((p.picard_first_below, p.stiff_above, p.spectral_above), (0.5, 1e6, 1e4));
/// assert!(p.active_set_precond);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[non_exhaustive]
pub struct Params {
    /// Picard's thresholds.
    pub picard: PicardParams,
    /// Coated Newton's thresholds.
    pub newton: NewtonParams,
    /// Bare active-set iterations without a new best residual after which it
    /// is stagnant (default 300: its residual is not monotone while the
    /// contact set changes).
    pub active_set_patience: usize,
    /// Precondition the bare active-set CG by the square root of the grid
    /// Laplacian (default true; false: plain Polonsky-Keer, whose iterations
    /// grow like `h^-1/2`).
    pub active_set_precond: bool,
    /// `auto` runs Picard first when the contraction estimate `L` is below
    /// this (default 0.5), else Newton first ([`crate::method::auto`]).
    pub picard_first_below: f64,
    /// The coating is stiff when the contraction estimate `L` is above this
    /// (default 1e6): coated Newton then starts from the bare solution
    /// ([`crate::method::Scheme::BareStart`], [`crate::method::auto`]).
    pub stiff_above: f64,
    /// Above this `L` (default 1e4) coated Newton preconditions its inner CG
    /// by the square root of the grid Laplacian instead of the diagonal, and
    /// a warm start takes the better of the elastic and coating lifts instead
    /// of the elastic one ([`crate::method::newton`]).
    pub spectral_above: f64,
}

/// Picard's thresholds.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[non_exhaustive]
pub struct PicardParams {
    /// Steps without a new best residual after which it is stagnant (default 50).
    pub patience: usize,
    /// Growth of the residual over its best value that counts as divergence (default 1e3).
    pub blow_up: f64,
    /// Consecutive increases of the residual that count as divergence (default 8).
    pub rises: usize,
}

/// Coated Newton's thresholds.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[non_exhaustive]
pub struct NewtonParams {
    /// Steps without a new best residual after which it is stagnant (default
    /// 50; Newton's residual falls at every accepted step).
    pub patience: usize,
    /// Halvings of the line search before giving up (default 60).
    pub max_halvings: usize,
}

impl Default for PicardParams {
    fn default() -> Self {
        PicardParams {
            patience: 50,
            blow_up: 1e3,
            rises: 8,
        }
    }
}

impl Default for NewtonParams {
    fn default() -> Self {
        NewtonParams {
            patience: 50,
            max_halvings: 60,
        }
    }
}

impl Default for Params {
    fn default() -> Self {
        Params {
            picard: PicardParams::default(),
            newton: NewtonParams::default(),
            active_set_patience: 300,
            active_set_precond: true,
            picard_first_below: 0.5,
            stiff_above: 1e6,
            spectral_above: 1e4,
        }
    }
}
