//! Bindings of `wedgecontact_solver`: scene, solve (GIL released, Ctrl-C aware),
//! solution, Table 1. Conversions only.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{channel, RecvTimeoutError};
use std::sync::Arc;
use std::time::Duration;

use numpy::{PyArray1, PyArrayMethods, PyReadonlyArray1, ToPyArray};
use pyo3::exceptions::{PyKeyboardInterrupt, PyRuntimeError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyDict, PyList, PyTuple, PyType};
use wedgecontact_solver::{
    curve, solve, table1, Load, Profile, Scene, Solution, SolveOptions, SolverError,
};

use crate::convert::{hash_of_json, repr_of_dict, same_len, slice, to_numpy, to_py};

use crate::errors::{
    attempts, convergence_err, domain_err, kernel_err, no_panic, panic_err, tolerance_err,
};
use crate::schema::{fields_of, from_form, no_attr, to_form, unexpected, variants_of};

/// How often the calling thread wakes to check for Ctrl-C while a solve runs.
const POLL: Duration = Duration::from_millis(50);
/// How long to wait for the worker to stop after a cancel before returning anyway.
const GRACE: Duration = Duration::from_millis(500);

/// A solver error as the Python exception a user expects.
pub fn solver_err(py: Python<'_>, e: SolverError) -> PyErr {
    match e {
        SolverError::InvalidInput { .. }
        | SolverError::InvalidName { .. }
        | SolverError::Unsupported { .. } => PyValueError::new_err(e.to_string()),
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
            attempts,
        ),
        SolverError::Interrupted => PyKeyboardInterrupt::new_err("solve interrupted"),
        SolverError::NearEdge { .. } => PyValueError::new_err(e.to_string()),
        // What is left of this error after the solver's checks is the grid
        // of a given h (too large a rectangle or load names its parameter).
        SolverError::TooLarge { .. } => {
            PyValueError::new_err(format!("invalid h: {e} (choose a larger h)"))
        }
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
            // `best` as a `_core.Solution` (the Python layer adds its scene).
            match Py::new(py, PySolution::new((**best).clone())) {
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

/// An error reading a file as the ValueError `invalid {what}: ...`.
pub(crate) fn in_file(py: Python<'_>, e: PyErr, what: &str) -> PyErr {
    let msg = e.value(py).to_string();
    let msg = msg
        .strip_prefix("invalid scene: ")
        .or_else(|| msg.strip_prefix("invalid physical scene: "))
        .unwrap_or(&msg);
    PyValueError::new_err(format!("invalid {what}: {msg}"))
}

/// The flat Python form of a scene: `Scene`'s serde fields with the fields
/// of `load`'s variants (`delta, gamma` or `force, center`) in its place.
struct Flat {
    /// Top-level serde fields.
    top: Vec<&'static str>,
    /// The tagged field (`load`) and its variants with their fields.
    load: &'static str,
    variants: Vec<(&'static str, Vec<&'static str>)>,
}

impl Flat {
    fn get() -> &'static Flat {
        static FLAT: std::sync::OnceLock<Flat> = std::sync::OnceLock::new();
        FLAT.get_or_init(|| {
            let top = fields_of::<Scene>();
            let variants = variants_of::<Load>();
            let load = top.iter().copied().find(|f| *f == "load").unwrap_or("load");
            Flat {
                top,
                load,
                variants,
            }
        })
    }

    /// Every name of the flat form, in order.
    fn names(&self) -> Vec<&'static str> {
        let mut out = Vec::new();
        for f in &self.top {
            if *f == self.load {
                for (_, fs) in &self.variants {
                    for x in fs {
                        if !out.contains(x) {
                            out.push(*x);
                        }
                    }
                }
            } else {
                out.push(f);
            }
        }
        out
    }

    /// The flat form of `scene`: the fields of the load's other variants are None.
    fn of<'py>(&self, py: Python<'py>, scene: &Scene) -> PyResult<Bound<'py, PyDict>> {
        let form = to_form(py, scene)?;
        let out = PyDict::new(py);
        for name in self.names() {
            out.set_item(name, py.None())?;
        }
        for (k, v) in form.iter() {
            let k: String = k.extract()?;
            if k == self.load {
                let load = v.cast_into::<PyDict>()?;
                for (_, inner) in load.iter() {
                    out.update(inner.cast_into::<PyDict>()?.as_mapping())?;
                }
            } else {
                out.set_item(k, v)?;
            }
        }
        Ok(out)
    }

    /// The Rust serde form from the flat keywords `kw` over the defaults:
    /// the load is the last variant one of whose fields is given (not None),
    /// else the default scene's. Dict values are refused unless `dicts`
    /// (they come from a file; objects such as a `Punch` come from code).
    fn form<'py>(
        &self,
        py: Python<'py>,
        kw: Option<&Bound<'py, PyDict>>,
        dicts: bool,
    ) -> PyResult<Bound<'py, PyDict>> {
        let base = to_form(py, &Scene::default())?;
        let default_load = base
            .get_item(self.load)?
            .ok_or_else(|| PyValueError::new_err("no default load"))?
            .cast_into::<PyDict>()?;
        base.del_item(self.load)?;
        let names = self.names();
        let given = PyDict::new(py);
        if let Some(kw) = kw {
            for (k, v) in kw.iter() {
                let key: String = k.extract()?;
                if !dicts && v.is_instance_of::<PyDict>() {
                    return Err(PyTypeError::new_err(format!(
                        "{key} must be a wedgecontact object (e.g. a Punch) or None, got dict"
                    )));
                }
                if key == self.load {
                    base.set_item(self.load, v)?;
                } else if self.top.contains(&key.as_str()) {
                    base.set_item(&key, v)?;
                } else if names.contains(&key.as_str()) {
                    given.set_item(&key, v)?;
                } else if dicts {
                    return Err(PyValueError::new_err(format!(
                        "unknown key `{key}` (known: {})",
                        names.join(", ")
                    )));
                } else {
                    return Err(unexpected("Scene", &key, &names));
                }
            }
        }
        if base.contains(self.load)? {
            return Ok(base);
        }
        let chosen = self.variants.iter().rev().find(|(_, fs)| {
            fs.iter()
                .any(|f| matches!(given.get_item(f), Ok(Some(v)) if !v.is_none()))
        });
        let load = PyDict::new(py);
        let inner = PyDict::new(py);
        let tag = match chosen {
            Some((tag, _)) => *tag,
            None => {
                let (tag, _) = self.variants[0];
                tag
            }
        };
        if let Some(d) = default_load.get_item(tag)? {
            inner.update(d.cast_into::<PyDict>()?.as_mapping())?;
        }
        let fields = &self
            .variants
            .iter()
            .find(|(t, _)| *t == tag)
            .map(|(_, f)| f.clone())
            .unwrap_or_default();
        for f in fields {
            if let Some(v) = given.get_item(f)? {
                if !v.is_none() {
                    inner.set_item(f, v)?;
                }
            }
        }
        // A required field of the chosen variant left out: name what was given.
        let probe = PyDict::new(py);
        probe.set_item(tag, inner.copy()?)?;
        if let Err(e) = from_form::<Load>(probe.as_any(), "load") {
            let with = fields.iter().find(|f| inner.contains(f).unwrap_or(false));
            let missing = fields.iter().find(|f| !inner.contains(f).unwrap_or(true));
            let is_missing = e.to_string().contains("missing key");
            if let (true, Some(w), Some(m)) = (is_missing, with, missing) {
                return Err(PyValueError::new_err(format!(
                    "invalid {w}: it needs {m} (pass {m} too)"
                )));
            }
            return Err(e);
        }
        load.set_item(tag, inner)?;
        base.set_item(self.load, load)?;
        Ok(base)
    }
}

