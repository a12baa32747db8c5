//! Binding of `wedgecontact_kernel::wedge::Wedge`.

use numpy::{PyArray1, PyReadonlyArray1};
use pyo3::prelude::*;
use wedgecontact_kernel::wedge::{Face, Wedge, WedgeOptions};
use wedgecontact_kernel::Par;

use crate::convert::{same_len, slice, to_numpy};
use crate::enums::face_arg;
use crate::errors::run_detached;

/// An elastic wedge (native part); the Python class `wedgecontact.Wedge` wraps it
/// and adds numpy broadcasting.
#[pyclass(name = "Wedge", module = "wedgecontact._core", frozen)]
pub struct PyWedge {
    inner: Wedge,
}

#[pymethods]
impl PyWedge {
    #[new]
    #[pyo3(signature = (alpha, nu = 0.3, face = None, tol = None))]
    fn new(
        py: Python<'_>,
        alpha: f64,
        nu: f64,
        face: Option<&Bound<'_, PyAny>>,
        tol: Option<f64>,
    ) -> PyResult<Self> {
        let face = face.map_or(Ok(Face::Sliding), face_arg)?;
        let options = WedgeOptions {
            tol: tol.unwrap_or(WedgeOptions::default().tol),
        };
        let inner = run_detached(py, || Wedge::with_options(alpha, nu, face, options))?;
        Ok(PyWedge { inner })
    }

    /// Aperture alpha in radians.
    #[getter]
    fn alpha(&self) -> f64 {
        self.inner.alpha()
    }

    /// Poisson ratio.
    #[getter]
    fn nu(&self) -> f64 {
        self.inner.nu()
    }

    /// Condition on the face phi = 0: "sliding", "clamped" or "free".
    #[getter]
    fn face(&self) -> String {
        self.inner.face().to_string()
    }

    /// The paper's letter of the problem: "A", "B" or "C".
    #[getter]
    fn problem(&self) -> String {
        self.inner.face().letter().to_string()
    }

    /// Kernel accuracy target `tol` (absolute, relative to 1/(r + x)).
    #[getter]
    fn tol(&self) -> f64 {
        self.inner.options().tol
    }

    /// K_* at (r[i], x[i], dz[i]) over equal-length contiguous float64 arrays.
    fn k_star<'py>(
        &self,
        py: Python<'py>,
        r: PyReadonlyArray1<'py, f64>,
        x: PyReadonlyArray1<'py, f64>,
        dz: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        self.batch(py, &r, &x, &dz, Wedge::k_star_batch)
    }

    /// K_* at every (r[a], x[b], dz[l]) of three contiguous float64 arrays, flat
    /// at (a * len(x) + b) * len(dz) + l (the tabulated grid path).
    fn k_star_grid<'py>(
        &self,
        py: Python<'py>,
        r: PyReadonlyArray1<'py, f64>,
        x: PyReadonlyArray1<'py, f64>,
        dz: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let (r, x, dz) = (slice(&r, "r")?, slice(&x, "x")?, slice(&dz, "dz")?);
        let w = &self.inner;
        let out = run_detached(py, || w.k_star_outer(r, x, dz, Par::Rayon))?;
        Ok(to_numpy(py, out))
    }

    /// The full kernel 1/R + K_* at (r[i], x[i], dz[i]) over equal-length arrays.
    fn green<'py>(
        &self,
        py: Python<'py>,
        r: PyReadonlyArray1<'py, f64>,
        x: PyReadonlyArray1<'py, f64>,
        dz: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        self.batch(py, &r, &x, &dz, Wedge::green_batch)
    }

    fn __repr__(&self) -> String {
        format!(
            "Wedge(alpha={:?}, nu={:?}, face={:?})",
            self.inner.alpha(),
            self.inner.nu(),
            self.inner.face().to_string()
        )
    }
}

/// One batched kernel evaluation (`k_star_batch` or `green_batch`) over three
/// equal-length arrays, with the GIL released.
type BatchFn = fn(&Wedge, &[f64], &[f64], &[f64], Par) -> wedgecontact_kernel::Result<Vec<f64>>;

impl PyWedge {
    fn batch<'py>(
        &self,
        py: Python<'py>,
        r: &PyReadonlyArray1<'py, f64>,
        x: &PyReadonlyArray1<'py, f64>,
        dz: &PyReadonlyArray1<'py, f64>,
        f: BatchFn,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let (r_s, x_s, dz_s) = (slice(r, "r")?, slice(x, "x")?, slice(dz, "dz")?);
        same_len(&[("r", r_s.len()), ("x", x_s.len()), ("dz", dz_s.len())])?;
        let w = &self.inner;
        let out = run_detached(py, || f(w, r_s, x_s, dz_s, Par::Rayon))?;
        Ok(to_numpy(py, out))
    }
}
