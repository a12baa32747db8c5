"""Punch shapes ``f(x, y)``: the paper's paraboloid, flat ends, cone, sphere, height maps.

The shapes and their checks live in Rust (``wedgecontact_solver::punch::Profile``):
a :class:`Punch` is its serde form, checked by Rust when it is made (kinds,
fields and ranges are Rust's; the constructors here only name the arguments).
"""

from __future__ import annotations

import json
import math
from typing import Any, Dict, Optional, Tuple

import numpy as np
from numpy.typing import ArrayLike

from . import _core

__all__ = ["Punch"]


def _array(v: Any, name: str, ndim: int) -> Any:
    try:
        a = np.asarray(v, dtype=np.float64)
    except (TypeError, ValueError):
        raise TypeError(f"punch.{name} must be an array of numbers") from None
    if a.ndim != ndim:
        raise ValueError(f"invalid punch.{name}: must be a {ndim}-D array, got shape {a.shape}")
    if not np.isfinite(a).all():
        raise ValueError(f"invalid punch.{name}: every value must be finite")
    return a.tolist()


class Punch:
    """The shape ``f(x, y)`` of the punch's base (``g = delta + gamma (lam + x) - f``).

    Build one with a constructor; every one takes a centre offset
    ``x0, y0`` (``rho`` is measured from it). Lengths are dimensionless in a
    :class:`Scene` and in metres in a :class:`PhysicalScene` (there ``x`` is
    measured from the punch axis, at distance ``a`` from the edge).

    - ``Punch.paraboloid(a0, b0)``: ``a0 x^2 + b0 y^2`` (what ``Scene`` uses without a punch);
    - ``Punch.flat_circle(radius)``, ``Punch.flat_rectangle(half_x, half_y)``: flat
      ends, no contact outside them;
    - ``Punch.cone(slope)``: ``slope * rho``;
    - ``Punch.sphere(radius)``: the exact sphere ``R - sqrt(R^2 - rho^2)``;
    - ``Punch.height_map(x, y, f)``: heights ``f[j, i]`` at ``(x[i], y[j])`` (the
      layout of ``Solution.pressure``), bilinear between, no contact outside the map.

    Bad values raise ValueError naming the field (when the scene is built).
    Flat punches are solved on a fixed ``h`` only (their stair-cased rim makes
    the error estimate unreliable; ``error_estimate`` is NaN for them).
    """

    __slots__ = ("kind", "params")

    def __init__(self, kind: str, params: Dict[str, Any]) -> None:
        if not isinstance(kind, str):
            raise TypeError(f"punch kind must be a str, got {type(kind).__name__}")
        if not isinstance(params, dict):
            raise TypeError(f"punch params must be a dict, got {type(params).__name__}")
        ((k, p),) = _core.punch_form({kind: params}).items()
        self.kind: str = k
        self.params: Dict[str, Any] = dict(p)

    @staticmethod
    def _make(kind: str, **values: Any) -> Punch:
        return Punch(kind, values)

    @classmethod
    def paraboloid(cls, a0: float, b0: float, x0: float = 0.0, y0: float = 0.0) -> Punch:
        """The paper's elliptic paraboloid ``a0 (x - x0)^2 + b0 (y - y0)^2``."""
        return cls._make("paraboloid", a0=a0, b0=b0, x0=x0, y0=y0)

    @classmethod
    def flat_circle(cls, radius: float, x0: float = 0.0, y0: float = 0.0) -> Punch:
        """A flat end of the given radius (``f = 0`` on the disk)."""
        return cls._make("flat_circle", radius=radius, x0=x0, y0=y0)

    @classmethod
    def flat_rectangle(
        cls, half_x: float, half_y: float, x0: float = 0.0, y0: float = 0.0
    ) -> Punch:
        """A flat rectangular end ``|x - x0| <= half_x, |y - y0| <= half_y``."""
        return cls._make("flat_rectangle", half_x=half_x, half_y=half_y, x0=x0, y0=y0)

    @classmethod
    def cone(cls, slope: float, x0: float = 0.0, y0: float = 0.0) -> Punch:
        """A cone ``f = slope * rho`` with its apex at ``(x0, y0)``."""
        return cls._make("cone", slope=slope, x0=x0, y0=y0)

    @classmethod
    def sphere(cls, radius: float, x0: float = 0.0, y0: float = 0.0) -> Punch:
        """The exact sphere ``R - sqrt(R^2 - rho^2)`` (no contact beyond ``rho = R``)."""
        return cls._make("sphere", radius=radius, x0=x0, y0=y0)

    @classmethod
    def height_map(
        cls, x: ArrayLike, y: ArrayLike, f: ArrayLike, x0: float = 0.0, y0: float = 0.0
    ) -> Punch:
        """Heights ``f[j, i]`` at ``(x[i] + x0, y[j] + y0)``; ``x``, ``y`` strictly
        increasing; bilinear between the samples; no contact outside the map."""
        p = {
            "x": _array(x, "x", 1),
            "y": _array(y, "y", 1),
            "f": _array(f, "f", 2),
            "x0": x0,
            "y0": y0,
        }
        return Punch("height_map", p)

    @property
    def offset(self) -> Tuple[float, float]:
        """The centre offset ``(x0, y0)``."""
        return (float(self.params["x0"]), float(self.params["y0"]))

    def base_outline(self, scale: float = 1.0, shift: float = 0.0) -> Optional[Tuple[Any, Any]]:
        """Closed outline ``(xs, ys)`` of a bounded base (None for the paraboloid and
        the cone, whose base is the whole plane), lengths times ``scale``, ``x`` plus ``shift``."""
        x0, y0 = self.offset
        p = self.params
        if self.kind in ("flat_circle", "sphere"):
            t = np.linspace(0.0, 2 * math.pi, 181)
            xs, ys = x0 + p["radius"] * np.cos(t), y0 + p["radius"] * np.sin(t)
        elif self.kind == "flat_rectangle":
            hx, hy = p["half_x"], p["half_y"]
            xs = x0 + np.array([-hx, hx, hx, -hx, -hx])
            ys = y0 + np.array([-hy, -hy, hy, hy, -hy])
        elif self.kind == "height_map":
            ax, ay = p["x"], p["y"]
            xs = x0 + np.array([ax[0], ax[-1], ax[-1], ax[0], ax[0]])
            ys = y0 + np.array([ay[0], ay[0], ay[-1], ay[-1], ay[0]])
        else:
            return None
        return (np.asarray(xs) * scale + shift, np.asarray(ys) * scale)

    def to_dict(self) -> Dict[str, Any]:
        """The serde form ``{kind: {field: value}}`` (``f`` as a list of rows)."""
        return {self.kind: dict(self.params)}

    def to_json(self) -> str:
        """Strict JSON of :meth:`to_dict`."""
        return json.dumps(self.to_dict(), allow_nan=False)

    @classmethod
    def from_dict(cls, d: Any) -> Punch:
        """Inverse of :meth:`to_dict`; unknown kinds or fields raise ValueError."""
        if not isinstance(d, dict) or len(d) != 1:
            raise ValueError(
                'invalid punch: expected an object with one key, the kind (e.g. "cone")'
            )
        ((kind, values),) = d.items()
        if not isinstance(values, dict):
            raise ValueError(f"invalid punch {kind!r}: expected an object of its fields")
        return cls(kind, values)

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Punch) and self.to_dict() == other.to_dict()

    def __hash__(self) -> int:
        return hash(self.to_json())

    def __repr__(self) -> str:
        if self.kind == "height_map":
            p = self.params
            return f"Punch.height_map({len(p['x'])} x {len(p['y'])} samples, x0={p['x0']}, y0={p['y0']})"
        args = ", ".join(f"{k}={v!r}" for k, v in self.params.items())
        return f"Punch.{self.kind}({args})"