/// A validated contact scene (`wedgecontact.Scene` derives from it): built
/// from keyword arguments through the serde form of `solver::Scene`.
#[pyclass(name = "Scene", module = "wedgecontact._core", frozen, subclass)]
pub struct PyScene {
    pub(crate) inner: Scene,
    /// The flat form, built once (the scene is frozen).
    flat: PyOnceLock<Py<PyDict>>,
}

impl PyScene {
    pub(crate) fn wrap(inner: Scene) -> Self {
        PyScene {
            inner,
            flat: PyOnceLock::new(),
        }
    }

    fn flat<'py>(&self, py: Python<'py>) -> PyResult<&Bound<'py, PyDict>> {
        let d = self.flat.get_or_try_init(py, || {
            Ok::<_, PyErr>(Flat::get().of(py, &self.inner)?.unbind())
        })?;
        Ok(d.bind(py))
    }

    /// Validate (GIL released, panics caught) and wrap.
    pub(crate) fn validated(py: Python<'_>, inner: Scene) -> PyResult<Self> {
        py.detach(|| no_panic(|| inner.validate()))
            .map_err(panic_err)?
            .map_err(|e| solver_err(py, e))?;
        Ok(PyScene::wrap(inner))
    }

    /// An instance of `cls` (a subclass) holding `inner`.
    pub(crate) fn of_class<'py>(
        cls: &Bound<'py, PyAny>,
        inner: Scene,
    ) -> PyResult<Bound<'py, PyAny>> {
        let py = cls.py();
        let kw = PyDict::new(py);
        kw.set_item("_form", PyScene::wrap(inner))?;
        cls.call((), Some(&kw))
    }
}

