//! The options of a solve from Python: keyword arguments through the serde
//! form of `SolveOptions`, whose defaults are Rust's.

use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use wedgecontact_solver::{Par, SolveOptions};

use crate::enums::{domain_arg, method_arg};
use crate::schema::{fields_of, from_form, no_attr, to_form};

/// `SolveOptions` from keyword arguments (unknown ones refused; the enums as
/// their pyclass or name; `None` for a default), on all threads with the
/// process's kernel cache.
pub fn from_kwargs(kwargs: Option<&Bound<'_, PyDict>>) -> PyResult<SolveOptions> {
    from_kwargs_over(&SolveOptions::default(), kwargs)
}

/// As [`from_kwargs`], each option not given taken from `base` (the fit's
/// defaults differ from a solve's).
pub fn from_kwargs_over(
    base: &SolveOptions,
    kwargs: Option<&Bound<'_, PyDict>>,
) -> PyResult<SolveOptions> {
    let mut opts = match kwargs {
        None => base.clone(),
        Some(k) => {
            let d = k.copy()?;
            // The enums take their pyclass or a name, with errors naming the valid values.
            let method = match d.get_item("method")? {
                Some(m) if !m.is_none() => Some(method_arg(&m)?),
                _ => None,
            };
            let domain = match d.get_item("domain")? {
                Some(v) if !v.is_none() => Some(domain_arg(&v)?),
                _ => None,
            };
            for key in ["method", "domain"] {
                if d.contains(key)? {
                    d.del_item(key)?;
                }
            }
            for (k, v) in d.copy()?.iter() {
                if v.is_none() {
                    d.del_item(k)?;
                }
            }
            if let Some(v) = d.get_item("max_iter")? {
                if v.is_instance_of::<pyo3::types::PyBool>() {
                    return Err(PyTypeError::new_err("max_iter must be an int, got bool"));
                }
                if let Ok(n) = v.extract::<i64>() {
                    if n < 1 {
                        return Err(PyValueError::new_err(format!(
                            "invalid max_iter = {n}: must be >= 1"
                        )));
                    }
                }
            }
            // The base's serde form, overridden by the keywords given.
            let form = to_form(k.py(), base)?;
            form.update(d.as_mapping())?;
            let mut o: SolveOptions = from_form(form.as_any(), "solve options")?;
            if let Some(m) = method {
                o.method = m;
            }
            if let Some(dm) = domain {
                o.domain = dm;
            }
            o
        }
    };
    opts.par = Par::Rayon;
    opts.cache = crate::cache::DEFAULT.clone();
    Ok(opts)
}

/// The options of a solve (the serde fields of Rust's `SolveOptions`) with
/// their defaults: `SolveOptions().tol` is the default tolerance.
#[pyclass(name = "SolveOptions", module = "wedgecontact._core", frozen)]
pub struct PySolveOptions {
    pub(crate) inner: SolveOptions,
}

#[pymethods]
impl PySolveOptions {
    #[new]
    #[pyo3(signature = (**kwargs))]
    fn new(kwargs: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        Ok(PySolveOptions {
            inner: from_kwargs(kwargs)?,
        })
    }

    /// The option names, in the Rust order.
    #[classattr]
    fn fields() -> Vec<&'static str> {
        fields_of::<SolveOptions>()
    }

    fn __getattr__<'py>(&self, py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyAny>> {
        to_form(py, &self.inner)?
            .get_item(name)?
            .ok_or_else(|| no_attr("SolveOptions", name))
    }

    /// The options as a dict (the serde form).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        to_form(py, &self.inner)
    }

    fn __repr__(slf: &Bound<'_, Self>) -> PyResult<String> {
        let d = slf.get().to_dict(slf.py())?;
        let mut parts = Vec::new();
        for (k, v) in d.iter() {
            parts.push(format!("{}={}", k.str()?, v.repr()?));
        }
        Ok(format!("SolveOptions({})", parts.join(", ")))
    }
}
