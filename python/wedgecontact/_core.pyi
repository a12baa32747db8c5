"""Typed stubs of the native module ``wedgecontact._core`` (PyO3).

The functions here take equal-length contiguous 1-D float64 arrays; the public
wrappers in ``wedgecontact`` add numpy broadcasting and type checks.
"""

from typing import Any, Dict, List, Optional, Tuple, final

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
class Wedge:
    def __new__(
        cls, alpha: float, nu: float = 0.3, face: str = "sliding", tol: Optional[float] = None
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

    def __new__(
        cls,
        *,
        face: str,
        alpha: float,
        nu: float,
        lam: float,
        eps: float,
        a0: float,
        b0: float,
        compliance: float,
        beta: float,
        delta: float,
        gamma: float,
        force: Optional[float] = None,
        center: Optional[float] = None,
        punch: Optional[str] = None,
    ) -> Scene:
        """``punch``: the serde JSON of a ``Profile`` (``Punch.to_json()``)."""
    def to_rust_json(self) -> str: ...

@final
class Solution:
    @property
    def force(self) -> float: ...
    @property
    def center(self) -> float: ...
    @property
    def delta(self) -> float: ...
    @property
    def gamma(self) -> float: ...
    @property
    def h(self) -> float: ...
    @property
    def rectangle(self) -> Tuple[float, float, float, float]: ...
    @property
    def x(self) -> NDArray[np.float64]: ...
    @property
    def y(self) -> NDArray[np.float64]: ...
    @property
    def pressure(self) -> NDArray[np.float64]:
        """Flat, index j * len(x) + i."""
    @property
    def contact(self) -> NDArray[np.bool_]: ...
    @property
    def iterations(self) -> int: ...
    @property
    def residuals(self) -> NDArray[np.float64]: ...
    @property
    def method(self) -> str: ...
    @property
    def attempts(self) -> List[str]: ...
    @property
    def error_estimate(self) -> float: ...
    @property
    def estimate_rule(self) -> str: ...
    @property
    def estimate_order(self) -> float: ...
    @property
    def force_value(self) -> str: ...
    @property
    def levels(self) -> List[Tuple[float, float]]: ...
    @property
    def kernel_tol(self) -> float: ...
    @property
    def residual_tol(self) -> float: ...
    @property
    def timings(self) -> Dict[str, float]: ...
    @property
    def no_contact(self) -> bool: ...
    def pressure_at(
        self, x: NDArray[np.float64], y: NDArray[np.float64]
    ) -> NDArray[np.float64]: ...

def solve(
    scene: Scene,
    tol: float = 1e-4,
    h: Optional[float] = None,
    method: str = "auto",
    max_iter: Optional[int] = None,
    kernel_tol: Optional[float] = None,
    domain: str = "auto",
) -> Solution:
    """Solve with the GIL released; Ctrl-C raises KeyboardInterrupt."""

def table1(
    tol: float = 1e-4, h: Optional[float] = None, method: str = "auto", domain: str = "auto"
) -> List[Dict[str, Any]]:
    """Table 1 of the paper, one dict per row."""

@final
class PhysicalScene:
    """A validated scene in SI units (serde JSON keys G, nu, R1, R2, a, A, beta, b, c, delta, P, gamma, H)."""

    @staticmethod
    def from_json(s: str) -> "PhysicalScene": ...
    @staticmethod
    def from_scene(scene: Scene, g: float, b: float) -> "PhysicalScene": ...
    def to_json(self) -> str: ...
    @property
    def theta(self) -> float: ...
    def scene_kwargs(self) -> Dict[str, Any]:
        """Keyword arguments of ``Scene``; ``punch`` (if any) as its serde JSON."""
    def solution_to_si(self, sol: Solution) -> Dict[str, Any]: ...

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
