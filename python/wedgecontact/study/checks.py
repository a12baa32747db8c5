"""Independent checks (numpy): the operator assembled here, the complementarity
residual, Picard's local contraction; and the classification of runs from
their typed reports (``Attempt``)."""

from __future__ import annotations

import math
import time
from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple

import numpy as np

from .._errors import ConvergenceError
from .._kernel import Wedge
from .._report import Attempt
from .._solver import Scene, Solution, solve

# --------------------------------------------------------------------------
# Independent checks (numpy): operator, residual, Picard's local contraction
# --------------------------------------------------------------------------


def _rect_integral(x1, x2, y1, y2):
    """Int over [x1,x2] x [y1,y2] of 1/sqrt(x^2 + y^2) (antiderivative x asinh(y/|x|) + y asinh(x/|y|))."""

    def f(x, y):
        x = np.asarray(x, float)
        y = np.asarray(y, float)
        with np.errstate(divide="ignore", invalid="ignore"):
            a = np.where(x == 0, 0.0, x * np.arcsinh(y / np.abs(np.where(x == 0, 1, x))))
            b = np.where(y == 0, 0.0, y * np.arcsinh(x / np.abs(np.where(y == 0, 1, y))))
        return a + b

    return f(x2, y2) - f(x1, y2) - f(x2, y1) + f(x1, y1)


_KSTAR_CACHE: Dict[Tuple, np.ndarray] = {}