#[pymethods]
impl PyScene {
    /// A scene from keyword arguments (the flat form: `delta, gamma` or
    /// `force, center` for the load); missing ones take `Scene::default`'s
    /// values. `_form`: a scene to copy.
    #[new]
    #[pyo3(signature = (*, _form = None, **kwargs))]
    fn new(
        py: Python<'_>,
        _form: Option<PyRef<'_, PyScene>>,
        kwargs: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Self> {
        if let Some(s) = _form {
            return Ok(PyScene::wrap(s.inner.clone()));
        }
        let form = Flat::get().form(py, kwargs, false)?;
        Self::validated(py, from_form(form.as_any(), "scene")?)
    }

    /// The names of the flat form (constructor keywords and attributes).
    #[classattr]
    fn fields() -> Vec<&'static str> {
        Flat::get().names()
    }

    fn __getattr__<'py>(&self, py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyAny>> {
        self.flat(py)?
            .get_item(name)?
            .ok_or_else(|| no_attr("Scene", name))
    }

    /// The paper's letter: "A", "B" or "C".
    #[getter]
    fn problem(&self) -> String {
        self.inner.face.letter().to_string()
    }

    /// True when the force is given (`delta` is then an unknown).
    #[getter]
    fn force_control(&self) -> bool {
        matches!(self.inner.load, Load::Force { .. })
    }

    /// The flat form as a dict (`lam = inf` a float; `punch` left out when None).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = self.flat(py)?.copy()?;
        if self.inner.punch.is_none() {
            d.del_item("punch")?;
        }
        Ok(d)
    }

    /// The Rust crate's serde JSON (`{"face": ..., "load": {"displacement":
    /// {"delta": ..., "gamma": ...}}}`; `lam = inf` as `"inf"`).
    fn to_json(&self) -> PyResult<String> {
        serde_json::to_string(&self.inner).map_err(|e| PyValueError::new_err(e.to_string()))
    }

    /// Inverse of `to_json` (missing fields take their defaults); also reads
    /// the flat form of `to_dict`.
    #[classmethod]
    fn from_json<'py>(cls: &Bound<'py, PyType>, s: &str) -> PyResult<Bound<'py, PyAny>> {
        let py = cls.py();
        let v: serde_json::Value = serde_json::from_str(s)
            .map_err(|e| PyValueError::new_err(format!("invalid scene JSON: {e}")))?;
        if !v.is_object() {
            return Err(PyValueError::new_err(
                "invalid scene JSON: expected an object",
            ));
        }
        let d = pythonize::pythonize(py, &v)?;
        Self::from_dict(cls, &d).map_err(|e| in_file(py, e, "scene JSON"))
    }

    /// From a dict: the Rust serde form (with `load`) or the flat form.
    #[classmethod]
    fn from_dict<'py>(
        cls: &Bound<'py, PyType>,
        d: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let py = cls.py();
        let d = d
            .cast::<PyDict>()
            .map_err(|_| PyValueError::new_err("invalid scene: expected an object"))?;
        let form = Flat::get().form(py, Some(d), true)?;
        let inner = Self::validated(py, from_form(form.as_any(), "scene")?)?.inner;
        PyScene::of_class(cls.as_any(), inner)
    }

    /// A copy with some fields changed (validated again).
    #[pyo3(signature = (**changes))]
    fn replace<'py>(
        slf: &Bound<'py, Self>,
        changes: Option<&Bound<'py, PyDict>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let py = slf.py();
        let d = Flat::get().of(py, &slf.get().inner)?;
        // The load's unset fields stay unset: the changes pick the variant.
        for name in Flat::get().names() {
            if d.get_item(name)?.is_some_and(|v| v.is_none()) {
                d.del_item(name)?;
            }
        }
        if let Some(c) = changes {
            d.update(c.as_mapping())?;
        }
        // Values read back from the form (a punch as its dict) are allowed.
        let form = Flat::get().form(py, Some(&d), true)?;
        if let Some(c) = changes {
            for (k, v) in c.iter() {
                if v.is_instance_of::<PyDict>() {
                    return Err(PyTypeError::new_err(format!(
                        "{k} must be a wedgecontact object (e.g. a Punch) or None, got dict"
                    )));
                }
            }
        }
        let inner = Self::validated(py, from_form(form.as_any(), "scene")?)?.inner;
        PyScene::of_class(slf.get_type().as_any(), inner)
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other
            .cast::<PyScene>()
            .is_ok_and(|o| o.get().inner == self.inner)
    }

    fn __hash__(&self) -> PyResult<u64> {
        Ok(hash_of_json(&self.to_json()?))
    }

    fn __repr__(slf: &Bound<'_, Self>) -> PyResult<String> {
        let d = slf.get().to_dict(slf.py())?;
        repr_of_dict(&slf.get_type().name()?.to_string(), &d, false)
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<(Bound<'py, PyAny>, (String,))> {
        Ok((
            slf.get_type().getattr("from_json")?,
            (slf.get().to_json()?,),
        ))
    }
}

