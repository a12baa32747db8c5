//! The exceptions of wedgecontact, defined here (re-exported by the Python
//! package), and the mapping of Rust errors and panics onto them.

use std::panic::{catch_unwind, AssertUnwindSafe};

use pyo3::create_exception;
use pyo3::exceptions::{PyRuntimeError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyTuple};
use wedgecontact_kernel::KernelError;
use wedgecontact_solver::method::Attempt;

use crate::schema::{fields_of, from_form, to_form};

/// One run of an iteration on one grid (Rust `method::Attempt`): its serde
/// fields as attributes (`method, termination, iterations, residual,
/// contraction, h`); built from them positionally or by keyword.
#[pyclass(name = "Attempt", module = "wedgecontact._core", frozen, eq)]
#[derive(Clone, PartialEq)]
pub struct PyAttempt {
    pub(crate) inner: Attempt,
}

#[pymethods]
impl PyAttempt {
    #[new]
    #[pyo3(signature = (*args, **kwargs))]
    fn new(
        py: Python<'_>,
        args: &Bound<'_, PyTuple>,
        kwargs: Option<&Bound<'_, pyo3::types::PyDict>>,
    ) -> PyResult<Self> {
        let d = pyo3::types::PyDict::new(py);
        for (name, v) in fields_of::<Attempt>().iter().zip(args.iter()) {
            d.set_item(name, v)?;
        }
        if let Some(kw) = kwargs {
            d.update(kw.as_mapping())?;
        }
        Ok(PyAttempt {
            inner: from_form(d.as_any(), "attempt")?,
        })
    }

    /// The serde field names.
    #[classattr]
    fn fields() -> Vec<&'static str> {
        fields_of::<Attempt>()
    }

    /// The last relative residual (infinity when it was not finite).
    #[getter]
    fn residual(&self) -> f64 {
        self.inner.residual
    }

    fn __getattr__<'py>(&self, py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyAny>> {
        let d = to_form(py, &self.inner)?;
        d.get_item(name)?.ok_or_else(|| {
            pyo3::exceptions::PyAttributeError::new_err(format!(
                "Attempt has no attribute {name:?}"
            ))
        })
    }

    /// The serde form as a dict.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        Ok(to_form(py, &self.inner)?.into_any())
    }

    fn __str__(&self) -> String {
        self.inner.to_string()
    }

    fn __repr__(&self) -> String {
        format!("Attempt({})", self.inner)
    }

    fn __reduce__<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<(Bound<'py, PyAny>, (Bound<'py, PyAny>,))> {
        let cls = py.get_type::<PyAttempt>().getattr("_from_dict")?;
        Ok((cls, (self.to_dict(py)?,)))
    }

    #[staticmethod]
    fn _from_dict(d: &Bound<'_, PyAny>) -> PyResult<Self> {
        Ok(PyAttempt {
            inner: from_form(d, "attempt")?,
        })
    }
}

/// Serde forms of attempts as a list of `Attempt`s.
pub fn attempts<'py>(py: Python<'py>, runs: &[Attempt]) -> PyResult<Bound<'py, PyList>> {
    PyList::new(py, runs.iter().map(|&inner| PyAttempt { inner }))
}

/// Attempts given from Python: `Attempt`s, or their serde dicts.
fn attempts_arg<'py>(py: Python<'py>, given: Option<&Bound<'py, PyAny>>) -> PyResult<Py<PyList>> {
    let out = PyList::empty(py);
    if let Some(g) = given {
        for a in g.try_iter()? {
            let a = a?;
            if a.cast::<PyAttempt>().is_ok() {
                out.append(a)?;
            } else {
                out.append(PyAttempt::_from_dict(&a)?)?;
            }
        }
    }
    Ok(out.unbind())
}

create_exception!(
    wedgecontact._core,
    ConvergenceError,
    PyRuntimeError,
    "The contact iteration did not converge.\n\nAttributes: method (the iteration that \
     failed), iterations, residual (relative, reached), hint (what to try instead), attempts \
     (every method run that led here, as Attempts; the last one failed)."
);
create_exception!(
    wedgecontact._core,
    ToleranceError,
    ConvergenceError,
    "The requested tol cannot be reached: the grid it needs (predicted from the error \
     estimate falling at the theoretical rate) exceeds the memory budget or the grid limit. \
     Raised before that grid is built, so within seconds of the start.\n\nAttributes: tol \
     (asked for), best (the finest solution computed, with its error_estimate; None after \
     unpickling), estimate (best.error_estimate, NaN without best), hint; method is \
     \"refinement\"."
);
create_exception!(
    wedgecontact._core,
    DomainError,
    PyValueError,
    "The contact reaches a side of the computational rectangle (it would be returned cut \
     off), or would reach the edge of the wedge. Raised with domain=\"fixed\" when the \
     paper's rectangle S is too small, and with domain=\"auto\" when a rectangle holding the \
     contact would reach the edge.\n\nAttributes: rectangle ((x_lo, x_hi, y_lo, y_hi) \
     solved on), side (\"x_lo\", \"x_hi\", \"y\" or \"edge\"), suggested_eps (an eps \
     whose rectangle would hold the contact; NaN when none can)."
);
create_exception!(
    wedgecontact._core,
    IdentifiabilityError,
    PyValueError,
    "The data do not determine the fitted coating parameters (too few points, a singular \
     J^T J, a coating too stiff to matter, a parameter at the end of its range).\n\n\
     Attributes: reason (why not), hint (what to do instead, e.g. fix beta with \
     fit=(\"compliance\",))."
);

