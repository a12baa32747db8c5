//! The memory budget of one solve and the bytes of an operator and its
//! iteration, in one leaf module (no imports from the crate) so that the
//! grid, the operator, the kernel cache and the errors all read the same
//! numbers. Each count is of the vectors the code allocates (the names below
//! are those of `operator/` and `method/`), checked against peak RSS in
//! `tests/test_memory.py`.

/// Memory one solve may use (bytes): its operator plus the kernel cache it
/// fills ([`crate::operator::cache::KernelCache`] evicts to stay within it).
pub const MEMORY_BUDGET: usize = 4 << 30;

/// Doubles per node the iteration holds at its peak besides the operator:
/// the problem's `g`, the active-set state (`q`, `C q`, the direction `t`),
/// one step's gap `u`, the preconditioned gradient and its input, `C t`, and
/// inside a product the frequency-major spectra (real and imaginary parts),
/// the products along x (`yr`, two, sharing the column spectra's buffer)
/// and the lines back along y (held between products too, for reuse); the warm
/// start and the preconditioner's symbol. Counted from the code, and
/// checked against peak RSS (`tests/test_memory.py`: within 2 % at `h =
/// 1/512` and `1/1024` on Table 1's rectangle).
pub const WORK_DOUBLES: usize = 16;

/// Doubles per node a coated solve holds besides the operator: Newton's
/// state (`v`, `q`, `C q`, `F`) and its line-search trial, the CG's vectors
/// on top of [`WORK_DOUBLES`]'s; measured against peak RSS (1.01 of it at
/// `h = 1/512`, `A = 0.3`).
pub const COATED_WORK_DOUBLES: usize = 21;

/// Bytes of the iteration's working set on `nx x ny` nodes: [`WORK_DOUBLES`]
/// each, or [`COATED_WORK_DOUBLES`] for a coated scene (`coated`).
pub fn working_bytes(nx: usize, ny: usize, coated: bool) -> usize {
    8 * nx
        * ny
        * if coated {
            COATED_WORK_DOUBLES
        } else {
            WORK_DOUBLES
        }
}

/// Bytes of `C_R` on `nx x ny` nodes: its table, and its 2-D spectrum where
/// the `K_*` part does not hold it (`spectrum`).
pub fn cr_bytes(nx: usize, ny: usize, spectrum: bool) -> usize {
    8 * nx * ny * if spectrum { 2 } else { 1 }
}

/// Bytes of a dense `K_*` part: `nx x nx` spectra per frequency along the
/// edge, `nx^2 ny` doubles (the table, transformed in place), with its
/// diagonal and row sums.
pub fn dense_part_bytes(nx: usize, ny: usize) -> usize {
    8 * (nx * nx * ny + nx + nx * ny)
}

/// Bytes of a factored `K_*` part with `n` Chebyshev radii: the Lagrange
/// matrix (`nx n`), the values `D_m` and their spectra (`2 n^2 ny`), the
/// diagonal and row sums.
pub fn low_rank_part_bytes(nx: usize, ny: usize, n: usize) -> usize {
    8 * (nx * n + 2 * n * n * ny + nx + nx * ny)
}

/// Bytes one grid of `nx x ny` nodes needs at least: `C_R` with its
/// spectrum and the iteration's working set (a half-space; a wedge adds its
/// `K_*` part, [`crate::operator::Operator::bytes_for`]).
///
/// ```
/// use wedgecontact_solver::memory::{operator_bytes, MEMORY_BUDGET};
/// // Table 1's rectangle at h = 1/1024: 1025 x 2049 nodes, about 0.3 GiB.
/// let b = operator_bytes(1025, 2049);
/// assert!(b > 1 << 28 && b < 1 << 29);
/// assert!(operator_bytes(4097, 8193) > MEMORY_BUDGET); // h = 1/4096
/// ```
pub fn operator_bytes(nx: usize, ny: usize) -> usize {
    saturate(operator_bytes_f64(nx as f64, ny as f64))
}

/// [`operator_bytes`] in f64, for sizes that may not fit a `usize`.
pub(crate) fn operator_bytes_f64(nx: f64, ny: f64) -> f64 {
    8.0 * (2 + WORK_DOUBLES) as f64 * nx * ny
}

/// `v` as a `usize`, saturating.
pub(crate) fn saturate(v: f64) -> usize {
    v.min(usize::MAX as f64) as usize
}
