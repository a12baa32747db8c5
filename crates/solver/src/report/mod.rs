//! Plain report data, the bottom layer of the crate: what a solve returns
//! ([`Solution`]), the record of each method run ([`Attempt`]), the rule behind
//! an error estimate ([`EstimateRule`]) and the rectangle solved on
//! ([`Rectangle`]). Nothing here names another module of the crate, so the
//! error type can carry these values without an import cycle.

pub mod attempt;
pub mod estimate;
pub mod rectangle;
pub mod solution;

pub use attempt::{Attempt, Method, Scheme, Termination};
pub use estimate::EstimateRule;
pub use rectangle::Rectangle;
pub use solution::{ForceValue, Products, Solution, Timings};
