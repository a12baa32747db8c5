"""wedgecontact.bessel_k_imag against mpmath, plus shape and error behaviour."""

import math

import mpmath
import numpy as np
import pytest

import wedgecontact as wc
from wedgecontact import _core

# ~50 points: all regions (x < nu oscillatory, turning point x ~ nu, x > nu
# monotone, tiny and large x, nu = 0).
NUS = [0.0, 0.3, 1.0, 2.5, 5.0, 10.0, 20.0, 35.0, 60.0]
XS = [0.003, 0.1, 0.9, 2.0, 4.9, 9.5, 10.5, 19.0, 33.0, 59.0]
POINTS = sorted(
    {(n, x) for i, n in enumerate(NUS) for j, x in enumerate(XS) if (i + j) % 2 == 0}
    | {(0.0, 1.0), (1.0, 1.0), (10.0, 10.0), (35.0, 35.0), (60.0, 0.5), (0.5, 60.0)}
)
TOL = 1e-11


def reference_scaled(nu, x):
    """e^{pi nu/2} K_{i nu}(x) with mpmath at 40 digits."""
    with mpmath.workdps(40):
        k = mpmath.besselk(1j * mpmath.mpf(nu), mpmath.mpf(x))
        return float(mpmath.re(k) * mpmath.exp(mpmath.pi * nu / 2))


def envelope(nu, x):
    """Amplitude of the scaled function in its oscillatory region x < nu."""
    return math.sqrt(2 * math.pi) * (nu * nu - x * x + nu ** (4.0 / 3.0)) ** -0.25


def test_point_count():
    assert 45 <= len(POINTS) <= 70
    assert sum(1 for n, x in POINTS if x < n) >= 15


@pytest.mark.parametrize("nu,x", POINTS)
def test_against_mpmath(nu, x):
    ref = reference_scaled(nu, x)
    ours = wc.bessel_k_imag(nu, x, scaled=True)
    if x < nu:
        err = abs(ours - ref) / envelope(nu, x)
    else:
        err = abs(ours - ref) / abs(ref)
    assert err < TOL, f"nu={nu} x={x}: {ours!r} vs {ref!r} (err {err:.2e})"


def test_vectorised_equals_scalar_calls():
    nu = np.array([p[0] for p in POINTS])
    x = np.array([p[1] for p in POINTS])
    vec = wc.bessel_k_imag(nu, x, scaled=True)
    one = [wc.bessel_k_imag(float(n), float(v), scaled=True) for n, v in zip(nu, x)]
    np.testing.assert_array_equal(vec, one)
    # the native scalar entry point gives the same numbers
    assert _core.bessel_k_imag_scalar(2.0, 1.5, False) == wc.bessel_k_imag(2.0, 1.5)


def test_known_value_k0():
    # K_0(1) = 0.42102443824070833...
    assert wc.bessel_k_imag(0.0, 1.0) == pytest.approx(0.42102443824070833, rel=1e-14, abs=0)


@pytest.mark.parametrize("nu,x", [(0.0, 1.0), (1.0, 0.5), (3.0, 2.0), (8.0, 12.0), (20.0, 5.0)])
def test_scaled_vs_unscaled(nu, x):
    k = wc.bessel_k_imag(nu, x)
    ks = wc.bessel_k_imag(nu, x, scaled=True)
    assert ks == pytest.approx(k * math.exp(math.pi * nu / 2), rel=1e-13, abs=1e-300)


def test_scaled_survives_underflow():
    # K_{800 i}(1) ~ e^{-400 pi}: underflows to 0; the scaled value does not.
    assert wc.bessel_k_imag(800.0, 1.0) == 0.0
    ks = wc.bessel_k_imag(800.0, 1.0, scaled=True)
    assert math.isfinite(ks) and abs(ks) <= 2 * envelope(800.0, 1.0)
    assert abs(ks) > 0


def test_even_in_nu():
    x = np.array([0.5, 2.0, 7.0])
    np.testing.assert_array_equal(wc.bessel_k_imag(-3.0, x), wc.bessel_k_imag(3.0, x))


def test_scalar_in_float_out():
    v = wc.bessel_k_imag(1.0, 2.0)
    assert type(v) is float
    assert type(wc.bessel_k_imag(np.float64(1.0), np.array(2.0))) is float
    assert type(wc.bessel_k_imag(1, 2)) is float  # ints are accepted