def operator_matrix(scene: Scene, x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Dense influence matrix ``C`` on the nodes ``x, y`` (row-major ``j * nx + i``):
    the exact cell integral of ``1/R`` plus ``h^2 K_*`` at the nodes, ``K_*`` from
    :class:`Wedge` (nothing for ``lam = inf``). Assembled here, independently of
    the solver's FFT operator; for small grids only."""
    x = np.asarray(x, float)
    y = np.asarray(y, float)
    h = float(x[1] - x[0])
    nx, ny = x.size, y.size
    X = np.tile(x, ny)
    Y = np.repeat(y, nx)
    dx = (X[:, None] - X[None, :]) / h
    dy = (Y[:, None] - Y[None, :]) / h
    C = h * _rect_integral(dx - 0.5, dx + 0.5, dy - 0.5, dy + 0.5)
    if math.isfinite(scene.lam):
        # The radii lam + x depend on where the rectangle starts (auto domains differ).
        key = (scene.face, scene.alpha, scene.nu, scene.lam, float(x[0]), h, nx, ny)
        tab = _KSTAR_CACHE.get(key)
        if tab is None:
            w = Wedge(scene.alpha, scene.nu, scene.face)
            r = scene.lam + x
            m = np.arange(ny) * h
            tab = np.asarray(w.k_star(r[:, None, None], r[None, :, None], m[None, None, :]))
            _KSTAR_CACHE[key] = tab
        i = np.tile(np.arange(nx), ny)
        j = np.repeat(np.arange(ny), nx)
        C = C + h * h * tab[i[:, None], i[None, :], np.abs(j[:, None] - j[None, :])]
    return C


def _gap(scene: Scene, delta: float, gamma: float, x: np.ndarray, y: np.ndarray) -> np.ndarray:
    X = np.tile(x, y.size)
    Y = np.repeat(y, x.size)
    rot = gamma * (scene.lam + X) if math.isfinite(scene.lam) else gamma * X
    return delta + rot - scene.a0 * X**2 - scene.b0 * Y**2


def independent_residual(
    scene: Scene, sol: Solution, C: Optional[np.ndarray] = None
) -> Dict[str, float]:
    """Re-check a solution with a numpy operator: ``min q``, ``|P - sum q h^2| / P``,
    and the complementarity residual ``max |min(w, c_pp q)| / max |g|`` with
    ``w = A q^beta + C q - g`` (0 only at a solution of the discrete problem)."""
    if C is None:
        C = operator_matrix(scene, sol.x, sol.y)
    q = np.asarray(sol.pressure, float).ravel()
    g = _gap(scene, sol.delta, sol.gamma, sol.x, sol.y)
    coat = np.where(q > 0, scene.compliance * np.power(np.maximum(q, 0), scene.beta), 0.0)
    w = coat + C @ q - g
    phi = np.minimum(w, np.diag(C) * q)
    scale = max(float(np.max(np.abs(g))), 1e-300)
    psum = float(q.sum() * sol.h**2)
    return {
        "min_q": float(q.min()),
        "force_mismatch": abs(psum - sol.force) / max(abs(sol.force), 1e-300),
        "residual": float(np.max(np.abs(phi)) / scale),
    }


def picard_rho(scene: Scene, sol: Solution, C: Optional[np.ndarray] = None) -> float:
    """Spectral radius of the Jacobian ``-C D`` of the undamped Picard map at the
    solution (``D = dq/dv`` on the contact nodes): ``rho > 1`` means the fixed
    point repels and successive approximations cannot converge to it (spec
    section 5); ``rho < 1`` means a local contraction. ``inf`` for ``A = 0``."""
    if scene.compliance <= 0:
        return math.inf
    if C is None:
        C = operator_matrix(scene, sol.x, sol.y)
    q = np.asarray(sol.pressure, float).ravel()
    act = q > 0
    if not act.any():
        return 0.0
    d = np.power(q[act], 1.0 - scene.beta) / (scene.beta * scene.compliance)
    s = np.sqrt(d)
    M = s[:, None] * C[np.ix_(act, act)] * s[None, :]  # similar to C_aa D_a, symmetric
    return float(np.max(np.abs(np.linalg.eigvalsh(0.5 * (M + M.T)))))


# --------------------------------------------------------------------------
# Stability sweep
# --------------------------------------------------------------------------


def _last_contraction(attempts: Sequence[Attempt]) -> Optional[float]:
    """Picard's contraction estimate ``L`` from the last run that made one."""
    known = [a.contraction for a in attempts if a.contraction is not None]
    return known[-1] if known else None


def classify(scene: Scene, h: float, method: str, max_iter: Optional[int] = None) -> Dict[str, Any]:
    """Run one solve and classify it: status ``converged`` (with iterations),
    ``diverged``/``stagnated``/``max_iter`` (ConvergenceError: the last
    attempt's termination), ``invalid``
    (ValueError, e.g. picard at A = 0) or ``error`` (anything else: a bug; the
    exception's class in ``error_type``)."""
    t0 = time.perf_counter()
    rec: Dict[str, Any] = {"method": method}
    try:
        sol = solve(scene, h=h, method=method, max_iter=max_iter)
    except ConvergenceError as e:
        rec.update(
            status=(e.attempts[-1].termination if e.attempts else "failed"),
            iterations=e.iterations,
            residual=e.residual,
            message=str(e.method),
        )
        L = _last_contraction(e.attempts)
        if L is not None:
            rec["L"] = L
    except ValueError as e:
        rec.update(status="invalid", message=str(e))
    except Exception as e:
        rec.update(status="error", error_type=type(e).__name__, message=str(e))
    else:
        rec.update(
            status="converged",
            iterations=sol.iterations,
            force=sol.force,
            used=sol.method,
            attempts=[str(a) for a in sol.attempts],
            solution=sol,
        )
        L = _last_contraction(sol.attempts)
        if L is not None:
            rec["L"] = L
    rec["seconds"] = time.perf_counter() - t0
    return rec


def stability_sweep(
    face: str,
    compliances: Sequence[float],
    deltas: Sequence[float],
    h: float,
    methods: Sequence[str] = ("picard", "newton", "auto"),
    tick: Callable[[], None] = lambda: None,
    base: Optional[Scene] = None,
) -> List[Dict[str, Any]]:
    """Every (compliance, delta) cell for each method; auto results are verified
    with :func:`independent_residual` and Picard's ``rho`` computed at them."""
    base = base or Scene(face=face)
    cells = []
    for a in compliances:
        for d in deltas:
            scene = base.replace(face=face, compliance=a, delta=d)
            cell: Dict[str, Any] = {"face": face, "compliance": a, "delta": d}
            for m in methods:
                cell[m] = classify(scene, h, m)
                tick()
            auto = cell.get("auto")
            ref = auto if auto and auto["status"] == "converged" else None
            if ref is None:
                for m in methods:
                    if cell[m]["status"] == "converged":
                        ref = cell[m]
                        break
            if ref is not None:
                sol = ref["solution"]
                C = operator_matrix(scene, sol.x, sol.y)
                cell["rho"] = picard_rho(scene, sol, C)
                for m in methods:
                    r = cell[m]
                    if r["status"] == "converged":
                        r["check"] = independent_residual(scene, r["solution"], C)
                        r["rel_diff_force"] = abs(r["force"] - ref["force"]) / max(
                            ref["force"], 1e-300
                        )
            for m in methods:
                cell[m].pop("solution", None)
            cells.append(cell)
    return cells
