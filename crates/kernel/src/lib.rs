//! # wedgecontact-kernel
//!
//! Special functions and the elastic-wedge kernel for contact problems:
//!
//! * [`bessel`]: `K_{i nu}(x)`, the Macdonald function of imaginary order, to
//!   full double precision (and its scaled form `e^{pi nu/2} K_{i nu}(x)`);
//! * [`wedge`]: the regular part `K_*` of the Green function of an elastic
//!   wedge whose face `phi = 0` is sliding (Problem A), clamped (B) or free (C).
//!
//! ```
//! use wedgecontact_kernel::{bessel::k_imag, wedge::{Face, Wedge}};
//! let k = k_imag(2.0, 1.5).unwrap();
//! assert!(k.is_finite());
//! // Problem A at 90 degrees: K_* is the mirror image 1/sqrt((r+x)^2+dz^2).
//! let w = Wedge::new(std::f64::consts::FRAC_PI_2, 0.3, Face::Sliding).unwrap();
//! let ks = w.k_star(1.0, 1.0, 0.0).unwrap();
//! assert!((ks - 0.5).abs() < 1e-9);
//! ```

#![warn(missing_docs)]

pub mod bessel;
pub mod error;
pub mod par;
pub mod quadrature;
pub mod wedge;

pub use error::{KernelError, Result};
pub use par::Par;
