//! The discrete influence operator `C`: `(C q)_p = sum_q C_pq q_q`, the
//! displacement at node `p` due to unit pressure on the cell of node `q`.
//!
//! `C = C_R + C_*`: `C_R` is the exact integral of `1/R` over each cell, `C_*`
//! the midpoint rule `h^2 K_*(lam + x_i, lam + x_k, y_j - y_l)`. Both depend on
//! `y_j - y_l` only, so `C` is block-Toeplitz in y with `nx x nx` blocks
//! `T_m`, `m = |j - l|`; no dense matrix is formed. A symmetric Toeplitz
//! sequence of order `n` is the leading block of the circulant of its even
//! extension, of period `2 n - 2` (a power of two on every `h = 2^-k` grid
//! of the paper's rectangle), whose eigenvalues are real.
//!
//! - `C_R` depends on `|x_i - x_k|` too: it is two-level Toeplitz, so one 2-D
//!   circulant of size `(2 nx - 2) x (2 ny - 2)` holds it: `O(N)` memory
//!   (its real spectrum, `nx ny` values) and `O(N log N)` per product
//!   (real FFTs along y, then along x for the real and imaginary parts).
//! - `C_*` is not Toeplitz in x. Where the kernel's radial Chebyshev proxy
//!   holds `K_*` (many radii, away from the edge) the table is `L D_m L^T`
//!   (`L`: `nx x n` Lagrange matrix, `n` = 32 or 64 Chebyshev radii) and the
//!   FFT along y commutes with `L`: per frequency `f` the block is
//!   `L hat D_f L^T`, `O(n^2 ny + nx n)` memory and `O(N n)` per product;
//!   `C_R` then goes through its 2-D FFT. Elsewhere (few radii, or the proxy
//!   falls back) a dense `nx x nx` block `hat T_f` per frequency, `nx^2 ny`
//!   values (the `K_*` table transformed in place, so the table and its
//!   spectra are never held together), `O(nx^2 ny)` per product, with `C_R`
//!   added in (free, as the blocks are dense anyway). Either form is what a
//!   [`KernelCache`](cache::KernelCache) keeps.
//!
//! The spectra of `q` are stored frequency-major so each product runs over
//! contiguous memory.
//!
//! With friction (issue 23) `C + s mu F`, `F` the tangential-load kernel's
//! part (`friction.rs`): not symmetric; `C` alone is [`Operator::without_friction`].
//!
//! Files: [`Operator`] (`influence.rs`), the bytes it needs (`need.rs`), the `K_*` part (`kstar.rs`) and its row sums (`abs_sums.rs`), the friction part (`friction.rs`), the
//! cache of `K_*` parts and wedges ([`cache`]), the FFTs and parallel loops
//! (`fft.rs`). Above the scene, below the methods.

mod abs_sums;
pub mod cache;
mod fft;
mod friction;
mod influence;
mod kstar;
mod need;

pub(crate) use fft::chunks;
pub use influence::{rect_integral, Operator};
