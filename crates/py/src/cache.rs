//! Binding of the solver's `KernelCache`: one per process (`DEFAULT`), used
//! by every solve from Python, exposed as `wedgecontact.kernel_cache`.

use std::sync::LazyLock;

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use wedgecontact_solver::cache::KernelCache;

/// The process's cache: solves, sweeps, curves and Table 1 share it.
pub(crate) static DEFAULT: LazyLock<KernelCache> = LazyLock::new(KernelCache::new);

/// Wedges and `K_*` tables kept between solves (native `wedgecontact.kernel_cache`).
#[pyclass(name = "KernelCache", module = "wedgecontact._core", frozen)]
pub struct PyKernelCache {
    inner: KernelCache,
}

#[pymethods]
impl PyKernelCache {
    /// Forget every cached wedge and table.
    fn clear(&self) {
        self.inner.clear();
    }

    /// Bytes held now.
    #[getter]
    fn nbytes(&self) -> usize {
        self.inner.bytes()
    }

    /// Size limit in bytes (setting it evicts what no longer fits).
    #[getter]
    fn get_limit(&self) -> usize {
        self.inner.limit()
    }

    #[setter]
    fn set_limit(&self, limit: i64) -> PyResult<()> {
        let limit = usize::try_from(limit).map_err(|_| {
            PyValueError::new_err(format!("invalid limit = {limit}: must be >= 0 (bytes)"))
        })?;
        self.inner.set_limit(limit);
        Ok(())
    }

    fn __len__(&self) -> usize {
        self.inner.len()
    }

    fn __repr__(&self) -> String {
        format!(
            "KernelCache(entries={}, nbytes={}, limit={})",
            self.inner.len(),
            self.inner.bytes(),
            self.inner.limit()
        )
    }
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyKernelCache>()?;
    m.add(
        "kernel_cache",
        PyKernelCache {
            inner: DEFAULT.clone(),
        },
    )?;
    m.add("MEMORY_BUDGET", wedgecontact_solver::memory::MEMORY_BUDGET)?;
    Ok(())
}