def test_broadcasting_shapes():
    nu = np.linspace(0, 5, 3).reshape(3, 1)
    x = np.array([0.5, 1.0, 2.0, 4.0])
    out = wc.bessel_k_imag(nu, x)
    assert out.shape == (3, 4) and out.dtype == np.float64
    for i in range(3):
        for j in range(4):
            assert out[i, j] == wc.bessel_k_imag(float(nu[i, 0]), float(x[j]))
    assert wc.bessel_k_imag(2.0, [1.0, 2.0]).shape == (2,)
    assert wc.bessel_k_imag([[1.0]], 2.0).shape == (1, 1)
    assert wc.bessel_k_imag(np.zeros((2, 0)), 1.0).shape == (2, 0)
    assert wc.bessel_k_imag(1.0, np.ones((2, 3, 4))).shape == (2, 3, 4)


def test_non_contiguous_and_other_dtypes():
    x = np.linspace(0.5, 10, 40)
    np.testing.assert_array_equal(
        wc.bessel_k_imag(1.5, x[::3]), wc.bessel_k_imag(1.5, x[::3].copy())
    )
    xf = x.astype(np.float32)
    np.testing.assert_array_equal(
        wc.bessel_k_imag(1.5, xf), wc.bessel_k_imag(1.5, xf.astype(np.float64))
    )
    np.testing.assert_array_equal(
        wc.bessel_k_imag(np.arange(3), 2.0), wc.bessel_k_imag([0.0, 1.0, 2.0], 2.0)
    )
    xt = np.asfortranarray(np.linspace(0.5, 3, 6).reshape(2, 3))
    np.testing.assert_array_equal(
        wc.bessel_k_imag(1.0, xt), wc.bessel_k_imag(1.0, np.ascontiguousarray(xt))
    )


def test_fast_paths_match_the_broadcast_path():
    # Equal-shape float64 arrays and pairs of floats skip the broadcasting
    # layer: same numbers, shapes and types as through it (lists go through it).
    nu = np.linspace(0.0, 40.0, 12).reshape(3, 4)
    x = np.linspace(0.05, 50.0, 12).reshape(3, 4)
    ref = wc.bessel_k_imag(nu.tolist(), x.tolist())
    for a, b in [(nu, x), (np.asfortranarray(nu), np.asfortranarray(x)), (nu.T, x.T)]:
        out = wc.bessel_k_imag(a, b)
        assert out.shape == a.shape and out.dtype == np.float64
        np.testing.assert_array_equal(out, ref if a.shape == ref.shape else ref.T)
    big = wc.bessel_k_imag(nu.astype(">f8"), x.astype(">f8"))
    np.testing.assert_array_equal(big, ref)
    v = wc.bessel_k_imag(float(nu[1, 2]), float(x[1, 2]), scaled=True)
    assert type(v) is float
    assert v == wc.bessel_k_imag(np.array(nu[1, 2]), np.array(x[1, 2]), scaled=True)
    with pytest.raises(ValueError, match=r"nu .*1500"):
        wc.bessel_k_imag(1501.0, 1.0)


def test_shape_mismatch():
    with pytest.raises(ValueError, match="broadcast"):
        wc.bessel_k_imag([1.0, 2.0], [1.0, 2.0, 3.0])


@pytest.mark.parametrize("x", [0.0, -1.0, float("nan"), float("inf"), -float("inf")])
def test_bad_x(x):
    with pytest.raises(ValueError, match=r"x .*> 0"):
        wc.bessel_k_imag(1.0, x)


def test_bad_x_inside_array():
    with pytest.raises(ValueError, match=r"invalid x = NaN"):
        wc.bessel_k_imag(1.0, [1.0, 2.0, float("nan")])
    with pytest.raises(ValueError, match=r"invalid x = -2"):
        wc.bessel_k_imag([1.0, 1.0], [[1.0, -2.0]])


@pytest.mark.parametrize("nu", [float("nan"), float("inf")])
def test_bad_nu(nu):
    with pytest.raises(ValueError, match=r"nu .*finite"):
        wc.bessel_k_imag(nu, 1.0)


@pytest.mark.parametrize("bad", ["1.0", None, 1j, [1 + 2j], object()])
def test_type_errors(bad):
    with pytest.raises(TypeError, match="x must be"):
        wc.bessel_k_imag(1.0, bad)
    with pytest.raises(TypeError, match="nu must be"):
        wc.bessel_k_imag(bad, 1.0)


