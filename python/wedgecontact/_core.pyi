"""Typed stubs of the native module ``wedgecontact._core`` (PyO3).

The functions here take equal-length contiguous 1-D float64 arrays; the public
wrappers in ``wedgecontact`` add numpy broadcasting and type checks.
"""

from typing import Any, ClassVar, Dict, List, Optional, Tuple, Union, final

import numpy as np
from numpy.typing import NDArray

__version__: str
BESSEL_NU_MAX: float  # domain of bessel_k_imag: |nu| <= BESSEL_NU_MAX
BESSEL_X_MAX: float  # and 0 < x <= BESSEL_X_MAX
ALPHA_MIN: float
FREE_ALPHA_MIN: float
MEMORY_BUDGET: int  # bytes one solve may use: operator plus kernel cache

def operator_bytes(nx: int, ny: int) -> int:
    """The operator's memory estimate on nx x ny nodes (bytes)."""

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
    SLIDING: ClassVar[Face]
    CLAMPED: ClassVar[Face]
    FREE: ClassVar[Face]
    @property
    def value(self) -> str: ...
    def __eq__(self, value: object, /) -> bool: ...
    def __hash__(self) -> int: ...

@final
class Method:
    AUTO: ClassVar[Method]
    PICARD: ClassVar[Method]
    NEWTON: ClassVar[Method]
    @property
    def value(self) -> str: ...
    def __eq__(self, value: object, /) -> bool: ...
    def __hash__(self) -> int: ...

@final
class Domain:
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

@final
class Scene:
    """A validated scene (raises ValueError naming a bad parameter)."""

    @staticmethod
    def from_dict(d: Dict[str, Any]) -> Scene:
        """From the Rust serde form (``load`` tagged by its kind) as Python objects."""
    @staticmethod
    def from_json(s: str) -> Scene: ...
    def to_rust_json(self) -> str: ...

@final
class Solution:
    def to_dict(self) -> Dict[str, Any]:
        """Every field of the Rust ``Solution`` in its serde form."""
    def pressure_at(
        self, x: NDArray[np.float64], y: NDArray[np.float64]
    ) -> NDArray[np.float64]: ...

def solve(
    scene: Scene,
    tol: float = 1e-4,
    h: Optional[float] = None,
    method: Union[Method, str, None] = None,
    max_iter: Optional[int] = None,
    kernel_tol: Optional[float] = None,
    domain: Union[Domain, str, None] = None,
) -> Solution:
    """Solve with the GIL released; Ctrl-C raises KeyboardInterrupt."""

def curve(
    scenes: List[Scene],
    warm: bool = True,
    tol: float = 1e-4,
    h: Optional[float] = None,
    method: Union[Method, str, None] = None,
    max_iter: Optional[int] = None,
    kernel_tol: Optional[float] = None,
    domain: Union[Domain, str, None] = None,
) -> Tuple[List[Solution], Optional[Exception]]:
    """Solve in order, each warm-started from the previous when ``warm``: the
    solutions before the first failure, and that failure (None if none)."""

def table1(
    tol: float = 1e-4,
    h: Optional[float] = None,
    method: Union[Method, str, None] = None,
    domain: Union[Domain, str, None] = None,
) -> List[Dict[str, Any]]:
    """Table 1 of the paper, one dict per row."""

@final
class PhysicalScene:
    """A validated scene in SI units (serde keys G, nu, R1, R2, a, A, beta, b, c, delta, P, gamma, H)."""

    @staticmethod
    def from_dict(d: Dict[str, Any]) -> PhysicalScene: ...
    @staticmethod
    def from_json(s: str) -> PhysicalScene: ...
    @staticmethod
    def from_scene(scene: Scene, g: float, b: float) -> PhysicalScene: ...
    def to_json(self) -> str: ...
    @property
    def theta(self) -> float: ...
    def to_scene(self) -> Scene: ...
    def solution_to_si(self, sol: Solution) -> PhysicalSolution: ...

@final
class PhysicalSolution:
    def to_dict(self) -> Dict[str, Any]:
        """The SI fields of the Rust ``PhysicalSolution`` in their serde form."""
    @property
    def edge(self) -> float: ...
    def pressure_at(
        self, x: NDArray[np.float64], y: NDArray[np.float64]
    ) -> NDArray[np.float64]: ...

def contact_size(sol: Solution) -> Tuple[float, float]:
    """Semi-axes of the contact set along x and y (dimensionless)."""

def fit_coating(
    scene: Scene,
    deltas: NDArray[np.float64],
    forces: NDArray[np.float64],
    fit: List[str],
    weights: Optional[NDArray[np.float64]],
    tol: float,
    h: Optional[float],
) -> Dict[str, Any]:
    """Coating fit of a dimensionless scene (GIL released): compliance, beta, stderr,
    covariance, residuals, forces_fitted, iterations, solves, h, error_estimate,
    residual_std, scene_json."""

def fit_coating_physical(
    scene: PhysicalScene,
    deltas: NDArray[np.float64],
    forces: NDArray[np.float64],
    fit: List[str],
    weights: Optional[NDArray[np.float64]],
    tol: float,
    h: Optional[float],
) -> Dict[str, Any]:
    """Coating fit in SI units: compliance (m/Pa^beta), beta, stderr, covariance,
    forces_fitted (N), scene_json, and the dimensionless result in "dimensionless"."""