/// Which exception an [`ExcMethod`] serves.
#[derive(Clone, Copy, PartialEq)]
enum Exc {
    Convergence,
    Tolerance,
    Domain,
    Identifiability,
}

/// `__init__` (the attributes from the arguments) or `__reduce__` of one of
/// the exceptions: a descriptor, so it binds to the instance like a method.
#[pyclass(module = "wedgecontact._core", frozen)]
struct ExcMethod {
    exc: Exc,
    reduce: bool,
    obj: Option<Py<PyAny>>,
}

#[pymethods]
impl ExcMethod {
    fn __get__(
        &self,
        py: Python<'_>,
        obj: Option<Py<PyAny>>,
        _owner: Option<Py<PyAny>>,
    ) -> ExcMethod {
        ExcMethod {
            exc: self.exc,
            reduce: self.reduce,
            obj: obj.map(|o| o.clone_ref(py)),
        }
    }

    #[pyo3(signature = (*args, **kwargs))]
    fn __call__<'py>(
        &self,
        py: Python<'py>,
        args: &Bound<'py, PyTuple>,
        kwargs: Option<&Bound<'py, PyDict>>,
    ) -> PyResult<Py<PyAny>> {
        let obj = self
            .obj
            .as_ref()
            .ok_or_else(|| PyTypeError::new_err("unbound exception method"))?
            .bind(py);
        if self.reduce {
            return reduce(obj);
        }
        init(obj, self.exc, args, kwargs)?;
        Ok(py.None())
    }
}

/// The names and defaults of an exception's arguments after `message`.
fn params(py: Python<'_>, exc: Exc) -> PyResult<Vec<(&'static str, Bound<'_, PyAny>)>> {
    let nan = || f64::NAN.into_pyobject(py).map(|v| v.into_any());
    let empty = || "".into_pyobject(py).map(|v| v.into_any());
    Ok(match exc {
        Exc::Convergence => vec![
            ("method", empty()?),
            ("iterations", 0usize.into_pyobject(py)?.into_any()),
            ("residual", nan()?),
            ("hint", empty()?),
            ("attempts", PyList::empty(py).into_any()),
        ],
        Exc::Tolerance => vec![
            ("tol", nan()?),
            ("best", py.None().into_bound(py)),
            ("hint", empty()?),
        ],
        Exc::Domain => vec![
            ("rectangle", PyTuple::new(py, [f64::NAN; 4])?.into_any()),
            ("side", empty()?),
            ("suggested_eps", nan()?),
        ],
        Exc::Identifiability => vec![("reason", empty()?), ("hint", empty()?)],
    })
}

fn init(
    obj: &Bound<'_, PyAny>,
    exc: Exc,
    args: &Bound<'_, PyTuple>,
    kwargs: Option<&Bound<'_, PyDict>>,
) -> PyResult<()> {
    let py = obj.py();
    let message = match args.get_item(0) {
        Ok(m) => m,
        Err(_) => match kwargs.and_then(|k| k.get_item("message").ok().flatten()) {
            Some(m) => m,
            None => "".into_pyobject(py)?.into_any(),
        },
    };
    obj.setattr("args", PyTuple::new(py, [&message])?)?;
    let ps = params(py, exc)?;
    if args.len() > ps.len() + 1 {
        return Err(PyTypeError::new_err(format!(
            "takes at most {} arguments ({} given)",
            ps.len() + 1,
            args.len()
        )));
    }
    for (i, (name, default)) in ps.into_iter().enumerate() {
        let v = match args.get_item(i + 1) {
            Ok(v) => v,
            Err(_) => match kwargs.and_then(|k| k.get_item(name).ok().flatten()) {
                Some(v) => v,
                None => default,
            },
        };
        let v = match name {
            "attempts" => attempts_arg(py, Some(&v))?.into_bound(py).into_any(),
            "rectangle" => {
                PyTuple::new(py, v.try_iter()?.collect::<PyResult<Vec<_>>>()?)?.into_any()
            }
            _ => v,
        };
        obj.setattr(name, v)?;
    }
    if exc == Exc::Tolerance {
        let estimate = estimate_of(&obj.getattr("best")?);
        obj.setattr("method", "refinement")?;
        obj.setattr("iterations", 0)?;
        obj.setattr("residual", estimate)?;
        obj.setattr("estimate", estimate)?;
        obj.setattr("attempts", PyList::empty(py))?;
    }
    Ok(())
}

