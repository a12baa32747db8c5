//! Binding of the solver's `KernelCache`: one per process (`DEFAULT`), used
//! by every solve from Python, exposed as `wedgecontact.kernel_cache`.

use std::sync::LazyLock;

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::solver::{run_cancellable, solver_err, PyScene};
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

/// Bytes a solve needs on its finest grid: `operator_bytes(scene, h, **options)`
/// (the `K_*` part in its form, built into the process cache where the
/// kernel's proxy may hold, `C_R` and the iteration's working set), or
/// `operator_bytes(nx, ny)`, the least a grid of `nx x ny` nodes needs.
#[pyfunction]
#[pyo3(signature = (scene_or_nx, h_or_ny, **options))]
fn operator_bytes(
    py: Python<'_>,
    scene_or_nx: &Bound<'_, PyAny>,
    h_or_ny: &Bound<'_, PyAny>,
    options: Option<&Bound<'_, PyDict>>,
) -> PyResult<usize> {
    if let Ok(nx) = scene_or_nx.extract::<usize>() {
        if options.is_some_and(|o| !o.is_empty()) {
            return Err(PyValueError::new_err(
                "operator_bytes(nx, ny) takes no options (pass a scene and h)",
            ));
        }
        let ny: usize = h_or_ny.extract()?;
        return Ok(wedgecontact_solver::memory::operator_bytes(nx, ny));
    }
    let scene = scene_or_nx
        .cast::<PyScene>()
        .map_err(|_| PyValueError::new_err("operator_bytes takes (scene, h) or (nx, ny)"))?
        .get()
        .inner
        .clone();
    let h: f64 = h_or_ny.extract()?;
    let opts = crate::options::from_kwargs(options)?;
    run_cancellable(py, move |_| {
        wedgecontact_solver::domain::grid_bytes(&scene, &opts, h)
    })?
    .map_err(|e| solver_err(py, e))
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyKernelCache>()?;
    m.add(
        "kernel_cache",
        PyKernelCache {
            inner: DEFAULT.clone(),
        },
    )?;
    m.add_function(wrap_pyfunction!(operator_bytes, m)?)?;
    m.add("MEMORY_BUDGET", wedgecontact_solver::memory::MEMORY_BUDGET)?;
    Ok(())
}
