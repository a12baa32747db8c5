"""Bessel functions of imaginary order and the elastic-wedge kernel."""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _core
from ._arrays import (
    FaceArg,
    FloatOrArray,
    as_real,
    as_real_array,
    broadcast_call,
    enum_name,
    outer_call,
)

__all__ = ["bessel_k_imag", "Wedge"]


def bessel_k_imag(nu: ArrayLike, x: ArrayLike, scaled: bool = False) -> FloatOrArray:
    """Macdonald function of imaginary order ``K_{i nu}(x)``.

    Parameters
    ----------
    nu : real scalar or array
        Order (the function is even in ``nu``), ``|nu| <= 1500``.
    x : real scalar or array
        Argument, ``0 < x <= 1500``.
    scaled : bool
        If true, return ``exp(pi |nu| / 2) K_{i nu}(x)``, which stays
        representable where ``K_{i nu}(x)`` underflows (large ``nu``, ``x < nu``).

    Notes
    -----
    ``nu`` and ``x`` broadcast like numpy ufunc arguments; the result is a float64
    array of the broadcast shape, or a Python float if both are scalars.

    Accuracy: on that domain (TOMS 831's) the scaled value is within 5e-14
    of Arb (``crates/kernel/tests/bessel_reference.rs``), relative to ``max(|value|, envelope)`` with the
    envelope ``sqrt(2 pi) (nu^2 - x^2 + nu^(4/3))^(-1/4)`` where ``x < nu``.
    Values below the double range (``x >~ |nu| + 708``) come out as 0 or subnormal.

    Raises ValueError (naming the parameter and its valid range) for input
    outside that domain (including NaN and infinities); TypeError for
    non-numeric input.
    """
    if not isinstance(scaled, (bool, int)):
        raise TypeError(f"scaled must be a bool, got {type(scaled).__name__}")
    if type(nu) is float and type(x) is float:
        # Two Python floats: the scalar binding (same checks and errors).
        return _core.bessel_k_imag_scalar(nu, x, bool(scaled))
    if (
        type(nu) is np.ndarray
        and type(x) is np.ndarray
        and nu.dtype == np.float64
        and x.dtype == np.float64
        and nu.ndim > 0
        and nu.shape == x.shape
    ):
        # Equal-shape float64 arrays (the usual vectorised call): nothing to
        # broadcast or convert, which saves most of the wrapper's time.
        flat = _core.bessel_k_imag(nu.reshape(-1), x.reshape(-1), bool(scaled))
        return flat.reshape(nu.shape)
    return broadcast_call(
        lambda n, v: _core.bessel_k_imag(n, v, bool(scaled)), (("nu", nu), ("x", x))
    )


