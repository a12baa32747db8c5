"""Scenes and solutions in SI units (spec section 4); the conversion is in Rust
(``wedgecontact_solver::units``)."""

from __future__ import annotations

import dataclasses
import json
import math
from typing import TYPE_CHECKING, Any, ClassVar, Dict, List, Optional, Tuple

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
from ._punch import Punch
from ._solver import Scene, Solution

__all__ = ["PhysicalScene", "PhysicalSolution"]

_LENGTHS_MAY_BE_INF = ("R1", "R2", "a")


@dataclasses.dataclass(frozen=True)
class PhysicalScene:
    """A contact problem in SI units; pass the parameters by keyword.

    Parameters
    ----------
    G : float
        Shear modulus of the wedge, Pa.
    R1, R2 : float
        Radii of the paraboloid across (``x``) and along (``y``) the edge, m,
        ``0 < R1 <= R2``; ``math.inf`` for a flat direction. Leave them out
        when ``punch`` is given.
    punch : Punch or None
        Any other punch shape (:class:`Punch`), lengths in m, ``x`` measured
        from the punch axis (distance ``a`` from the edge).
    a : float
        Distance of the punch axis from the edge, m, ``> c``; ``math.inf``: half-space.
    b, c : float
        Half-sizes of the rectangle ``S`` that contains the contact: ``b`` along
        the edge (``y``, also the length scale), ``c`` across it (``x``), m.
    nu : float
        Poisson ratio (default 0.3).
    A : float
        Coating compliance, m / Pa^beta (default 0: bare wedge); ``beta`` its exponent.
    delta : float or None
        Indentation, m (displacement control), with the rotation ``gamma`` (rad).
    P : float or None
        Force, N (force control; give exactly one of ``delta`` and ``P``), and
        optionally ``H``, its point of application, m from the edge.
    face, alpha
        As in :class:`Scene`.

    Notes
    -----
    The dimensionless scene is ``to_scene()``; ``wc.solve(physical_scene)``
    returns a :class:`PhysicalSolution` (SI units, with the dimensionless
    solution in ``.dimensionless``). Invalid values raise ValueError naming the key.
    """

    if TYPE_CHECKING:  # set in __post_init__; not a dataclass field
        _native: _core.PhysicalScene

    G: float
    a: float
    b: float
    c: float
    R1: Optional[float] = None
    R2: Optional[float] = None
    nu: float = 0.3
    A: float = 0.0
    beta: float = 0.4
    delta: Optional[float] = None
    P: Optional[float] = None
    gamma: float = 0.0
    H: Optional[float] = None
    face: str = "sliding"
    alpha: float = math.pi / 2
    punch: Optional[Punch] = None

    kind: ClassVar[str] = "physical"
    units: ClassVar[str] = "SI"

    def __post_init__(self) -> None:
        object.__setattr__(self, "face", enum_name(self.face, "face", _core.Face))
        if self.punch is not None and not isinstance(self.punch, Punch):
            raise TypeError(
                f"punch must be a wedgecontact.Punch or None, got {type(self.punch).__name__}"
            )
        for f in dataclasses.fields(self):
            if f.name in ("face", "punch"):
                continue
            v = getattr(self, f.name)
            if v is None and f.name in ("delta", "P", "H", "R1", "R2"):
                continue
            object.__setattr__(self, f.name, as_real(v, f.name))
        d = {k: v for k, v in self.to_dict().items() if v is not None}
        native = _core.PhysicalScene.from_dict(d)
        object.__setattr__(self, "_native", native)
        object.__setattr__(self, "face", json.loads(native.to_json())["face"])

    def _fields(self) -> Dict[str, Any]:
        return {f.name: getattr(self, f.name) for f in dataclasses.fields(self)}

    @property
    def theta(self) -> float:
        """``G / (1 - nu)``, Pa."""
        return float(self._native.theta)

    def to_scene(self) -> Scene:
        """The dimensionless :class:`Scene` (spec section 4)."""
        return Scene.from_json(self._native.to_scene().to_rust_json())

    @classmethod
    def from_scene(cls, scene: Scene, G: float, b: float) -> "PhysicalScene":
        """The physical scene of a dimensionless one, for shear modulus ``G`` (Pa)
        and length scale ``b`` (m); inverse of :meth:`to_scene`."""
        if not isinstance(scene, Scene):
            raise TypeError(f"scene must be a wedgecontact.Scene, got {type(scene).__name__}")
        native = object.__getattribute__(scene, "_native_scene")
        ps = _core.PhysicalScene.from_scene(native, as_real(G, "G"), as_real(b, "b"))
        return cls.from_json(ps.to_json())

    def replace(self, **changes: Any) -> "PhysicalScene":
        """A copy with some fields changed (validated again)."""
        return dataclasses.replace(self, **changes)

    def to_dict(self) -> Dict[str, Any]:
        """The fields as a dict (``None`` for an absent delta, P, H, R1, R2 or
        punch; the punch as :meth:`Punch.to_dict`)."""
        d = self._fields()
        if self.punch is not None:
            d["punch"] = self.punch.to_dict()
        return d

    def to_json(self) -> str:
        """The JSON of the Rust crate's serde form (infinite lengths as ``"inf"``)."""
        return str(self._native.to_json())

    @classmethod
    def from_json(cls, s: str) -> "PhysicalScene":
        """Read :meth:`to_json`'s JSON; unknown keys and bad values raise ValueError naming them."""
        try:
            d = json.loads(s)
        except (TypeError, json.JSONDecodeError) as exc:
            raise ValueError(f"invalid physical scene JSON: {exc}") from None
        if not isinstance(d, dict):
            raise ValueError("invalid physical scene JSON: expected an object")
        return cls.from_dict(d)

    @classmethod
    def from_dict(cls, d: Dict[str, Any]) -> "PhysicalScene":
        """From a dict of the fields (``"inf"`` accepted for R1, R2, a)."""
        names = [f.name for f in dataclasses.fields(cls)]
        unknown = sorted(set(d) - set(names))
        if unknown:
            raise ValueError(
                f"invalid physical scene: unknown key(s) {', '.join(unknown)} "
                f"(known: {', '.join(names)})"
            )
        required = [f.name for f in dataclasses.fields(cls) if f.default is dataclasses.MISSING]
        missing = [k for k in required if k not in d]
        if missing:
            raise ValueError(f"invalid physical scene: missing key(s) {', '.join(missing)}")
        d = dict(d)
        if d.get("punch") is not None:
            d["punch"] = Punch.from_dict(d["punch"])
        for k in _LENGTHS_MAY_BE_INF:
            if d.get(k) is not None:
                d[k] = serde_inf(d[k])
        return cls(**d)

    def solve(
        self,
        tol: float = 1e-4,
        h: Optional[float] = None,
        method: MethodArg = "auto",
        max_iter: Optional[int] = None,
        kernel_tol: Optional[float] = None,
        domain: DomainArg = "auto",
    ) -> "PhysicalSolution":
        """Solve (see :func:`wedgecontact.solve`) and convert the result to SI units
        (also ``best`` of a ``ToleranceError``)."""
        try:
            sol = self.to_scene().solve(
                tol=tol, h=h, method=method, max_iter=max_iter, kernel_tol=kernel_tol, domain=domain
            )
        except ToleranceError as e:
            if isinstance(e.best, Solution):
                e.best = PhysicalSolution(self, e.best)
            raise
        return PhysicalSolution(self, sol)

    def _solve_curve(self, scenes: List[Any], warm: bool, **solve_kwargs: Any) -> List[Any]:
        """:meth:`Scene._solve_curve` on the dimensionless scenes, in SI units."""
        dims = [s.to_scene() for s in scenes]
        try:
            sols = self.to_scene()._solve_curve(dims, warm, **solve_kwargs)
        except ToleranceError as e:
            if isinstance(e.best, Solution):
                at = [k for k, d in enumerate(dims) if d is e.best.scene]
                e.best = PhysicalSolution(scenes[at[0]] if at else self, e.best)
            raise
        return [PhysicalSolution(s, sol) for s, sol in zip(scenes, sols)]

    @property
    def force_control(self) -> bool:
        """True when the force ``P`` is given (``delta`` is then an unknown)."""
        return self.P is not None

    def with_load(
        self, *, delta: Optional[float] = None, force: Optional[float] = None
    ) -> "PhysicalScene":
        """A copy at indentation ``delta`` (m) or at force ``force`` (N, ``gamma = 0``)."""
        if delta is not None:
            return self.replace(delta=delta, P=None, H=None)
        return self.replace(P=force, delta=None, gamma=0.0)

    def _fit_coating(
        self, deltas: Any, forces: Any, fit: List[str], weights: Any, tol: float, h: Any
    ) -> Tuple[Dict[str, Any], Dict[str, Any], "PhysicalScene"]:
        """The Rust fit on this scene: (raw result, its dimensionless part, fitted scene)."""
        raw = _core.fit_coating_physical(self._native, deltas, forces, fit, weights, tol, h)
        return raw, raw["dimensionless"], PhysicalScene.from_json(raw["scene_json"])


