//! Typed errors of the kernel crate.

use std::borrow::Cow;
use thiserror::Error;

/// Everything that can go wrong when evaluating a kernel-crate function.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum KernelError {
    /// A parameter is NaN, infinite or outside its valid range.
    #[error("invalid {name} = {value}: must be {range}")]
    InvalidInput {
        /// Name of the offending parameter, as the user sees it.
        name: &'static str,
        /// The value that was passed.
        value: f64,
        /// Human-readable valid range, e.g. "in (0, pi]".
        range: Cow<'static, str>,
    },
    /// A word-valued parameter (a face) that is not one of its words.
    #[error("invalid {name} = {got:?}: must be {expected}")]
    InvalidName {
        /// Name of the parameter, as the user sees it.
        name: &'static str,
        /// The word that was passed.
        got: String,
        /// The words accepted.
        expected: &'static str,
    },
    /// Two arrays that must have the same length do not.
    #[error("length mismatch: {what} ({left} vs {right})")]
    LengthMismatch {
        /// What was being compared.
        what: &'static str,
        /// First length.
        left: usize,
        /// Second length.
        right: usize,
    },
    /// A linear system of the method could not be solved.
    #[error("numerical failure: {0}")]
    Numerical(String),
}

/// Shorthand result type.
pub type Result<T> = std::result::Result<T, KernelError>;

/// Check that `value` is finite and satisfies `ok`, else an [`KernelError::InvalidInput`].
pub(crate) fn check(
    name: &'static str,
    value: f64,
    range: &'static str,
    ok: impl Fn(f64) -> bool,
) -> Result<f64> {
    if value.is_finite() && ok(value) {
        Ok(value)
    } else {
        Err(KernelError::InvalidInput {
            name,
            value,
            range: range.into(),
        })
    }
}
