//! The Rust enums of the public API as Python enums (`wedgecontact.Face`,
//! `Method`, `Domain`). Arguments take either the enum or its name as a
//! string (the names of the Python API before the enums, still accepted).

use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use wedgecontact_kernel::wedge::Face;
use wedgecontact_solver::{Domain, Method};

/// Condition on the face `phi = 0` of the wedge (Problem A, B, C).
#[pyclass(name = "Face", module = "wedgecontact._core", eq, frozen, hash)]
#[derive(Clone, Copy, PartialEq, Eq, Hash)]
pub enum PyFace {
    /// Problem A: sliding support.
    #[pyo3(name = "SLIDING")]
    Sliding,
    /// Problem B: clamped.
    #[pyo3(name = "CLAMPED")]
    Clamped,
    /// Problem C: free of load.
    #[pyo3(name = "FREE")]
    Free,
}

/// The iteration (`"auto"` picks by the contraction estimate, with fallback).
#[pyclass(name = "Method", module = "wedgecontact._core", eq, frozen, hash)]
#[derive(Clone, Copy, PartialEq, Eq, Hash)]
pub enum PyMethod {
    /// The solver's choice.
    #[pyo3(name = "AUTO")]
    Auto,
    /// Successive approximations.
    #[pyo3(name = "PICARD")]
    Picard,
    /// Newton (active-set Newton for a bare wedge).
    #[pyo3(name = "NEWTON")]
    Newton,
}

/// The computational rectangle: chosen from the scene, or the paper's `S`.
#[pyclass(name = "Domain", module = "wedgecontact._core", eq, frozen, hash)]
#[derive(Clone, Copy, PartialEq, Eq, Hash)]
pub enum PyDomain {
    /// Holds `S0 = {g > 0}`, grows when needed.
    #[pyo3(name = "AUTO")]
    Auto,
    /// The paper's `S = {|x| <= eps, |y| <= 1}`.
    #[pyo3(name = "FIXED")]
    Fixed,
}

impl From<PyFace> for Face {
    fn from(f: PyFace) -> Face {
        match f {
            PyFace::Sliding => Face::Sliding,
            PyFace::Clamped => Face::Clamped,
            PyFace::Free => Face::Free,
        }
    }
}

impl From<PyMethod> for Method {
    fn from(m: PyMethod) -> Method {
        match m {
            PyMethod::Auto => Method::Auto,
            PyMethod::Picard => Method::Picard,
            PyMethod::Newton => Method::Newton,
        }
    }
}

impl From<PyDomain> for Domain {
    fn from(d: PyDomain) -> Domain {
        match d {
            PyDomain::Auto => Domain::Auto,
            PyDomain::Fixed => Domain::Fixed,
        }
    }
}

#[pymethods]
impl PyFace {
    /// Every serde name.
    #[classattr]
    fn names() -> Vec<String> {
        [PyFace::Sliding, PyFace::Clamped, PyFace::Free]
            .map(|f| f.value())
            .to_vec()
    }

    /// The serde name: `"sliding"`, `"clamped"` or `"free"`.
    #[getter]
    fn value(&self) -> String {
        Face::from(*self).to_string()
    }
    fn __str__(&self) -> String {
        self.value()
    }
}

#[pymethods]
impl PyMethod {
    /// Every name (the CLI's `--method` choices).
    #[classattr]
    fn names() -> Vec<&'static str> {
        [PyMethod::Auto, PyMethod::Picard, PyMethod::Newton]
            .map(|m| m.value())
            .to_vec()
    }

    /// The serde name: `"auto"`, `"picard"` or `"newton"`.
    #[getter]
    fn value(&self) -> &'static str {
        match self {
            PyMethod::Auto => "auto",
            PyMethod::Picard => "picard",
            PyMethod::Newton => "newton",
        }
    }
    fn __str__(&self) -> &'static str {
        self.value()
    }
}

#[pymethods]
impl PyDomain {
    /// Every name (the CLI's `--domain` choices).
    #[classattr]
    fn names() -> Vec<&'static str> {
        [PyDomain::Auto, PyDomain::Fixed]
            .map(|d| d.value())
            .to_vec()
    }

    /// The name: `"auto"` or `"fixed"`.
    #[getter]
    fn value(&self) -> &'static str {
        match self {
            PyDomain::Auto => "auto",
            PyDomain::Fixed => "fixed",
        }
    }
    fn __str__(&self) -> &'static str {
        self.value()
    }
}

/// An enum argument: the pyclass enum, or its name as a string (parsed by
/// the Rust `FromStr`, whose error names the valid values).
fn arg<E, R>(obj: &Bound<'_, PyAny>, what: &str, valid: &str) -> PyResult<R>
where
    E: Copy + Into<R> + Sync + pyo3::PyClass<Frozen = pyo3::pyclass::boolean_struct::True>,
    R: std::str::FromStr,
{
    if let Ok(e) = obj.cast::<E>() {
        return Ok((*e.get()).into());
    }
    let Ok(s) = obj.extract::<String>() else {
        return Err(PyTypeError::new_err(format!(
            "{what} must be a wedgecontact.{} or a str, got {}",
            E::NAME,
            obj.get_type().name()?
        )));
    };
    s.parse::<R>().map_err(|_| {
        PyValueError::new_err(format!("invalid {what} = {s:?}: must be one of {valid}"))
    })
}

/// A `face=` argument.
pub fn face_arg(obj: &Bound<'_, PyAny>) -> PyResult<Face> {
    arg::<PyFace, Face>(
        obj,
        "face",
        "\"sliding\" (or \"A\"), \"clamped\" (\"B\"), \"free\" (\"C\")",
    )
}

/// A `method=` argument.
pub fn method_arg(obj: &Bound<'_, PyAny>) -> PyResult<Method> {
    arg::<PyMethod, Method>(obj, "method", "\"auto\", \"picard\", \"newton\"")
}

/// A `domain=` argument.
pub fn domain_arg(obj: &Bound<'_, PyAny>) -> PyResult<Domain> {
    arg::<PyDomain, Domain>(obj, "domain", "\"auto\", \"fixed\"")
}

/// Add the enums to `_core`.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyFace>()?;
    m.add_class::<PyMethod>()?;
    m.add_class::<PyDomain>()?;
    Ok(())
}
