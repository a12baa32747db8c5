//! What a `K_*` evaluation accepts and what it will cost, decided before
//! anything is allocated.
//!
//! `K_*` is homogeneous of degree -1: `K_*(t r, t x, t dz) = K_*(r, x, dz) / t`.
//! Inputs whose largest radius lies outside `[2^-SCALE_FREE, 2^SCALE_FREE]` are
//! evaluated at `t = 2^k` times themselves, largest radius in `[1/2, 1)`, and the
//! value multiplied by `t` (exact in binary floating point); inside that range
//! nothing is rescaled, so ordinary inputs keep their bits.
//!
//! The Psi line's trapezoid rule in `s` needs about `6 |dz|_max / min(r + x)`
//! nodes (the `cos(dz s)` oscillation up to `s ~ (2 u_max + ln(1/tol)) / min(r + x)`),
//! each holding two rows of `n` orders per radius: near the edge (`r, x -> 0`
//! at fixed `dz`) that grows without bound. [`psi_bytes`] counts it from the
//! rule's plan ([`super::sgrid::SPlan`]); an evaluation that would exceed
//! [`KSTAR_BYTES_MAX`] is refused with an `InvalidInput` naming `dz`.

/// Radii and `|dz|` of one evaluation lie in `[RADIUS_MIN, RADIUS_MAX]`
/// (`|dz| <= RADIUS_MAX`): `K_* ~ 1/(r + x)` then stays a finite `f64`.
pub const RADIUS_MIN: f64 = 1e-300;
/// See [`RADIUS_MIN`].
pub const RADIUS_MAX: f64 = 1e300;

/// Smallest `min(r, x) / max(r, x)` over the radii of one evaluation on the
/// general route (`r << x`): below it `zeta - 1 ~ x / (2 r)` and the `s` range
/// of the Psi line leave the range of `f64`.
pub const RADIUS_RATIO_MIN: f64 = 1e-200;

/// Largest memory (bytes) one `K_*` evaluation may allocate: Bessel rows of
/// the Psi line, their pair products and the table it returns.
pub const KSTAR_BYTES_MAX: usize = 4 << 30;

/// Largest radii in `[2^-SCALE_FREE, 2^SCALE_FREE]` are evaluated as given.
const SCALE_FREE: i32 = 32;

/// The `k` of the rescaling `t = 2^k` for inputs whose largest radius is
/// `hi` (0 inside the scale-free range).
pub(crate) fn scale_exponent(hi: f64) -> i32 {
    let e = hi.log2().floor() as i32;
    if (-SCALE_FREE..=SCALE_FREE).contains(&e) {
        0
    } else {
        -(e + 1)
    }
}

/// `v 2^k` for `|k| <= 2100` without forming an infinite or zero `2^k`.
pub(crate) fn pow2(v: f64, k: i32) -> f64 {
    let a = k / 3;
    let b = k - 2 * a;
    v * 2f64.powi(a) * 2f64.powi(a) * 2f64.powi(b)
}

/// Peak bytes of the Psi line on `nr` radii and `m` offsets with `orders`
/// orders on an `s` rule of `s_nodes` nodes: the two rows of every radius
/// (`K~` and `Q K~`), the rule itself, the shared series phases and, on the
/// grid path (`grid`), the pair products of a block and their cosine sums.
pub(crate) fn psi_bytes(nr: f64, m: f64, orders: f64, s_nodes: f64, grid: bool) -> f64 {
    let block = (super::sgrid::S_BLOCK as f64).min(s_nodes);
    let rows = nr * 2.0 * orders * s_nodes + 2.0 * s_nodes + 2.0 * orders * s_nodes;
    let pairs = if grid {
        let np = nr * nr;
        2.0 * np * block + m * block + np * m
    } else {
        2.0 * block + nr * m
    };
    8.0 * (rows + pairs)
}

/// `v` as a `usize`, saturating.
pub(crate) fn saturate(v: f64) -> usize {
    v.min(usize::MAX as f64) as usize
}

/// `bytes` in GiB, for messages.
pub(crate) fn gib(bytes: f64) -> f64 {
    bytes / (1u64 << 30) as f64
}

/// Mirror image `1/sqrt((r + x)^2 + dz^2)` (Problem A at 90 degrees); by
/// `hypot` where a square would leave the range of `f64`.
pub(crate) fn mirror(r: f64, x: f64, dz: f64) -> f64 {
    let big = r.max(x).max(dz.abs());
    if (1e-150..=1e150).contains(&big) {
        1.0 / ((r + x).powi(2) + dz * dz).sqrt()
    } else {
        1.0 / (0.5 * r + 0.5 * x).hypot(0.5 * dz) * 0.5
    }
}

/// What [`Wedge::k_star`](super::Wedge::k_star) accepts for a radius.
pub(crate) const RADII: &str = "in [1e-300, 1e300] (distances from the edge)";
/// What [`Wedge::k_star`](super::Wedge::k_star) accepts for `dz`.
pub(crate) const DZ: &str = "finite with |dz| <= 1e300";

pub(crate) fn in_range(v: f64) -> bool {
    (RADIUS_MIN..=RADIUS_MAX).contains(&v)
}

/// `zeta - 1 = ((r - x)^2 + dz^2) / (2 r x)`, exact near `zeta = 1`.
pub(crate) fn zeta_minus_one(r: f64, x: f64, dz: f64) -> f64 {
    ((r - x).powi(2) + dz * dz) / (2.0 * r * x)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rescaling_is_exact_and_spares_ordinary_inputs() {
        assert_eq!(scale_exponent(1.0), 0);
        assert_eq!(scale_exponent(3e9), 0);
        for hi in [1e-300, 1e-200, 1e-12, 1e12, 1e200, 1e300] {
            let k = scale_exponent(hi);
            let t = pow2(hi, k);
            assert!((0.5..1.0).contains(&t), "{hi:e}: {t}");
            assert_eq!(pow2(pow2(hi, k), -k), hi);
        }
        assert_eq!(pow2(1.0, -1074), f64::from_bits(1));
        assert_eq!(pow2(f64::from_bits(1), 1074), 1.0);
    }
}
