"""The contact problem: Scene, solve, Solution, Table 1.

The classes derive from Rust's (``wedgecontact._core``): the fields, their
defaults and ranges are those of the Rust structs' serde forms; here are the
docs, numpy broadcasting, plots and the calls into the solver.
"""

from __future__ import annotations

from typing import Any, ClassVar, Dict, List, Optional, Tuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _core, _repr
from ._arrays import FloatOrArray, broadcast_call
from ._errors import ToleranceError
from ._kernel import Wedge
from ._punch import Punch
from ._report import Attempt
from ._scene import SceneLike

__all__ = ["Scene", "Solution", "SolveOptions", "solve", "table1"]

#: The options of a solve with their defaults (``SolveOptions().tol``), from Rust.
SolveOptions = _core.SolveOptions


def _punch(scene: Any) -> Optional[Punch]:
    """The punch of a scene (its serde dict, or None) as a :class:`Punch`."""
    form = scene.to_dict().get("punch")
    return None if form is None else Punch.from_dict(form)


class Scene(_core.Scene):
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
    friction : float
        Coulomb friction coefficient ``mu >= 0`` of a punch sliding across the
        edge (0: no friction). Only the half-space, face A at ``pi/2`` and face
        C at ``pi`` have the tangential-load kernel it needs; other wedges raise
        ValueError (see the guide's page on sliding friction).
    motion : str
        ``"away"`` (from the edge) or ``"toward"`` it: the direction of sliding.

    Notes
    -----
    Pass the parameters by keyword. The defaults are the scene of the paper's
    Table 1 with ``A = 0.3`` (Rust's ``Scene::default``); ``Scene.fields``
    lists the keywords, which are also the attributes. Invalid values raise
    ValueError naming the parameter and its valid range (TypeError for a
    value of the wrong type). The class is Rust's (``wedgecontact._core.Scene``,
    frozen, built through the serde form of ``solver::Scene``); this one adds
    the methods that call the solver.
    """

    kind: ClassVar[str] = "dimensionless"
    units: ClassVar[str] = "dimensionless"

    @property
    def punch(self) -> Optional[Punch]:
        """The punch's shape (:class:`Punch`), or None for the paraboloid."""
        return _punch(self)

    def wedge(self) -> Wedge:
        """The elastic wedge of this scene (``alpha, nu, face``)."""
        return Wedge(self.alpha, self.nu, self.face)

    def solve(self, **options: Any) -> "Solution":
        """Solve (see :func:`wedgecontact.solve`)."""
        try:
            raw = _core.solve(self, **options)
        except ToleranceError as e:
            if isinstance(e.best, _core.Solution) and not isinstance(e.best, Solution):
                e.best = Solution(e.best, self)
            raise
        return Solution(raw, self)

    def _solve_curve(self, scenes: List[Any], warm: bool, **options: Any) -> List[Any]:
        """Solve ``scenes`` (copies of this scene at other loads) in order, each
        warm-started from the previous when ``warm`` (for :func:`wedgecontact.curve`)."""
        raws, err = _core.curve(scenes, warm, **options)
        if err is not None:
            best = getattr(err, "best", None)
            if isinstance(err, ToleranceError) and isinstance(best, _core.Solution):
                err.best = Solution(best, scenes[len(raws)])
            raise err
        return [Solution(raw, s) for raw, s in zip(raws, scenes)]

    def with_load(self, *, delta: Optional[float] = None, force: Optional[float] = None) -> "Scene":
        """A copy at indentation ``delta`` (displacement control) or at ``force``
        (force control, keeping ``center``)."""
        if delta is not None:
            return self.replace(delta=delta, force=None, center=None)
        return self.replace(force=force)

    def _fit_coating(
        self, deltas: Any, forces: Any, fit: Optional[List[str]], weights: Any, **options: Any
    ) -> Tuple[Dict[str, Any], Dict[str, Any], "Scene"]:
        """The Rust fit on this scene: (raw result, its dimensionless part, fitted scene)."""
        raw = _core.fit_coating(self, deltas, forces, fit, weights, **options)
        return raw, raw, Scene.from_json(raw.pop("scene_json"))


class Solution(_core.Solution):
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
    tangential_force : float, the friction force ``mu P`` (0 without friction).
    force_value : str, what ``force`` is: "finest_grid" (never extrapolated), or
        "rim_corrected" for a bare flat punch: the finest grid's P times
        sqrt(A / A_h), the base's area over that of its nodes' cells (under force
        control ``force`` is the given one and ``delta`` is the corrected value:
        the grid's ``delta`` divided by that factor).
    levels : list of (h, P) per grid solved ((h, delta) under force control).
    kernel_tol, residual_tol : float, the kernel and iteration tolerances used.
    timings : dict of seconds (kernel, assembly, iteration, total).
    products : dict, the operator products on the finest grid and the savings
        the scene allowed in them (the Rust ``Products``: its docs list them).
    no_contact : bool, True when the punch does not touch.
    """

    force: float
    force_value: str
    tangential_force: float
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
    products: Dict[str, int]
    no_contact: bool

    _repr_html_ = _repr.solution_html  # Jupyter: key figures and a pressure picture

    def __init__(self, raw: Any, scene: Optional[Scene] = None) -> None:
        # The fields are Rust's (``_core.Solution``, a copy of ``raw``).
        self.scene: Optional[Scene] = scene

    def pressure_at(self, x: ArrayLike, y: ArrayLike) -> FloatOrArray:
        """Pressure at ``(x, y)``: exact at nodes, bilinear between, 0 outside the rectangle.

        numpy broadcasting; scalars give a float.
        """
        return broadcast_call(self._pressure_at, (("x", x), ("y", y)))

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


def solve(scene: SceneLike, **options: Any) -> Any:
    """Solve the contact problem of ``scene``: a :class:`Scene` gives a
    :class:`Solution`, a :class:`PhysicalScene` a :class:`PhysicalSolution`.

    Options (keywords; :class:`SolveOptions` holds them and their Rust defaults)
    ----------------------------------------------------------------------------
    tol : float in (0, 1)
        Target relative error of ``P`` when ``h`` is chosen automatically
        (default ``SolveOptions().tol``):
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
    return scene.solve(**options)


def table1(**options: Any) -> List[Dict[str, Any]]:
    """Table 1 of the paper, computed: one dict per row (options as for :func:`solve`) (problem, compliance,
    x, q, paper_q, force, paper_force, q_rel, force_rel, h, error_estimate,
    method, iterations, timings, error). ``q`` and ``force`` are times 1e3 like
    the paper; a row whose computation failed has ``q = None`` and ``error`` set."""
    return list(_core.table1(**options))
