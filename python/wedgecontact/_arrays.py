"""Input conversion shared by the public functions: type checks and numpy broadcasting.

The native module ``wedgecontact._core`` takes equal-length contiguous 1-D float64
arrays; everything here only reshapes and converts, it computes nothing.
"""

from __future__ import annotations

import math
from typing import Any, Callable, Tuple, Union

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _core

FloatOrArray = Union[float, NDArray[np.float64]]
#: An enum argument: the enum or its name.
FaceArg = Union[str, _core.Face]
MethodArg = Union[str, _core.Method]
DomainArg = Union[str, _core.Domain]

_REAL_KINDS = "biuf"


def as_real_array(value: ArrayLike, name: str) -> NDArray[Any]:
    """``np.asarray(value)``, or TypeError if it does not hold real numbers."""
    try:
        arr = np.asarray(value)
    except (TypeError, ValueError) as exc:
        raise TypeError(
            f"{name} must be a real number or an array of real numbers: {exc}"
        ) from None
    if arr.dtype.kind not in _REAL_KINDS:
        raise TypeError(
            f"{name} must be a real number or an array of real numbers, "
            f"got {type(value).__name__} (dtype {arr.dtype})"
        )
    return arr


def as_real(value: Any, name: str) -> float:
    """A real scalar as float, or TypeError naming the parameter."""
    if isinstance(value, (str, bytes, complex)) or not hasattr(value, "__float__"):
        raise TypeError(f"{name} must be a real number, got {type(value).__name__}")
    if isinstance(value, np.ndarray) and value.ndim != 0:
        raise TypeError(f"{name} must be a real number, got an array of shape {value.shape}")
    if np.iscomplexobj(value):
        raise TypeError(f"{name} must be a real number, got {type(value).__name__}")
    return float(value)


def enum_name(value: Any, name: str, enum: Any) -> str:
    """The name of an enum argument (``wedgecontact.Face``, ``Method``, ``Domain``)
    given as the enum or as a string; TypeError otherwise."""
    if isinstance(value, enum):
        return str(value.value)
    if not isinstance(value, str):
        raise TypeError(
            f"{name} must be a str or a wedgecontact.{enum.__name__}, got {type(value).__name__}"
        )
    return value


def serde_inf(value: Any) -> Any:
    """Read the Rust serde form of a value that may be infinite
    (``wedgecontact_solver::serde_inf``): ``"inf"``, ``"Infinity"``, ``"+inf"``
    and ``None`` are ``math.inf``; anything else is returned as it is."""
    if value is None or (isinstance(value, str) and value in ("inf", "Infinity", "+inf")):
        return math.inf
    return value


def broadcast_call(
    func: Callable[..., NDArray[np.float64]],
    named: Tuple[Tuple[str, ArrayLike], ...],
) -> FloatOrArray:
    """Broadcast the named inputs, call ``func`` on flat float64 copies, reshape.

    Scalars (0-d inputs only) give a Python float.
    """
    arrays = [as_real_array(v, n) for n, v in named]
    try:
        b = np.broadcast_arrays(*arrays)
    except ValueError:
        shapes = ", ".join(f"{n}{a.shape}" for (n, _), a in zip(named, arrays))
        raise ValueError(f"shapes do not broadcast together: {shapes}") from None
    shape = b[0].shape
    flat = [np.ascontiguousarray(a, dtype=np.float64).reshape(-1) for a in b]
    out = np.asarray(func(*flat), dtype=np.float64).reshape(shape)
    if all(a.ndim == 0 for a in arrays):
        return float(out)
    return out


def outer_vectors(arrays: list[NDArray[Any]]) -> list[NDArray[np.float64]] | None:
    """The value vectors of inputs that broadcast as an outer product, else None.

    That is: each input varies along at most one axis (after numpy's
    broadcasting aligns them) and no two along the same one, as in
    ``r[:, None, None], x[None, :, None], dz[None, None, :]``; all-scalar and
    empty inputs give None (nothing to share).
    """
    ndim = max(a.ndim for a in arrays)
    seen: set[int] = set()
    varying = 0
    for a in arrays:
        axes = [ndim - a.ndim + i for i, n in enumerate(a.shape) if n != 1]
        if len(axes) > 1 or any(ax in seen for ax in axes) or a.size == 0:
            return None
        seen.update(axes)
        varying += len(axes)
    if varying == 0:
        return None
    return [np.ascontiguousarray(a, dtype=np.float64).reshape(-1) for a in arrays]


def outer_call(
    grid: Callable[..., NDArray[np.float64]],
    pointwise: Callable[..., NDArray[np.float64]],
    named: tuple[tuple[str, ArrayLike], ...],
) -> FloatOrArray:
    """Like :func:`broadcast_call` with ``pointwise``, but inputs that form an
    outer product go to ``grid``, which takes the three value vectors and
    returns the flat ``len(v0) x len(v1) x len(v2)`` table."""
    arrays = [as_real_array(v, n) for n, v in named]
    vectors = outer_vectors(arrays)
    if vectors is None:
        return broadcast_call(pointwise, named)
    shape = np.broadcast_shapes(*(a.shape for a in arrays))
    table = np.asarray(grid(*vectors), dtype=np.float64)
    table = table.reshape([v.size for v in vectors])
    # Index of each broadcast point into the vectors, then one gather.
    index = [np.arange(a.size).reshape(a.shape) for a in arrays]
    out = table[tuple(np.broadcast_arrays(*index))]
    return np.ascontiguousarray(out).reshape(shape)
