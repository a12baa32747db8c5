"""Solutions as plain data (JSON-safe dicts) and files."""

from __future__ import annotations

import dataclasses
import math
from typing import Any, Dict

import numpy as np

from . import _core

__all__ = ["clean", "solution_dict", "physical_solution_dict"]


def clean(v: Any) -> Any:
    """JSON-safe copy: numpy values become Python ones, NaN and infinities become None."""
    if isinstance(v, np.ndarray):
        return clean(v.tolist())
    if isinstance(v, (np.floating, np.integer, np.bool_)):
        v = v.item()
    if isinstance(v, float) and not math.isfinite(v):
        return None
    if isinstance(v, dict):
        return {k: clean(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [clean(x) for x in v]
    if dataclasses.is_dataclass(v) and not isinstance(v, type):
        return clean(dataclasses.asdict(v))
    if isinstance(v, _core.Attempt):
        return clean(v.to_dict())
    return v


# Array fields of the serde forms, left out by ``arrays=False``.
_ARRAYS = ("x", "y", "pressure", "contact", "residuals")


def solution_dict(sol: Any, arrays: bool = True) -> Dict[str, Any]:
    """Every field of a :class:`Solution` (the Rust serde form's) as plain
    data, with the scene and the contact size (arrays as nested lists when
    ``arrays``; ``pressure[j][i]`` at ``(x[i], y[j])``)."""
    scene = getattr(sol, "scene", None)
    d: Dict[str, Any] = {"scene": scene.to_dict() if scene is not None else None}
    d.update((k, getattr(sol, k)) for k in sol.fields if arrays or k not in _ARRAYS)
    d["contact_size"] = list(sol.contact_size)
    return clean(d)


def physical_solution_dict(sol: Any, arrays: bool = True) -> Dict[str, Any]:
    """A :class:`PhysicalSolution` as plain data: SI fields under ``"si"`` (units
    N, m, Pa), the dimensionless solution at the top level like :func:`solution_dict`."""
    d = solution_dict(sol.dimensionless, arrays=arrays)
    d["scene"] = sol.scene.to_dict()
    d["dimensionless_scene"] = sol.scene.to_scene().to_dict()
    d["si"] = clean({k: getattr(sol, k) for k in sol.fields if arrays or k not in _ARRAYS})
    return clean(d)