/// `(type, (message,), state)`: the attributes travel in `state`; `best`
/// (a solution, which does not pickle) as None.
fn reduce(obj: &Bound<'_, PyAny>) -> PyResult<Py<PyAny>> {
    let py = obj.py();
    let state = obj.getattr("__dict__")?.cast_into::<PyDict>()?.copy()?;
    if state.contains("best")? {
        state.set_item("best", py.None())?;
    }
    let args = obj.getattr("args")?;
    Ok((obj.get_type(), args, state)
        .into_pyobject(py)?
        .into_any()
        .unbind())
}

fn estimate_of(best: &Bound<'_, PyAny>) -> f64 {
    if best.is_none() {
        return f64::NAN;
    }
    best.getattr("error_estimate")
        .and_then(|v| v.extract::<f64>())
        .unwrap_or(f64::NAN)
}

/// `ConvergenceError(message, method, iterations, residual, hint, attempts)`.
pub fn convergence_err(
    py: Python<'_>,
    message: String,
    method: String,
    iterations: usize,
    residual: f64,
    hint: String,
    runs: &[Attempt],
) -> PyErr {
    match attempts(py, runs) {
        Ok(a) => {
            ConvergenceError::new_err((message, method, iterations, residual, hint, a.unbind()))
        }
        Err(e) => e,
    }
}

/// `ToleranceError(message, tol, best, hint)`: `tol` cannot be reached;
/// `best` is the best solution so far.
pub fn tolerance_err(
    _py: Python<'_>,
    message: String,
    tol: f64,
    best: Py<PyAny>,
    hint: String,
) -> PyErr {
    ToleranceError::new_err((message, tol, best, hint))
}

/// `DomainError(message, rectangle, side, suggested_eps)`.
pub fn domain_err(
    _py: Python<'_>,
    message: String,
    rectangle: (f64, f64, f64, f64),
    side: &str,
    suggested_eps: f64,
) -> PyErr {
    DomainError::new_err((message, rectangle, side.to_string(), suggested_eps))
}

/// `IdentifiabilityError(message, reason, hint)`.
pub fn identifiability_err(
    _py: Python<'_>,
    message: String,
    reason: String,
    hint: String,
) -> PyErr {
    IdentifiabilityError::new_err((message, reason, hint))
}

/// A kernel error as the Python exception a user expects.
pub fn kernel_err(e: KernelError) -> PyErr {
    match e {
        KernelError::InvalidInput { .. }
        | KernelError::InvalidName { .. }
        | KernelError::LengthMismatch { .. } => PyValueError::new_err(e.to_string()),
        // A method of the kernel that failed (the Fredholm collocation): the
        // project's exception for a method that fails, not a bare RuntimeError.
        KernelError::Numerical(_) => ConvergenceError::new_err((
            e.to_string(),
            "kernel".to_string(),
            0usize,
            f64::NAN,
            "the wedge kernel's collocation failed; report the wedge (alpha, nu, face)".to_string(),
            Vec::<f64>::new(),
        )),
    }
}

/// Text of a panic payload.
fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        (*s).to_string()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "unknown panic".to_string()
    }
}

/// Run `f`, turning a panic into an `Err(String)` (never unwinding into Python).
pub fn no_panic<T>(f: impl FnOnce() -> T) -> Result<T, String> {
    catch_unwind(AssertUnwindSafe(f)).map_err(|p| panic_message(p.as_ref()))
}

/// The RuntimeError raised when Rust code panicked (a bug: please report it).
pub fn panic_err(msg: String) -> PyErr {
    PyRuntimeError::new_err(format!(
        "internal error in wedgecontact (Rust panic: {msg}); please report it"
    ))
}

/// Release the GIL, run `f` guarded against panics, map its kernel error.
pub fn run_detached<T, F>(py: Python<'_>, f: F) -> PyResult<T>
where
    F: FnOnce() -> Result<T, KernelError> + Send,
    T: Send,
{
    py.detach(|| no_panic(f))
        .map_err(panic_err)?
        .map_err(kernel_err)
}

/// Add the exceptions (with their `__init__` and `__reduce__`) and `Attempt` to `_core`.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add_class::<PyAttempt>()?;
    let types = [
        (py.get_type::<ConvergenceError>(), Exc::Convergence),
        (py.get_type::<ToleranceError>(), Exc::Tolerance),
        (py.get_type::<DomainError>(), Exc::Domain),
        (py.get_type::<IdentifiabilityError>(), Exc::Identifiability),
    ];
    for (t, exc) in types {
        for reduce in [false, true] {
            let name = if reduce { "__reduce__" } else { "__init__" };
            let method = ExcMethod {
                exc,
                reduce,
                obj: None,
            };
            t.setattr(name, Py::new(py, method)?)?;
        }
        m.add(t.name()?, t)?;
    }
    Ok(())
}
