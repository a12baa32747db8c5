"""The plane-strain wedge under a line load on one face, by the Mellin transform
(issue 23, check 4): the 2-D reference that a load uniform along the edge must
reproduce when the 3-D kernels ``K`` and ``L`` are integrated over ``dz``.

Independent of the 3-D kernels: the Airy stress function of the wedge
``0 <= phi <= alpha`` (plane strain, shear modulus 1) is a Mellin superposition

    Phi = (1 / 2 pi i) Int_{c - i inf}^{c + i inf} r^(lam + 1) F(phi; lam) dlam,
    F = a1 cos((lam + 1) phi) + a2 sin((lam + 1) phi) + a3 cos((lam - 1) phi) + a4 sin((lam - 1) phi)

with, per term, ``r^(1 - lam) sigma_phiphi = lam (lam + 1) F``, ``r^(1 - lam)
sigma_rphi = -lam F'`` and the displacements ``2 r^(-lam) (u_r, u_phi)`` of
Barber's table (``(-(lam+1) cos, (lam+1) sin)`` for ``cos((lam+1) phi)``,
``((kappa - lam) cos, (kappa + lam) sin)`` for ``cos((lam-1) phi)``, and the
sine analogues; checked symbolically against the plane-strain Hooke law).

A unit line load at ``r = 1`` on the face ``phi = alpha``: its Mellin transform
(``r sigma(r, alpha) = (1 / 2 pi i) Int r^lam sigma~(lam) dlam``) is
``-1`` for the normal pressure (``sigma_phiphi = -delta(r - 1)``) and ``+1``
for the tangential traction pointing away from the edge (``sigma_rphi =
delta(r - 1)``). The face ``phi = 0`` is sliding (``u_phi = sigma_rphi = 0``),
clamped (``u_r = u_phi = 0``) or free (``sigma_phiphi = sigma_rphi = 0``).
Four linear equations per ``lam`` give ``F``; the transform of the normal
displacement of the loaded face into the wedge is ``W(lam) = -u_phi(alpha)``.
The contour ``0 < c < Re lam_1`` (``lam_1`` the wedge's first eigenvalue)
makes the displacement vanish at the edge: the 2-D displacements are defined
up to a rigid motion, so the comparison is between differences in ``r``.

The 3-D kernels are per ``1 / (2 pi theta)``, ``theta = G / (1 - nu)``: a unit
line load along the edge gives ``Int K dz = 2 pi / (1 - nu) * w`` (and ``L``
likewise), ``w`` the 2-D displacement at ``G = 1``.

Closed forms of the half-plane (``alpha = pi``, free), used to subtract the
part of ``W`` that decays slowly (``1 / lam``) so that the inversion
integrand decays exponentially:

- tangential: ``w = (1 - 2 nu) / 2 * H(r - 1)`` (the step of Johnson's (2.19),
  ahead of the force into the solid), so ``lam W = (1 - 2 nu) / 2``;
- normal (Flamant): ``w = -(1 - nu) / pi ln|r - 1|``, so
  ``lam W = -(1 - nu) cot(pi lam)``.

For Problem A at 90 degrees (the reflection) the tangential ``lam W`` is the
same constant, and the normal one is ``-(1 - nu) cot(pi lam / 2)``.
"""

from __future__ import annotations

import math
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

FaceName = Literal["sliding", "clamped", "free"]
LoadName = Literal["normal", "tangential"]

__all__ = ["transform", "half_plane_transform", "integrated_difference", "l_star_symbol"]


def _basis(lam: NDArray[Any], phi: float, nu: float) -> dict[str, NDArray[Any]]:
    """Per basis function (last axis, 4): ``F``, ``F'``, ``2 u_r``, ``2 u_phi`` at
    ``phi``, all times ``exp(-|Im lam| phi)`` (no overflow far up the contour)."""
    kap = 3.0 - 4.0 * nu
    lp, lm = lam + 1.0, lam - 1.0
    damp = np.abs(lam.imag) * phi

    def cos_sin(z: NDArray[Any]) -> tuple[NDArray[Any], NDArray[Any]]:
        e1, e2 = np.exp(1j * z - damp), np.exp(-1j * z - damp)
        return 0.5 * (e1 + e2), -0.5j * (e1 - e2)

    cp, sp = cos_sin(lp * phi)
    cm, sm = cos_sin(lm * phi)
    f = np.stack([cp, sp, cm, sm], axis=-1)
    df = np.stack([-lp * sp, lp * cp, -lm * sm, lm * cm], axis=-1)
    ur = np.stack([-lp * cp, -lp * sp, (kap - lam) * cm, (kap - lam) * sm], axis=-1)
    up = np.stack([lp * sp, -lp * cp, (kap + lam) * sm, -(kap + lam) * cm], axis=-1)
    return {"f": f, "df": df, "ur": ur, "up": up}


