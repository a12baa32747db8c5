//! # wedgecontact-solver
//!
//! Discretisation, iterations and equilibrium for the contact of a rigid
//! elliptic punch with a coated elastic wedge (spec sections 4-5): find
//! `q >= 0` on a rectangle `S` holding the contact (the paper's
//! `{|x| <= eps, |y| <= 1}`, or one chosen from the scene) with
//!
//! ```text
//! A q^beta + Int_S K q dS' = g = delta + gamma (lam + x) - A0 x^2 - B0 y^2   where q > 0,
//!            Int_S K q dS' >= g                                             where q = 0,
//! ```
//!
//! `K = 1/R + K_*`; other punch shapes `f` (flat ends, cone, exact sphere,
//! height maps) replace `A0 x^2 + B0 y^2` through [`punch::Profile`]. Nodes every `h`, pressure constant on the `h x h` cell of
//! each node, collocation at the nodes ([`grid`], [`operator`]); Picard, Newton
//! and the bare active-set method ([`method`]); force control ([`equilibrium`]);
//! the choice of `h` from the tolerance ([`refine`]) and of the rectangle
//! from the scene ([`domain`]); the paper's Table 1 ([`table1`]).
//!
//! ```
//! use wedgecontact_solver::{solve, Scene, SolveOptions, Face};
//! // Problem A at 90 degrees (exact mirror kernel), coating A = 0.5
//! let scene = Scene::table1(Face::Sliding, 0.5);
//! let sol = solve(&scene, &SolveOptions { h: Some(0.125), ..Default::default() }).unwrap();
//! assert!((sol.force * 1e3 - 0.891).abs() < 0.03); // paper: 0.891
//! assert!(*sol.residuals.last().unwrap() <= 1e-10);
//! ```

#![warn(missing_docs)]
// Index loops mirror the formulas (node p, line i, frequency f).
#![allow(clippy::needless_range_loop)]

// Layers, bottom to top: report, base, geometry, model, operator, method,
// solving, fit, table1. A file imports only from layers below it and from lower
// files of its own folder (scripts/check_cycles.py checks there is no cycle).
pub mod base;
pub mod fit;
pub mod geometry;
pub mod method;
pub mod model;
pub mod operator;
pub mod report;
pub mod solving;
pub mod table1;

// The paths of the flat layout this crate had, kept for users.
pub use base::{budget, error, memory};
pub use geometry::{grid, punch};
pub use model::{scene, serde_inf, units};
pub use operator::cache;
pub use report::solution;
pub use solving::{domain, equilibrium, refine, rim};

pub use domain::Domain;
pub use error::{Result, SolverError};
pub use grid::Rectangle;
pub use method::{Attempt, Method, Scheme, Termination};
pub use punch::{BoundingBox, Profile};
pub use refine::{EstimateRule, Kind};
pub use report::{ForceValue, Products, Solution, Timings};
pub use scene::{Load, Motion, Scene};
pub use solving::{curve, solve, SolveOptions};
pub use wedgecontact_kernel::{wedge::Face, KernelError, Par};
