"""Typed stubs of the native module ``wedgecontact._core`` (PyO3).

The functions here take equal-length contiguous 1-D float64 arrays; the public
wrappers in ``wedgecontact`` add numpy broadcasting and type checks.
"""

from typing import Any, ClassVar, Dict, List, Optional, Tuple, Union, final

import numpy as np
from numpy.typing import NDArray
from typing_extensions import Self, disjoint_base

__version__: str
BESSEL_NU_MAX: float  # domain of bessel_k_imag: |nu| <= BESSEL_NU_MAX
BESSEL_X_MAX: float  # and 0 < x <= BESSEL_X_MAX
ALPHA_MIN: float
FREE_ALPHA_MIN: float
MEMORY_BUDGET: int  # bytes one solve may use: operator plus kernel cache

def operator_bytes(
    scene_or_nx: Union[int, "Scene"], h_or_ny: Union[int, float], **options: Any
) -> int:
    """Bytes a solve of ``scene`` at fixed ``h`` needs at its peak (``options``
    as for ``solve``: ``domain``, ``tol``, ``kernel_tol``), or with
    ``(nx, ny)`` the least a grid of nx x ny nodes needs (bytes)."""

@final
class KernelCache:
    """Wedges and K_* tables kept between solves, bounded in bytes."""

    def clear(self) -> None: ...
    @property
    def nbytes(self) -> int: ...
    @property
    def limit(self) -> int: ...
    @limit.setter
    def limit(self, limit: int) -> None: ...
    def __len__(self) -> int: ...

kernel_cache: KernelCache

def bessel_k_imag(
    nu: NDArray[np.float64], x: NDArray[np.float64], scaled: bool = False
) -> NDArray[np.float64]:
    """K_{i nu}(x) (or e^{pi |nu|/2} K_{i nu}(x)) element-wise; |nu| <= 1500, 0 < x <= 1500."""

def bessel_k_imag_scalar(nu: float, x: float, scaled: bool = False) -> float:
    """K_{i nu}(x) (or the scaled form) at one point; |nu| <= 1500, 0 < x <= 1500."""

def bessel_k_imag_naive(nu: NDArray[np.float64], x: NDArray[np.float64]) -> NDArray[np.float64]:
    """Naive-integral baseline (benchmarks only; inaccurate for x < nu)."""

@final
class Face:
    names: ClassVar[List[str]]
    SLIDING: ClassVar[Face]
    CLAMPED: ClassVar[Face]
    FREE: ClassVar[Face]
    @property
    def value(self) -> str: ...
    def __eq__(self, value: object, /) -> bool: ...
    def __hash__(self) -> int: ...

@final
class Method:
    names: ClassVar[List[str]]
    AUTO: ClassVar[Method]
    PICARD: ClassVar[Method]
    NEWTON: ClassVar[Method]
    @property
    def value(self) -> str: ...
    def __eq__(self, value: object, /) -> bool: ...
    def __hash__(self) -> int: ...

@final
class Domain:
    names: ClassVar[List[str]]
    AUTO: ClassVar[Domain]
    FIXED: ClassVar[Domain]
    @property
    def value(self) -> str: ...
    def __eq__(self, value: object, /) -> bool: ...
    def __hash__(self) -> int: ...

@final
class Wedge:
    def __new__(
        cls,
        alpha: float,
        nu: float = 0.3,
        face: Union[Face, str, None] = None,
        tol: Optional[float] = None,
    ) -> Wedge: ...
    @property
    def tol(self) -> float: ...
    @property
    def alpha(self) -> float: ...
    @property
    def nu(self) -> float: ...
    @property
    def face(self) -> str: ...
    @property
    def problem(self) -> str: ...
    def k_star(
        self, r: NDArray[np.float64], x: NDArray[np.float64], dz: NDArray[np.float64]
    ) -> NDArray[np.float64]: ...
    def k_star_grid(
        self, r: NDArray[np.float64], x: NDArray[np.float64], dz: NDArray[np.float64]
    ) -> NDArray[np.float64]: ...
    def green(
        self, r: NDArray[np.float64], x: NDArray[np.float64], dz: NDArray[np.float64]
    ) -> NDArray[np.float64]: ...

@disjoint_base
class Scene:
    """A validated scene, frozen, built from keywords through Rust's serde form.

    Attributes are the serde fields (``Scene.fields``), read from Rust.
    """

    fields: ClassVar[List[str]]
    def __new__(cls, *, _form: Optional[Scene] = None, **kwargs: Any) -> Self: ...
    def __getattr__(self, name: str) -> Any: ...
    @property
    def problem(self) -> str: ...
    @property
    def force_control(self) -> bool: ...
    def to_dict(self) -> Dict[str, Any]: ...
    def to_json(self) -> str: ...
    @classmethod
    def from_json(cls, s: str) -> Self: ...
    @classmethod
    def from_dict(cls, d: Dict[str, Any]) -> Self: ...
    def replace(self, **changes: Any) -> Self: ...
    def __eq__(self, other: object, /) -> bool: ...
    def __hash__(self) -> int: ...
    def __reduce__(self) -> Tuple[Any, Tuple[str]]: ...

@disjoint_base
class Solution:
    """A converged solution: the serde fields of Rust's ``Solution``, grids as numpy arrays."""

    def __new__(cls, raw: Solution, scene: Any = None) -> Self: ...
    def __getattr__(self, name: str) -> Any: ...
    @property
    def fields(self) -> Tuple[str, ...]: ...
    @property
    def contact_size(self) -> Tuple[float, float]: ...
    def to_serde(self) -> Dict[str, Any]:
        """Every field of the Rust ``Solution`` in its serde form."""
    def _pressure_at(
        self, x: NDArray[np.float64], y: NDArray[np.float64]
    ) -> NDArray[np.float64]: ...

