//! Steepest descent through one of the two saddles, for the oscillatory side.
//!
//! Region (see `mod.rs`): `x < nu`, outside the series, and
//! `Phi = nu acosh(nu/x) - sqrt(nu^2 - x^2) >= PHI_SADDLE` (away from the
//! turning point).
//!
//! Method: `K_{i nu}(x) = Re Int_{G} e^{phi(t)} dt`, `phi = -x ch t + i nu t`,
//! where `G` runs from `-inf` through the saddle `t_s = -mu + i pi/2`
//! (`ch mu = nu/x`) to `+i inf` (the other half of the deformed real line is
//! its mirror image `t -> -conj t`, giving the conjugate). With
//! `X = sqrt(nu^2 - x^2)` and `t = t_s + w`, exactly
//!
//! `phi(t) - phi(t_s) = i H(w)`, `H(w) = 2 X sh^2(w/2) - nu (sh w - w)`,
//! `e^{pi nu/2} e^{phi(t_s)} = e^{-i Phi}`,
//!
//! so the steepest-descent path is `H(w) = i tau^2`, `tau in R`, and
//!
//! `e^{pi nu/2} K_{i nu}(x) = Re[ e^{-i Phi} Int_R e^{-tau^2} w'(tau) dtau ]`,
//! `w'(tau) = 2 i tau / H'(w)`, `H'(w) = X sh w - 2 nu sh^2(w/2)`.
//!
//! `w(tau)` is found by Newton's method continued from `tau = 0`
//! (`w ~ e^{i pi/4} sqrt(2/X) tau`). Every factor is formed without
//! cancellation (`sh w - w` by its series for |w| < 1), so the integral is
//! accurate to ~1e-16 relative; the only large quantity, `Phi` (up to ~1.5e4),
//! is formed in double-double. `w(tau)` is analytic in `|Im tau| < sqrt(Phi)`
//! (the other saddle maps to `tau^2 = -2 i Phi`), and the Gaussian weight
//! limits the step to ~0.5: `h = min(0.5, 0.16 sqrt(Phi))`, `|tau| <= 6.3`.
//!
//! Error: a few 1e-16 relative to the envelope `sqrt(2 pi / X)`; measured
//! <= 7e-15 (including the `Phi` reduction at `nu ~ 200`). Cost: ~26-80
//! nodes, ~2 Newton steps each. The loop is latency-bound (each node starts
//! from the previous one), so the two halves `tau > 0`, `tau < 0` advance in
//! lock step as two independent chains: 1.4x faster, same bits.
//! Sources: DLMF 10.32.9, 10.45, 2.4(iv); Gil, Segura & Temme, J. Comput.
//! Phys. 175 (2002) 398 and ACM TOMS 30 (2004) 145 (non-oscillating integral
//! representations for `x < nu`); the `H(w) = i tau^2` parametrisation and its
//! implementation are our own.

use super::dd::Dd;

#[derive(Clone, Copy, Debug)]
struct C {
    re: f64,
    im: f64,
}

impl C {
    #[inline]
    fn new(re: f64, im: f64) -> C {
        C { re, im }
    }
    #[inline]
    fn add(self, b: C) -> C {
        C::new(self.re + b.re, self.im + b.im)
    }
    #[inline]
    fn sub(self, b: C) -> C {
        C::new(self.re - b.re, self.im - b.im)
    }
    #[inline]
    fn mul(self, b: C) -> C {
        C::new(
            self.re * b.re - self.im * b.im,
            self.re * b.im + self.im * b.re,
        )
    }
    #[inline]
    fn scale(self, s: f64) -> C {
        C::new(self.re * s, self.im * s)
    }
    #[inline]
    fn div(self, b: C) -> C {
        let d = 1.0 / (b.re * b.re + b.im * b.im);
        C::new(
            (self.re * b.re + self.im * b.im) * d,
            (self.im * b.re - self.re * b.im) * d,
        )
    }
    #[inline]
    fn abs1(self) -> f64 {
        self.re.abs() + self.im.abs()
    }
}

/// `H(w)` and its first three derivatives for the saddle path (see module docs).
#[inline]
fn h_derivs(w: C, big_x: f64, nu: f64) -> [C; 4] {
    let (sa, ca) = (0.5 * w.re).sinh_cosh_pair();
    let (sb, cb) = (0.5 * w.im).sin_cos();
    let sh2 = C::new(sa * cb, ca * sb); // sh(w/2)
    let ch2 = C::new(ca * cb, sa * sb); // ch(w/2)
    let sh = sh2.mul(ch2).scale(2.0);
    let sq = sh2.mul(sh2);
    let shm = if w.abs1() < 1.0 {
        let t = w.mul(w);
        // sh w - w = w t (1/6 + t/120 + ...)
        let mut p = C::new(1.0 / 51_090_942_171_709_440_000.0, 0.0);
        for &c in &[
            1.0 / 121_645_100_408_832_000.0,
            1.0 / 355_687_428_096_000.0,
            1.0 / 1_307_674_368_000.0,
            1.0 / 6_227_020_800.0,
            1.0 / 39_916_800.0,
            1.0 / 362_880.0,
            1.0 / 5040.0,
            1.0 / 120.0,
            1.0 / 6.0,
        ] {
            p = p.mul(t).add(C::new(c, 0.0));
        }
        p.mul(t).mul(w)
    } else {
        sh.sub(w)
    };
    let ch = sq.scale(2.0).add(C::new(1.0, 0.0));
    let h0 = sq.scale(2.0 * big_x).sub(shm.scale(nu));
    let h1 = sh.scale(big_x).sub(sq.scale(2.0 * nu));
    let h2 = ch.scale(big_x).sub(sh.scale(nu));
    let h3 = sh.scale(big_x).sub(ch.scale(nu));
    [h0, h1, h2, h3]
}

