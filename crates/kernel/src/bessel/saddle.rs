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
//! `w(tau)` is analytic in `|Im tau| < sqrt(Phi)` (the other saddle maps to
//! `tau^2 = -2 i Phi`), and the Gaussian weight limits the step to ~0.5:
//! trapezoid with `h = min(0.5, 0.16 sqrt(Phi))` on `|tau| <= 3 na h`,
//! `na = ceil(6.3 / (3h))` (30-36 nodes in the region).
//!
//! The nodes in two passes:
//! 1. [`seed_paths`]: a continuation from `tau = 0`
//!    (`w ~ e^{i pi/4} sqrt(2/X) tau`) to every third node only (the
//!    anchors, step `3h`): third-order Taylor predictor, one evaluation of `H`
//!    (`vmath`'s branch-free `exp`, `sin_cos`, inlined: 17 % fewer
//!    instructions in the region than with libm calls), one Chebyshev step
//!    (cubic), to ~1e-10; the
//!    two nodes between two anchors by septic Hermite interpolation of
//!    `w, w', w'', w'''` (<= 1.6e-7 relative on 92 615 points of the region).
//!    The directions `tau > 0`, `tau < 0` are two latency-bound chains
//!    advanced in lock step; a batch advances the chains of 8 points in lock
//!    step too ([`ks_saddle_lanes`], vectorised across points, same bits as
//!    one at a time), which cut the chains' share of the `bench_bessel.py`
//!    batch (one thread, perf) from 27 % to 15 % of a total that also fell.
//! 2. [`refine`]: every node on its own, vectorised across nodes with the
//!    branch-free `exp` and `sin_cos` of `vmath.rs`: a full-accuracy
//!    evaluation of `H` and its first three derivatives (`sh w - w` by its
//!    series for `|w|_1 < 1`), one Chebyshev step, accepted when
//!    `|delta| <= STEP_TOL |w| = 2e-6 |w|` (the error left is then ~1e-17);
//!    `H'` at the moved node by Taylor. One node not accepted sends all
//!    through the pass again (up to 3 times), then through Newton with libm:
//!    never met on those 92 615 points (all accepted on the first pass), kept
//!    so that no unconverged node is ever summed.
//!
//! Every factor is formed without cancellation, so the integral is accurate
//! to ~1e-16 relative to the envelope `sqrt(2 pi / X)`; the only large
//! quantity, `Phi` (up to ~1.5e4), is formed in double-double.
//!
//! Error (against Arb, relative to the envelope; `tests/bessel_saddle.rs`):
//! <= 2.7e-16 on the 107 saddle rows of the committed table, 4.9e-16 on the
//! 11 815 of the dense one (the former rule, Newton continued node by node
//! to `1e-8 |w|`: 2.9e-16 and 5.4e-16). Cost: 10-12 libm evaluations in the
//! chains and 4-5 vector blocks of 8 nodes, against ~2 libm evaluations at
//! each of the 26-36 nodes along the chains before: about half the time
//! (README, "Accuracy and speed"). Below the region, down to `Phi = 0.3`,
//! the rule still agrees with the turning-band rule of `line.rs` to
//! <= 1.1e-15 of the envelope (unit test): the threshold `PHI_SADDLE` is
//! set by cost, not by this rule's accuracy.
//! Sources: DLMF 10.32.9, 10.45, 2.4(iv); Gil, Segura & Temme, J. Comput.
//! Phys. 175 (2002) 398 and ACM TOMS 30 (2004) 145 (non-oscillating integral
//! representations for `x < nu`); the `H(w) = i tau^2` parametrisation and its
//! implementation are our own.

use super::dd::Dd;
use super::line::SHM;
use super::vmath;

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
        let (re, im) = shm_series(w.re, w.im);
        C::new(re, im)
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

/// Largest number of nodes per direction kept on the stack (`3 na <= 48` for
/// `Phi >= 0.7`; the region has `Phi >= 5`); more go to the heap.
const NODES_STACK: usize = 48;

/// Nodes (both directions, padded to [`LANES`]) at `Phi >= PHI_SADDLE = 5`:
/// `h >= 0.16 sqrt(5)`, so `na <= 6` and `6 na <= 36`, padded to 40.
const NODES_REGION: usize = 40;