@final
class SolveOptions:
    """The options of a solve with Rust's defaults (``SolveOptions().tol``)."""

    fields: ClassVar[List[str]]
    def __new__(cls, **kwargs: Any) -> SolveOptions: ...
    def __getattr__(self, name: str) -> Any: ...
    def to_dict(self) -> Dict[str, Any]: ...

@final
class Attempt:
    """One method run on one grid (Rust ``method::Attempt``)."""

    fields: ClassVar[List[str]]
    def __new__(cls, *args: Any, **kwargs: Any) -> Attempt: ...
    def __getattr__(self, name: str) -> Any: ...
    @property
    def residual(self) -> float: ...
    def to_dict(self) -> Dict[str, Any]: ...
    @staticmethod
    def _from_dict(d: Dict[str, Any]) -> Attempt: ...
    def __eq__(self, other: object, /) -> bool: ...
    def __reduce__(self) -> Tuple[Any, Tuple[Dict[str, Any]]]: ...

class ConvergenceError(RuntimeError):
    method: str
    iterations: int
    residual: float
    hint: str
    attempts: List[Attempt]
    def __init__(
        self,
        message: str,
        method: str = ...,
        iterations: int = ...,
        residual: float = ...,
        hint: str = ...,
        attempts: Any = None,
    ) -> None: ...
    def __reduce__(self) -> Tuple[Any, Tuple[Any, ...]]: ...

@final
class ToleranceError(ConvergenceError):
    tol: float
    best: Any
    estimate: float
    def __init__(
        self, message: str, tol: float = ..., best: Any = None, hint: str = ...
    ) -> None: ...

@final
class DomainError(ValueError):
    rectangle: Tuple[float, float, float, float]
    side: str
    suggested_eps: float
    def __init__(
        self,
        message: str,
        rectangle: Tuple[float, float, float, float] = ...,
        side: str = ...,
        suggested_eps: float = ...,
    ) -> None: ...
    def __reduce__(self) -> Tuple[Any, Tuple[Any, ...]]: ...

@final
class IdentifiabilityError(ValueError):
    reason: str
    hint: str
    def __init__(self, message: str, reason: str = ..., hint: str = ...) -> None: ...
    def __reduce__(self) -> Tuple[Any, Tuple[Any, ...]]: ...

def solve(scene: Scene, **options: Any) -> Solution:
    """Solve with the GIL released; Ctrl-C raises KeyboardInterrupt."""

def curve(
    scenes: List[Scene], warm: bool = True, **options: Any
) -> Tuple[List[Solution], Optional[Exception]]:
    """Solve in order, each warm-started from the previous when ``warm``: the
    solutions before the first failure, and that failure (None if none)."""

def table1(**options: Any) -> List[Dict[str, Any]]:
    """Table 1 of the paper, one dict per row."""

def punch_form(d: Dict[str, Any]) -> Dict[str, Any]:
    """A punch's serde form checked by Rust (canonical dict)."""

FIT_OPTIONS: Dict[str, Any]

@disjoint_base
class PhysicalScene:
    """A validated scene in SI units, frozen, built from keywords through Rust's serde form."""

    fields: ClassVar[List[str]]
    def __new__(cls, *, _form: Optional[PhysicalScene] = None, **kwargs: Any) -> Self: ...
    def __getattr__(self, name: str) -> Any: ...
    @classmethod
    def from_dict(cls, d: Dict[str, Any]) -> Self: ...
    @classmethod
    def from_json(cls, s: str) -> Self: ...
    @classmethod
    def from_scene(cls, scene: Scene, G: float, b: float) -> Self: ...
    def replace(self, **changes: Any) -> Self: ...
    def to_dict(self) -> Dict[str, Any]: ...
    def to_json(self) -> str: ...
    @property
    def theta(self) -> float: ...
    @property
    def force_control(self) -> bool: ...
    def _to_scene(self) -> Scene: ...
    def message_in_si(self, message: str) -> Optional[str]: ...
    def solution_to_si(self, sol: Solution) -> PhysicalSolution: ...
    def __eq__(self, other: object, /) -> bool: ...
    def __hash__(self) -> int: ...
    def __reduce__(self) -> Tuple[Any, Tuple[str]]: ...

@final
class PhysicalSolution:
    @property
    def fields(self) -> Tuple[str, ...]: ...
    def __getattr__(self, name: str) -> Any: ...
    def to_dict(self) -> Dict[str, Any]:
        """The SI fields of the Rust ``PhysicalSolution`` in their serde form."""
    @property
    def edge(self) -> float: ...
    def pressure_at(
        self, x: NDArray[np.float64], y: NDArray[np.float64]
    ) -> NDArray[np.float64]: ...

def fit_coating(
    scene: Scene,
    deltas: NDArray[np.float64],
    forces: NDArray[np.float64],
    fit: Optional[List[str]],
    weights: Optional[NDArray[np.float64]],
    **solve: Any,
) -> Dict[str, Any]:
    """Coating fit of a dimensionless scene (GIL released): compliance, beta, stderr,
    covariance, residuals, forces_fitted, iterations, solves, h, error_estimate,
    residual_std, scene_json."""

def fit_coating_physical(
    scene: PhysicalScene,
    deltas: NDArray[np.float64],
    forces: NDArray[np.float64],
    fit: Optional[List[str]],
    weights: Optional[NDArray[np.float64]],
    **solve: Any,
) -> Dict[str, Any]:
    """Coating fit in SI units: compliance (m/Pa^beta), beta, stderr, covariance,
    forces_fitted (N), scene_json, and the dimensionless result in "dimensionless"."""
