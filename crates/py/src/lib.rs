//! PyO3 layer of wedgecontact: conversions, exceptions and GIL release only,
//! no numerics. The Python package `wedgecontact` wraps this module
//! (`wedgecontact._core`) and adds numpy broadcasting.

mod bessel;
mod cache;
mod convert;
mod enums;
mod errors;
mod fit;
mod options;
mod schema;
mod solver;
mod units;
mod wedge;

use pyo3::prelude::*;

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("ALPHA_MIN", wedgecontact_kernel::wedge::ALPHA_MIN)?;
    m.add("FREE_ALPHA_MIN", wedgecontact_kernel::wedge::FREE_ALPHA_MIN)?;
    m.add_function(wrap_pyfunction!(bessel::bessel_k_imag, m)?)?;
    m.add_function(wrap_pyfunction!(bessel::bessel_k_imag_scalar, m)?)?;
    m.add_function(wrap_pyfunction!(bessel::bessel_k_imag_naive, m)?)?;
    m.add("BESSEL_NU_MAX", wedgecontact_kernel::bessel::NU_MAX)?;
    m.add("BESSEL_X_MAX", wedgecontact_kernel::bessel::X_MAX)?;
    m.add_class::<wedge::PyWedge>()?;
    m.add_class::<solver::PyScene>()?;
    m.add_class::<solver::PySolution>()?;
    m.add_class::<options::PySolveOptions>()?;
    m.add_function(wrap_pyfunction!(solver::py_solve, m)?)?;
    m.add_function(wrap_pyfunction!(solver::py_operator_bytes, m)?)?;
    m.add_function(wrap_pyfunction!(solver::py_curve, m)?)?;
    m.add_function(wrap_pyfunction!(solver::py_table1, m)?)?;
    m.add_function(wrap_pyfunction!(solver::py_punch_form, m)?)?;
    enums::register(m)?;
    errors::register(m)?;
    units::register(m)?;
    cache::register(m)?;
    fit::register(m)?;
    Ok(())
}
