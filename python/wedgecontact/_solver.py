"""The contact problem: Scene, solve, Solution, Table 1."""

from __future__ import annotations

import dataclasses
import json
import math
from typing import Any, ClassVar, Dict, List, Optional, Tuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _core, _repr
from ._arrays import (
    DomainArg,
    FloatOrArray,
    MethodArg,
    as_real,
    broadcast_call,
    enum_name,
    serde_inf,
)
from ._errors import ToleranceError
from ._kernel import Wedge
from ._punch import Punch
from ._report import Attempt
from ._scene import SceneLike

__all__ = ["Scene", "Solution", "solve", "table1"]

_FACES = {
    "a": "sliding",
    "sliding": "sliding",
    "b": "clamped",
    "clamped": "clamped",
    "c": "free",
    "free": "free",
}
_REAL_FIELDS = ("alpha", "nu", "lam", "eps", "a0", "b0", "compliance", "beta", "delta", "gamma")
_LOAD_FIELDS = ("delta", "gamma", "force", "center")


@dataclasses.dataclass(frozen=True)
class Scene:
    """A contact problem in the dimensionless variables of the paper (spec section 4).

    Parameters
    ----------
    face : "sliding" ("A"), "clamped" ("B") or "free" ("C")
        Condition on the unloaded face ``phi = 0`` of the wedge.
    alpha : float
        Aperture in radians: ``[ALPHA_MIN, pi]`` (sliding, clamped),
        ``[FREE_ALPHA_MIN, 2 pi)`` (free); see ``wedgecontact.ALPHA_MIN``.
    nu : float
        Poisson ratio in ``(-1, 0.5]``.
    lam : float
        ``a / b``, distance of the rectangle's centre from the edge, ``> eps``;
        ``math.inf`` is the half-space.
    eps : float
        Half-width ``c / b`` of the rectangle ``S = {|x| <= eps, |y| <= 1}``.
    a0, b0 : float
        Curvatures ``b / (2 R1)`` across and ``b / (2 R2)`` along the edge.
    compliance : float
        Coating compliance ``A >= 0`` (0: bare wedge).
    beta : float
        Coating exponent in ``(0, 1)``.
    delta, gamma : float
        Indentation and rotation of the punch (displacement control).
    force : float or None
        If given (``> 0``), force control: ``delta`` is solved for (and
        ``delta``/``gamma`` given here are ignored).
    center : float or None
        With ``force``: its point of application ``H / b``, inside
        ``(lam - eps, lam + eps)``; ``gamma`` is then solved for too.
    punch : Punch or None
        The punch's shape (:class:`Punch`); None is the paraboloid from
        ``a0``, ``b0`` (which are ignored when a punch is given). Flat bases
        must lie strictly inside ``S``; no bounded base may reach the edge.

    Notes
    -----
    The defaults are the scene of the paper's Table 1 with ``A = 0.3``.
    Invalid values raise ValueError naming the parameter and its valid range.
    """

    face: str = "sliding"
    alpha: float = math.pi / 2
    nu: float = 0.3
    lam: float = 1.0
    eps: float = 0.5
    a0: float = 0.3
    b0: float = 0.05
    compliance: float = 0.3
    beta: float = 0.4
    delta: float = 0.05
    gamma: float = 0.0
    force: Optional[float] = None
    center: Optional[float] = None
    punch: Optional[Punch] = None

    def __post_init__(self) -> None:
        face = enum_name(self.face, "face", _core.Face)
        canonical = _FACES.get(face.lower())
        if canonical is None:
            raise ValueError(
                f'invalid face = {self.face!r}: must be one of "sliding" (or "A"), '
                f'"clamped" ("B"), "free" ("C")'
            )
        object.__setattr__(self, "face", canonical)
        for name in _REAL_FIELDS:
            object.__setattr__(self, name, as_real(getattr(self, name), name))
        for name in ("force", "center"):
            value = getattr(self, name)
            if value is not None:
                object.__setattr__(self, name, as_real(value, name))
        if self.punch is not None and not isinstance(self.punch, Punch):
            raise TypeError(
                f"punch must be a wedgecontact.Punch or None, got {type(self.punch).__name__}"
            )
        object.__setattr__(self, "_native_scene", self._build_native())

    def _build_native(self) -> Any:
        return _core.Scene.from_dict(self._rust_form())

    def _rust_form(self) -> Dict[str, Any]:
        """The Rust crate's serde form (``load`` tagged by its kind) as Python objects."""
        d = self.to_dict()
        for name in _LOAD_FIELDS:
            del d[name]
        if self.force is None and self.center is not None:
            raise ValueError(
                "invalid center: it is the point of application of a given force; pass force too"
            )
        if self.force is None:
            d["load"] = {"displacement": {"delta": self.delta, "gamma": self.gamma}}
        else:
            d["load"] = {"force": {"force": self.force, "center": self.center}}
        return d

    @property
    def problem(self) -> str:
        """The paper's letter: "A", "B" or "C"."""
        return {"sliding": "A", "clamped": "B", "free": "C"}[self.face]

    @property
    def force_control(self) -> bool:
        """True when the force is given (``delta`` is then an unknown)."""
        return self.force is not None

    def wedge(self) -> Wedge:
        """The elastic wedge of this scene (``alpha, nu, face``)."""
        return Wedge(self.alpha, self.nu, self.face)

    kind: ClassVar[str] = "dimensionless"
    units: ClassVar[str] = "dimensionless"

    def solve(
        self,
        tol: float = 1e-4,
        h: Optional[float] = None,
        method: MethodArg = "auto",
        max_iter: Optional[int] = None,
        kernel_tol: Optional[float] = None,
        domain: DomainArg = "auto",
    ) -> "Solution":
        """Solve (see :func:`wedgecontact.solve`)."""
        opts = _check_solve_options(tol, h, method, max_iter, kernel_tol, domain)
        native = object.__getattribute__(self, "_native_scene")
        try:
            raw = _core.solve(native, *opts)
        except ToleranceError as e:
            if isinstance(e.best, Solution) and e.best.scene is None:
                e.best.scene = self
            raise
        return Solution(raw, self)

    def _solve_curve(self, scenes: List[Any], warm: bool, **solve_kwargs: Any) -> List[Any]:
        """Solve ``scenes`` (copies of this scene at other loads) in order, each
        warm-started from the previous when ``warm`` (for :func:`wedgecontact.curve`)."""
        opts = _check_solve_options(**solve_kwargs)
        natives = [object.__getattribute__(s, "_native_scene") for s in scenes]
        raws, err = _core.curve(natives, warm, *opts)
        if err is not None:
            best = getattr(err, "best", None)
            if isinstance(err, ToleranceError) and isinstance(best, Solution):
                best.scene = scenes[len(raws)]
            raise err
        return [Solution(raw, s) for raw, s in zip(raws, scenes)]

    def with_load(self, *, delta: Optional[float] = None, force: Optional[float] = None) -> "Scene":
        """A copy at indentation ``delta`` (displacement control) or at ``force``
        (force control, keeping ``center``)."""
        if delta is not None:
            return self.replace(delta=delta, force=None, center=None)
        return self.replace(force=force)

    def replace(self, **changes: Any) -> "Scene":
        """A copy with some fields changed (validated again)."""
        return dataclasses.replace(self, **changes)

    def _fit_coating(
        self, deltas: Any, forces: Any, fit: List[str], weights: Any, tol: float, h: Any
    ) -> Tuple[Dict[str, Any], Dict[str, Any], "Scene"]:
        """The Rust fit on this scene: (raw result, its dimensionless part, fitted scene)."""
        native = object.__getattribute__(self, "_native_scene")
        raw = _core.fit_coating(native, deltas, forces, fit, weights, tol, h)
        return raw, raw, self.replace(compliance=raw["compliance"], beta=raw["beta"])

    def to_dict(self) -> Dict[str, Any]:
        """The fields as a dict (``lam = inf`` stays a float; the punch as
        :meth:`Punch.to_dict`, left out when None)."""
        d = {f.name: getattr(self, f.name) for f in dataclasses.fields(self)}
        if self.punch is None:
            del d["punch"]
        else:
            d["punch"] = self.punch.to_dict()
        return d

    def to_json(self) -> str:
        """The Rust crate's serde JSON (``{"face": ..., "load": {"displacement":
        {"delta": ..., "gamma": ...}}}``; ``lam = inf`` as ``"inf"``)."""
        return str(object.__getattribute__(self, "_native_scene").to_rust_json())

    @classmethod
    def from_json(cls, s: str) -> "Scene":
        """Inverse of :meth:`to_json` (missing fields take their defaults).

        Also reads the flat form of :meth:`to_dict` (``delta``, ``gamma``,
        ``force``, ``center`` at the top level).
        """
        try:
            d = json.loads(s)
        except (TypeError, json.JSONDecodeError) as exc:
            raise ValueError(f"invalid scene JSON: {exc}") from None
        if not isinstance(d, dict):
            raise ValueError("invalid scene JSON: expected an object")
        d = dict(d)
        load = d.pop("load", None)
        if isinstance(load, dict) and len(load) == 1:
            kind, values = next(iter(load.items()))
            if kind == "displacement" and isinstance(values, dict):
                d.update(delta=values.get("delta", 0.0), gamma=values.get("gamma", 0.0))
            elif kind == "force" and isinstance(values, dict):
                d.update(force=values.get("force"), center=values.get("center"))
            else:
                raise ValueError(f"invalid scene JSON: unknown load {kind!r}")
        elif load is not None:
            raise ValueError("invalid scene JSON: load must be an object with one key")
        if "lam" in d:
            d["lam"] = serde_inf(d["lam"])
        names = {f.name for f in dataclasses.fields(cls)}
        unknown = sorted(set(d) - names)
        if unknown:
            raise ValueError(f"invalid scene JSON: unknown field(s) {', '.join(unknown)}")
        if d.get("punch") is not None:
            d["punch"] = Punch.from_dict(d["punch"])
        return cls(**d)