/// `[H, H', H'', H''']` at `w` to ~1e-12 relative, for the continuation:
/// `vmath`'s `exp` and `sin_cos` only, and `sh w - w` without its series (the
/// cancellation costs at most ~1e-11 at the smallest `|w|` of a first node;
/// [`refine`] evaluates to full accuracy).
#[inline(always)]
fn h_derivs_quick(w: C, big_x: f64, nu: f64) -> [C; 4] {
    // The branch-free vmath functions, inlined (no libm calls in the chain).
    let e = vmath::exp(0.5 * w.re);
    let ei = 1.0 / e;
    let (sa, ca) = (0.5 * (e - ei), 0.5 * (e + ei));
    let (sb, cb) = vmath::sin_cos(0.5 * w.im);
    let sh2 = C::new(sa * cb, ca * sb); // sh(w/2)
    let ch2 = C::new(ca * cb, sa * sb); // ch(w/2)
    let sh = sh2.mul(ch2).scale(2.0);
    let chm1 = sh2.mul(sh2).scale(2.0);
    let ch = chm1.add(C::new(1.0, 0.0));
    [
        chm1.scale(big_x).sub(sh.sub(w).scale(nu)),
        sh.scale(big_x).sub(chm1.scale(nu)),
        ch.scale(big_x).sub(sh.scale(nu)),
        sh.scale(big_x).sub(ch.scale(nu)),
    ]
}

/// One point's path: the step `h`, the number of anchors per direction `na`,
/// `X`, `nu`, and the first derivative at the saddle `w1`.
#[derive(Clone, Copy, Debug)]
struct Seed {
    h: f64,
    na: usize,
    big_x: f64,
    nu: f64,
    w1: C,
}

/// One point's nodes: `w` (real and imaginary parts) and `tau`.
struct Nodes<'a> {
    wr: &'a mut [f64],
    wi: &'a mut [f64],
    tau: &'a mut [f64],
}

/// The predictor and Chebyshev steps of one anchor (see [`seed_paths`]):
/// from the last anchor's `[w, w', w'', w''']` to `w` at `tau` and
/// `[H, H', H'', H''']` there, each lane stopping on its own test. A lane
/// already `done` (past its last anchor) is carried unchanged, so each lane
/// does exactly the operations it would do alone.
#[inline(always)]
fn anchors<const N: usize>(
    p: &[Seed; N],
    st: &[[C; 4]; N],
    step: &[f64; N],
    tau: &[f64; N],
    mut done: [bool; N],
) -> ([C; N], [[C; 4]; N]) {
    let one = C::new(1.0, 0.0);
    let zero = C::new(0.0, 0.0);
    let mut wn = [zero; N];
    for j in 0..N {
        let ([w0, d, w2, w3], s) = (st[j], step[j]);
        wn[j] = w0
            .add(d.scale(s))
            .add(w2.scale(0.5 * s * s))
            .add(w3.scale(s * s * s / 6.0));
    }
    let mut v = [[zero; 4]; N];
    for iter in 1..=12 {
        for j in 0..N {
            let mut vj = h_derivs_quick(wn[j], p[j].big_x, p[j].nu);
            let r = one.div(vj[1]);
            let q = vj[0].sub(C::new(0.0, tau[j] * tau[j])).mul(r);
            let delta = q.add(vj[2].mul(q).mul(q).mul(r).scale(0.5));
            let w = wn[j].sub(delta);
            // The derivatives at the moved point, to second order.
            let d2 = delta.mul(delta).scale(0.5);
            let (h2, h3) = (vj[2], vj[3]);
            vj[1] = vj[1].sub(h2.mul(delta)).add(h3.mul(d2));
            vj[2] = h2.sub(h3.mul(delta)).add(h2.mul(d2));
            vj[3] = h3.sub(h2.mul(delta)).add(h3.mul(d2));
            let stop = delta.abs1() <= 1e-3 * w.abs1() || iter == 12;
            if !done[j] {
                wn[j] = w;
                if stop {
                    v[j] = vj;
                }
            }
            done[j] |= stop;
        }
        if done.iter().all(|&d| d) {
            break;
        }
    }
    (wn, v)
}

