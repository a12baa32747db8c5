//! Array conversions between numpy and Rust slices.

use numpy::{IntoPyArray, PyArray1, PyReadonlyArray1};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

/// A contiguous view of a 1-D float64 array, or a ValueError naming it.
pub fn slice<'a>(a: &'a PyReadonlyArray1<'_, f64>, name: &str) -> PyResult<&'a [f64]> {
    a.as_slice().map_err(|_| {
        PyValueError::new_err(format!("{name} must be a contiguous 1-D float64 array"))
    })
}

/// A Rust vector as a new 1-D numpy array.
pub fn to_numpy<'py>(py: Python<'py>, v: Vec<f64>) -> Bound<'py, PyArray1<f64>> {
    v.into_pyarray(py)
}

/// Check that all lengths agree (numpy broadcasting is done by the Python layer).
pub fn same_len(lens: &[(&str, usize)]) -> PyResult<()> {
    if let Some(&(n0, l0)) = lens.first() {
        for &(n, l) in &lens[1..] {
            if l != l0 {
                return Err(PyValueError::new_err(format!(
                    "length mismatch: {n0} has {l0} values but {n} has {l}"
                )));
            }
        }
    }
    Ok(())
}

/// A Rust value as Python objects through its serde form (structs as dicts,
/// unit enum variants as their serde names, `Vec`s as lists, NaN kept), so a
/// new serde field reaches Python without binding code.
pub fn to_py<'py, T: serde::Serialize>(py: Python<'py>, value: &T) -> PyResult<Bound<'py, PyAny>> {
    pythonize::pythonize(py, value).map_err(PyErr::from)
}

/// Hash of a frozen class by its JSON form (equal forms hash equal).
pub fn hash_of_json(json: &str) -> u64 {
    use std::hash::{Hash, Hasher};
    let mut h = std::collections::hash_map::DefaultHasher::new();
    json.hash(&mut h);
    h.finish()
}

/// `Name(key=value, ...)` from a class's serde dict; `None` values are left
/// out when `skip_none` (the optional keys a caller did not set).
pub fn repr_of_dict(
    name: &str,
    d: &Bound<'_, pyo3::types::PyDict>,
    skip_none: bool,
) -> PyResult<String> {
    let mut parts = Vec::new();
    for (k, v) in d.iter() {
        if !(skip_none && v.is_none()) {
            parts.push(format!("{}={}", k.str()?, v.repr()?));
        }
    }
    Ok(format!("{name}({})", parts.join(", ")))
}
