//! The Psi terms of (3.1)/(3.4): the Fredholm equation (3.2)-(3.3) by Nystrom
//! collocation at Gauss-Legendre nodes, reduced to one symmetric matrix `Q`.
//!
//! Writing `Psi_m(u, X) = 2 ch(pi u/2) p(u, X) / ch(pi u)` and
//! `E(u, tau) = ch(pi u) ch(pi tau) Int_0^inf sh(pi t) g_m(t) dt / ((ch pi t + ch pi u)(ch pi t + ch pi tau))`
//! (symmetric; it grows like `e^{(pi - b) min(u, tau)}`, `b` the rate of the mode), (3.2) becomes
//! `p(u) = (c/2) Int th(pi tau) W_m(tau) E(u, tau) [2 p(tau) / ch(pi tau) + e^{-pi tau/2} K~_{i tau}(X)] dtau`,
//! `c = 1 - 2 nu`, `K~ = e^{pi tau/2} K`, and the second line of (3.1) becomes
//! `T2(r, x, dz) = Int_0^inf K~(s r)^T Q K~(s x) cos(dz s) ds`, with `K~(X)` the vector
//! of `K~_{i u_j}(X)` at the nodes. The unknowns are scaled by `e^{-pi u_i/2}`
//! (on a thin wedge `p` grows like `e^{(pi/2 - b) u}` over a range `u ~ 1/b`,
//! which overflowed the unscaled system): with the bounded, symmetric
//! `E^_ij = e^{-pi (u_i + u_j)/2} E(u_i, u_j)`,
//! `Q = diag(beta) (I - 2 E^ diag(a sigma))^{-1} E^ diag(a)`, where
//! `a_j = (c/2) w_j th(pi u_j) W(u_j)`, `sigma_j = e^{pi u_j} / ch(pi u_j)`,
//! `beta_i = (8/pi^2) w_i th(pi u_i) W(u_i)`; `Q` is symmetric (push-through identity).
//! One LU factorisation serves every `X`. Problem C uses `Q = (Q_3 - Q_4)/2`.
//! Every factor is bounded (no `e^{pi u}` growth), so nothing overflows.

use super::face::Mode;
use crate::error::{KernelError, Result};
use crate::quadrature::gauss_legendre;
use faer::linalg::solvers::Solve;
use faer::Mat;
use std::f64::consts::PI;

/// The Nystrom nodes in `u` and the matrix `Q` (row-major, `n x n`).
#[derive(Debug, Clone)]
pub(crate) struct PsiPart {
    /// Collocation nodes `u_j`.
    pub(crate) u: Vec<f64>,
    /// `Q`, row-major.
    pub(crate) q: Vec<f64>,
    /// End of the `u` range.
    pub(crate) u_max: f64,
}

impl PsiPart {
    /// Build `Q` for the modes of a face with `n` Gauss nodes on `[0, u_max]`.
    pub(crate) fn new(modes: &[Mode], nu: f64, n: usize, u_max: f64) -> Result<Self> {
        let (u, w) = gauss_legendre(n, 0.0, u_max);
        let mut q = vec![0.0; n * n];
        let sign_scale = if modes.len() == 1 {
            [1.0, 0.0]
        } else {
            [0.5, -0.5]
        };
        for (mode, scale) in modes.iter().zip(sign_scale) {
            let qm = q_matrix(mode, nu, &u, &w)?;
            for (a, b) in q.iter_mut().zip(qm) {
                *a += scale * b;
            }
        }
        // Self-check: Q is symmetric in exact arithmetic (reciprocity of K_*);
        // a visibly asymmetric Q means the collocation system was too
        // ill-conditioned to trust.
        let scale = q.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let asym = (0..n)
            .flat_map(|i| (0..i).map(move |j| (i, j)))
            .fold(0.0f64, |m, (i, j)| {
                m.max((q[i * n + j] - q[j * n + i]).abs())
            });
        if asym.is_nan() || asym > 1e-8 * scale {
            return Err(KernelError::Numerical(format!(
                "the Nystrom matrix of (3.2) lost its symmetry ({asym:.1e} of {scale:.1e}): \
                 this aperture is outside the kernel's verified range"
            )));
        }
        Ok(PsiPart { u, q, u_max })
    }
}

