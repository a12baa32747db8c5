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
use wedgecontact_solver::{
    solve, table1, Domain, Load, Method, Par, Scene, Solution, SolveOptions, SolverError,
};

use crate::convert::{same_len, slice, to_numpy};
use crate::errors::{convergence_err, domain_err, kernel_err, no_panic, panic_err, tolerance_err};
use crate::wedge::parse_face;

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
            ..
        } => convergence_err(
            py,
            e.to_string(),
            method.clone(),
            iterations,
            residual,
            hint.clone(),
        ),
        SolverError::Interrupted => PyKeyboardInterrupt::new_err("solve interrupted"),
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
            match Py::new(
                py,
                PySolution {
                    inner: (**best).clone(),
                },
            ) {
                Ok(obj) => tolerance_err(py, message, tol, obj.into_any(), hint),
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

fn parse_method(s: &str) -> PyResult<Method> {
    s.parse::<Method>().map_err(|_| {
        PyValueError::new_err(format!(
            "invalid method = {s:?}: must be one of \"auto\", \"picard\", \"newton\""
        ))
    })
}

fn parse_domain(s: &str) -> PyResult<Domain> {
    s.parse::<Domain>().map_err(|_| {
        PyValueError::new_err(format!(
            "invalid domain = {s:?}: must be one of \"auto\", \"fixed\""
        ))
    })
}

fn options(
    tol: f64,
    h: Option<f64>,
    method: &str,
    max_iter: Option<usize>,
    kernel_tol: Option<f64>,
    domain: &str,
) -> PyResult<SolveOptions> {
    let defaults = SolveOptions::default();
    Ok(SolveOptions {
        tol,
        kernel_tol,
        h,
        method: parse_method(method)?,
        max_iter: max_iter.unwrap_or(defaults.max_iter),
        par: Par::Rayon,
        domain: parse_domain(domain)?,
        cancel: None,
        ..defaults
    })
}

/// A validated contact scene (native part of `wedgecontact.Scene`).
#[pyclass(name = "Scene", module = "wedgecontact._core", frozen)]
pub struct PyScene {
    pub(crate) inner: Scene,
}

#[pymethods]
impl PyScene {
    #[new]
    #[pyo3(signature = (*, face, alpha, nu, lam, eps, a0, b0, compliance, beta, delta, gamma, force = None, center = None, punch = None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        face: &str,
        alpha: f64,
        nu: f64,
        lam: f64,
        eps: f64,
        a0: f64,
        b0: f64,
        compliance: f64,
        beta: f64,
        delta: f64,
        gamma: f64,
        force: Option<f64>,
        center: Option<f64>,
        punch: Option<&str>,
    ) -> PyResult<Self> {
        let face = parse_face(face)?;
        let punch = punch
            .map(serde_json::from_str)
            .transpose()
            .map_err(|e| PyValueError::new_err(format!("invalid punch: {e}")))?;
        let load = match (force, center) {
            (Some(force), center) => Load::Force { force, center },
            (None, None) => Load::Displacement { delta, gamma },
            (None, Some(_)) => return Err(PyValueError::new_err(
                "invalid center: it is the point of application of a given force; pass force too",
            )),
        };
        let inner = Scene {
            face,
            alpha,
            nu,
            lam,
            eps,
            a0,
            b0,
            compliance,
            beta,
            load,
            punch,
        };
        py.detach(|| no_panic(|| inner.validate()))
            .map_err(panic_err)?
            .map_err(|e| solver_err(py, e))?;
        Ok(PyScene { inner })
    }

    /// The Rust crate's JSON form of the scene (serde).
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
    #[getter]
    fn force(&self) -> f64 {
        self.inner.force
    }
    #[getter]
    fn center(&self) -> f64 {
        self.inner.center
    }
    #[getter]
    fn delta(&self) -> f64 {
        self.inner.delta
    }
    #[getter]
    fn gamma(&self) -> f64 {
        self.inner.gamma
    }
    #[getter]
    fn h(&self) -> f64 {
        self.inner.h
    }
    /// `(x_lo, x_hi, y_lo, y_hi)` of the computational rectangle.
    #[getter]
    fn rectangle(&self) -> (f64, f64, f64, f64) {
        let r = self.inner.rectangle;
        (r.x_lo, r.x_hi, -r.y_half, r.y_half)
    }
    #[getter]
    fn x<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        to_numpy(py, self.inner.x.clone())
    }
    #[getter]
    fn y<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        to_numpy(py, self.inner.y.clone())
    }
    /// Nodal pressure, flat, index `j * len(x) + i`.
    #[getter]
    fn pressure<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        to_numpy(py, self.inner.pressure.clone())
    }
    /// Contact flags, flat, same layout as `pressure`.
    #[getter]
    fn contact<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<bool>> {
        PyArray1::from_slice(py, &self.inner.contact)
    }
    #[getter]
    fn iterations(&self) -> usize {
        self.inner.iterations
    }
    #[getter]
    fn residuals<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        to_numpy(py, self.inner.residuals.clone())
    }
    #[getter]
    fn method(&self) -> String {
        self.inner.method.to_string()
    }
    #[getter]
    fn attempts(&self) -> Vec<String> {
        self.inner.attempts.iter().map(|a| a.to_string()).collect()
    }
    #[getter]
    fn error_estimate(&self) -> f64 {
        self.inner.error_estimate
    }
    /// `"fitted"`, `"clipped"`, `"preasymptotic"`, `"oscillating"`,
    /// `"one_difference"`, `"unchanged"` or `"unavailable"`.
    #[getter]
    fn estimate_rule(&self) -> String {
        serde_name(serde_json::to_value(self.inner.estimate_rule))
    }
    #[getter]
    fn estimate_order(&self) -> f64 {
        self.inner.estimate_order
    }
    /// `"finest_grid"`.
    #[getter]
    fn force_value(&self) -> String {
        serde_name(serde_json::to_value(self.inner.force_value))
    }
    /// `(h, P)` (or `(h, delta)` under force control) per grid, coarse to fine.
    #[getter]
    fn levels(&self) -> Vec<(f64, f64)> {
        self.inner.levels.clone()
    }
    #[getter]
    fn kernel_tol(&self) -> f64 {
        self.inner.kernel_tol
    }
    #[getter]
    fn residual_tol(&self) -> f64 {
        self.inner.residual_tol
    }
    #[getter]
    fn timings<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        timings_dict(py, &self.inner)
    }
    #[getter]
    fn no_contact(&self) -> bool {
        self.inner.no_contact
    }

    /// Pressure at `(x[k], y[k])` over equal-length arrays (exact at nodes,
    /// bilinear between, 0 outside the rectangle).
    fn pressure_at<'py>(
        &self,
        py: Python<'py>,
        x: PyReadonlyArray1<'py, f64>,
        y: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let (xs, ys) = (slice(&x, "x")?, slice(&y, "y")?);
        same_len(&[("x", xs.len()), ("y", ys.len())])?;
        if let Some(v) = xs.iter().chain(ys).find(|v| v.is_nan()) {
            return Err(PyValueError::new_err(format!(
                "invalid point coordinate = {v}: must not be NaN"
            )));
        }
        let sol = &self.inner;
        let out = py
            .detach(|| {
                no_panic(|| {
                    xs.iter()
                        .zip(ys)
                        .map(|(&a, &b)| sol.pressure_at(a, b))
                        .collect::<Vec<f64>>()
                })
            })
            .map_err(panic_err)?;
        Ok(to_numpy(py, out))
    }
}

