"""Force-indentation curves: one scene, many loads."""

from __future__ import annotations

import dataclasses
from typing import Any, List, Optional

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _repr
from ._arrays import as_real_array
from ._scene import SceneLike

__all__ = ["Curve", "curve"]


@dataclasses.dataclass
class Curve:
    """The result of :func:`curve`: one entry per load, in the order given.

    ``units`` is ``"SI"`` (N, m) for a :class:`PhysicalScene`, else
    ``"dimensionless"``. ``contact_size[k]`` = semi-axes (along x, along y).
    """

    units: str
    delta: NDArray[np.float64]
    force: NDArray[np.float64]
    center: NDArray[np.float64]
    gamma: NDArray[np.float64]
    contact_size: NDArray[np.float64]
    error_estimate: NDArray[np.float64]
    method: List[str]
    solutions: List[Any]

    _repr_html_ = _repr.curve_html  # Jupyter: the points and P(delta)

    def __len__(self) -> int:
        return len(self.force)

    def plot(self, path: Optional[str] = None, **kwargs: Any) -> Any:
        """Force vs indentation, contact size and centre vs force (matplotlib). Returns the Figure."""
        from ._plot import plot_curve

        return plot_curve(self, path=path, **kwargs)


def curve(
    scene: SceneLike,
    deltas: Optional[ArrayLike] = None,
    forces: Optional[ArrayLike] = None,
    warm: bool = True,
    **solve_kwargs: Any,
) -> Curve:
    """Solve ``scene`` for each indentation in ``deltas`` (or each force in
    ``forces``, force control), in the scene's units: dimensionless for a
    :class:`Scene`, SI (m, N) for a :class:`PhysicalScene`.

    The points are solved one after the other. With ``warm`` (the default)
    each grid of a point starts from the previous point's pressure on the grid
    of the same ``h`` (interpolated when the rectangle differs) and, under
    force control, from its indentation: fewer iterations, and results that
    meet the same tolerances as ``warm=False`` (each point from scratch).
    ``solve_kwargs`` go to :func:`wedgecontact.solve` (``tol``, ``h``, ``method``,
    ``max_iter``, ``kernel_tol``, ``domain``): each point gets its own rectangle.
    """
    if (deltas is None) == (forces is None):
        raise ValueError("give exactly one of deltas and forces")
    name = "deltas" if deltas is not None else "forces"
    given = deltas if deltas is not None else forces
    assert given is not None  # exactly one was given (checked above)
    loads = as_real_array(given, name).astype(float).reshape(-1)
    if loads.size == 0:
        raise ValueError(f"{name} is empty")
    if not isinstance(scene, SceneLike):
        raise TypeError(f"scene must be a Scene or PhysicalScene, got {type(scene).__name__}")
    if not isinstance(warm, bool):
        raise TypeError(f"warm must be a bool, got {type(warm).__name__}")
    scenes = [
        scene.with_load(delta=float(v)) if deltas is not None else scene.with_load(force=float(v))
        for v in loads
    ]
    sols = scene._solve_curve(scenes, warm, **solve_kwargs)
    per_point = {
        f.name: np.array([getattr(s, f.name) for s in sols], dtype=float)
        for f in dataclasses.fields(Curve)
        if f.name not in ("units", "method", "solutions")
    }
    per_point["contact_size"] = per_point["contact_size"].reshape(-1, 2)
    return Curve(
        units=scene.units,
        method=[s.method for s in sols],
        solutions=sols,
        **per_point,
    )
