//! Bounded fuzzing of the raw-`f64` entry points: `k_imag`, `k_imag_scaled`,
//! `Wedge::new` and `Scene::validate` must never panic, and never return NaN
//! (or infinity) for valid input.
//!
//! `cargo run --release -p wedgecontact-solver --example fuzz [cases] [seed]`
//! (default 1_000_000 cases). Inputs mix raw bit patterns (every NaN payload,
//! subnormal and infinity can occur), special values and values inside and
//! around the valid ranges. Exits non-zero on the first violation.

use std::panic::{catch_unwind, AssertUnwindSafe};
use wedgecontact_kernel::bessel::{k_imag, k_imag_scaled};
use wedgecontact_kernel::wedge::Wedge;
use wedgecontact_solver::{Face, Load, Scene};

/// xorshift64*: a tiny deterministic generator (no dependency needed).
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
    /// A raw pattern, a special value, or a value in `[lo, hi]` (log-spaced when `lo > 0`).
    fn f64_in(&mut self, lo: f64, hi: f64) -> f64 {
        match self.next() % 8 {
            0 => f64::from_bits(self.next()),
            1 => [
                f64::NAN,
                f64::INFINITY,
                f64::NEG_INFINITY,
                0.0,
                -0.0,
                f64::MIN_POSITIVE,
                5e-324,
                f64::MAX,
            ][(self.next() % 8) as usize],
            2 => -self.f64_in(lo, hi),
            _ if lo > 0.0 => (lo.ln() + self.unit() * (hi.ln() - lo.ln())).exp(),
            _ => lo + self.unit() * (hi - lo),
        }
    }
}

fn main() {
    let mut args = std::env::args().skip(1);
    let cases: u64 = args
        .next()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1_000_000);
    let seed: u64 = args.next().and_then(|s| s.parse().ok()).unwrap_or(0x5eed);
    let mut rng = Rng(seed | 1);
    let (mut valid_bessel, mut valid_scene, mut wedges, mut rejected) = (0u64, 0u64, 0u64, 0u64);
    for case in 0..cases {
        let (nu, x) = (rng.f64_in(1e-8, 500.0), rng.f64_in(1e-10, 600.0));
        let outcome = catch_unwind(AssertUnwindSafe(|| (k_imag(nu, x), k_imag_scaled(nu, x))));
        let Ok((k, ks)) = outcome else {
            eprintln!("case {case}: k_imag({nu:e}, {x:e}) panicked");
            std::process::exit(1);
        };
        if nu.is_finite() && x.is_finite() && x > 0.0 {
            valid_bessel += 1;
            let (k, ks) = (
                k.expect("valid input accepted"),
                ks.expect("valid input accepted"),
            );
            if !k.is_finite() || !ks.is_finite() {
                eprintln!("case {case}: K_(i {nu:e})({x:e}) = {k}, scaled {ks}");
                std::process::exit(1);
            }
        } else if k.is_ok() || ks.is_ok() {
            eprintln!("case {case}: invalid ({nu:e}, {x:e}) accepted");
            std::process::exit(1);
        }

        let face = [Face::Sliding, Face::Clamped, Face::Free][(rng.next() % 3) as usize];
        let mut s = Scene::table1(face, rng.f64_in(1e-3, 2.0));
        s.alpha = rng.f64_in(1e-3, 7.0);
        s.nu = rng.f64_in(-1.0, 0.5);
        s.lam = rng.f64_in(0.1, 10.0);
        s.eps = rng.f64_in(0.05, 2.0);
        s.a0 = rng.f64_in(1e-3, 2.0);
        s.b0 = rng.f64_in(1e-3, 2.0);
        s.beta = rng.f64_in(0.01, 1.0);
        s.load = if rng.next().is_multiple_of(2) {
            Load::Displacement {
                delta: rng.f64_in(1e-4, 1.0),
                gamma: rng.f64_in(-0.1, 0.1),
            }
        } else {
            Load::Force {
                force: rng.f64_in(1e-6, 1.0),
                center: None,
            }
        };
        let checked = catch_unwind(AssertUnwindSafe(|| s.validate().is_ok()));
        let Ok(ok) = checked else {
            eprintln!("case {case}: Scene::validate panicked on {s:?}");
            std::process::exit(1);
        };
        if ok {
            valid_scene += 1;
            // Building a wedge costs milliseconds: sample a few of the valid ones.
            if valid_scene % 2000 == 1 && !s.is_half_space() {
                wedges += 1;
                let w = catch_unwind(|| {
                    Wedge::new(s.alpha, s.nu, s.face).map(|w| w.k_star(s.lam, s.lam, 0.1))
                });
                match w {
                    // A finite value, or a typed error (e.g. an aperture outside
                    // the kernel's verified range) are both fine.
                    Ok(Ok(Ok(v))) if v.is_finite() => {}
                    Ok(Err(_)) => rejected += 1,
                    other => {
                        eprintln!("case {case}: wedge for valid {s:?} gave {other:?}");
                        std::process::exit(1);
                    }
                }
            }
        }
    }
    println!(
        "fuzz: {cases} cases, no panic, no NaN: {valid_bessel} valid Bessel inputs, \
         {valid_scene} valid scenes, {wedges} wedges built ({rejected} refused with a typed error)"
    );
}
