"""Issue 6, section 3: property tests with hypothesis."""

import math

import numpy as np
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st

import wedgecontact as wc

nus = st.floats(0.0, 1500.0)
xs = st.floats(-10.0, math.log10(1500.0)).map(lambda e: min(10.0**e, 1500.0))


@settings(max_examples=300, deadline=None)
@given(nu=nus, x=xs)
def test_bessel_finite_even_and_scaled_consistent(nu, x):
    ks = wc.bessel_k_imag(nu, x, scaled=True)
    assert math.isfinite(ks)
    assert wc.bessel_k_imag(-nu, x, scaled=True) == ks
    k = wc.bessel_k_imag(nu, x)
    assert math.isfinite(k)
    assert abs(k - ks * math.exp(-math.pi * nu / 2)) <= 1e-13 * abs(ks) + 1e-300


@settings(max_examples=100, deadline=None)
@given(nu=st.floats(0.0, 40.0), x=st.floats(0.5, 40.0))
def test_bessel_satisfies_the_ode(nu, x):
    # x^2 K'' + x K' - (x^2 - nu^2) K = 0, central differences in x, with a
    # step that resolves the local oscillation (wavelength ~ x / nu).
    h = 2e-4 * x / (1.0 + nu / x)

    def k(t):
        return wc.bessel_k_imag(nu, t, scaled=True)

    k0, kp, km = k(x), k(x + h), k(x - h)
    d1, d2 = (kp - km) / (2 * h), (kp - 2 * k0 + km) / h**2
    residual = x * x * d2 + x * d1 - (x * x - nu * nu) * k0
    # Scale: the largest term of the equation; the FD error is O(h^2).
    scale = max(x * x * abs(d2), x * abs(d1), abs(x * x - nu * nu) * abs(k0), 1e-300)
    envelope = math.sqrt(2 * math.pi) * (abs(nu * nu - x * x) + nu ** (4 / 3) + 1) ** -0.25
    assert abs(residual) <= 1e-5 * max(scale, (nu * nu + x * x) * envelope)


faces = st.sampled_from(["sliding", "clamped", "free"])


@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    face=faces,
    frac=st.floats(0.35, 0.95),
    r=st.floats(0.3, 3.0),
    x=st.floats(0.3, 3.0),
    dz=st.floats(-2.0, 2.0),
    c=st.floats(0.2, 5.0),
)
# a subnormal dz once gave NaN (the s-grid's softplus scale overflowed)
@example(face="sliding", frac=0.75, r=1.0, x=1.0, dz=2.2250738585e-313, c=1.0)
def test_k_star_symmetric_and_homogeneous(face, frac, r, x, dz, c):
    alpha = frac * (2 * math.pi if face == "free" else math.pi)
    w = wc.Wedge(alpha, 0.3, face)
    k = w.k_star(r, x, dz)
    scale = 1.0 / (r + x)
    assert abs(k - w.k_star(x, r, dz)) <= 1e-9 * scale
    assert abs(c * w.k_star(c * r, c * x, c * dz) - k) <= 1e-9 * scale


def influence(sol, lam):
    """Independent dense operator for Problem A at 90 degrees (kernel 1/R + 1/R+,
    the mirror image): exact cell integrals of 1/R, midpoint rule for 1/R+."""
    xg, yg = np.meshgrid(sol.x, sol.y)
    px, py = xg.ravel(), yg.ravel()
    h = sol.h

    def rect(x1, x2, y1, y2):
        def f(x, y):
            a = np.where(x == 0, 0.0, x * np.arcsinh(y / np.where(x == 0, 1, np.abs(x))))
            b = np.where(y == 0, 0.0, y * np.arcsinh(x / np.where(y == 0, 1, np.abs(y))))
            return a + b

        return f(x2, y2) - f(x1, y2) - f(x2, y1) + f(x1, y1)

    dx = px[:, None] - px[None, :]
    dy = py[:, None] - py[None, :]
    c = rect(dx - h / 2, dx + h / 2, dy - h / 2, dy + h / 2)
    # The solver's discretisation: midpoint rule for the smooth K_* part.
    mirror = h * h / np.sqrt((2 * lam + px[:, None] + px[None, :]) ** 2 + dy**2)
    return c + mirror


@settings(max_examples=6, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    compliance=st.sampled_from([0.0, 0.2, 0.5]),
    delta=st.floats(0.02, 0.08),
    a0=st.floats(0.2, 0.5),
)
def test_solver_pressure_properties(compliance, delta, a0):
    s = wc.Scene(face="sliding", compliance=compliance, delta=delta, a0=a0)
    sol = wc.solve(s, h=0.125)
    q = sol.pressure
    assert np.all(q >= 0)
    assert np.all(q[~sol.contact] == 0)
    # The discretised complementarity problem, checked with an operator
    # assembled here from the formulas, not by the solver.
    c = influence(sol, s.lam)
    xg, yg = np.meshgrid(sol.x, sol.y)
    gap = delta - s.a0 * xg**2 - s.b0 * yg**2
    w = (c @ q.ravel()).reshape(q.shape) + compliance * q**s.beta - gap
    # The solver's promise (RESIDUAL_TOL = 1e-10): max |min(w, c_pp q)| <= 1e-10 max |g|
    # on its grid; the slack covers rounding between this dense product and its FFT one.
    phi = np.minimum(w, np.diag(c).reshape(q.shape) * q)
    assert np.abs(phi).max() <= 1.01e-10 * np.abs(gap).max()
    # P grows with delta.
    bigger = wc.solve(
        wc.Scene(face="sliding", compliance=compliance, delta=delta * 1.2, a0=a0),
        h=0.125,
    )
    assert bigger.force > sol.force
