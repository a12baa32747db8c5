"""wedgecontact: contact of a rigid elliptic punch with a coated elastic wedge.

Public API
----------
bessel_k_imag(nu, x, scaled=False)
    Macdonald function ``K_{i nu}(x)`` of imaginary order (numpy broadcasting).
Wedge(alpha, nu=0.3, face="sliding")
    The elastic-wedge kernel: ``.k_star(r, x, dz)`` and ``.green(r, x, dz)``.
ALPHA_MIN, FREE_ALPHA_MIN
    Smallest supported apertures (sliding and clamped faces; free face).
Scene, solve, Solution, SolveOptions, ConvergenceError, ToleranceError, DomainError
    The contact problem and its solver (the classes, fields, defaults and
    exceptions are Rust's, from ``wedgecontact._core``).
Punch
    Punch shapes: paraboloid, flat circle and rectangle, cone, sphere, height map.
PhysicalScene, PhysicalSolution
    The same in SI units (``wc.solve(PhysicalScene(...))``).
curve, sweep
    A force-indentation curve; many scenes on any concurrent.futures executor.
fit_coating, CoatingFit, IdentifiabilityError
    The coating ``(A, beta)`` identified from a measured force-indentation curve.
kernel_cache, MEMORY_BUDGET, operator_bytes
    The process's cache of wedges and ``K_*`` tables (``clear()``, ``limit``),
    the memory budget of one solve and the operator's byte estimate.

The numerics are in Rust (crates ``wedgecontact-kernel`` and
``wedgecontact-solver``); ``wedgecontact._core`` is the PyO3 binding.
"""

from . import _core
from ._curve import Curve, curve
from ._errors import ConvergenceError, DomainError, IdentifiabilityError, ToleranceError
from ._fit import CoatingFit, fit_coating
from ._kernel import Wedge, bessel_k_imag
from ._physical import PhysicalScene, PhysicalSolution
from ._punch import Punch
from ._report import Attempt
from ._solver import Scene, Solution, SolveOptions, solve, table1
from ._sweep import SweepResults, sweep

Face = _core.Face
Method = _core.Method
Domain = _core.Domain

__version__: str = _core.__version__
#: Smallest supported aperture (radians) of the sliding and clamped faces.
ALPHA_MIN: float = _core.ALPHA_MIN
#: Smallest supported aperture (radians) of the free face.
FREE_ALPHA_MIN: float = _core.FREE_ALPHA_MIN
#: Bytes one solve may use (its operator plus the kernel cache).
MEMORY_BUDGET: int = _core.MEMORY_BUDGET
#: The process's cache of wedges and K_* tables, shared by every solve:
#: ``kernel_cache.clear()``, ``kernel_cache.limit = bytes``, ``kernel_cache.nbytes``.
kernel_cache: _core.KernelCache = _core.kernel_cache
#: ``operator_bytes(scene, h, **options)``: bytes a solve of ``scene`` at fixed
#: ``h`` needs at its peak (its K_* part in the form it takes, built into
#: ``kernel_cache``, and the iteration's working set); ``operator_bytes(nx, ny)``:
#: the least a grid of ``nx x ny`` nodes needs.
operator_bytes = _core.operator_bytes

__all__ = [
    "Face",
    "Method",
    "Domain",
    "__version__",
    "ALPHA_MIN",
    "FREE_ALPHA_MIN",
    "MEMORY_BUDGET",
    "kernel_cache",
    "operator_bytes",
    "bessel_k_imag",
    "Wedge",
    "ConvergenceError",
    "Attempt",
    "ToleranceError",
    "DomainError",
    "Punch",
    "Scene",
    "Solution",
    "SolveOptions",
    "solve",
    "table1",
    "PhysicalScene",
    "PhysicalSolution",
    "curve",
    "Curve",
    "sweep",
    "SweepResults",
    "fit_coating",
    "CoatingFit",
    "IdentifiabilityError",
]
