//! The wedge kernel `K_*`: the regular part of the Green function of the loaded
//! face `phi = alpha` of an elastic wedge, for the three conditions on the
//! other face `phi = 0` (spec section 3).

mod conical;
mod face;
mod fredholm;
mod kernel;
mod kseries;
mod ktable;
mod outer;
mod proxy;
mod reach;
mod sgrid;
mod table;
mod tangential;

pub use face::{check_wedge, Face, ALPHA_MIN, FREE_ALPHA_MIN};
pub use kernel::{Wedge, WedgeOptions};
pub use reach::{KSTAR_BYTES_MAX, RADIUS_MAX, RADIUS_MIN, RADIUS_RATIO_MIN};
pub use table::{ChebyshevTable, KStarGrid, KStarTable};
pub use tangential::{kappa1, l_half_space, Tangential};
