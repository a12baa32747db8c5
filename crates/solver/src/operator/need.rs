//! The bytes an operator and its iteration need on one grid, counted before
//! anything large is allocated (module docs of [`crate::base::memory`]).

use std::sync::Arc;
use wedgecontact_kernel::wedge::Wedge;
use wedgecontact_kernel::Par;

use super::cache::KernelCache;
use super::fft::Fft;
use super::influence::{cr_table, Operator};
use super::kstar::KStarPart;
use crate::base::error::{Result, SolverError};
use crate::base::memory;
use crate::geometry::grid::Grid;
use crate::model::scene::Scene;

/// How [`Operator::need`] counts the `K_*` part.
#[derive(Clone, Copy)]
enum Count {
    /// Exactly: the factored part built (into the cache) where the radial
    /// proxy may hold, to know whether it does; else the dense form.
    Built,
    /// The dense form with the rectangle moved this far from the edge
    /// (near the edge the proxy does not hold), built nothing.
    Shifted(f64),
    /// A lower bound, built nothing: the proxy's attempts where it may hold
    /// (or the dense form where that is smaller).
    Bound,
}

impl Operator {
    /// Bytes one grid needs at least, whatever the scene
    /// ([`memory::operator_bytes`]: `C_R` and the iteration, a half-space).
    pub fn bytes_needed(grid: &Grid) -> usize {
        memory::operator_bytes(grid.nx, grid.ny)
    }

    /// Bytes a solve of `scene` on `grid` needs at its peak: `C_R`, the
    /// `K_*` part in the form it takes and the iteration's working set
    /// ([`memory::working_bytes`]), or the build's peak where that is larger
    /// (the kernel's transient, `Wedge::dense_bytes`: the Bessel rows of the
    /// Psi line grow like `1 / (lam + x_lo)` near the edge). Where the
    /// kernel's radial proxy may hold, the factored part is built (and kept
    /// in `cache` for the operator) to know whether it does: its attempts
    /// are small, the dense table it avoids is `8 nx^2 ny` bytes.
    pub fn bytes_for(
        scene: &Scene,
        grid: &Grid,
        kernel_tol: f64,
        cache: &KernelCache,
    ) -> Result<usize> {
        Self::need(scene, grid, kernel_tol, cache, Count::Built)
    }

    /// Bytes of the `K_*` part on `grid` held in `cache` (0 when none is).
    pub fn cached_part_bytes(
        scene: &Scene,
        grid: &Grid,
        kernel_tol: f64,
        cache: &KernelCache,
    ) -> Result<usize> {
        if scene.is_half_space() {
            return Ok(0);
        }
        let wedge = cache.wedge(scene, kernel_tol)?;
        let (radii, dz) = Self::radii(scene, grid, 0.0);
        Ok([false, true]
            .into_iter()
            .map(|dense| cache.held(&wedge, (dense, &radii, &dz)))
            .sum())
    }

    /// The radii `lam + x_i + shift` and offsets `dz = m h` of `grid`.
    pub(super) fn radii(scene: &Scene, grid: &Grid, shift: f64) -> (Vec<f64>, Vec<f64>) {
        let radii = grid.x.iter().map(|x| scene.lam + x + shift).collect();
        let dz = (0..grid.ny).map(|m| m as f64 * grid.h).collect();
        (radii, dz)
    }

    /// The bytes of a solve on `grid`, counted as `how` says.
    fn need(
        scene: &Scene,
        grid: &Grid,
        kernel_tol: f64,
        cache: &KernelCache,
        how: Count,
    ) -> Result<usize> {
        let (nx, ny) = (grid.nx, grid.ny);
        let work = memory::working_bytes(nx, ny, scene.compliance > 0.0);
        let half = memory::cr_bytes(nx, ny, true) + work;
        if scene.is_half_space() {
            return Ok(half);
        }
        let wedge = cache.wedge(scene, kernel_tol)?;
        if wedge.is_zero() {
            return Ok(half);
        }
        let shift = if let Count::Shifted(d) = how { d } else { 0.0 };
        let (radii, dz) = Self::radii(scene, grid, shift);
        let dense = || Self::dense_need(&wedge, grid, (&radii, &dz), work);
        match how {
            Count::Built => {
                if let Some(p) =
                    Self::factored(&wedge, grid, (&radii, &dz), cache, Par::Rayon, (work, None))?
                {
                    let n = p.degree().unwrap_or(usize::MAX);
                    let attempts = wedge.proxy_bytes_to(&radii, &dz, n).unwrap_or(0);
                    return Ok(half + p.bytes().max(attempts));
                }
                Ok(dense())
            }
            Count::Shifted(_) => Ok(dense()),
            Count::Bound => Ok(wedge
                .proxy_bytes(&radii, &dz)
                .map_or_else(dense, |a| dense().min(half.saturating_add(a)))),
        }
    }