/// The serde name of a unit enum variant (`"finest_grid"`, `"fitted"`, ...)
/// from its `serde_json::to_value`.
fn serde_name(v: serde_json::Result<serde_json::Value>) -> String {
    match v {
        Ok(serde_json::Value::String(s)) => s,
        _ => String::new(),
    }
}

fn timings_dict<'py>(py: Python<'py>, s: &Solution) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("kernel", s.timings.kernel)?;
    d.set_item("assembly", s.timings.assembly)?;
    d.set_item("iteration", s.timings.iteration)?;
    d.set_item("total", s.timings.total)?;
    Ok(d)
}

/// Solve `scene`; releases the GIL, and Ctrl-C raises KeyboardInterrupt.
#[pyfunction(name = "solve")]
#[pyo3(signature = (scene, tol = 1e-4, h = None, method = "auto", max_iter = None, kernel_tol = None, domain = "auto"))]
#[allow(clippy::too_many_arguments)]
pub fn py_solve(
    py: Python<'_>,
    scene: &PyScene,
    tol: f64,
    h: Option<f64>,
    method: &str,
    max_iter: Option<usize>,
    kernel_tol: Option<f64>,
    domain: &str,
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

/// Table 1 of the paper: one dict per row, ours beside the paper's.
#[pyfunction(name = "table1")]
#[pyo3(signature = (tol = 1e-4, h = None, method = "auto", domain = "auto"))]
pub fn py_table1<'py>(
    py: Python<'py>,
    tol: f64,
    h: Option<f64>,
    method: &str,
    domain: &str,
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
                d.set_item("timings", timings_dict(py, &r.solution)?)?;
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
