//! Bindings of `wedgecontact_solver::units`: a scene in SI units (read from
//! the same JSON as the Rust crate's serde form), its dimensionless scene,
//! and a solution in SI units. Conversions only.

use numpy::{PyArray1, PyReadonlyArray1};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use wedgecontact_solver::units::{contact_size, PhysicalScene, PhysicalSolution};

use crate::convert::{from_py, to_py};
use crate::solver::{points, solver_err, PyScene, PySolution};

/// A validated scene in SI units (native part of `wedgecontact.PhysicalScene`).
#[pyclass(name = "PhysicalScene", module = "wedgecontact._core", frozen)]
pub struct PyPhysicalScene {
    pub(crate) inner: PhysicalScene,
}

#[pymethods]
impl PyPhysicalScene {
    /// From the serde form as Python objects (keys `G, nu, R1, R2, a, A,
    /// beta, b, c, delta, P, gamma, H, face, alpha, punch`), validated;
    /// ValueError names a bad key.
    #[staticmethod]
    fn from_dict(py: Python<'_>, d: &Bound<'_, PyAny>) -> PyResult<Self> {
        Self::validated(py, from_py(d, "physical scene")?)
    }

    /// From the serde JSON (infinite lengths as `"inf"`), validated.
    #[staticmethod]
    fn from_json(py: Python<'_>, s: &str) -> PyResult<Self> {
        let inner = serde_json::from_str(s)
            .map_err(|e| PyValueError::new_err(format!("invalid physical scene: {e}")))?;
        Self::validated(py, inner)
    }

    /// The physical scene of `scene` for shear modulus `G` (Pa) and length scale `b` (m).
    #[staticmethod]
    #[pyo3(name = "from_scene")]
    fn py_from_scene(py: Python<'_>, scene: &PyScene, g: f64, b: f64) -> PyResult<Self> {
        let inner = PhysicalScene::from_scene(&scene.inner, g, b).map_err(|e| solver_err(py, e))?;
        Ok(PyPhysicalScene { inner })
    }

    /// The serde JSON (infinite lengths as `"inf"`).
    fn to_json(&self) -> PyResult<String> {
        serde_json::to_string(&self.inner).map_err(|e| PyValueError::new_err(e.to_string()))
    }

    /// `G / (1 - nu)`, Pa.
    #[getter]
    fn theta(&self) -> f64 {
        self.inner.theta()
    }

    /// The dimensionless scene (spec section 4).
    fn to_scene(&self, py: Python<'_>) -> PyResult<PyScene> {
        let inner = self.inner.to_scene().map_err(|e| solver_err(py, e))?;
        Ok(PyScene { inner })
    }

    /// A solution of this scene's dimensionless scene in SI units.
    fn solution_to_si(&self, sol: &PySolution) -> PyPhysicalSolution {
        PyPhysicalSolution {
            inner: self.inner.solution_to_si(&sol.inner),
        }
    }

    fn __repr__(&self) -> String {
        format!("{:?}", self.inner)
    }
}

impl PyPhysicalScene {
    fn validated(py: Python<'_>, inner: PhysicalScene) -> PyResult<Self> {
        inner.validate().map_err(|e| solver_err(py, e))?;
        inner.to_scene().map_err(|e| solver_err(py, e))?;
        Ok(PyPhysicalScene { inner })
    }
}

/// A solution in SI units (native part of `wedgecontact.PhysicalSolution`).
#[pyclass(name = "PhysicalSolution", module = "wedgecontact._core", frozen)]
pub struct PyPhysicalSolution {
    inner: PhysicalSolution,
}

#[pymethods]
impl PyPhysicalSolution {
    /// The SI fields in their serde form (a dict; the dimensionless solution
    /// is left out: Python keeps it as a `Solution`).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let d = to_py(py, &self.inner)?;
        d.del_item("dimensionless")?;
        Ok(d)
    }

    /// Position of the wedge's edge on `x`, m: 0, or `-inf` for the half-space.
    #[getter]
    fn edge(&self) -> f64 {
        self.inner.edge()
    }

    /// Pressure (Pa) at `(x[k], y[k])` in metres (`x` as the solution's).
    fn pressure_at<'py>(
        &self,
        py: Python<'py>,
        x: PyReadonlyArray1<'py, f64>,
        y: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        points(py, &x, &y, |a, b| self.inner.pressure_at(a, b))
    }
}

/// Semi-axes of the contact set along x and y (dimensionless).
#[pyfunction(name = "contact_size")]
pub fn py_contact_size(sol: &PySolution) -> (f64, f64) {
    let [a, b] = contact_size(&sol.inner);
    (a, b)
}

/// Add this module's names to `_core`.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyPhysicalScene>()?;
    m.add_class::<PyPhysicalSolution>()?;
    m.add_function(wrap_pyfunction!(py_contact_size, m)?)?;
    Ok(())
}
