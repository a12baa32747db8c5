//! The memory budget of one solve and the byte estimate of an operator, in
//! one leaf module (no imports from the crate) so that the grid, the
//! operator, the kernel cache and the errors all read the same numbers.

/// Memory one solve may use (bytes): its operator plus the kernel cache it
/// fills ([`crate::operator::cache::KernelCache`] evicts to stay within it).
pub const MEMORY_BUDGET: usize = 4 << 30;

/// Bytes of an operator on `nx x ny` nodes, the largest case (a wedge with
/// `K_*`): [`kstar_bytes`] and `O(nx ny)` for `C_R`, its spectrum and the
/// buffers of a product (16 doubles a node, generously).
///
/// ```
/// use wedgecontact_solver::memory::{kstar_bytes, operator_bytes, MEMORY_BUDGET};
/// // Table 1's rectangle at h = 1/256: 257 x 513 nodes, about 0.27 GiB,
/// // nearly all of it the K_* part.
/// let b = operator_bytes(257, 513);
/// assert!(b > 1 << 28 && b < 1 << 29 && b - kstar_bytes(257, 513) < 1 << 25);
/// assert!(operator_bytes(1025, 2049) > MEMORY_BUDGET); // h = 1/1024
/// ```
pub fn operator_bytes(nx: usize, ny: usize) -> usize {
    saturate(operator_bytes_f64(nx as f64, ny as f64))
}

/// Bytes of the `K_*` part on `nx x ny` nodes at most: a dense `nx x nx`
/// block per frequency along the edge, `nx^2 ny` doubles (the table,
/// transformed in place). Where the kernel's radial Chebyshev proxy applies
/// the part is held factored, `O(n^2 ny)` with `n <= 64` Chebyshev radii
/// (what a [`crate::operator::cache::KernelCache`] then counts); whether it applies is
/// known only once `K_*` is evaluated (near the edge and on sharp wedges the
/// kernel falls back to the dense table), so the budget keeps this bound.
pub fn kstar_bytes(nx: usize, ny: usize) -> usize {
    saturate(kstar_bytes_f64(nx as f64, ny as f64))
}

fn kstar_bytes_f64(nx: f64, ny: f64) -> f64 {
    8.0 * (nx * nx * ny + 2.0 * nx * ny)
}

/// [`operator_bytes`] in f64, for sizes that may not fit a `usize`.
pub(crate) fn operator_bytes_f64(nx: f64, ny: f64) -> f64 {
    kstar_bytes_f64(nx, ny) + 8.0 * 16.0 * nx * ny
}

/// `v` as a `usize`, saturating.
pub(crate) fn saturate(v: f64) -> usize {
    v.min(usize::MAX as f64) as usize
}