class Solution:
    """A converged contact solution (from :func:`solve`): the fields of the Rust
    ``Solution`` (its serde form), with numpy arrays; a field Rust adds later
    appears here as it comes.

    Attributes
    ----------
    force, center, delta, gamma, h : float
        ``P``, ``H / b``, indentation, rotation, node spacing.
    rectangle : tuple of float
        ``(x_lo, x_hi, y_lo, y_hi)``, the computational rectangle solved on
        (x measured from ``lam``); the contact lies strictly inside it.
    x, y : 1-D float64 arrays
        Node coordinates.
    pressure : 2-D float64 array, ``pressure[j, i]`` at ``(x[i], y[j])``.
    contact : 2-D bool array, ``pressure > 0``.
    iterations : int
    residuals : 1-D float64 array, relative residual after each iteration.
    method : str, ``"picard"`` or ``"newton"``.
    attempts : list of Attempt, every method run on the finest grid, as data
        (method, termination, iterations, residual, contraction L, h).
    solves : int, inner solves on the finest grid (more than one under force control).
    error_estimate : float, estimated relative error, from the last grids, of the
        load's unknown: under displacement control ``|force / P - 1|``, ``P`` the
        force of the continuous problem at the given ``delta`` (the rim-corrected
        force for a flat punch); under force control (``Scene(force=...)``, where
        ``force`` is the given one) ``|delta / delta_exact - 1|``, nothing about ``gamma``
        or the pressure. Meant to bracket that error; NaN with one grid.
    estimate_rule : str, how it was estimated: "fitted", "clipped", "preasymptotic",
        "oscillating", "one_difference", "unchanged" or "unavailable".
    estimate_order : float, convergence order the estimate used (NaN if none).
    force_value : str, what ``force`` is: "finest_grid" (never extrapolated), or
        "rim_corrected" for a bare flat punch: the finest grid's P times
        sqrt(A / A_h), the base's area over that of its nodes' cells.
    levels : list of (h, P) per grid solved ((h, delta) under force control).
    kernel_tol, residual_tol : float, the kernel and iteration tolerances used.
    timings : dict of seconds (kernel, assembly, iteration, total).
    no_contact : bool, True when the punch does not touch.
    """

    force: float
    force_value: str
    center: float
    delta: float
    gamma: float
    h: float
    rectangle: Tuple[float, float, float, float]
    x: NDArray[np.float64]
    y: NDArray[np.float64]
    pressure: NDArray[np.float64]
    contact: NDArray[np.bool_]
    iterations: int
    residuals: NDArray[np.float64]
    method: str
    attempts: List[Attempt]
    solves: int
    error_estimate: float
    estimate_rule: str
    estimate_order: float
    levels: List[Tuple[float, float]]
    kernel_tol: float
    residual_tol: float
    timings: Dict[str, float]
    no_contact: bool

    _repr_html_ = _repr.solution_html  # Jupyter: key figures and a pressure picture

    def __init__(self, raw: Any, scene: Optional[Scene] = None) -> None:
        self._raw = raw
        self.scene: Optional[Scene] = scene
        d = raw.to_dict()
        #: The field names, in the Rust order (the serde form's keys).
        self.fields: Tuple[str, ...] = tuple(d)
        shape = (len(d["y"]), len(d["x"]))
        for name, value in d.items():
            setattr(self, name, _from_serde(name, value, shape))

    def pressure_at(self, x: ArrayLike, y: ArrayLike) -> FloatOrArray:
        """Pressure at ``(x, y)``: exact at nodes, bilinear between, 0 outside the rectangle.

        numpy broadcasting; scalars give a float.
        """
        return broadcast_call(self._raw.pressure_at, (("x", x), ("y", y)))

    @property
    def contact_size(self) -> tuple:
        """Semi-axes ``(along x, along y)`` of the contact set (resolution ``h/2``)."""
        return tuple(_core.contact_size(self._raw))

    def to_dict(self, arrays: bool = True) -> Dict[str, Any]:
        """Plain JSON-safe data (NaN as None); arrays as nested lists when ``arrays``."""
        from ._io import solution_dict

        return solution_dict(self, arrays=arrays)

    def plot(self, path: Optional[str] = None, **kwargs: Any) -> Any:
        """Pressure map with the contact boundary and the edge direction, and the
        profiles ``q(x, 0)``, ``q(0, y)`` (matplotlib); saved to ``path`` if given.
        Returns the Figure."""
        from ._plot import plot_solution

        return plot_solution(self, path=path, **kwargs)

    def __repr__(self) -> str:
        return (
            f"Solution(force={self.force:.6g}, center={self.center:.6g}, delta={self.delta:.6g}, "
            f"gamma={self.gamma:.6g}, h={self.h:g}, grid={self.x.size}x{self.y.size}, "
            f"method={self.method!r}, iterations={self.iterations})"
        )


