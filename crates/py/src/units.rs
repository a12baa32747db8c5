//! Bindings of `wedgecontact_solver::units`: a scene in SI units (read from
//! the same JSON as the Rust crate's serde form), its dimensionless scene,
//! and a solution in SI units. Conversions only.

use numpy::{PyArray1, PyArrayMethods, PyReadonlyArray1, ToPyArray};
use pyo3::exceptions::{PyAttributeError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyDict, PyTuple, PyType};
use wedgecontact_solver::units::{PhysicalScene, PhysicalSolution};

use crate::convert::{hash_of_json, repr_of_dict, to_py};
use crate::schema::{fields_of, from_form, to_form, unexpected};
use crate::solver::{in_file, points, solver_err, PyScene, PySolution};

/// A validated scene in SI units (`wedgecontact.PhysicalScene` derives from
/// it): built from keyword arguments through the serde form of
/// `solver::units::PhysicalScene`, which gives the keys, defaults and ranges.
#[pyclass(
    name = "PhysicalScene",
    module = "wedgecontact._core",
    frozen,
    subclass
)]
pub struct PyPhysicalScene {
    pub(crate) inner: PhysicalScene,
    /// The fields as a dict, built once (the scene is frozen).
    form: PyOnceLock<Py<PyDict>>,
}

#[pymethods]
impl PyPhysicalScene {
    /// From keyword arguments (the serde keys: `G, a, b, c, R1, R2, ...`);
    /// ValueError or TypeError names a bad key. `_form`: a scene to copy.
    #[new]
    #[pyo3(signature = (*, _form = None, **kwargs))]
    fn new(
        py: Python<'_>,
        _form: Option<PyRef<'_, PyPhysicalScene>>,
        kwargs: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Self> {
        if let Some(s) = _form {
            return Ok(PyPhysicalScene::wrap(s.inner.clone()));
        }
        let d = match kwargs {
            Some(k) => k.copy()?,
            None => PyDict::new(py),
        };
        let names = fields_of::<PhysicalScene>();
        for (k, v) in d.iter() {
            let key: String = k.extract()?;
            if !names.contains(&key.as_str()) {
                return Err(unexpected("PhysicalScene", &key, &names));
            }
            if v.is_instance_of::<PyDict>() {
                return Err(PyTypeError::new_err(format!(
                    "{key} must be a wedgecontact object (e.g. a Punch) or None, got dict"
                )));
            }
        }
        Self::build(py, &d)
    }

    /// The serde keys (constructor keywords and attributes).
    #[classattr]
    fn fields() -> Vec<&'static str> {
        fields_of::<PhysicalScene>()
    }

