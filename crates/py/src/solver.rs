//! Bindings of `wedgecontact_solver`: scene, solve (GIL released, Ctrl-C aware),
//! solution, Table 1. Conversions only.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{channel, RecvTimeoutError};
use std::sync::Arc;
use std::time::Duration;

use numpy::{PyArray1, PyReadonlyArray1};
use pyo3::exceptions::{PyKeyboardInterrupt, PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use wedgecontact_solver::{curve, solve, table1, Par, Scene, Solution, SolveOptions, SolverError};

use crate::convert::{from_py, same_len, slice, to_numpy, to_py};
use crate::enums::{domain_arg, method_arg};
use crate::errors::{convergence_err, domain_err, kernel_err, no_panic, panic_err, tolerance_err};

/// How often the calling thread wakes to check for Ctrl-C while a solve runs.
const POLL: Duration = Duration::from_millis(50);
/// How long to wait for the worker to stop after a cancel before returning anyway.
const GRACE: Duration = Duration::from_millis(500);

/// A solver error as the Python exception a user expects.
pub fn solver_err(py: Python<'_>, e: SolverError) -> PyErr {
    match e {
        SolverError::InvalidInput { .. } => PyValueError::new_err(e.to_string()),
        SolverError::Convergence {
            ref method,
            iterations,
            residual,
            ref hint,
            ref attempts,
        } => convergence_err(
            py,
            e.to_string(),
            method.clone(),
            iterations,
            residual,
            hint.clone(),
            to_py(py, attempts).map_or_else(|_| py.None(), Bound::unbind),
        ),
        SolverError::Interrupted => PyKeyboardInterrupt::new_err("solve interrupted"),
        SolverError::NearEdge { .. } => PyValueError::new_err(e.to_string()),
        SolverError::TooLarge { .. } => PyValueError::new_err(format!(
            "invalid h/tol: {e} (choose a larger h, or a larger tol)"
        )),
        SolverError::Unreachable {
            tol,
            ref reason,
            ref best,
        } => {
            let message = e.to_string();
            let hint = format!(
                "use `best` (estimated error {:.2e}) or a tol above that estimate ({reason})",
                best.error_estimate
            );
            // `best` as the typed Python `Solution` (its scene is set by the caller).
            let wrap = || -> PyResult<Py<PyAny>> {
                let raw = Py::new(
                    py,
                    PySolution {
                        inner: (**best).clone(),
                    },
                )?;
                let cls = py.import("wedgecontact._solver")?.getattr("Solution")?;
                Ok(cls.call1((raw,))?.unbind())
            };
            match wrap() {
                Ok(obj) => tolerance_err(py, message, tol, obj, hint),
                Err(err) => err,
            }
        }
        SolverError::Domain {
            rectangle: r,
            side,
            suggested_eps,
            ref detail,
        } => domain_err(
            py,
            detail.clone(),
            (r.x_lo, r.x_hi, -r.y_half, r.y_half),
            side,
            suggested_eps,
        ),
        SolverError::Kernel(k) => kernel_err(k),
    }
}

/// Run `job(cancel)` on a worker thread with the GIL released; wake every
/// [`POLL`] to run Python's signal handlers, and on an exception (Ctrl-C)
/// raise the cancel flag and return that exception.
pub(crate) fn run_cancellable<T, F>(py: Python<'_>, job: F) -> PyResult<Result<T, SolverError>>
where
    T: Send + 'static,
    F: FnOnce(Arc<AtomicBool>) -> Result<T, SolverError> + Send + 'static,
{
    let cancel = Arc::new(AtomicBool::new(false));
    let flag = Arc::clone(&cancel);
    let (tx, mut rx) = channel();
    std::thread::Builder::new()
        .name("wedgecontact-solve".into())
        .spawn(move || {
            let _ = tx.send(no_panic(move || job(flag)));
        })
        .map_err(|e| PyRuntimeError::new_err(format!("cannot start the solver thread: {e}")))?;
    loop {
        // The receiver is Send but not Sync: move it through the detached closure.
        let (got, back) = py.detach(move || (rx.recv_timeout(POLL), rx));
        rx = back;
        match got {
            Ok(Ok(result)) => return Ok(result),
            Ok(Err(msg)) => return Err(panic_err(msg)),
            Err(RecvTimeoutError::Disconnected) => {
                return Err(panic_err("the solver thread ended without a result".into()))
            }
            Err(RecvTimeoutError::Timeout) => {
                if let Err(e) = py.check_signals() {
                    cancel.store(true, Ordering::Relaxed);
                    // Give the worker a moment to stop; it cleans up by itself otherwise.
                    let _ = py.detach(move || rx.recv_timeout(GRACE).is_ok());
                    return Err(e);
                }
            }
        }
    }
}

fn options(
    tol: f64,
    h: Option<f64>,
    method: Option<&Bound<'_, PyAny>>,
    max_iter: Option<usize>,
    kernel_tol: Option<f64>,
    domain: Option<&Bound<'_, PyAny>>,
) -> PyResult<SolveOptions> {
    let defaults = SolveOptions::default();
    Ok(SolveOptions {
        tol,
        kernel_tol,
        h,
        method: method.map_or(Ok(defaults.method), method_arg)?,
        max_iter: max_iter.unwrap_or(defaults.max_iter),
        par: Par::Rayon,
        domain: domain.map_or(Ok(defaults.domain), domain_arg)?,
        cancel: None,
        cache: crate::cache::DEFAULT.clone(),
        ..defaults
    })
}

/// A validated contact scene (native part of `wedgecontact.Scene`).
#[pyclass(name = "Scene", module = "wedgecontact._core", frozen)]
pub struct PyScene {
    pub(crate) inner: Scene,
}

impl PyScene {
    /// Validate (GIL released, panics caught) and wrap.
    pub(crate) fn validated(py: Python<'_>, inner: Scene) -> PyResult<Self> {
        py.detach(|| no_panic(|| inner.validate()))
            .map_err(panic_err)?
            .map_err(|e| solver_err(py, e))?;
        Ok(PyScene { inner })
    }
}

#[pymethods]
impl PyScene {
    /// From the Rust crate's serde form as Python objects (`{"face": ...,
    /// "load": {"displacement": {...}}}`), validated.
    #[staticmethod]
    fn from_dict(py: Python<'_>, d: &Bound<'_, PyAny>) -> PyResult<Self> {
        Self::validated(py, from_py(d, "scene")?)
    }

    /// From the Rust crate's serde JSON, validated.
    #[staticmethod]
    fn from_json(py: Python<'_>, s: &str) -> PyResult<Self> {
        let inner = serde_json::from_str(s)
            .map_err(|e| PyValueError::new_err(format!("invalid scene JSON: {e}")))?;
        Self::validated(py, inner)
    }

    /// The Rust crate's JSON form of the scene (serde; `lam = inf` as `"inf"`).
    fn to_rust_json(&self) -> PyResult<String> {
        serde_json::to_string(&self.inner).map_err(|e| PyValueError::new_err(e.to_string()))
    }

    fn __repr__(&self) -> String {
        format!("{:?}", self.inner)
    }
}

/// A converged solution (native part of `wedgecontact.Solution`).
#[pyclass(name = "Solution", module = "wedgecontact._core", frozen)]
pub struct PySolution {
    pub(crate) inner: Solution,
}

#[pymethods]
impl PySolution {
    /// Every field of the Rust `Solution` in its serde form (a dict).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_py(py, &self.inner)
    }

    /// Pressure at `(x[k], y[k])` over equal-length arrays (exact at nodes,
    /// bilinear between, 0 outside the rectangle).
    fn pressure_at<'py>(
        &self,
        py: Python<'py>,
        x: PyReadonlyArray1<'py, f64>,
        y: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        points(py, &x, &y, |a, b| self.inner.pressure_at(a, b))
    }
}

