//! Bindings of `wedgecontact_solver::fit`: the coating fit (GIL released,
//! Ctrl-C aware) for dimensionless and SI scenes. Conversions only.

use numpy::PyReadonlyArray1;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use wedgecontact_solver::fit::{
    fit_coating, fit_coating_physical, CoatingFit, FitError, FitOptions, Param,
};

use crate::convert::{slice, to_numpy};
use crate::errors::identifiability_err;
use crate::options::{from_kwargs_over, PySolveOptions};
use crate::solver::{run_cancellable, solver_err, PyScene};
use crate::units::PyPhysicalScene;

/// A fit error as the Python exception a user expects: ValueError for bad
/// input, `wedgecontact.IdentifiabilityError` (a ValueError) when the data do
/// not determine the parameters, the solver's mapping otherwise.
fn fit_err(py: Python<'_>, e: FitError) -> PyErr {
    match e {
        FitError::InvalidInput { .. } => PyValueError::new_err(e.to_string()),
        FitError::NotIdentifiable {
            ref reason,
            ref hint,
        } => identifiability_err(py, e.to_string(), reason.clone(), hint.clone()),
        FitError::Solver(s) => solver_err(py, s),
    }
}

fn options(
    py: Python<'_>,
    fit: Option<Vec<String>>,
    weights: Option<PyReadonlyArray1<'_, f64>>,
    solve: Option<&Bound<'_, PyDict>>,
) -> PyResult<FitOptions> {
    let defaults = FitOptions::default();
    let params = match fit {
        None => defaults.params.clone(),
        Some(names) => names
            .iter()
            .map(|s| s.parse::<Param>())
            .collect::<Result<Vec<Param>, FitError>>()
            .map_err(|e| fit_err(py, e))?,
    };
    let weights = match weights {
        Some(w) => Some(slice(&w, "weights")?.to_vec()),
        None => None,
    };
    // The contact solves' options over the fit's defaults (tol 1e-3, the paper's S).
    let solve = from_kwargs_over(&defaults.solve, solve)?;
    Ok(FitOptions {
        params,
        weights,
        solve,
        ..defaults
    })
}

fn fit_dict<'py>(py: Python<'py>, f: &CoatingFit) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("compliance", f.compliance)?;
    d.set_item("beta", f.beta)?;
    d.set_item("stderr", (f.stderr[0], f.stderr[1]))?;
    d.set_item("covariance", f.covariance.map(|r| r.to_vec()).to_vec())?;
    d.set_item("residuals", to_numpy(py, f.residuals.clone()))?;
    d.set_item("forces_fitted", to_numpy(py, f.forces_fitted.clone()))?;
    d.set_item("iterations", f.iterations)?;
    d.set_item("solves", f.solves)?;
    d.set_item("h", f.h)?;
    d.set_item("error_estimate", f.error_estimate)?;
    d.set_item("residual_std", f.residual_std)?;
    let json = serde_json::to_string(&f.scene).map_err(|e| PyValueError::new_err(e.to_string()))?;
    d.set_item("scene_json", json)?;
    Ok(d)
}

/// `fit_coating` or `fit_coating_physical`.
type FitFn<S, R> = fn(&S, &[f64], &[f64], &FitOptions) -> Result<R, FitError>;

/// The arguments both bindings share, converted, and the fit `run` on `scene`
/// with the GIL released (Ctrl-C cancels it).
#[allow(clippy::too_many_arguments)]
fn run_fit<'py, S, R>(
    py: Python<'py>,
    scene: S,
    deltas: PyReadonlyArray1<'py, f64>,
    forces: PyReadonlyArray1<'py, f64>,
    fit: Option<Vec<String>>,
    weights: Option<PyReadonlyArray1<'py, f64>>,
    solve: Option<&Bound<'py, PyDict>>,
    run: FitFn<S, R>,
) -> PyResult<R>
where
    S: Send + 'static,
    R: Send + 'static,
{
    let (d, p) = (
        slice(&deltas, "deltas")?.to_vec(),
        slice(&forces, "forces")?.to_vec(),
    );
    let mut opts = options(py, fit, weights, solve)?;
    run_cancellable(py, move |cancel| {
        opts.solve.cancel = Some(cancel);
        Ok(run(&scene, &d, &p, &opts))
    })?
    .map_err(|e| solver_err(py, e))?
    .map_err(|e| fit_err(py, e))
}

/// Fit the coating of a dimensionless scene: a dict of the result.
#[pyfunction(name = "fit_coating")]
#[pyo3(signature = (scene, deltas, forces, fit, weights, **solve))]
#[allow(clippy::too_many_arguments)]
pub fn py_fit_coating<'py>(
    py: Python<'py>,
    scene: &PyScene,
    deltas: PyReadonlyArray1<'py, f64>,
    forces: PyReadonlyArray1<'py, f64>,
    fit: Option<Vec<String>>,
    weights: Option<PyReadonlyArray1<'py, f64>>,
    solve: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyDict>> {
    let scene = scene.inner.clone();
    let f = run_fit(py, scene, deltas, forces, fit, weights, solve, fit_coating)?;
    fit_dict(py, &f)
}

/// Fit the coating of a scene in SI units (m, N): a dict of the result.
#[pyfunction(name = "fit_coating_physical")]
#[pyo3(signature = (scene, deltas, forces, fit, weights, **solve))]
#[allow(clippy::too_many_arguments)]
pub fn py_fit_coating_physical<'py>(
    py: Python<'py>,
    scene: &PyPhysicalScene,
    deltas: PyReadonlyArray1<'py, f64>,
    forces: PyReadonlyArray1<'py, f64>,
    fit: Option<Vec<String>>,
    weights: Option<PyReadonlyArray1<'py, f64>>,
    solve: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyDict>> {
    let scene = scene.inner.clone();
    let f = run_fit(
        py,
        scene,
        deltas,
        forces,
        fit,
        weights,
        solve,
        fit_coating_physical,
    )?;
    let out = PyDict::new(py);
    out.set_item("compliance", f.compliance)?;
    out.set_item("beta", f.beta)?;
    out.set_item("stderr", (f.stderr[0], f.stderr[1]))?;
    out.set_item("covariance", f.covariance.map(|r| r.to_vec()).to_vec())?;
    out.set_item("forces_fitted", to_numpy(py, f.forces_fitted.clone()))?;
    let json = serde_json::to_string(&f.scene).map_err(|e| PyValueError::new_err(e.to_string()))?;
    out.set_item("scene_json", json)?;
    out.set_item("dimensionless", fit_dict(py, &f.dimensionless)?)?;
    Ok(out)
}

/// Add this module's names to `_core`.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    // The defaults of the options Python passes (the CLI's `--tol` of `fit`).
    let defaults = FitOptions::default();
    let d = PyDict::new(m.py());
    d.set_item("max_iter", defaults.max_iter)?;
    // The contact solves' defaults: a SolveOptions (tol 1e-3, domain fixed).
    d.set_item(
        "solve",
        PySolveOptions {
            inner: defaults.solve,
        },
    )?;
    d.set_item("params", crate::convert::to_py(m.py(), &defaults.params)?)?;
    m.add("FIT_OPTIONS", d)?;
    m.add_function(wrap_pyfunction!(py_fit_coating, m)?)?;
    m.add_function(wrap_pyfunction!(py_fit_coating_physical, m)?)?;
    Ok(())
}