    /// Bytes of the dense form on `grid`: `C_R` and the working set beside
    /// the part, or the build's peak (the kernel's table and Bessel rows,
    /// then the row sums and one `nx ny` slab per thread).
    pub(super) fn dense_need(
        wedge: &Wedge,
        grid: &Grid,
        (radii, dz): (&[f64], &[f64]),
        work: usize,
    ) -> usize {
        let (nx, ny) = (grid.nx, grid.ny);
        let slabs = 8 * nx * ny * (1 + rayon::current_num_threads());
        let build = wedge
            .dense_bytes(radii, dz)
            .saturating_add(slabs)
            .max(memory::dense_part_bytes(nx, ny) + work);
        build.saturating_add(memory::cr_bytes(nx, ny, false))
    }

    /// The factored `K_*` part on `grid` (from `cache`, or built and kept
    /// there), `None` where the kernel's radial proxy is not tried, its
    /// attempts do not fit the budget, or it does not hold.
    pub(super) fn factored(
        wedge: &Wedge,
        grid: &Grid,
        (radii, dz): (&[f64], &[f64]),
        cache: &KernelCache,
        par: Par,
        (work, cr): (usize, Option<&[f64]>),
    ) -> Result<Option<Arc<KStarPart>>> {
        let (nx, ny) = (grid.nx, grid.ny);
        let Some(attempts) = wedge.proxy_bytes(radii, dz) else {
            return Ok(None);
        };
        let room = memory::cr_bytes(nx, ny, true) + work;
        if room.saturating_add(attempts) > memory::MEMORY_BUDGET {
            return Ok(None);
        }
        cache.part(wedge, (false, radii, dz), (room, attempts), || {
            let Some(table) = wedge.k_star_grid_proxy(radii, dz, par)? else {
                return Ok(None);
            };
            let fy = Fft::new(2 * ny - 2);
            let own;
            let cr = match cr {
                Some(cr) => cr,
                None => {
                    own = cr_table(grid);
                    &own
                }
            };
            Ok(Some(KStarPart::low_rank(table, cr, grid, &fy, par)))
        })
    }

    /// Refuse, before anything is allocated, a solve whose peak would
    /// exceed [`memory::MEMORY_BUDGET`]: [`SolverError::NearEdge`], naming
    /// `lam - eps` and the smallest one at which the dense form fits at this
    /// `h`, or [`SolverError::TooLarge`] where it fits at no distance from
    /// the edge.
    pub fn check_fits(
        scene: &Scene,
        grid: &Grid,
        kernel_tol: f64,
        cache: &KernelCache,
    ) -> Result<()> {
        let bytes = Self::need(scene, grid, kernel_tol, cache, Count::Built)?;
        if bytes <= memory::MEMORY_BUDGET {
            return Ok(());
        }
        Err(Self::refusal(scene, grid, kernel_tol, cache, bytes))
    }

    /// [`Operator::check_fits`] building nothing, for a grid the refinement
    /// only considers: where the radial proxy may hold it is assumed to (its
    /// attempts counted, or the dense form where that is smaller), so the
    /// bytes are at most what the grid needs and a grid refused here does not
    /// fit. One accepted is checked exactly ([`Operator::check_fits`]) before
    /// it is solved. (Building the factored part of every grid a `tol`
    /// predicted took 95 of the 101 s of Table 1's bare sliding row at
    /// `tol = 1e-5`.)
    pub fn may_fit(scene: &Scene, grid: &Grid, kernel_tol: f64, cache: &KernelCache) -> Result<()> {
        let bytes = Self::need(scene, grid, kernel_tol, cache, Count::Bound)?;
        if bytes <= memory::MEMORY_BUDGET {
            return Ok(());
        }
        Err(SolverError::TooLarge {
            nodes: grid.len(),
            bytes,
            budget: memory::MEMORY_BUDGET,
        })
    }

    /// The error of a solve needing `bytes`, above the budget.
    pub(super) fn refusal(
        scene: &Scene,
        grid: &Grid,
        kernel_tol: f64,
        cache: &KernelCache,
        bytes: usize,
    ) -> SolverError {
        let budget = memory::MEMORY_BUDGET;
        let nearest = scene.lam + grid.rect.x_lo;
        // The smallest shift of the rectangle away from the edge that fits
        // (the need falls as the nearest node moves out): doubling, then bisection.
        let fits = |d: f64| {
            Self::need(scene, grid, kernel_tol, cache, Count::Shifted(d)).is_ok_and(|b| b <= budget)
        };
        let mut hi = nearest.max(1e-12);
        while !fits(hi) && hi < 1e6 {
            hi *= 2.0;
        }
        if !fits(hi) {
            return SolverError::TooLarge {
                nodes: grid.len(),
                bytes,
                budget,
            };
        }
        let mut lo = 0.0;
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if fits(mid) {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        let gap = scene.lam - scene.eps;
        SolverError::NearEdge {
            gap,
            nearest,
            h: grid.h,
            bytes,
            budget,
            fits: gap + hi,
        }
    }
}