/// Continue `w(tau)` from the saddle along both directions `dir = +1, -1` to
/// the anchors `tau = 3 a h dir`, `a = 1..=na`, and seed all nodes
/// `tau = k h dir`, `k = 1..=3 na`: every third from the anchors, the two
/// between by septic Hermite interpolation of `w, w', w'', w'''` from the
/// anchors around them. Nodes are written round by round (`6 (a - 1)` +
/// the three of `dir = +1`, then of `-1`) to `out`, and the rest padded
/// with `tau = 0`, to be finished by [`refine`].
///
/// Each anchor: third-order Taylor predictor from the previous one (the
/// derivatives of `w` follow from `H'(w) w' = 2 i tau`), one evaluation of
/// `H` and its derivatives, then Chebyshev's cubically convergent step
/// `delta = q + H'' q^2 / (2 H')`, `q = (H - i tau^2) / H'`, repeated only
/// while it exceeds `1e-3 |w|`. The derivatives at `w - delta` follow by
/// Taylor (the fourth derivative of `H` is `H''`). Each direction is a
/// latency-bound chain: the two are advanced in lock step, and so are the
/// `N` points (a batch seeds 8 points at once, which vectorises the chains
/// across points; each point's nodes have the bits of `N = 1`).
#[inline(always)]
fn seed_paths<const N: usize>(p: &[Seed; N], out: &mut [Nodes<'_>; N]) {
    let i2 = C::new(0.0, 2.0);
    let zero = C::new(0.0, 0.0);
    let one = C::new(1.0, 0.0);
    // Per direction and lane: w, w', w'', w''' at the last anchor.
    let mut st = [[[zero; 4]; N]; 2];
    for j in 0..N {
        let (big_x, nu) = (p[j].big_x, p[j].nu);
        // w'' and w''' at the saddle (H' = 0), from the series of H(w) = i tau^2:
        // w = c1 tau + c2 tau^2 + c3 tau^3, c1^2 = 2i/X, c2 = i nu / (3 X^2),
        // c3 = -i c1 (1 / (12 X) - 5 nu^2 / (36 X^3)).
        let w2_0 = C::new(0.0, 2.0 * nu / (3.0 * big_x * big_x));
        let w3_0 = C::new(
            0.0,
            -6.0 * (1.0 / (12.0 * big_x) - 5.0 * nu * nu / (36.0 * big_x.powi(3))),
        )
        .mul(p[j].w1);
        st[0][j] = [zero, p[j].w1, w2_0, w3_0];
        st[1][j] = st[0][j];
    }
    let na_max = p.iter().map(|q| q.na).max().unwrap_or(0);
    for a in 1..=na_max {
        for (l, dir) in [1.0, -1.0].into_iter().enumerate() {
            let step: [f64; N] = std::array::from_fn(|j| dir * 3.0 * p[j].h);
            let tau: [f64; N] = std::array::from_fn(|j| dir * (3 * a) as f64 * p[j].h);
            let done: [bool; N] = std::array::from_fn(|j| a > p[j].na);
            let (wn, v) = anchors(p, &st[l], &step, &tau, done);
            for j in 0..N {
                if done[j] {
                    continue;
                }
                let h = p[j].h;
                let [w0, d, w2, w3] = st[l][j];
                // w' = 2 i tau / H', and from its derivatives
                // w'' = (2 i - H'' w'^2) / H', w''' = -(H''' w'^3 + 3 H'' w' w'') / H'.
                let v = v[j];
                let r = one.div(v[1]);
                let dn = C::new(0.0, 2.0 * tau[j]).mul(r);
                let w2n = i2.sub(v[2].mul(dn).mul(dn)).mul(r);
                let w3n = v[3]
                    .mul(dn)
                    .mul(dn)
                    .mul(dn)
                    .add(v[2].mul(dn).mul(w2n).scale(3.0))
                    .mul(r)
                    .scale(-1.0);
                let wn = wn[j];
                // The two nodes between this anchor and the previous one: septic
                // Hermite on the interval (half-length s = 3h/2, derivatives in
                // tau scaled by s^j) at a third of the way from each end.
                let s = 1.5 * h;
                let (lo, hi) = if dir > 0.0 {
                    ([w0, d, w2, w3], [wn, dn, w2n, w3n])
                } else {
                    ([wn, dn, w2n, w3n], [w0, d, w2, w3])
                };
                let herm = |a: [C; 4], b: [C; 4]| {
                    // f(-1/3) from the ends a = f(-1), b = f(1).
                    a[0].scale(1808.0 / 2187.0)
                        .add(b[0].scale(379.0 / 2187.0))
                        .add(a[1].scale(992.0 / 2187.0 * s))
                        .sub(b[1].scale(292.0 / 2187.0 * s))
                        .add(a[2].scale(224.0 / 2187.0 * s * s))
                        .add(b[2].scale(88.0 / 2187.0 * s * s))
                        .add(a[3].scale(64.0 / 6561.0 * s * s * s))
                        .sub(b[3].scale(32.0 / 6561.0 * s * s * s))
                };
                let flip = |v: [C; 4]| [v[0], v[1].scale(-1.0), v[2], v[3].scale(-1.0)];
                let left = herm(lo, hi);
                let right = herm(flip(hi), flip(lo));
                let (near, far) = if dir > 0.0 {
                    (left, right)
                } else {
                    (right, left)
                };
                let base = 6 * (a - 1) + 3 * l;
                let o = &mut out[j];
                for (i, wk) in [near, far, wn].into_iter().enumerate() {
                    (o.wr[base + i], o.wi[base + i]) = (wk.re, wk.im);
                    o.tau[base + i] = dir * (3 * a - 2 + i) as f64 * h;
                }
                st[l][j] = [wn, dn, w2n, w3n];
            }
        }
    }
    // Padding up to a multiple of LANES: nodes at tau = 0 add nothing.
    for (q, o) in p.iter().zip(out.iter_mut()) {
        for k in 6 * q.na..o.wr.len() {
            (o.wr[k], o.wi[k], o.tau[k]) = (1.0, 0.0, 0.0);
        }
    }
}

/// Lanes of [`refine`]'s loop: fixed, so the order of the sum (and its bits)
/// does not depend on the machine's vector width.
pub(crate) const LANES: usize = 8;

/// Chebyshev steps accepted by [`refine`]: `|delta| <= STEP_TOL |w|` leaves
/// ~`STEP_TOL^3` relative (about 1e-17).
const STEP_TOL: f64 = 2e-6;

/// `sinh a` for `|a| < 0.5` by its Taylor series (to `a^15`: truncation
/// `< 2e-20` relative), where `(e^a - e^-a)/2` would cancel.
#[inline(always)]
fn sinh_small(a: f64) -> f64 {
    let t = a * a;
    // 1/15!, then 1/13! ... 1/3! (`line::SHM` holds 1/(2k+1)!, k = 1..=10).
    let mut p = SHM[6];
    for &c in SHM[..6].iter().rev() {
        p = p * t + c;
    }
    a + a * (t * p)
}

/// `sh w - w` for `|w|_1 < 1` by its series in `w^2` (to `w^21`).
#[inline(always)]
fn shm_series(wr: f64, wi: f64) -> (f64, f64) {
    let (tr, ti) = (wr * wr - wi * wi, 2.0 * wr * wi);
    // 1/21!, then 1/19! ... 1/3! (`line::SHM`).
    let (mut pr, mut pi) = (SHM[9], 0.0);
    for &c in SHM[..9].iter().rev() {
        let r = pr * tr - pi * ti + c;
        pi = pr * ti + pi * tr;
        pr = r;
    }
    // p t w
    let (qr, qi) = (pr * tr - pi * ti, pr * ti + pi * tr);
    (qr * wr - qi * wi, qr * wi + qi * wr)
}

/// The loop of [`refine`] (compiled at each vector width by it).
#[inline(always)]
fn refine_body(
    wr: &mut [f64],
    wi: &mut [f64],
    tau: &[f64],
    big_x: f64,
    nu: f64,
) -> (f64, f64, f64) {
    let mut acc_re = [0.0; LANES];
    let mut acc_im = [0.0; LANES];
    let mut worst = [0.0f64; LANES];
    for ((cr, ci), ct) in wr
        .chunks_exact_mut(LANES)
        .zip(wi.chunks_exact_mut(LANES))
        .zip(tau.chunks_exact(LANES))
    {
        let cr: &mut [f64; LANES] = cr.try_into().unwrap();
        let ci: &mut [f64; LANES] = ci.try_into().unwrap();
        let ct: &[f64; LANES] = ct.try_into().unwrap();
        let mut vr = [0.0; LANES];
        let mut vi = [0.0; LANES];
        let mut ratio = [0.0; LANES];
        for j in 0..LANES {
            let (w_re, w_im, t) = (cr[j], ci[j], ct[j]);
            let (a, b) = (0.5 * w_re, 0.5 * w_im);
            let e = vmath::exp(a);
            let ei = 1.0 / e;
            let sa = if a.abs() < 0.5 {
                sinh_small(a)
            } else {
                0.5 * (e - ei)
            };
            let ca = 0.5 * (e + ei);
            let (sb, cb) = vmath::sin_cos(b);
            let (s_re, s_im) = (sa * cb, ca * sb); // sh(w/2)
            let (c_re, c_im) = (ca * cb, sa * sb); // ch(w/2)
            let sh_re = 2.0 * (s_re * c_re - s_im * c_im);
            let sh_im = 2.0 * (s_re * c_im + s_im * c_re);
            let q_re = 2.0 * (s_re * s_re - s_im * s_im); // ch w - 1
            let q_im = 4.0 * s_re * s_im;
            let (ms_re, ms_im) = shm_series(w_re, w_im);
            let small = w_re.abs() + w_im.abs() < 1.0;
            let m_re = if small { ms_re } else { sh_re - w_re };
            let m_im = if small { ms_im } else { sh_im - w_im };
            // H - i tau^2 and H', H'', H'''
            let f_re = big_x * q_re - nu * m_re;
            let f_im = big_x * q_im - nu * m_im - t * t;
            let d1_re = big_x * sh_re - nu * q_re;
            let d1_im = big_x * sh_im - nu * q_im;
            let d2_re = big_x * (1.0 + q_re) - nu * sh_re;
            let d2_im = big_x * q_im - nu * sh_im;
            let d3_re = big_x * sh_re - nu * (1.0 + q_re);
            let d3_im = big_x * sh_im - nu * q_im;
            // r = 1/H', u = f r, delta = u + H'' u^2 r / 2
            let inv = 1.0 / (d1_re * d1_re + d1_im * d1_im);
            let (r_re, r_im) = (d1_re * inv, -d1_im * inv);
            let u_re = f_re * r_re - f_im * r_im;
            let u_im = f_re * r_im + f_im * r_re;
            let (u2_re, u2_im) = (u_re * u_re - u_im * u_im, 2.0 * u_re * u_im);
            let (g_re, g_im) = (d2_re * r_re - d2_im * r_im, d2_re * r_im + d2_im * r_re);
            let dl_re = u_re + 0.5 * (g_re * u2_re - g_im * u2_im);
            let dl_im = u_im + 0.5 * (g_re * u2_im + g_im * u2_re);
            // H' at w - delta: H' - H'' delta + H''' delta^2 / 2.
            let (e2_re, e2_im) = (0.5 * (dl_re * dl_re - dl_im * dl_im), dl_re * dl_im);
            let p_re = d1_re - (d2_re * dl_re - d2_im * dl_im) + (d3_re * e2_re - d3_im * e2_im);
            let p_im = d1_im - (d2_re * dl_im + d2_im * dl_re) + (d3_re * e2_im + d3_im * e2_re);
            // e^{-tau^2} 2 i tau / H'
            let k = 2.0 * t * vmath::exp(-t * t) / (p_re * p_re + p_im * p_im);
            vr[j] = k * p_im;
            vi[j] = k * p_re;
            let r = (dl_re.abs() + dl_im.abs()) / (w_re.abs() + w_im.abs());
            // A NaN (overflow) counts as not converged.
            let r = if r.is_nan() { f64::INFINITY } else { r };
            ratio[j] = if t != 0.0 { r } else { 0.0 };
            cr[j] = w_re - dl_re;
            ci[j] = w_im - dl_im;
        }
        for j in 0..LANES {
            acc_re[j] += vr[j];
            acc_im[j] += vi[j];
            worst[j] = worst[j].max(ratio[j]);
        }
    }
    let worst = worst.iter().fold(0.0f64, |m, &r| m.max(r));
    (acc_re.iter().sum(), acc_im.iter().sum(), worst)
}

vmath::simd_fn! {
    /// One Chebyshev step from a full-accuracy evaluation at every node
    /// (`wr`, `wi`, `tau`, padded to a multiple of [`LANES`] with `tau = 0`,
    /// which adds nothing); the moved nodes are written back. Returns
    /// `sum e^{-tau^2} w'(tau)`, `w' = 2 i tau / H'` at the moved nodes, and the
    /// largest `|delta| / |w|` (to check against [`STEP_TOL`]).
    fn refine(wr: &mut [f64], wi: &mut [f64], tau: &[f64], big_x: f64, nu: f64) -> (f64, f64, f64) {
        refine_body(wr, wi, tau, big_x, nu)
    }
}

/// The node sum with libm and Newton run to `1e-8 |w|` at each node: the
/// fallback where [`refine`] does not settle in a few passes (not met in
/// the region; kept so that no node is ever accepted unconverged).
fn refine_newton(wr: &[f64], wi: &[f64], tau: &[f64], big_x: f64, nu: f64) -> C {
    let mut acc = C::new(0.0, 0.0);
    for ((&a, &b), &t) in wr.iter().zip(wi).zip(tau) {
        if t == 0.0 {
            continue;
        }
        let mut w = C::new(a, b);
        let target = C::new(0.0, t * t);
        let mut hp = C::new(0.0, 0.0);
        for _ in 0..50 {
            let hv = h_derivs(w, big_x, nu);
            let delta = hv[0].sub(target).div(hv[1]);
            w = w.sub(delta);
            hp = hv[1].sub(hv[2].mul(delta));
            if delta.abs1() <= 1e-8 * w.abs1() {
                break;
            }
        }
        acc = acc.add(C::new(0.0, 2.0 * t).div(hp).scale((-t * t).exp()));
    }
    acc
}

/// `Int_R e^{-tau^2} w'(tau) dtau` by the trapezoid rule of step `h` on
/// `|tau| <= 3 na h` for each of `N` points, with `flat[j]` scratch for
/// `3 m` values (`m >= 6 na`, a multiple of [`LANES`]): the paths seeded in
/// lock step ([`seed_paths`]), then the nodes of each of the first `len`
/// points (the others are padding, left 0) refined on their own.
#[inline(always)]
fn path_integrals<const N: usize>(p: &[Seed; N], flat: [&mut [f64]; N], len: usize) -> [C; N] {
    let mut nodes = flat.map(|f| {
        let m = f.len() / 3;
        let (wr, rest) = f.split_at_mut(m);
        let (wi, tau) = rest.split_at_mut(m);
        Nodes { wr, wi, tau }
    });
    seed_paths(p, &mut nodes);
    let mut out = [C::new(0.0, 0.0); N];
    for ((o, q), n) in out.iter_mut().zip(p).zip(nodes.iter_mut()).take(len) {
        *o = q.w1.add(refined(n, q)).scale(q.h);
    }
    out
}

/// `sum e^{-tau^2} w'(tau)` over one point's seeded nodes: [`refine`] until
/// every step is within [`STEP_TOL`] (up to 3 passes), else Newton.
#[inline(always)]
fn refined(n: &mut Nodes<'_>, q: &Seed) -> C {
    for _ in 0..3 {
        let (sr, si, worst) = refine(n.wr, n.wi, n.tau, q.big_x, q.nu);
        if worst <= STEP_TOL {
            return C::new(sr, si);
        }
    }
    refine_newton(n.wr, n.wi, n.tau, q.big_x, q.nu)
}

vmath::simd_fn! {
    /// [`path_integrals`] for one point. Dispatched like [`refine`], so that
    /// the chain's `vmath` functions are compiled with FMA where the CPU has it.
    fn path_integral(p: &Seed, flat: &mut [f64]) -> C {
        path_integrals::<1>(&[*p], [flat], 1)[0]
    }
}

vmath::simd_fn! {
    /// [`path_integrals`] for [`LANES`] points in the region (`m <= NODES_REGION`).
    fn path_integral_lanes(
        p: &[Seed; LANES],
        flat: &mut [[f64; 3 * NODES_REGION]; LANES],
        len: usize,
    ) -> [C; LANES] {
        let mut it = flat.iter_mut();
        let flat = p.map(|q| &mut it.next().expect("one buffer per lane")[..3 * nodes_of(q.na)]);
        path_integrals(p, flat, len)
    }
}

/// Nodes of both directions for `na` anchors each, padded to [`LANES`].
#[inline]
fn nodes_of(na: usize) -> usize {
    (6 * na).div_ceil(LANES) * LANES
}

/// The [`Seed`] of `(nu, x)` and the phase `Phi` (see module docs).
#[inline]
fn seed(nu: f64, x: f64) -> (Seed, Dd) {
    let (phi, big_x) = phase(nu, x);
    let h = (0.16 * phi.hi.sqrt()).min(0.5);
    // Anchors every third node, the last at |tau| >= 6.3.
    let na = vmath::ceil_usize(6.3 / (3.0 * h));
    let s = (2.0 / big_x).sqrt() * std::f64::consts::FRAC_1_SQRT_2;
    let w1 = C::new(s, s); // e^{i pi/4} sqrt(2/X)
    (
        Seed {
            h,
            na,
            big_x,
            nu,
            w1,
        },
        phi,
    )
}

/// `Re(e^{-i Phi} J)`, the value from the path integral `J`.
#[inline]
fn finish(phi: Dd, j: C) -> f64 {
    let (c, sn) = phi.cos_sin();
    c * j.re + sn * j.im
}

/// `e^{pi nu/2} K_{i nu}(x)` by the saddle-point integral (see module docs).
pub(crate) fn ks_saddle(nu: f64, x: f64) -> f64 {
    let (p, phi) = seed(nu, x);
    let m = nodes_of(p.na);
    let j = if m <= NODES_REGION {
        // The region's sizes: a smaller buffer to zero (seed_paths writes
        // every entry; zeroing the large one was ~1 % of the time).
        let mut flat = [0.0; 3 * NODES_REGION];
        path_integral(&p, &mut flat[..3 * m])
    } else if 3 * p.na <= NODES_STACK {
        let mut flat = [0.0; 3 * 2 * NODES_STACK];
        path_integral(&p, &mut flat[..3 * m])
    } else {
        let mut flat = vec![0.0; 3 * m];
        path_integral(&p, &mut flat)
    };
    finish(phi, j)
}

/// [`ks_saddle`] at the first `len` of [`LANES`] points (the others are
/// padding, returned as 0), their paths seeded in lock step (same bits as
/// one at a time); if one has more nodes than the region's, or only one
/// point is real, they go one at a time.
pub(crate) fn ks_saddle_lanes(nu: &[f64; LANES], x: &[f64; LANES], len: usize) -> [f64; LANES] {
    let single = |j: usize| if j < len { ks_saddle(nu[j], x[j]) } else { 0.0 };
    if len <= 1 {
        return std::array::from_fn(single);
    }
    let seeds: [(Seed, Dd); LANES] = std::array::from_fn(|j| seed(nu[j], x[j]));
    if seeds.iter().any(|(p, _)| nodes_of(p.na) > NODES_REGION) {
        return std::array::from_fn(single);
    }
    let mut flat = [[0.0; 3 * NODES_REGION]; LANES];
    let j = path_integral_lanes(&seeds.map(|s| s.0), &mut flat, len);
    std::array::from_fn(|k| {
        if k < len {
            finish(seeds[k].1, j[k])
        } else {
            0.0
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The run-time-dispatched pass (AVX-512 or AVX2 where the CPU has them)
    /// gives the same bits as the baseline build, and its sum agrees with
    /// the libm Newton fallback.
    #[test]
    fn refine_is_width_independent_and_matches_newton() {
        for &(nu, x) in &[(60.0, 35.0), (57.0, 43.0), (300.0, 200.0), (1400.0, 300.0)] {
            let (phi, big_x) = phase(nu, x);
            let h = (0.16 * phi.hi.sqrt()).min(0.5);
            let na = (6.3 / (3.0 * h)).ceil() as usize;
            let s = (2.0 / big_x).sqrt() * std::f64::consts::FRAC_1_SQRT_2;
            let m = (6 * na).div_ceil(LANES) * LANES;
            let (mut wr, mut wi, mut tau) = (vec![0.0; m], vec![0.0; m], vec![0.0; m]);
            let p = Seed {
                h,
                na,
                big_x,
                nu,
                w1: C::new(s, s),
            };
            seed_paths(
                &[p],
                &mut [Nodes {
                    wr: &mut wr,
                    wi: &mut wi,
                    tau: &mut tau,
                }],
            );
            let (mut wr2, mut wi2) = (wr.clone(), wi.clone());
            let got = refine(&mut wr, &mut wi, &tau, big_x, nu);
            let base = refine_body(&mut wr2, &mut wi2, &tau, big_x, nu);
            assert!(got.2 <= STEP_TOL, "{}", got.2);
            assert_eq!(got.0.to_bits(), base.0.to_bits());
            assert_eq!(got.1.to_bits(), base.1.to_bits());
            assert_eq!(wr, wr2);
            assert_eq!(wi, wi2);
            let newton = refine_newton(&wr, &wi, &tau, big_x, nu);
            let scale = (2.0 / big_x).sqrt();
            for (a, b) in [(got.0, newton.re), (got.1, newton.im)] {
                assert!((a - b).abs() <= 1e-15 * scale, "{got:?} {newton:?}");
            }
        }
    }

    /// `x` with `Phi(nu, x) = target`, by bisection (Phi falls as x grows).
    fn x_at_phase(nu: f64, target: f64) -> f64 {
        let (mut lo, mut hi) = (1e-3 * nu, nu * (1.0 - 1e-12));
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if phase(nu, mid).0.hi > target {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        0.5 * (lo + hi)
    }

    /// Paths seeded eight at a time (lanes with 5 and 6 anchors, which stop
    /// at different rounds) give each point the bits of a single call; with
    /// one point of more nodes than the region's, every lane goes alone; a
    /// part-full batch gives its real lanes the same bits.
    #[test]
    fn lanes_match_single_calls() {
        let mut nu = [20.0, 60.0, 60.0, 57.0, 300.0, 1400.0, 800.0, 45.0];
        let mut x = [9.0, 0.0, 35.0, 43.0, 200.0, 300.0, 700.0, 0.0];
        (x[1], x[7]) = (x_at_phase(60.0, 5.5), x_at_phase(45.0, 12.0));
        let na: Vec<usize> = (0..LANES).map(|j| seed(nu[j], x[j]).0.na).collect();
        assert!(na.contains(&5) && na.contains(&6), "{na:?}");
        for round in 0..2 {
            if round == 1 {
                // Phi = 0.5: more nodes than NODES_REGION.
                (nu[3], x[3]) = (60.0, x_at_phase(60.0, 0.5));
                assert!(nodes_of(seed(nu[3], x[3]).0.na) > NODES_REGION);
            }
            for len in [1, 3, LANES] {
                // Only the first len lanes are real (the queue's padding).
                let lanes = ks_saddle_lanes(&nu, &x, len);
                for j in 0..len {
                    let one = ks_saddle(nu[j], x[j]).to_bits();
                    assert_eq!(lanes[j].to_bits(), one, "nu = {}, x = {}", nu[j], x[j]);
                }
            }
        }
    }

    /// Below the region (`Phi` down to 0.3, where more than `NODES_STACK`
    /// nodes go to the heap) the rule still agrees with the independent
    /// turning-band rule of `line.rs`: measured <= 1.1e-15 of the envelope.
    #[test]
    fn agrees_with_band_rule_below_the_threshold() {
        for &nu in &[20.0, 60.0, 600.0] {
            for &target in &[0.3, 0.7, 1.0, 2.0, 3.0, 4.0, 5.0] {
                let x = x_at_phase(nu, target);
                let band = super::super::line::ks_line(nu, x, true);
                let env = (2.0 * std::f64::consts::PI).sqrt()
                    * (nu * nu - x * x + nu.powf(4.0 / 3.0)).powf(-0.25);
                let e = (ks_saddle(nu, x) - band).abs() / env;
                assert!(e <= 2e-15, "nu = {nu}, Phi = {target}: {e:e}");
            }
        }
    }
}