/// A converged solution (`wedgecontact.Solution` derives from it): every
/// serde field of `solver::Solution` as an attribute, the grids as read-only
/// numpy arrays (`pressure[j, i]` at `(x[i], y[j])`), built once.
#[pyclass(name = "Solution", module = "wedgecontact._core", frozen, subclass)]
pub struct PySolution {
    pub(crate) inner: Solution,
    attrs: PyOnceLock<Py<PyDict>>,
}

impl PySolution {
    pub(crate) fn new(inner: Solution) -> Self {
        PySolution {
            inner,
            attrs: PyOnceLock::new(),
        }
    }

    fn attrs<'py>(&self, py: Python<'py>) -> PyResult<&Bound<'py, PyDict>> {
        let d = self.attrs.get_or_try_init(py, || -> PyResult<Py<PyDict>> {
            let s = &self.inner;
            let d = to_form(py, s)?;
            let (nx, ny) = (s.x.len(), s.y.len());
            let frozen = |a: Bound<'py, PyAny>| -> PyResult<Bound<'py, PyAny>> {
                a.getattr("flags")?.setattr("writeable", false)?;
                Ok(a)
            };
            d.set_item("x", frozen(s.x.to_pyarray(py).into_any())?)?;
            d.set_item("y", frozen(s.y.to_pyarray(py).into_any())?)?;
            d.set_item("residuals", frozen(s.residuals.to_pyarray(py).into_any())?)?;
            let p = s.pressure.to_pyarray(py).reshape([ny, nx])?;
            d.set_item("pressure", frozen(p.into_any())?)?;
            let c = s.contact.to_pyarray(py).reshape([ny, nx])?;
            d.set_item("contact", frozen(c.into_any())?)?;
            let r = s.rectangle;
            d.set_item("rectangle", (r.x_lo, r.x_hi, -r.y_half, r.y_half))?;
            d.set_item("levels", PyList::new(py, s.levels.iter().copied())?)?;
            d.set_item("attempts", attempts(py, &s.attempts)?)?;
            Ok(d.unbind())
        })?;
        Ok(d.bind(py))
    }
}

