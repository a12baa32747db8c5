//! Mapping of Rust errors and panics onto Python exceptions.

use std::panic::{catch_unwind, AssertUnwindSafe};

use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use wedgecontact_kernel::KernelError;

/// `wedgecontact.ConvergenceError(message, method, iterations, residual, hint, attempts)`
/// (`attempts`: the serde forms of the method runs),
/// defined in Python (`wedgecontact/_errors.py`) so that it pickles and has
/// documented attributes.
pub fn convergence_err(
    py: Python<'_>,
    message: String,
    method: String,
    iterations: usize,
    residual: f64,
    hint: String,
    attempts: Py<PyAny>,
) -> PyErr {
    let build = || -> PyResult<PyErr> {
        let cls = py
            .import("wedgecontact._errors")?
            .getattr("ConvergenceError")?;
        let value = cls.call1((
            message.clone(),
            method,
            iterations,
            residual,
            hint,
            attempts,
        ))?;
        Ok(PyErr::from_value(value))
    };
    build().unwrap_or_else(|_| PyRuntimeError::new_err(message))
}

/// `wedgecontact.ToleranceError(message, tol, best, hint)` (a
/// `ConvergenceError`, defined in `wedgecontact/_errors.py`): `tol` cannot be
/// reached; `best` is the best solution so far.
pub fn tolerance_err(
    py: Python<'_>,
    message: String,
    tol: f64,
    best: Py<PyAny>,
    hint: String,
) -> PyErr {
    let build = || -> PyResult<PyErr> {
        let cls = py
            .import("wedgecontact._errors")?
            .getattr("ToleranceError")?;
        let value = cls.call1((message.clone(), tol, best, hint))?;
        Ok(PyErr::from_value(value))
    };
    build().unwrap_or_else(|_| PyRuntimeError::new_err(message))
}

/// `wedgecontact.DomainError(message, rectangle, side, suggested_eps)`, a
/// ValueError defined in Python (`wedgecontact/_errors.py`).
pub fn domain_err(
    py: Python<'_>,
    message: String,
    rectangle: (f64, f64, f64, f64),
    side: &str,
    suggested_eps: f64,
) -> PyErr {
    let build = || -> PyResult<PyErr> {
        let cls = py.import("wedgecontact._errors")?.getattr("DomainError")?;
        let value = cls.call1((message.clone(), rectangle, side, suggested_eps))?;
        Ok(PyErr::from_value(value))
    };
    build().unwrap_or_else(|_| PyValueError::new_err(message))
}

/// A kernel error as the Python exception a user expects.
pub fn kernel_err(e: KernelError) -> PyErr {
    match e {
        KernelError::InvalidInput { .. }
        | KernelError::InvalidName { .. }
        | KernelError::LengthMismatch { .. } => PyValueError::new_err(e.to_string()),
        KernelError::Numerical(_) => PyRuntimeError::new_err(e.to_string()),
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
