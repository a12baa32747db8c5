//! An owned cache of wedges and their `K_*` parts on grids, passed in the
//! options ([`crate::SolveOptions::cache`]) instead of process-wide statics:
//! clones share one store, so refinement levels, force-control steps, sweep
//! and curve points and Table 1's scenes reuse what an earlier solve built.
//!
//! Everything cached is a pure function of its key (bit patterns of the
//! wedge's `(face, alpha, nu, tol)` and of the grid's radii and `dz`), so a
//! hit gives the same bits as a rebuild. The store is bounded in bytes (a
//! wedge counts its Bessel-row cache, [`Wedge::cache_bytes`]); least recently
//! used entries go first, and an entry is kept only while the store and the
//! operator being built fit [`MEMORY_BUDGET`].

use std::sync::{Arc, Mutex, MutexGuard};

use wedgecontact_kernel::wedge::{Face, Wedge, WedgeOptions};

use super::kstar::KStarPart;
use crate::base::error::Result;
use crate::base::memory::MEMORY_BUDGET;
use crate::model::scene::Scene;

/// Default size limit of a [`KernelCache`] (bytes).
pub const DEFAULT_LIMIT: usize = 1 << 30;

/// `(face, alpha, nu, tol)` bit patterns.
type WedgeKey = (Face, u64, u64, u64);
/// The wedge key with the form (dense: `true`) and the radii and `dz` of the grid.
type PartKey = (WedgeKey, bool, Vec<u64>, Vec<u64>);

enum Entry {
    Wedge(WedgeKey, Arc<Wedge>),
    /// `None`: the radial proxy does not hold on this grid (the dense form is
    /// another entry).
    Part(PartKey, Option<Arc<KStarPart>>),
}

impl Entry {
    fn bytes(&self) -> usize {
        match self {
            Entry::Wedge(_, w) => w.cache_bytes(),
            Entry::Part(_, p) => p.as_ref().map_or(0, |p| p.bytes()),
        }
    }
}

struct Store {
    limit: usize,
    /// Least recently used first.
    entries: Vec<Entry>,
}

impl Store {
    fn bytes(&self) -> usize {
        self.entries.iter().map(Entry::bytes).sum()
    }

    /// Drop least recently used entries until `bytes() + extra <= cap`.
    fn shrink_to(&mut self, cap: usize, extra: usize) {
        let mut held = self.bytes();
        while !self.entries.is_empty() && held.saturating_add(extra) > cap {
            held -= self.entries.remove(0).bytes();
        }
    }

    /// The value `pick` finds, its entry moved to most recently used.
    fn hit<T>(&mut self, pick: impl Fn(&Entry) -> Option<T>) -> Option<T> {
        let (i, v) = self
            .entries
            .iter()
            .enumerate()
            .find_map(|(i, e)| pick(e).map(|v| (i, v)))?;
        let e = self.entries.remove(i);
        self.entries.push(e);
        Some(v)
    }

    /// What `pick` finds if another thread kept it while the caller built
    /// `value` (the same bits: keep one copy, and one Bessel-row cache per
    /// wedge), else `value`, its entry `e` kept if it fits within `cap`.
    fn get_or_keep<T>(
        &mut self,
        pick: impl Fn(&Entry) -> Option<T>,
        e: Entry,
        cap: usize,
        value: T,
    ) -> T {
        if let Some(v) = self.hit(pick) {
            return v;
        }
        self.insert(e, cap);
        value
    }

    /// Keep `e` if it fits beside the rest within `cap`.
    fn insert(&mut self, e: Entry, cap: usize) {
        let b = e.bytes();
        if b <= cap {
            self.shrink_to(cap, b);
            self.entries.push(e);
        }
    }
}