#[pymethods]
impl PySolution {
    /// A copy of the native solution `raw` (for the Python class; `scene` is
    /// kept by it).
    #[new]
    #[pyo3(signature = (raw, scene = None))]
    fn py_new(raw: PyRef<'_, PySolution>, scene: Option<&Bound<'_, PyAny>>) -> Self {
        let _ = scene;
        PySolution::new(raw.inner.clone())
    }

    /// The field names, in the Rust order (the serde form's keys).
    #[getter]
    fn fields<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        PyTuple::new(py, self.attrs(py)?.keys())
    }

    fn __getattr__<'py>(&self, py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyAny>> {
        self.attrs(py)?
            .get_item(name)?
            .ok_or_else(|| no_attr("Solution", name))
    }

    /// Every field of the Rust `Solution` in its serde form (a dict).
    fn to_serde<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_py(py, &self.inner)
    }

    /// Semi-axes `(along x, along y)` of the contact set (resolution `h/2`).
    #[getter]
    fn contact_size(&self) -> (f64, f64) {
        let [a, b] = wedgecontact_solver::units::contact_size(&self.inner);
        (a, b)
    }

    /// Pressure at `(x[k], y[k])` over equal-length arrays (exact at nodes,
    /// bilinear between, 0 outside the rectangle).
    fn _pressure_at<'py>(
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

/// Solve `scene` with the options given by keyword (`SolveOptions`);
/// releases the GIL, and Ctrl-C raises KeyboardInterrupt.
#[pyfunction(name = "solve")]
#[pyo3(signature = (scene, **options))]
pub fn py_solve(
    py: Python<'_>,
    scene: &PyScene,
    options: Option<&Bound<'_, PyDict>>,
) -> PyResult<PySolution> {
    let opts = crate::options::from_kwargs(options)?;
    let scene = scene.inner.clone();
    let result = run_cancellable(py, move |cancel| {
        let opts = SolveOptions {
            cancel: Some(cancel),
            ..opts
        };
        solve(&scene, &opts)
    })?;
    match result {
        Ok(inner) => Ok(PySolution::new(inner)),
        Err(e) => Err(solver_err(py, e)),
    }
}

/// Bytes a solve needs on its finest grid: `operator_bytes(scene, h, **options)`
/// (the `K_*` part in its form, built into the process cache where the
/// kernel's proxy may hold, `C_R` and the iteration's working set), or
/// `operator_bytes(nx, ny)`, the least a grid of `nx x ny` nodes needs.
#[pyfunction(name = "operator_bytes")]
#[pyo3(signature = (scene_or_nx, h_or_ny, **options))]
pub fn py_operator_bytes(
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

/// Solve `scenes` in order, each warm-started from the previous one when
/// `warm` (`wedgecontact_solver::curve`): the solutions before the first
/// failure, and that failure as an exception object (None when all solved).
#[pyfunction(name = "curve")]
#[pyo3(signature = (scenes, warm = true, **options))]
pub fn py_curve(
    py: Python<'_>,
    scenes: Vec<PyRef<'_, PyScene>>,
    warm: bool,
    options: Option<&Bound<'_, PyDict>>,
) -> PyResult<(Vec<PySolution>, Py<PyAny>)> {
    let opts = crate::options::from_kwargs(options)?;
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
    Ok((sols.into_iter().map(PySolution::new).collect(), err))
}

/// Table 1 of the paper: one dict per row, ours beside the paper's.
#[pyfunction(name = "table1")]
#[pyo3(signature = (**options))]
pub fn py_table1<'py>(
    py: Python<'py>,
    options: Option<&Bound<'_, PyDict>>,
) -> PyResult<Bound<'py, PyList>> {
    let opts = crate::options::from_kwargs(options)?;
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

/// A punch shape's serde form (`{kind: {field: value}}`) checked by Rust's
/// `Profile` (kinds, fields, ranges): its canonical dict, or ValueError
/// (TypeError for a wrong type) naming the field.
#[pyfunction(name = "punch_form")]
pub fn py_punch_form<'py>(py: Python<'py>, d: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyDict>> {
    let p: Profile = from_form(d, "punch")?;
    p.validate().map_err(|e| solver_err(py, e))?;
    to_form(py, &p)
}