/// The scaled `E^(u_i, u_j) = e^{-pi (u_i + u_j)/2} E(u_i, u_j)` (bounded by
/// ~`e^{-b min(u_i, u_j) - pi |u_i - u_j| / 2}`) by composite Gauss-Legendre
/// in `t`, every factor of its integrand bounded.
fn e_matrix(mode: &Mode, u: &[f64]) -> Vec<f64> {
    let n = u.len();
    let u_max = u.iter().cloned().fold(0.0, f64::max);
    let b = mode.rate();
    // Beyond max(u) the integrand falls like e^{-(pi + b)(t - u_max)}.
    let t_max = u_max + 40.0 / (PI + b).min(2.0 * PI) + 2.0;
    // Panels: geometric towards t = 0, then uniform of width <= 0.5. Near
    // t = 0, sh(pi t) g(t) has a Lorentzian layer (or a Lorentzian dip) of
    // width w ~ 2 min(|sin b|, |cos b|) / b when either is small (A near pi/2,
    // B near pi/4 and pi/2, C near pi/2, pi, 3 pi/2 and 2 pi): the halving goes
    // on down to 1e-3 w (each panel [c, 2c] then sees the poles at +-i w at
    // least c away: 10 Gauss nodes leave ~1e-15 of it).
    let w_layer = 2.0 * b.sin().abs().min(b.cos().abs()) / b;
    let finest = (0.5 * 0.5f64.powi(14)).min(1e-3 * w_layer).max(1e-300);
    let levels = (0.5 / finest).log2().ceil().min(1000.0) as i32;
    let mut breaks: Vec<f64> = (0..=levels)
        .map(|k| 0.5 * 0.5f64.powi(levels - k))
        .collect();
    breaks.insert(0, 0.0);
    let panels = ((t_max - 0.5) / 0.5).ceil().max(1.0) as usize;
    let width = (t_max - 0.5) / panels as f64;
    breaks.extend((1..=panels).map(|p| 0.5 + p as f64 * width));
    let (xg, wg) = gauss_legendre(10, 0.0, 1.0);
    let mut e = vec![0.0; n * n];
    let mut a = vec![0.0; n];
    for pair in breaks.windows(2) {
        let (t0, dt) = (pair[0], pair[1] - pair[0]);
        for (x, wq) in xg.iter().zip(&wg) {
            let t = t0 + x * dt;
            // sh(pi t) e^{-pi t} g(t): bounded (g decays like e^{-b t}).
            let phi = -0.5 * (-2.0 * PI * t).exp_m1() * mode.g(t) * wq * dt;
            if phi == 0.0 {
                continue;
            }
            let et = 1.0 + (-2.0 * PI * t).exp();
            for (ai, &ui) in a.iter_mut().zip(u) {
                // e^{pi (t - u)/2} ch(pi u) / (ch(pi t) + ch(pi u)), without overflow.
                let d = 0.5 * PI * (t - ui);
                let rho = et / (1.0 + (-2.0 * PI * ui).exp());
                *ai = 1.0 / ((-d).exp() + d.exp() * rho);
            }
            for i in 0..n {
                let pa = phi * a[i];
                for j in i..n {
                    e[i * n + j] += pa * a[j];
                }
            }
        }
    }
    for i in 0..n {
        for j in 0..i {
            e[i * n + j] = e[j * n + i];
        }
    }
    e
}

fn q_matrix(mode: &Mode, nu: f64, u: &[f64], w: &[f64]) -> Result<Vec<f64>> {
    let n = u.len();
    let c = 1.0 - 2.0 * nu;
    let e = e_matrix(mode, u);
    let thw: Vec<f64> = u.iter().map(|&x| (PI * x).tanh() * mode.w(x)).collect();
    let a: Vec<f64> = (0..n).map(|j| 0.5 * c * w[j] * thw[j]).collect();
    // sigma_j = e^{pi u_j} / ch(pi u_j).
    let sigma: Vec<f64> = u
        .iter()
        .map(|&x| 2.0 / (1.0 + (-2.0 * PI * x).exp()))
        .collect();
    // (I - 2 E^ diag(a sigma)) M = E^ diag(a)
    let lhs = Mat::<f64>::from_fn(n, n, |i, j| {
        let d = if i == j { 1.0 } else { 0.0 };
        d - 2.0 * e[i * n + j] * a[j] * sigma[j]
    });
    let rhs = Mat::<f64>::from_fn(n, n, |i, j| e[i * n + j] * a[j]);
    let lu = lhs.partial_piv_lu();
    let m = lu.solve(&rhs);
    let mut q = vec![0.0; n * n];
    for i in 0..n {
        let bi = 8.0 / (PI * PI) * w[i] * thw[i];
        for j in 0..n {
            q[i * n + j] = bi * m[(i, j)];
        }
    }
    if q.iter().any(|v| !v.is_finite()) {
        return Err(KernelError::Numerical(
            "the Fredholm system (3.2) is singular at this aperture".into(),
        ));
    }
    Ok(q)
}

/// Nystrom nodes for the Psi line: the integrand decays like `e^{-min(pi/2, b) u}`.
pub(crate) fn psi_nodes(rate: f64, tol: f64) -> (usize, f64) {
    let decay = rate.min(0.5 * PI);
    let u_max = ((1.0 / tol).ln() + 2.0) / decay;
    // Four nodes per unit of u resolve the log-periodic oscillation of
    // K~_{iu}(s x) at the small s that still carry weight above tol: at the
    // default tol (u_max = 16, 64 nodes) the Psi line is within ~5e-12 of its
    // converged value for the spec's checkpoints (3 per unit gave ~1e-9; on
    // thin wedges, alpha = 0.2 clamped, 3 per unit gave 1.3e-8, 4 gave 1.5e-10).
    // No cap: u_max ~ 12 / alpha, 1000 nodes at ALPHA_MIN.
    let n = ((PSI_NODES_PER_UNIT * u_max).ceil() as usize).max(24);
    (n, u_max)
}

/// Gauss nodes per unit of `u` in the Psi line.
const PSI_NODES_PER_UNIT: f64 = 4.0;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::wedge::Face;

    #[test]
    fn q_is_symmetric() {
        // Reciprocity of K_*: the discrete Q inherits the symmetry of E.
        for face in [Face::Clamped, Face::Free, Face::Sliding] {
            let modes = Mode::of(face, 1.2, 0.3);
            let p = PsiPart::new(&modes, 0.3, 24, 14.0).unwrap();
            let n = p.u.len();
            let scale = p.q.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            for i in 0..n {
                for j in 0..n {
                    let (a, b) = (p.q[i * n + j], p.q[j * n + i]);
                    assert!((a - b).abs() <= 1e-12 * scale, "{face:?} {i} {j}: {a} {b}");
                }
            }
        }
    }
}