/// Wedges and `K_*` parts already built, bounded in bytes; cloning shares
/// the store (it is an `Arc<Mutex<..>>`).
///
/// ```
/// use wedgecontact_solver::{cache::KernelCache, solve, Face, Scene, SolveOptions};
/// let mut scene = Scene::table1(Face::Clamped, 0.3);
/// scene.alpha = 1.4;
/// let opts = SolveOptions { h: Some(0.125), ..Default::default() };
/// let first = solve(&scene, &opts).unwrap();
/// assert!(opts.cache.bytes() > 0); // the wedge and its K_* part are kept
/// let again = solve(&scene, &opts).unwrap(); // ... and reused, same bits
/// assert_eq!(first.pressure, again.pressure);
/// opts.cache.set_limit(0); // evicts everything, keeps nothing new
/// assert_eq!((opts.cache.bytes(), opts.cache.len()), (0, 0));
/// ```
#[derive(Clone)]
pub struct KernelCache {
    store: Arc<Mutex<Store>>,
}

impl Default for KernelCache {
    fn default() -> Self {
        KernelCache::with_limit(DEFAULT_LIMIT)
    }
}

impl std::fmt::Debug for KernelCache {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("KernelCache")
            .field("entries", &self.len())
            .field("bytes", &self.bytes())
            .field("limit", &self.limit())
            .finish()
    }
}

impl KernelCache {
    /// An empty cache of [`DEFAULT_LIMIT`] bytes.
    pub fn new() -> KernelCache {
        KernelCache::default()
    }

    /// An empty cache holding at most `limit` bytes (0: nothing is kept).
    pub fn with_limit(limit: usize) -> KernelCache {
        KernelCache {
            store: Arc::new(Mutex::new(Store {
                limit,
                entries: Vec::new(),
            })),
        }
    }

    fn lock(&self) -> MutexGuard<'_, Store> {
        // A panic elsewhere cannot leave the store inconsistent: every
        // mutation is a push or a remove.
        self.store.lock().unwrap_or_else(|e| e.into_inner())
    }

    /// Bytes held now (wedges with their Bessel rows, `K_*` parts).
    pub fn bytes(&self) -> usize {
        self.lock().bytes()
    }

    /// Number of entries (wedges and `K_*` parts).
    pub fn len(&self) -> usize {
        self.lock().entries.len()
    }

    /// True when nothing is cached.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The size limit (bytes).
    pub fn limit(&self) -> usize {
        self.lock().limit
    }

    /// Set the size limit, evicting least recently used entries beyond it.
    pub fn set_limit(&self, limit: usize) {
        let mut s = self.lock();
        s.limit = limit;
        s.shrink_to(limit, 0);
    }

    /// Forget everything: the next solve builds its wedges and tables afresh.
    pub fn clear(&self) {
        self.lock().entries.clear();
    }

    /// The scene's wedge at kernel tolerance `tol`, built once.
    pub(crate) fn wedge(&self, scene: &Scene, tol: f64) -> Result<Arc<Wedge>> {
        let key = wedge_key(scene.face, scene.alpha, scene.nu, tol);
        let pick = |e: &Entry| match e {
            Entry::Wedge(k, w) if *k == key => Some(w.clone()),
            _ => None,
        };
        if let Some(w) = self.lock().hit(pick) {
            return Ok(w);
        }
        let w = Arc::new(Wedge::with_options(
            scene.alpha,
            scene.nu,
            scene.face,
            WedgeOptions { tol },
        )?);
        let mut s = self.lock();
        let cap = s.limit.min(MEMORY_BUDGET);
        Ok(s.get_or_keep(pick, Entry::Wedge(key, w.clone()), cap, w))
    }

    /// The `K_*` part of `wedge` on the grid of `radii` and `dz` in the form
    /// `dense` or factored, from the cache or by `build` (`None`: the factored
    /// form does not hold here, which is kept too); kept when it fits beside
    /// an operator that needs `room` further bytes within [`MEMORY_BUDGET`].
    /// Before a build that takes `peak` bytes, entries are evicted so that
    /// the two fit the budget.
    pub(crate) fn part(
        &self,
        wedge: &Wedge,
        (dense, radii, dz): (bool, &[f64], &[f64]),
        (room, peak): (usize, usize),
        build: impl FnOnce() -> Result<Option<KStarPart>>,
    ) -> Result<Option<Arc<KStarPart>>> {
        let key = part_key(wedge, (dense, radii, dz));
        let pick = |e: &Entry| match e {
            Entry::Part(k, p) if *k == key => Some(p.clone()),
            _ => None,
        };
        {
            let mut s = self.lock();
            if let Some(p) = s.hit(pick) {
                return Ok(p);
            }
            s.shrink_to(MEMORY_BUDGET, peak);
        }
        let p = build()?.map(Arc::new);
        let mut s = self.lock();
        let cap = s.limit.min(MEMORY_BUDGET.saturating_sub(room));
        Ok(s.get_or_keep(pick, Entry::Part(key.clone(), p.clone()), cap, p))
    }
}

