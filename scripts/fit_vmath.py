#!/usr/bin/env python3
"""Coefficients of the polynomials in crates/kernel/src/bessel/vmath.rs, and their error.

    python3 scripts/fit_vmath.py

Fits, by mpmath.chebyfit (Chebyshev interpolation at 40 digits), then rounds to doubles:

* ``(e^r - 1 - r) / r^2`` on ``|r| <= 0.3466`` (degree 9; ``exp``);
* ``(cos r - 1) / r^2`` and ``(sin r / r - 1) / r^2`` as polynomials in ``z = r^2`` on
  ``|r| <= pi/4`` (slightly beyond; degrees 6 and 5; ``sin_cos``).

Then evaluates each in double arithmetic exactly as vmath.rs does (Horner, no fused
multiply-add) on 20 001 points and prints the largest error in ulp against mpmath:
relative for ``e^r`` and ``sin r``, absolute over the double epsilon for ``cos r``
(which is near 1), for the fitted and for the Taylor coefficients they replaced.
"""

from __future__ import annotations

import math

import mpmath as mp
import numpy as np

mp.mp.dps = 40
EPS = 2.0**-52
R_EXP = 0.3466
R_TRIG = math.pi / 4 * 1.0004


def _exp_p(r):
    if abs(r) > mp.mpf(10) ** -10:
        return (mp.exp(r) - 1 - r) / r**2
    return mp.mpf(1) / 2 + r / 6 + r * r / 24


def _cos_p(z):
    if z > mp.mpf(10) ** -20:
        return (mp.cos(mp.sqrt(z)) - 1) / z
    return mp.mpf(-1) / 2 + z / 24


def _sin_p(z):
    if z > mp.mpf(10) ** -20:
        return (mp.sin(mp.sqrt(z)) / mp.sqrt(z) - 1) / z
    return mp.mpf(-1) / 6 + z / 120


def horner(c, t):
    p = np.full_like(t, c[0])
    for q in c[1:]:
        p = p * t + q
    return p


def main() -> None:
    exp_c = [float(c) for c in mp.chebyfit(_exp_p, [-R_EXP, R_EXP], 10)]
    cos_c = [float(c) for c in mp.chebyfit(_cos_p, [0, R_TRIG**2], 7)]
    sin_c = [float(c) for c in mp.chebyfit(_sin_p, [0, R_TRIG**2], 6)]
    taylor_exp = [1 / math.factorial(k) for k in range(13, 1, -1)]
    taylor_cos = [(-1) ** k / math.factorial(2 * k) for k in range(8, 0, -1)]
    taylor_sin = [(-1) ** k / math.factorial(2 * k + 1) for k in range(8, 0, -1)]

    r = np.linspace(-R_EXP, R_EXP, 20001)
    ref = [mp.exp(mp.mpf(float(v))) for v in r]
    for name, c in (("fit", exp_c), ("taylor", taylor_exp)):
        v = 1.0 + r * (1.0 + r * horner(c, r))
        err = max(float(abs((mp.mpf(float(a)) - b) / b)) for a, b in zip(v, ref)) / EPS
        print(f"exp  {name:6s} {len(c):2d} coefficients: {err:.3f} ulp")
    print("EXP_C =", [repr(c) for c in exp_c])

    r = np.linspace(-R_TRIG, R_TRIG, 20001)
    z = r * r
    for name, cc, sc in (("fit", cos_c, sin_c), ("taylor", taylor_cos, taylor_sin)):
        cv = 1.0 + z * horner(cc, z)
        sv = r + r * (z * horner(sc, z))
        ec = max(float(abs(mp.mpf(float(a)) - mp.cos(mp.mpf(float(t))))) for a, t in zip(cv, r))
        es = max(
            float(abs(mp.mpf(float(a)) - mp.sin(mp.mpf(float(t)))) / abs(mp.sin(mp.mpf(float(t)))))
            for a, t in zip(sv, r)
            if t != 0
        )
        print(
            f"cos  {name:6s} {len(cc):2d} coefficients: {ec / EPS:.3f} ulp of 1; "
            f"sin {len(sc):2d}: {es / EPS:.3f} ulp"
        )
    print("COS_C =", [repr(c) for c in cos_c])
    print("SIN_C =", [repr(c) for c in sin_c])


if __name__ == "__main__":
    main()
