//! Solving a scene: the options ([`SolveOptions`]), the entry points
//! ([`solve`], [`curve`]), force control on one grid ([`equilibrium`]), the
//! choice of `h` ([`refine`]), of the rectangle ([`domain`]) and the flat
//! punch's rim correction ([`rim`]). Above the methods, below the fit.

pub mod domain;
pub mod equilibrium;
mod options;
pub mod refine;
pub mod rim;
mod run;

pub use options::{Domain, SolveOptions};
pub use run::{curve, solve};
