//! How an error estimate was formed (the rule of [`crate::solving::refine`]).

use serde::Serialize;

/// Which branch of the rule produced an estimate ([`crate::solving::refine`] docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum EstimateRule {
    /// Same-sign differences, observed order within `[P_MIN, theory]`.
    Fitted,
    /// Same-sign differences falling faster than theory: theory's order used.
    Clipped,
    /// Same-sign differences falling slower than `h^P_MIN`: `P_MIN` used.
    Preasymptotic,
    /// Differences of opposite sign: the larger difference.
    Oscillating,
    /// Two grids only: the one difference.
    OneDifference,
    /// The last three values are equal (e.g. no contact): zero.
    Unchanged,
    /// One grid only: no estimate (NaN).
    Unavailable,
}