def _from_serde(name: str, value: Any, shape: Tuple[int, int]) -> Any:
    """A field of the Rust ``Solution``'s serde form as the Python attribute:
    read-only numpy arrays (``pressure`` and ``contact`` as 2-D grids), the
    rectangle as ``(x_lo, x_hi, y_lo, y_hi)``, tuples for pairs."""
    if name in ("x", "y", "residuals", "pressure"):
        arr = np.asarray(value, dtype=np.float64)
    elif name == "contact":
        arr = np.asarray(value, dtype=np.bool_)
    elif name == "rectangle":
        return (value["x_lo"], value["x_hi"], -value["y_half"], value["y_half"])
    elif name == "levels":
        return [tuple(level) for level in value]
    elif name == "attempts":
        return [Attempt.from_serde(a) for a in value]
    else:
        return value
    if name in ("pressure", "contact"):
        arr = arr.reshape(shape)
    arr.flags.writeable = False
    return arr


def _check_options(tol: Any, h: Any, method: Any, domain: Any = "auto") -> tuple:
    tol = as_real(tol, "tol")
    if h is not None:
        h = as_real(h, "h")
    method = enum_name(method, "method", _core.Method)
    domain = enum_name(domain, "domain", _core.Domain)
    return tol, h, method, domain


def _check_solve_options(
    tol: Any = 1e-4,
    h: Any = None,
    method: Any = "auto",
    max_iter: Any = None,
    kernel_tol: Any = None,
    domain: Any = "auto",
) -> tuple:
    """The options of :func:`solve`, checked, in ``_core.solve``'s order."""
    tol, h, method, domain = _check_options(tol, h, method, domain)
    if max_iter is not None and (isinstance(max_iter, bool) or not isinstance(max_iter, int)):
        raise TypeError(f"max_iter must be an int, got {type(max_iter).__name__}")
    if max_iter is not None and max_iter < 1:
        raise ValueError(f"invalid max_iter = {max_iter}: must be >= 1")
    if kernel_tol is not None:
        kernel_tol = as_real(kernel_tol, "kernel_tol")
    return tol, h, method, max_iter, kernel_tol, domain