def test_naive_baseline_binding():
    # Where x >= nu the naive integral is accurate; the baseline exists for benchmarks.
    nu = np.array([0.0, 1.0, 2.0, 5.0])
    x = np.array([1.0, 2.0, 3.0, 8.0])
    naive = _core.bessel_k_imag_naive(nu, x)
    np.testing.assert_allclose(naive, wc.bessel_k_imag(nu, x), rtol=1e-9)
    with pytest.raises(ValueError, match="x"):
        _core.bessel_k_imag_naive(np.array([1.0]), np.array([0.0]))
    with pytest.raises(ValueError, match="length"):
        _core.bessel_k_imag_naive(np.array([1.0]), np.array([1.0, 2.0]))


def test_published_values():
    # Published independently of this package, with the scaling e^{pi nu/2} of
    # scaled=True (checked against Arb to the 15 digits given).
    assert wc.bessel_k_imag(10.0, 3.0) == pytest.approx(-6.37599397987386e-8, rel=1e-14, abs=0)
    for nu, x, want in [
        (10.0, 5.0, -0.718332716656816),
        (100.0, 3.0, 0.0824577014681303),
    ]:
        got = wc.bessel_k_imag(nu, x, scaled=True)
        assert abs(got - want) <= 5e-15 * envelope(nu, x), (nu, x, got)


def test_domain_constants_and_docs():
    assert _core.BESSEL_NU_MAX == 1500.0 and _core.BESSEL_X_MAX == 1500.0
    doc = wc.bessel_k_imag.__doc__ or ""
    assert f"|nu| <= {_core.BESSEL_NU_MAX:g}" in doc
    assert f"0 < x <= {_core.BESSEL_X_MAX:g}" in doc
    # The edges themselves are inside.
    assert math.isfinite(wc.bessel_k_imag(_core.BESSEL_NU_MAX, _core.BESSEL_X_MAX, scaled=True))
    assert math.isfinite(wc.bessel_k_imag(-_core.BESSEL_NU_MAX, 5e-324, scaled=True))


@pytest.mark.parametrize(
    "nu,x,name",
    [(1500.5, 1.0, "nu"), (-2000.0, 1.0, "nu"), (1.0, 1500.5, "x"), (800.0, 1e5, "x")],
)
def test_outside_the_domain_raises(nu, x, name):
    with pytest.raises(ValueError, match=rf"invalid {name} = .*validated domain"):
        wc.bessel_k_imag(nu, x)
    with pytest.raises(ValueError, match=rf"invalid {name}"):
        wc.bessel_k_imag([0.5, nu], [1.0, x], scaled=True)


def arb_scaled(nu, x):
    """e^{pi nu/2} K_{i nu}(x) by python-flint, precision raised until the ball
    is below 1e-20 of max(|value|, envelope)."""
    from flint import acb, arb, ctx

    m = envelope(nu, x) if x < nu else 0.0
    prec = 128
    old = ctx.prec
    try:
        while True:
            ctx.prec = prec
            s = (arb.pi() * arb(nu) / 2).exp() * acb(arb(x)).bessel_k(acb(0, arb(nu))).real
            if s.is_finite() and s.rad() < arb(1e-20) * max(abs(s.mid()), arb(m)):
                return float(s.mid())
            prec *= 2
            assert prec <= 1 << 16, (nu, x)
    finally:
        ctx.prec = old


def test_random_points_over_the_domain_against_arb():
    # A small seeded sample of the domain (the dense check with ~60 000 points is
    # crates/kernel/tests/bessel_dense.rs); same metric and target as the Rust tests.
    rng = np.random.default_rng(831)
    n = 200
    nu = rng.uniform(0, 1500, n)
    x = np.where(
        np.arange(n) % 2 == 0,
        10 ** rng.uniform(-10, math.log10(1500), n),
        np.minimum(nu * rng.uniform(0.5, 1.5, n) + 1e-3, 1500),
    )
    got = wc.bessel_k_imag(nu, x, scaled=True)
    worst = 0.0
    for a, b, g in zip(nu, x, got):
        ref = arb_scaled(float(a), float(b))
        m = envelope(a, b) if b < a else 0.0
        worst = max(worst, abs(g - ref) / max(abs(ref), m, 2.2250738585072014e-308))
    assert worst <= 5e-14, worst