/// `f(x[k], y[k])` over equal-length arrays, NaN coordinates refused (GIL released).
pub(crate) fn points<'py>(
    py: Python<'py>,
    x: &PyReadonlyArray1<'py, f64>,
    y: &PyReadonlyArray1<'py, f64>,
    f: impl Fn(f64, f64) -> f64 + Sync,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let (xs, ys) = (slice(x, "x")?, slice(y, "y")?);
    same_len(&[("x", xs.len()), ("y", ys.len())])?;
    if let Some(v) = xs.iter().chain(ys).find(|v| v.is_nan()) {
        return Err(PyValueError::new_err(format!(
            "invalid point coordinate = {v}: must not be NaN"
        )));
    }
    let out = py
        .detach(|| {
            no_panic(|| {
                xs.iter()
                    .zip(ys)
                    .map(|(&a, &b)| f(a, b))
                    .collect::<Vec<f64>>()
            })
        })
        .map_err(panic_err)?;
    Ok(to_numpy(py, out))
}

/// Solve `scene`; releases the GIL, and Ctrl-C raises KeyboardInterrupt.
#[pyfunction(name = "solve")]
#[pyo3(signature = (scene, tol = 1e-4, h = None, method = None, max_iter = None, kernel_tol = None, domain = None))]
#[allow(clippy::too_many_arguments)]
pub fn py_solve(
    py: Python<'_>,
    scene: &PyScene,
    tol: f64,
    h: Option<f64>,
    method: Option<&Bound<'_, PyAny>>,
    max_iter: Option<usize>,
    kernel_tol: Option<f64>,
    domain: Option<&Bound<'_, PyAny>>,
) -> PyResult<PySolution> {
    let opts = options(tol, h, method, max_iter, kernel_tol, domain)?;
    let scene = scene.inner.clone();
    let result = run_cancellable(py, move |cancel| {
        let opts = SolveOptions {
            cancel: Some(cancel),
            ..opts
        };
        solve(&scene, &opts)
    })?;
    match result {
        Ok(inner) => Ok(PySolution { inner }),
        Err(e) => Err(solver_err(py, e)),
    }
}