    fn __getattr__<'py>(&self, py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyAny>> {
        self.form(py)?.get_item(name)?.ok_or_else(|| {
            PyAttributeError::new_err(format!("'PhysicalScene' object has no attribute '{name}'"))
        })
    }

    /// The fields as a dict (None for an absent `delta, P, H, R1, R2, punch`;
    /// infinite lengths as floats).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        self.form(py)?.copy()
    }

    /// From the serde JSON (infinite lengths as `"inf"`), validated;
    /// unknown and missing keys raise ValueError naming them.
    #[classmethod]
    fn from_json<'py>(cls: &Bound<'py, PyType>, s: &str) -> PyResult<Bound<'py, PyAny>> {
        let v: serde_json::Value = serde_json::from_str(s)
            .map_err(|e| PyValueError::new_err(format!("invalid physical scene JSON: {e}")))?;
        if !v.is_object() {
            return Err(PyValueError::new_err(
                "invalid physical scene JSON: expected an object",
            ));
        }
        let d = pythonize::pythonize(cls.py(), &v)?;
        Self::from_dict(cls, &d).map_err(|e| in_file(cls.py(), e, "physical scene"))
    }

    /// From a dict of the serde keys (`"inf"` accepted for R1, R2, a).
    #[classmethod]
    fn from_dict<'py>(
        cls: &Bound<'py, PyType>,
        d: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let inner = Self::build(cls.py(), d)?.inner;
        Self::of_class(cls.as_any(), inner)
    }

    /// The physical scene of `scene` for shear modulus `G` (Pa) and length scale `b` (m).
    #[classmethod]
    #[pyo3(name = "from_scene", signature = (scene, G, b))]
    #[allow(non_snake_case)]
    fn py_from_scene<'py>(
        cls: &Bound<'py, PyType>,
        scene: &Bound<'py, PyAny>,
        G: &Bound<'py, PyAny>,
        b: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let py = cls.py();
        let scene = scene.cast::<PyScene>().map_err(|_| {
            PyTypeError::new_err(format!(
                "scene must be a wedgecontact.Scene, got {}",
                scene
                    .get_type()
                    .name()
                    .map(|n| n.to_string())
                    .unwrap_or_default()
            ))
        })?;
        let real = |v: &Bound<'py, PyAny>, name: &str| -> PyResult<f64> {
            if v.is_instance_of::<pyo3::types::PyString>() {
                return Err(PyTypeError::new_err(format!(
                    "{name} must be a real number, got str"
                )));
            }
            v.extract::<f64>()
                .map_err(|_| PyTypeError::new_err(format!("{name} must be a real number")))
        };
        let inner = PhysicalScene::from_scene(&scene.get().inner, real(G, "G")?, real(b, "b")?)
            .map_err(|e| solver_err(py, e))?;
        Self::of_class(cls.as_any(), inner)
    }

    /// A copy with some fields changed (validated again).
    #[pyo3(signature = (**changes))]
    fn replace<'py>(
        slf: &Bound<'py, Self>,
        changes: Option<&Bound<'py, PyDict>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let py = slf.py();
        let d = slf.get().to_dict(py)?;
        if let Some(c) = changes {
            for (k, v) in c.iter() {
                if v.is_instance_of::<PyDict>() {
                    return Err(PyTypeError::new_err(format!(
                        "{k} must be a wedgecontact object (e.g. a Punch) or None, got dict"
                    )));
                }
            }
            d.update(c.as_mapping())?;
        }
        let inner = Self::build(py, &d)?.inner;
        Self::of_class(slf.get_type().as_any(), inner)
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

    /// True when the force `P` is given (`delta` is then an unknown).
    #[getter]
    fn force_control(&self) -> bool {
        self.inner.force.is_some()
    }

    /// The dimensionless scene (spec section 4), as a `_core.Scene`.
    fn _to_scene(&self, py: Python<'_>) -> PyResult<PyScene> {
        let inner = self.inner.to_scene().map_err(|e| solver_err(py, e))?;
        Ok(PyScene::wrap(inner))
    }

    /// `message` (of the dimensionless solve) naming the SI key, or None.
    fn message_in_si(&self, message: &str) -> Option<String> {
        self.inner.message_in_si(message)
    }

    /// A solution of this scene's dimensionless scene in SI units.
    fn solution_to_si(&self, sol: &PySolution) -> PyPhysicalSolution {
        PyPhysicalSolution {
            inner: self.inner.solution_to_si(&sol.inner),
            attrs: PyOnceLock::new(),
        }
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> PyResult<bool> {
        match other.cast::<PyPhysicalScene>() {
            Ok(o) => Ok(o.get().to_json()? == self.to_json()?),
            Err(_) => Ok(false),
        }
    }

    fn __hash__(&self) -> PyResult<u64> {
        Ok(hash_of_json(&self.to_json()?))
    }

    fn __repr__(slf: &Bound<'_, Self>) -> PyResult<String> {
        let d = slf.get().to_dict(slf.py())?;
        repr_of_dict(&slf.get_type().name()?.to_string(), &d, true)
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<(Bound<'py, PyAny>, (String,))> {
        Ok((
            slf.get_type().getattr("from_json")?,
            (slf.get().to_json()?,),
        ))
    }
}

impl PyPhysicalScene {
    fn wrap(inner: PhysicalScene) -> Self {
        PyPhysicalScene {
            inner,
            form: PyOnceLock::new(),
        }
    }

    /// Every serde key, None for an absent one (built once).
    fn form<'py>(&self, py: Python<'py>) -> PyResult<&Bound<'py, PyDict>> {
        let d = self.form.get_or_try_init(py, || -> PyResult<Py<PyDict>> {
            let form = to_form(py, &self.inner)?;
            let out = PyDict::new(py);
            for name in fields_of::<PhysicalScene>() {
                out.set_item(
                    name,
                    form.get_item(name)?
                        .unwrap_or_else(|| py.None().into_bound(py)),
                )?;
            }
            Ok(out.unbind())
        })?;
        Ok(d.bind(py))
    }

    /// From the serde form (None values left out: the serde defaults apply), validated.
    fn build(py: Python<'_>, d: &Bound<'_, PyAny>) -> PyResult<Self> {
        let d = d
            .cast::<PyDict>()
            .map_err(|_| PyValueError::new_err("invalid physical scene: expected an object"))?;
        let kept = PyDict::new(py);
        for (k, v) in d.iter() {
            if !v.is_none() {
                kept.set_item(k, v)?;
            }
        }
        let inner: PhysicalScene = from_form(kept.as_any(), "physical scene")?;
        inner.validate().map_err(|e| solver_err(py, e))?;
        inner.to_scene().map_err(|e| solver_err(py, e))?;
        Ok(PyPhysicalScene::wrap(inner))
    }

    fn of_class<'py>(cls: &Bound<'py, PyAny>, inner: PhysicalScene) -> PyResult<Bound<'py, PyAny>> {
        let kw = PyDict::new(cls.py());
        kw.set_item("_form", PyPhysicalScene::wrap(inner))?;
        cls.call((), Some(&kw))
    }
}

