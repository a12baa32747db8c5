"""Scenes and solutions in SI units (spec section 4); the classes and the
conversion are Rust's (``wedgecontact_solver::units``)."""

from __future__ import annotations

from typing import Any, ClassVar, Dict, List, Optional, Tuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _core, _repr
from ._arrays import FloatOrArray, broadcast_call
from ._errors import ToleranceError
from ._punch import Punch
from ._solver import Scene, Solution, _punch

__all__ = ["PhysicalScene", "PhysicalSolution"]


class PhysicalScene(_core.PhysicalScene):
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
    The class is Rust's (``wedgecontact._core.PhysicalScene``, frozen, built
    through the serde form of ``solver::units::PhysicalScene``, whose defaults
    and ranges apply; ``PhysicalScene.fields`` lists the keys). The
    dimensionless scene is ``to_scene()``; ``wc.solve(physical_scene)``
    returns a :class:`PhysicalSolution` (SI units, with the dimensionless
    solution in ``.dimensionless``). Invalid values raise ValueError naming the key.
    """

    kind: ClassVar[str] = "physical"
    units: ClassVar[str] = "SI"

    @property
    def punch(self) -> Optional[Punch]:
        """The punch's shape (:class:`Punch`, lengths in m), or None."""
        return _punch(self)

    def to_scene(self) -> Scene:
        """The dimensionless :class:`Scene` (spec section 4)."""
        return Scene(_form=self._to_scene())

    def solve(self, **options: Any) -> "PhysicalSolution":
        """Solve (see :func:`wedgecontact.solve`) and convert the result to SI units
        (also ``best`` of a ``ToleranceError``)."""
        try:
            sol = self.to_scene().solve(**options)
        except ToleranceError as e:
            if isinstance(e.best, Solution):
                e.best = PhysicalSolution(self, e.best)
            raise
        except ValueError as e:
            raise self._in_si(e) from None
        return PhysicalSolution(self, sol)

    def _in_si(self, e: ValueError) -> ValueError:
        """``e`` naming the SI key instead of the dimensionless parameter (Rust's
        ``PhysicalScene::message_in_si``); other errors unchanged."""
        message = self.message_in_si(str(e)) if type(e) is ValueError else None
        return e if message is None else ValueError(message)

    def _solve_curve(self, scenes: List[Any], warm: bool, **options: Any) -> List[Any]:
        """:meth:`Scene._solve_curve` on the dimensionless scenes, in SI units."""
        dims = [s.to_scene() for s in scenes]
        try:
            sols = self.to_scene()._solve_curve(dims, warm, **options)
        except ToleranceError as e:
            if isinstance(e.best, Solution):
                at = [k for k, d in enumerate(dims) if d is e.best.scene]
                e.best = PhysicalSolution(scenes[at[0]] if at else self, e.best)
            raise
        return [PhysicalSolution(s, sol) for s, sol in zip(scenes, sols)]

    def with_load(
        self, *, delta: Optional[float] = None, force: Optional[float] = None
    ) -> "PhysicalScene":
        """A copy at indentation ``delta`` (m) or at force ``force`` (N, ``gamma = 0``)."""
        if delta is not None:
            return self.replace(delta=delta, P=None, H=None)
        return self.replace(P=force, delta=None, gamma=0.0)

    def _fit_coating(
        self, deltas: Any, forces: Any, fit: Optional[List[str]], weights: Any, **options: Any
    ) -> Tuple[Dict[str, Any], Dict[str, Any], "PhysicalScene"]:
        """The Rust fit on this scene: (raw result, its dimensionless part, fitted scene)."""
        raw = _core.fit_coating_physical(self, deltas, forces, fit, weights, **options)
        return raw, raw["dimensionless"], PhysicalScene.from_json(raw.pop("scene_json"))


class PhysicalSolution:
    """A solution in SI units (from ``wc.solve(physical_scene)``).

    Attributes
    ----------
    force : float, N.          tangential_force : float, the friction force ``mu P``, N.
    center : float, m from the edge (``H``; half-space: from the punch axis).
    delta : float, m.          gamma : float, rad.          h : float, node spacing, m.
    x, y : 1-D arrays, m: ``x`` from the edge (half-space: from the punch axis), ``y`` along it.
    pressure : 2-D array, Pa, ``pressure[j, i]`` at ``(x[i], y[j])``; contact: 2-D bool.
    contact_size : (float, float), semi-axes of the contact set along x and y, m.
    method, iterations, error_estimate, no_contact, timings : as in :class:`Solution`.
    dimensionless : the :class:`Solution` in the paper's variables.
    scene : the :class:`PhysicalScene`.
    """

    force: float
    tangential_force: float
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
        self._raw = scene.solution_to_si(sol)
        self.scene = scene
        self.dimensionless = sol
        self.contact: NDArray[np.bool_] = sol.contact
        #: The SI field names (the Rust ``PhysicalSolution``'s serde keys).
        self.fields: Tuple[str, ...] = tuple(self._raw.fields)

    def __getattr__(self, name: str) -> Any:
        # The SI fields are Rust's (numpy arrays for the grids).
        if name.startswith("__") or name == "_raw":
            raise AttributeError(name)
        return getattr(self._raw, name)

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
