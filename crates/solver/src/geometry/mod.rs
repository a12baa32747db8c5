//! Geometry of the problem: the collocation grid ([`grid`]) and the punch
//! shapes ([`punch`]); above the error type, below the scene.

pub mod grid;
pub mod punch;
