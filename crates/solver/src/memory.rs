//! The memory budget of one solve and the byte estimate of an operator, in
//! one leaf module (no imports from the crate) so that the grid, the
//! operator, the kernel cache and the errors all read the same numbers.

/// Memory one solve may use (bytes): its operator plus the kernel cache it
/// fills ([`crate::cache::KernelCache`] evicts to stay within it).
pub const MEMORY_BUDGET: usize = 4 << 30;

/// Bytes of an operator on `nx x ny` nodes, the largest case (a wedge with
/// `K_*`): the `K_*` table and the circulant spectra, `nx^2 ny` doubles
/// each, and a few node vectors.
///
/// ```
/// use wedgecontact_solver::memory::{operator_bytes, MEMORY_BUDGET};
/// // Table 1's rectangle at h = 1/256: 257 x 513 nodes, about 0.5 GiB.
/// let b = operator_bytes(257, 513);
/// assert!(b > 1 << 29 && b < MEMORY_BUDGET);
/// ```
pub fn operator_bytes(nx: usize, ny: usize) -> usize {
    saturate(operator_bytes_f64(nx as f64, ny as f64))
}

/// [`operator_bytes`] in f64, for sizes that may not fit a `usize`.
pub(crate) fn operator_bytes_f64(nx: f64, ny: f64) -> f64 {
    8.0 * nx * nx * (2.0 * ny) + 64.0 * nx * ny
}

/// `v` as a `usize`, saturating.
pub(crate) fn saturate(v: f64) -> usize {
    v.min(usize::MAX as f64) as usize
}