trait SinhCosh {
    fn sinh_cosh_pair(self) -> (f64, f64);
}

impl SinhCosh for f64 {
    #[inline]
    fn sinh_cosh_pair(self) -> (f64, f64) {
        if self.abs() < 0.5 {
            let s = self.sinh();
            (s, (1.0 + s * s).sqrt())
        } else {
            let e = self.exp();
            let ei = 1.0 / e;
            (0.5 * (e - ei), 0.5 * (e + ei))
        }
    }
}

/// `Phi = nu acosh(nu/x) - sqrt(nu^2 - x^2)` in double-double, and `X` in f64.
pub(crate) fn phase(nu: f64, x: f64) -> (Dd, f64) {
    let big_x = (Dd::sum(nu, -x) * Dd::sum(nu, x)).sqrt();
    let mu = (big_x.add_f64(nu)).div_f64(x).ln();
    (mu.mul_f64(nu) - big_x, big_x.hi)
}

/// Integrate `e^{-tau^2} w'(tau)` over `tau = k h dir`, `k = 1..=n`, for
/// both directions `dir = +1, -1` at once.
///
/// Each node: third-order Taylor predictor from the previous node (the
/// derivatives of `w` follow from `H'(w) w' = 2 i tau`), then Newton steps
/// until the correction is `<= 1e-8 |w|` (the remaining error is then
/// ~1e-16); `H'` at the corrected point is updated to second order with `H''`.
/// The two directions are independent continuations advanced in lock step
/// (Newton runs until both have converged): two dependency chains the CPU
/// overlaps, which nearly halves the time of this latency-bound loop.
#[inline]
fn halves(h: f64, n: usize, big_x: f64, nu: f64, w1: C) -> [C; 2] {
    let i2 = C::new(0.0, 2.0);
    let zero = C::new(0.0, 0.0);
    // State at tau = 0: w = 0, w' = w1, H' = 0, H'' = X, H''' = -nu.
    let mut w = [zero; 2];
    let mut dw = [w1; 2];
    let mut hd = [[zero, zero, C::new(big_x, 0.0), C::new(-nu, 0.0)]; 2];
    let mut acc = [zero; 2];
    let dirs = [1.0, -1.0];
    for k in 1..=n {
        let mut wn = [zero; 2];
        let mut target = [zero; 2];
        let mut tau = [0.0; 2];
        for l in 0..2 {
            let step = dirs[l] * h;
            tau[l] = dirs[l] * k as f64 * h;
            let hdl = &hd[l];
            let d = dw[l];
            // w'' and w''' at the previous node.
            let (w2, w3) = if k == 1 {
                // At the saddle (H' = 0): w'' = -H''' w'^2 / (3 H'').
                (hdl[3].mul(d).mul(d).div(hdl[2].scale(-3.0)), zero)
            } else {
                let w2 = i2.sub(hdl[2].mul(d).mul(d)).div(hdl[1]);
                let w3 = hdl[3]
                    .mul(d)
                    .mul(d)
                    .mul(d)
                    .add(hdl[2].mul(d).mul(w2).scale(3.0))
                    .div(hdl[1])
                    .scale(-1.0);
                (w2, w3)
            };
            wn[l] = w[l]
                .add(d.scale(step))
                .add(w2.scale(0.5 * step * step))
                .add(w3.scale(step * step * step / 6.0));
            target[l] = C::new(0.0, tau[l] * tau[l]);
        }
        let mut done = [false; 2];
        for _ in 0..12 {
            for l in 0..2 {
                if done[l] {
                    continue;
                }
                let hv = h_derivs(wn[l], big_x, nu);
                let delta = hv[0].sub(target[l]).div(hv[1]);
                wn[l] = wn[l].sub(delta);
                hd[l] = hv;
                hd[l][1] = hv[1].sub(hv[2].mul(delta));
                done[l] = delta.abs1() <= 1e-8 * wn[l].abs1();
            }
            if done[0] && done[1] {
                break;
            }
        }
        for l in 0..2 {
            w[l] = wn[l];
            // w' = 2 i tau / H'(w)
            dw[l] = C::new(0.0, 2.0 * tau[l]).div(hd[l][1]);
            acc[l] = acc[l].add(dw[l].scale((-tau[l] * tau[l]).exp()));
        }
    }
    acc
}

/// `e^{pi nu/2} K_{i nu}(x)` by the saddle-point integral (see module docs).
pub(crate) fn ks_saddle(nu: f64, x: f64) -> f64 {
    let (phi, big_x) = phase(nu, x);
    let h = (0.16 * phi.hi.sqrt()).min(0.5);
    let n = (6.3 / h).ceil() as usize;
    let s = (2.0 / big_x).sqrt() * std::f64::consts::FRAC_1_SQRT_2;
    let w1 = C::new(s, s); // e^{i pi/4} sqrt(2/X)
    let [up, down] = halves(h, n, big_x, nu, w1);
    let j = w1.add(up).add(down).scale(h);
    let (c, sn) = phi.cos_sin();
    // Re(e^{-i Phi} J)
    c * j.re + sn * j.im
}