def transform(
    lam: ArrayLike, alpha: float, nu: float, face: FaceName, load: LoadName
) -> NDArray[Any]:
    """Mellin transform ``W(lam)`` of the normal displacement (into the wedge) of
    the face ``phi = alpha`` under a unit line load at ``r = 1`` (module docs)."""
    lam = np.atleast_1d(np.asarray(lam, dtype=np.complex128))
    b0, ba = _basis(lam, 0.0, nu), _basis(lam, alpha, nu)
    l1 = lam[:, None]
    s_pp = lambda b: l1 * (l1 + 1.0) * b["f"]  # noqa: E731  r^(1-lam) sigma_phiphi
    s_rp = lambda b: -l1 * b["df"]  # noqa: E731  r^(1-lam) sigma_rphi
    rows0 = {
        "sliding": (b0["up"], s_rp(b0)),
        "clamped": (b0["ur"], b0["up"]),
        "free": (s_pp(b0), s_rp(b0)),
    }[face]
    m = np.stack([rows0[0], rows0[1], s_pp(ba), s_rp(ba)], axis=1)
    rhs = np.zeros((lam.size, 4), dtype=np.complex128)
    if load == "normal":
        rhs[:, 2] = -1.0
    else:
        rhs[:, 3] = 1.0
    # the rows at phi = alpha carry exp(-|Im lam| alpha), and so does u_phi(alpha):
    # the unscaled right-hand side gives a / exp(-|Im lam| alpha), and W directly
    a = np.linalg.solve(m, rhs[..., None])[..., 0]
    return -0.5 * np.sum(ba["up"] * a, axis=-1)


def half_plane_transform(lam: ArrayLike, nu: float, load: LoadName) -> NDArray[Any]:
    """The closed form of ``W`` for the half-plane (module docs)."""
    lam = np.atleast_1d(np.asarray(lam, dtype=np.complex128))
    if load == "normal":
        return -(1.0 - nu) / (np.tan(math.pi * lam) * lam)
    return (1.0 - 2.0 * nu) / (2.0 * lam) + 0.0 * lam


def integrated_difference(
    r: float,
    r_ref: float,
    alpha: float,
    nu: float,
    face: FaceName,
    load: LoadName,
    c: float = 0.25,
    dt: float = 0.02,
    tail: float = 1e-12,
) -> float:
    """``D(r) - D(r_ref)`` in the units of the 3-D kernel integrated over ``dz``,
    where ``D`` is the 2-D wedge's displacement minus the half-plane's: the
    plane-strain limit of ``Int K_* dz`` (normal load) or ``Int L_* dz``
    (tangential), load at ``x = 1``, up to a constant.

    The inversion runs along ``Re lam = c`` by the trapezoidal rule (spectrally
    accurate: the integrand is analytic and decays exponentially), out to where
    the integrand falls below ``tail`` relative to its peak (or to 1).
    """
    lr, lref = math.log(r), math.log(r_ref)
    total, peak, t0 = 0.0, 0.0, 0.0
    while True:
        t = t0 + dt * np.arange(400)
        lam = c + 1j * t
        d = transform(lam, alpha, nu, face, load) - half_plane_transform(lam, nu, load)
        g = np.real((np.exp(lam * lr) - np.exp(lam * lref)) * d)
        w = np.where(t == 0.0, 0.5, 1.0)
        total += float(np.sum(w * g))
        peak = max(peak, float(np.max(np.abs(g))))
        if float(np.max(np.abs(g[-100:]))) < tail * max(peak, 1.0):
            break
        if t0 > 600.0:
            raise ArithmeticError(f"the Mellin integrand did not decay (alpha = {alpha}, {face})")
        t0 = float(t[-1]) + dt
    # (1 / 2 pi) Int_R = (1 / pi) Int_0^inf Re, times 2 pi / (1 - nu)
    return 2.0 * dt * total / (1.0 - nu)


def l_star_symbol(lam: ArrayLike, alpha: float, nu: float, face: FaceName) -> NDArray[Any]:
    """Closed form of ``lam (W - W_half_plane)`` for the tangential load: the
    Mellin symbol of the plane-strain limit of ``L_*`` (solved symbolically
    from the same four conditions; ``docs/friction_lstar.md``).

    - sliding: ``-(1 - nu) (lam + 1) sin 2a / (sin 2a lam + lam sin 2a)``
    - free: ``-(1 - nu) lam (lam + 1) sin^2 a / (lam^2 sin^2 a - sin^2 a lam)``
    - clamped: ``-(1 - nu) (lam (lam + 1) sin^2 a - 2 (1 - 2 nu)(1 - nu))
      / (lam^2 sin^2 a - 4 (1 - nu)^2 + kappa sin^2 a lam)``
    """
    lam = np.atleast_1d(np.asarray(lam, dtype=np.complex128))
    s2, s1 = math.sin(2.0 * alpha), math.sin(alpha) ** 2
    if face == "sliding":
        return -(1.0 - nu) * (lam + 1.0) * s2 / (np.sin(2.0 * alpha * lam) + lam * s2)
    if face == "free":
        return -(1.0 - nu) * lam * (lam + 1.0) * s1 / (lam**2 * s1 - np.sin(alpha * lam) ** 2)
    kap = 3.0 - 4.0 * nu
    den = lam**2 * s1 - 4.0 * (1.0 - nu) ** 2 + kap * np.sin(alpha * lam) ** 2
    return -(1.0 - nu) * (lam * (lam + 1.0) * s1 - 2.0 * (1.0 - 2.0 * nu) * (1.0 - nu)) / den