impl KernelCache {
    /// Bytes of the part of `wedge` on the grid of `radii` and `dz` in the
    /// form `dense` held now (0 when none is).
    pub(crate) fn held(&self, wedge: &Wedge, (dense, radii, dz): (bool, &[f64], &[f64])) -> usize {
        let key = part_key(wedge, (dense, radii, dz));
        self.lock()
            .entries
            .iter()
            .map(|e| match e {
                Entry::Part(k, p) if *k == key => p.as_ref().map_or(0, |p| p.bytes()),
                _ => 0,
            })
            .sum()
    }
}

/// The key of the part of `wedge` on the grid of `radii` and `dz` in the form `dense`.
fn part_key(wedge: &Wedge, (dense, radii, dz): (bool, &[f64], &[f64])) -> PartKey {
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<u64>>();
    (
        wedge_key(wedge.face(), wedge.alpha(), wedge.nu(), wedge.options().tol),
        dense,
        bits(radii),
        bits(dz),
    )
}

fn wedge_key(face: Face, alpha: f64, nu: f64, tol: f64) -> WedgeKey {
    (face, alpha.to_bits(), nu.to_bits(), tol.to_bits())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{solve, SolveOptions};

    #[test]
    fn an_entry_kept_meanwhile_by_another_thread_is_used_once() {
        // Two threads missed the same wedge and built it; the one finishing
        // second gets the first one's (and so shares its Bessel rows).
        let wedge = || Arc::new(Wedge::new(1.4, 0.3, Face::Clamped).unwrap());
        let key = wedge_key(Face::Clamped, 1.4, 0.3, 1e-10);
        let pick = |e: &Entry| match e {
            Entry::Wedge(k, w) if *k == key => Some(w.clone()),
            _ => None,
        };
        let mut store = Store {
            limit: DEFAULT_LIMIT,
            entries: Vec::new(),
        };
        let (first, second) = (wedge(), wedge());
        let kept = store.get_or_keep(
            pick,
            Entry::Wedge(key, first.clone()),
            DEFAULT_LIMIT,
            first.clone(),
        );
        assert!(Arc::ptr_eq(&kept, &first));
        let got = store.get_or_keep(
            pick,
            Entry::Wedge(key, second.clone()),
            DEFAULT_LIMIT,
            second,
        );
        assert!(Arc::ptr_eq(&got, &first));
        assert_eq!(store.entries.len(), 1);
    }

    #[test]
    fn bounded_shared_by_clones_and_cleared() {
        let mut scene = Scene::table1(Face::Clamped, 0.3);
        scene.alpha = 1.4;
        let opts = SolveOptions {
            h: Some(0.125),
            ..Default::default()
        };
        let fresh = solve(&scene, &opts).unwrap();
        let full = opts.cache.bytes();
        // a wedge and its parts at h = 1/8 and the estimate's coarser grids
        assert!(opts.cache.len() >= 2 && full > 0);
        // a clone shares the store: clearing it clears the original
        opts.cache.clone().clear();
        assert!(opts.cache.is_empty());
        // a limit below what one solve builds keeps the store within it ...
        opts.cache.set_limit(full / 2);
        let small = solve(&scene, &opts).unwrap();
        assert!(opts.cache.bytes() <= full / 2);
        // ... and never changes a result
        assert_eq!(small.pressure, fresh.pressure);
        assert_eq!(small.force.to_bits(), fresh.force.to_bits());
    }
}