def solve(
    scene: SceneLike,
    tol: float = 1e-4,
    h: Optional[float] = None,
    method: MethodArg = "auto",
    max_iter: Optional[int] = None,
    kernel_tol: Optional[float] = None,
    domain: DomainArg = "auto",
) -> Any:
    """Solve the contact problem of ``scene``: a :class:`Scene` gives a
    :class:`Solution`, a :class:`PhysicalScene` a :class:`PhysicalSolution`.

    Parameters
    ----------
    tol : float in (0, 1)
        Target relative error of ``P`` when ``h`` is chosen automatically:
        grids are refined (at least three) until the error estimate is below
        ``tol``. It also sets the kernel tolerance (``tol / 100``) and the
        iteration's residual tolerance (``min(1e-10, tol / 1000)``).
    h : float or None
        Fixed node spacing (``2 eps / h`` must be an integer), or None to
        refine until the error estimate is below ``tol``.
    method : "auto", "picard" or "newton"
    max_iter : int or None
        Iteration budget of one method run (None: the solver's default).
    kernel_tol : float in (0, 1e-3] or None
        For experts: tolerance of ``K_*`` relative to ``1/(r + x)`` instead of
        ``tol / 100``.
    domain : "auto" or "fixed"
        The computational rectangle. "auto": the bounding box of
        ``S0 = {g > 0}`` (which holds the contact) on whole multiples of the
        coarsest ``h``, enlarged when the contact reaches a side (force
        control: re-solved until it holds ``S0`` of the solved load).
        "fixed": the paper's ``S = {|x| <= eps, |y| <= 1}``. Either way a
        solution is only returned when its contact is strictly inside;
        ``Solution.rectangle`` says which was used.

    Raises
    ------
    DomainError
        A ValueError: the contact reaches a side of the "fixed" rectangle, or
        would reach the edge of the wedge (attributes rectangle, side, suggested_eps).
    ValueError
        Invalid input (the message names the parameter and its range).
    ToleranceError
        ``tol`` cannot be reached within the memory budget (a ConvergenceError;
        ``best`` holds the best solution and its estimate). Raised early.
    ConvergenceError
        The iteration did not converge (attributes method, iterations, residual, hint).
    KeyboardInterrupt
        Ctrl-C while solving (the solver is stopped).
    """
    if not isinstance(scene, SceneLike):
        raise TypeError(
            f"scene must be a wedgecontact.Scene or PhysicalScene, got {type(scene).__name__}"
        )
    return scene.solve(
        tol=tol, h=h, method=method, max_iter=max_iter, kernel_tol=kernel_tol, domain=domain
    )


def table1(
    tol: float = 1e-4,
    h: Optional[float] = None,
    method: MethodArg = "auto",
    domain: DomainArg = "auto",
) -> List[Dict[str, Any]]:
    """Table 1 of the paper, computed: one dict per row (problem, compliance,
    x, q, paper_q, force, paper_force, q_rel, force_rel, h, error_estimate,
    method, iterations, timings, error). ``q`` and ``force`` are times 1e3 like
    the paper; a row whose computation failed has ``q = None`` and ``error`` set."""
    tol, h, method, domain = _check_options(tol, h, method, domain)
    return list(_core.table1(tol, h, method, domain))