class PhysicalSolution:
    """A solution in SI units (from ``wc.solve(physical_scene)``).

    Attributes
    ----------
    force : float, N.          center : float, m from the edge (``H``; half-space: from the punch axis).
    delta : float, m.          gamma : float, rad.          h : float, node spacing, m.
    x, y : 1-D arrays, m: ``x`` from the edge (half-space: from the punch axis), ``y`` along it.
    pressure : 2-D array, Pa, ``pressure[j, i]`` at ``(x[i], y[j])``; contact: 2-D bool.
    contact_size : (float, float), semi-axes of the contact set along x and y, m.
    method, iterations, error_estimate, no_contact, timings : as in :class:`Solution`.
    dimensionless : the :class:`Solution` in the paper's variables.
    scene : the :class:`PhysicalScene`.
    """

    force: float
    center: float
    delta: float
    gamma: float
    h: float
    x: NDArray[np.float64]
    y: NDArray[np.float64]
    pressure: NDArray[np.float64]
    contact_size: Tuple[float, float]
    x_origin: float
    half_space: bool
    length_scale: float
    pressure_scale: float

    _repr_html_ = _repr.physical_solution_html  # Jupyter: SI figures and a pressure picture

    def __init__(self, scene: PhysicalScene, sol: Solution) -> None:
        self._raw = scene._native.solution_to_si(sol._raw)
        self.scene = scene
        self.dimensionless = sol
        self.contact: NDArray[np.bool_] = sol.contact
        d = self._raw.to_dict()
        #: The SI field names (the Rust ``PhysicalSolution``'s serde keys).
        self.fields: Tuple[str, ...] = tuple(d)
        for name, value in d.items():
            if name in ("x", "y", "pressure"):
                value = np.asarray(value, dtype=np.float64)
                if name == "pressure":
                    value = value.reshape(sol.pressure.shape)
                value.flags.writeable = False
            elif name == "contact_size":
                value = tuple(value)
            setattr(self, name, value)

    method = property(lambda self: self.dimensionless.method, doc="As in Solution.")
    iterations = property(lambda self: self.dimensionless.iterations, doc="As in Solution.")
    error_estimate = property(lambda self: self.dimensionless.error_estimate, doc="As in Solution.")
    rectangle = property(
        lambda self: self.dimensionless.rectangle, doc="As in Solution (dimensionless)."
    )
    no_contact = property(lambda self: self.dimensionless.no_contact, doc="As in Solution.")
    timings = property(lambda self: self.dimensionless.timings, doc="As in Solution.")

    @property
    def edge(self) -> float:
        """Position of the wedge edge on the ``x`` axis (0, or -inf for the half-space)."""
        return float(self._raw.edge)

    def pressure_at(self, x: ArrayLike, y: ArrayLike) -> FloatOrArray:
        """Pressure (Pa) at ``(x, y)`` in metres (``x`` as for :attr:`x`); numpy broadcasting."""
        return broadcast_call(self._raw.pressure_at, (("x", x), ("y", y)))

    def to_dict(self, arrays: bool = True) -> Dict[str, Any]:
        """Plain data: the SI fields and the dimensionless solution (see ``Solution.to_dict``)."""
        from ._io import physical_solution_dict

        return physical_solution_dict(self, arrays=arrays)

    def plot(self, path: Optional[str] = None, **kwargs: Any) -> Any:
        """Pressure map and profiles in SI units (matplotlib); see ``Solution.plot``."""
        from ._plot import plot_solution

        return plot_solution(self, path=path, **kwargs)

    def __repr__(self) -> str:
        return (
            f"PhysicalSolution(force={self.force:.6g} N, center={self.center:.6g} m, "
            f"delta={self.delta:.6g} m, contact_size=({self.contact_size[0]:.4g}, "
            f"{self.contact_size[1]:.4g}) m, method={self.method!r})"
        )