/// A solution in SI units (native part of `wedgecontact.PhysicalSolution`).
#[pyclass(name = "PhysicalSolution", module = "wedgecontact._core", frozen)]
pub struct PyPhysicalSolution {
    inner: PhysicalSolution,
    /// The SI fields as attributes, built once.
    attrs: PyOnceLock<Py<PyDict>>,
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

    /// The SI field names (the serde keys, the dimensionless solution left out).
    #[getter]
    fn fields<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        PyTuple::new(py, self.attrs(py)?.keys())
    }

    /// The SI fields as attributes: the grids as read-only numpy arrays
    /// (`pressure[j, i]` at `(x[i], y[j])`), `contact_size` a pair.
    fn __getattr__<'py>(&self, py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyAny>> {
        self.attrs(py)?.get_item(name)?.ok_or_else(|| {
            PyAttributeError::new_err(format!(
                "'PhysicalSolution' object has no attribute '{name}'"
            ))
        })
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

/// Add this module's names to `_core`.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyPhysicalScene>()?;
    m.add_class::<PyPhysicalSolution>()?;
    Ok(())
}

impl PyPhysicalSolution {
    fn attrs<'py>(&self, py: Python<'py>) -> PyResult<&Bound<'py, PyDict>> {
        let d = self.attrs.get_or_try_init(py, || -> PyResult<Py<PyDict>> {
            let s = &self.inner;
            let d = to_py(py, s)?.cast_into::<PyDict>()?;
            d.del_item("dimensionless")?;
            let frozen = |a: Bound<'py, PyAny>| -> PyResult<Bound<'py, PyAny>> {
                a.getattr("flags")?.setattr("writeable", false)?;
                Ok(a)
            };
            d.set_item("x", frozen(s.x.to_pyarray(py).into_any())?)?;
            d.set_item("y", frozen(s.y.to_pyarray(py).into_any())?)?;
            let p = s.pressure.to_pyarray(py).reshape([s.y.len(), s.x.len()])?;
            d.set_item("pressure", frozen(p.into_any())?)?;
            d.set_item("contact_size", (s.contact_size[0], s.contact_size[1]))?;
            Ok(d.unbind())
        })?;
        Ok(d.bind(py))
    }
}