class Wedge:
    """Elastic wedge of aperture ``alpha`` (radians) with Poisson ratio ``nu``.

    ``face`` is the condition on the face ``phi = 0``: ``"sliding"`` (or
    ``"A"``), ``"clamped"`` (``"B"``) or ``"free"`` (``"C"``). The punch loads
    the face ``phi = alpha``.

    Valid ranges: ``alpha`` in ``[ALPHA_MIN, pi]`` for sliding and clamped
    faces, in ``[FREE_ALPHA_MIN, 2 pi)`` for the free face (the module
    constants ``wedgecontact.ALPHA_MIN`` and ``wedgecontact.FREE_ALPHA_MIN``;
    thinner wedges raise ``ValueError``); ``nu`` in ``(-1, 0.5]``.
    """

    __slots__ = ("_w",)

    def __init__(
        self,
        alpha: float = math.pi / 2,
        nu: float = 0.3,
        face: FaceArg = "sliding",
        tol: "float | None" = None,
    ) -> None:
        face = enum_name(face, "face", _core.Face)
        args = (as_real(alpha, "alpha"), as_real(nu, "nu"), face)
        if tol is None:
            self._w = _core.Wedge(*args)
        else:  # kernel accuracy target in (0, 1) (default 1e-10)
            self._w = _core.Wedge(*args, tol=as_real(tol, "tol"))

    @property
    def alpha(self) -> float:
        """Aperture in radians."""
        return self._w.alpha

    @property
    def nu(self) -> float:
        """Poisson ratio."""
        return self._w.nu

    @property
    def face(self) -> str:
        """Condition on the face ``phi = 0``: ``"sliding"``, ``"clamped"`` or ``"free"``."""
        return self._w.face

    @property
    def problem(self) -> str:
        """The paper's letter of the problem: ``"A"``, ``"B"`` or ``"C"``."""
        return self._w.problem

    @property
    def tol(self) -> float:
        """Accuracy target of ``K_*`` (absolute, relative to ``1/(r + x)``)."""
        return self._w.tol

    def k_star(self, r: ArrayLike, x: ArrayLike, dz: ArrayLike) -> FloatOrArray:
        """Regular part ``K_*(r, x, dz)`` of the kernel.

        ``r, x > 0`` are distances from the edge of the observation and load
        points, ``dz = z - y`` their offset along the edge; numpy broadcasting.
        Inputs that broadcast as an outer product (such as ``r[:, None, None]``,
        ``x[None, :, None]``, ``dz[None, None, :]``) go through the tabulated
        grid path of :meth:`k_star_grid`.

        Accepted: ``r, x`` in ``[1e-300, 1e300]``, ``|dz| <= 1e300``; tiny and
        huge scales are evaluated by homogeneity, ``K_*(t r, t x, t dz) =
        K_*(r, x, dz) / t``. Where the Psi line is used, also ``min(r, x) >=
        1e-200 max(r, x)`` over the call's points, and a quadrature within
        4 GiB: its cost grows like ``|dz| / min(r, x)`` (about ``<= 5e5``).
        Outside, a ``ValueError`` naming the range.
        """
        named = (("r", r), ("x", x), ("dz", dz))
        return outer_call(self._w.k_star_grid, self._w.k_star, named)

    def k_star_grid(self, r: ArrayLike, x: ArrayLike, dz: ArrayLike) -> NDArray[np.float64]:
        """``K_*(r[a], x[b], dz[l])`` at every ``a, b, l``: shape ``(len(r), len(x), len(dz))``.

        ``r``, ``x`` and ``dz`` are 1-D (a scalar counts as one value). The
        Bessel tables and the sums over the kernel's quadrature are shared
        along each axis, which makes this much faster than the same points
        given to :meth:`k_star` as equal-shape arrays, with the same numbers:
        bit for bit while ``r`` and ``x`` hold at most 48 distinct radii;
        beyond, ``K_*`` is interpolated in the radii from Chebyshev nodes with
        its error held below ``tol``.
        """
        vectors = []
        for name, v in (("r", r), ("x", x), ("dz", dz)):
            a = as_real_array(v, name)
            if a.ndim > 1:
                raise ValueError(f"{name} must be 1-D or a scalar, got shape {a.shape}")
            vectors.append(np.ascontiguousarray(a, dtype=np.float64).reshape(-1))
        flat = self._w.k_star_grid(*vectors)
        return np.asarray(flat, dtype=np.float64).reshape([v.size for v in vectors])

    def green(self, r: ArrayLike, x: ArrayLike, dz: ArrayLike) -> FloatOrArray:
        """Full kernel ``K = 1/R + K_*``, ``R = sqrt((r - x)^2 + dz^2)`` (inf at ``R = 0``)."""
        return broadcast_call(self._w.green, (("r", r), ("x", x), ("dz", dz)))

    def __repr__(self) -> str:
        return f"Wedge(alpha={self.alpha!r}, nu={self.nu!r}, face={self.face!r})"

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Wedge):
            return NotImplemented
        return (self.alpha, self.nu, self.face) == (other.alpha, other.nu, other.face)

    def __hash__(self) -> int:
        return hash((self.alpha, self.nu, self.face))
