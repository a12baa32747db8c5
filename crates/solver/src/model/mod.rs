//! The problem as the user states it: the dimensionless scene ([`scene`]), the
//! same in SI units ([`units`]) and the JSON form of infinite values
//! ([`serde_inf`]); above the geometry, below the operator.

pub mod scene;
pub mod serde_inf;
pub mod units;
