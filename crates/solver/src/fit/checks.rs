//! The checks of a fit: its data and parameters, and that they identify the coating.

use nalgebra::DMatrix;

use super::api::{invalid, FitError, FitOptions, Param};

/// The data, sorted by `delta`, as the fit uses them.
pub(super) struct Data {
    /// `order[k]`: index in the caller's arrays of the k-th smallest `delta`.
    pub(super) order: Vec<usize>,
    pub(super) deltas: Vec<f64>,
    pub(super) ln_forces: Vec<f64>,
    pub(super) weights: Vec<f64>,
}

pub(super) fn check_data(
    deltas: &[f64],
    forces: &[f64],
    opts: &FitOptions,
) -> Result<Data, FitError> {
    if deltas.is_empty() {
        return Err(invalid("deltas", "is empty".into()));
    }
    if forces.len() != deltas.len() {
        return Err(invalid(
            "forces",
            format!(
                "has {} values but deltas has {}",
                forces.len(),
                deltas.len()
            ),
        ));
    }
    for (name, values) in [("deltas", deltas), ("forces", forces)] {
        if let Some((k, v)) = values
            .iter()
            .enumerate()
            .find(|(_, v)| !(v.is_finite() && **v > 0.0))
        {
            return Err(invalid(
                name,
                format!("[{k}] = {v}: every value must be finite and > 0"),
            ));
        }
    }
    let weights = match &opts.weights {
        None => vec![1.0; deltas.len()],
        Some(w) => {
            if w.len() != deltas.len() {
                return Err(invalid(
                    "weights",
                    format!("has {} values but deltas has {}", w.len(), deltas.len()),
                ));
            }
            if let Some((k, v)) = w
                .iter()
                .enumerate()
                .find(|(_, v)| !(v.is_finite() && **v > 0.0))
            {
                return Err(invalid(
                    "weights",
                    format!("[{k}] = {v}: every weight must be finite and > 0"),
                ));
            }
            let mean = w.iter().sum::<f64>() / w.len() as f64;
            w.iter().map(|v| v / mean).collect()
        }
    };
    let mut order: Vec<usize> = (0..deltas.len()).collect();
    order.sort_by(|&i, &j| deltas[i].total_cmp(&deltas[j]));
    for pair in order.windows(2) {
        let (i, j) = (pair[0], pair[1]);
        if deltas[j] > deltas[i] && forces[j] <= forces[i] {
            return Err(invalid(
                "forces",
                format!(
                    "not increasing with delta: P = {} at delta = {} but P = {} at delta = {}",
                    forces[i], deltas[i], forces[j], deltas[j]
                ),
            ));
        }
    }
    Ok(Data {
        deltas: order.iter().map(|&i| deltas[i]).collect(),
        ln_forces: order.iter().map(|&i| forces[i].ln()).collect(),
        weights: order.iter().map(|&i| weights[i]).collect(),
        order,
    })
}

/// The fitted parameters: indices into `theta = [ln A, beta]`.
pub(super) fn check_params(params: &[Param]) -> Result<Vec<usize>, FitError> {
    if params.is_empty() {
        return Err(invalid(
            "fit",
            "is empty: name \"compliance\", \"beta\" or both".into(),
        ));
    }
    let mut free: Vec<usize> = Vec::new();
    for p in params {
        if free.contains(&p.index()) {
            return Err(invalid("fit", format!("names {p:?} twice")));
        }
        free.push(p.index());
    }
    free.sort_unstable();
    Ok(free)
}

/// Refuse a (near-)singular `J^T W J`: a zero column, or correlation 1 after
/// scaling to unit diagonal.
pub(super) fn check_regular(jtj: &DMatrix<f64>, free: &[usize]) -> Result<(), FitError> {
    let n = free.len();
    let fix_beta = if n == 2 {
        "fix beta (fit compliance only) or measure over a wider range of delta"
    } else {
        "measure over a wider range of delta"
    };
    for c in 0..n {
        if !(jtj[(c, c)] > 0.0 && jtj[(c, c)].is_finite()) {
            return Err(FitError::NotIdentifiable {
                reason: format!(
                    "the forces do not depend on {}",
                    ["the compliance", "beta"][free[c]]
                ),
                hint: fix_beta.into(),
            });
        }
    }
    if n == 2 {
        let rho = jtj[(0, 1)] / (jtj[(0, 0)] * jtj[(1, 1)]).sqrt();
        if 1.0 - rho.abs() < 1e-10 {
            return Err(FitError::NotIdentifiable {
                reason: format!(
                    "J^T J is singular (correlation of A and beta {rho:.12}): \
                     the curve fixes only a combination of them"
                ),
                hint: fix_beta.into(),
            });
        }
    }
    Ok(())
}

/// Refuse a coating too stiff to matter: doubling `A` moves the forces less
/// than the scatter `s` of the data (or, for exact data, than the model's
/// accuracy `tol`).
pub(super) fn check_coating_matters(
    jac: &[[f64; 2]],
    free: &[usize],
    s: f64,
    tol: f64,
) -> Result<(), FitError> {
    if !free.contains(&0) {
        return Ok(());
    }
    let effect = std::f64::consts::LN_2 * jac.iter().map(|j| j[0].abs()).fold(0.0, f64::max);
    let scatter = s.max(tol);
    if effect < scatter {
        return Err(FitError::NotIdentifiable {
            reason: format!(
                "the coating is too stiff to matter: doubling A changes the forces by at most \
                 {:.3} %, less than the scatter {:.3} % of the data",
                100.0 * effect,
                100.0 * scatter
            ),
            hint: "a bare wedge (A = 0) fits as well; the data determine no coating".into(),
        });
    }
    Ok(())
}