/// Solve `scenes` in order, each warm-started from the previous one when
/// `warm` (`wedgecontact_solver::curve`): the solutions before the first
/// failure, and that failure as an exception object (None when all solved).
#[pyfunction(name = "curve")]
#[pyo3(signature = (scenes, warm = true, tol = 1e-4, h = None, method = None, max_iter = None, kernel_tol = None, domain = None))]
#[allow(clippy::too_many_arguments)]
pub fn py_curve(
    py: Python<'_>,
    scenes: Vec<PyRef<'_, PyScene>>,
    warm: bool,
    tol: f64,
    h: Option<f64>,
    method: Option<&Bound<'_, PyAny>>,
    max_iter: Option<usize>,
    kernel_tol: Option<f64>,
    domain: Option<&Bound<'_, PyAny>>,
) -> PyResult<(Vec<PySolution>, Py<PyAny>)> {
    let opts = options(tol, h, method, max_iter, kernel_tol, domain)?;
    let scenes: Vec<Scene> = scenes.iter().map(|s| s.inner.clone()).collect();
    let (sols, err) = run_cancellable(py, move |cancel| {
        let opts = SolveOptions {
            cancel: Some(cancel),
            ..opts
        };
        let (sols, err) = curve(&scenes, &opts, warm);
        match err {
            Some(SolverError::Interrupted) => Err(SolverError::Interrupted),
            err => Ok((sols, err)),
        }
    })?
    .map_err(|e| solver_err(py, e))?;
    let err = err.map_or_else(
        || py.None(),
        |e| solver_err(py, e).into_value(py).into_any(),
    );
    Ok((
        sols.into_iter().map(|inner| PySolution { inner }).collect(),
        err,
    ))
}

/// Table 1 of the paper: one dict per row, ours beside the paper's.
#[pyfunction(name = "table1")]
#[pyo3(signature = (tol = 1e-4, h = None, method = None, domain = None))]
pub fn py_table1<'py>(
    py: Python<'py>,
    tol: f64,
    h: Option<f64>,
    method: Option<&Bound<'_, PyAny>>,
    domain: Option<&Bound<'_, PyAny>>,
) -> PyResult<Bound<'py, PyList>> {
    let opts = options(tol, h, method, None, None, domain)?;
    let rows = run_cancellable(py, move |cancel| {
        let opts = SolveOptions {
            cancel: Some(cancel),
            ..opts
        };
        let rows = table1::compute(&opts);
        // Interrupts and invalid options are not per-row failures: raise them.
        for (_, r) in &rows {
            if let Err(e @ (SolverError::Interrupted | SolverError::InvalidInput { .. })) = r {
                return Err(e.clone());
            }
        }
        Ok(rows)
    })?
    .map_err(|e| solver_err(py, e))?;
    let out = PyList::empty(py);
    for (paper, row) in rows {
        let d = PyDict::new(py);
        d.set_item("problem", paper.face.letter().to_string())?;
        d.set_item("face", paper.face.to_string())?;
        d.set_item("compliance", paper.compliance)?;
        d.set_item("x", table1::XS.to_vec())?;
        d.set_item("paper_q", paper.q.to_vec())?;
        d.set_item("paper_force", paper.force)?;
        match row {
            Ok(r) => {
                d.set_item("q", r.q.to_vec())?;
                d.set_item("force", r.force)?;
                d.set_item("q_rel", r.q_rel.to_vec())?;
                d.set_item("force_rel", r.force_rel)?;
                d.set_item("h", r.solution.h)?;
                d.set_item("error_estimate", r.solution.error_estimate)?;
                d.set_item("method", r.solution.method.to_string())?;
                d.set_item("iterations", r.solution.iterations)?;
                d.set_item("timings", to_py(py, &r.solution.timings)?)?;
                d.set_item("error", py.None())?;
            }
            Err(e) => {
                d.set_item("q", py.None())?;
                d.set_item("force", py.None())?;
                d.set_item("error", e.to_string())?;
            }
        }
        out.append(d)?;
    }
    Ok(out)
}
