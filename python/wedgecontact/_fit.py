"""Identify the coating ``(A, beta)`` from a measured force-indentation curve.

The fit (Levenberg-Marquardt on ``ln P_model - ln P_k``, sensitivities by
implicit differentiation of the solver's Newton system) is in Rust
(``wedgecontact_solver::fit``); this module converts arguments and results.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _core, _repr
from ._arrays import as_real, as_real_array
from ._physical import PhysicalScene
from ._scene import SceneLike
from ._solver import Scene

__all__ = ["CoatingFit", "fit_coating"]


@dataclasses.dataclass(frozen=True)
class CoatingFit:
    """The result of :func:`fit_coating`, in the units of the scene.

    Attributes
    ----------
    compliance, beta : float
        Fitted (or fixed) coating law ``u = A q^beta``; ``A`` is dimensionless
        for a :class:`Scene`, in m/Pa^beta for a :class:`PhysicalScene`.
    stderr : (float, float)
        Standard errors of ``A`` and ``beta`` (0 for a fixed parameter).
    covariance : 2 x 2 float64 array
        Covariance of ``(A, beta)`` from ``J^T J`` and the residual variance.
    residuals : 1-D array
        Relative residuals ``ln(forces_fitted / forces)`` per point, in the order given.
    forces_fitted : 1-D array
        Model forces at the fitted parameters (N for SI scenes).
    iterations : int
        Levenberg-Marquardt iterations (all grids).
    scene : Scene or PhysicalScene
        The input scene with the fitted ``compliance``/``A`` and ``beta``.
    deltas, forces : 1-D arrays
        The data, as given.
    h : float
        Node spacing of the final (dimensionless) grid.
    error_estimate : float
        Estimated relative discretisation error of the fitted forces.
    residual_std : float
        Scatter ``sqrt(sum w r^2 / (m - n))`` of the relative residuals.
    units : str
        ``"SI"`` or ``"dimensionless"``.
    """

    compliance: float
    beta: float
    stderr: tuple[float, float]
    covariance: NDArray[np.float64]
    residuals: NDArray[np.float64]
    forces_fitted: NDArray[np.float64]
    iterations: int
    scene: Scene | PhysicalScene
    deltas: NDArray[np.float64]
    forces: NDArray[np.float64]
    h: float
    error_estimate: float
    residual_std: float
    units: str

    _repr_html_ = _repr.fit_html  # Jupyter: A, beta with errors; data against fit

    def to_dict(self) -> dict[str, Any]:
        """Plain JSON-safe data (NaN as None; the scene as its JSON object)."""
        import json

        from ._io import clean

        d = {f.name: getattr(self, f.name) for f in dataclasses.fields(self)}
        d["scene"] = json.loads(self.scene.to_json())
        return dict(clean(d))

    def plot(self, path: str | None = None) -> Any:
        """Measured forces against the fitted curve, and the relative residuals
        (matplotlib); saved to ``path`` if given. Returns the Figure."""
        import matplotlib.pyplot as plt

        si = self.units == "SI"
        order = np.argsort(self.deltas)
        fig, (top, bottom) = plt.subplots(2, 1, figsize=(6, 6), sharex=True, height_ratios=(3, 1))
        top.plot(self.deltas, self.forces, "o", label="measured")
        top.plot(self.deltas[order], self.forces_fitted[order], "-", label="fit")
        top.set_ylabel("force P (N)" if si else "force P")
        a_unit = " m/Pa^beta" if si else ""
        top.set_title(
            f"A = {self.compliance:.4g} +- {self.stderr[0]:.2g}{a_unit}, "
            f"beta = {self.beta:.4g} +- {self.stderr[1]:.2g}"
        )
        top.legend()
        bottom.axhline(0.0, color="0.6", lw=0.8)
        bottom.plot(self.deltas, 100 * self.residuals, "o")
        bottom.set_ylabel("residual (%)")
        bottom.ticklabel_format(axis="x", style="sci", scilimits=(-3, 3))
        bottom.set_xlabel("indentation delta (m)" if si else "indentation delta")
        fig.tight_layout()
        if path is not None:
            fig.savefig(path, dpi=120)
        return fig

    def __repr__(self) -> str:
        return (
            f"CoatingFit(compliance={self.compliance:.6g} +- {self.stderr[0]:.2g}, "
            f"beta={self.beta:.6g} +- {self.stderr[1]:.2g}, points={len(self.deltas)}, "
            f"iterations={self.iterations}, units={self.units!r})"
        )


def _data(values: ArrayLike, name: str) -> NDArray[np.float64]:
    arr = as_real_array(values, name)
    if arr.ndim != 1:
        raise ValueError(f"invalid {name}: must be 1-D, got shape {arr.shape}")
    return np.ascontiguousarray(arr, dtype=np.float64)


def fit_coating(
    scene: Scene | PhysicalScene,
    deltas: ArrayLike,
    forces: ArrayLike,
    *,
    fit: Sequence[str] | None = None,
    weights: ArrayLike | None = None,
    **options: Any,
) -> CoatingFit:
    """Fit the coating law ``u = A q^beta`` of ``scene`` to a measured curve.

    Parameters
    ----------
    scene : Scene or PhysicalScene
        The geometry (face, alpha, nu, lam, eps, a0, b0 or the punch) and the
        starting values ``compliance``/``A`` (> 0) and ``beta``; its load is
        ignored (except a rotation ``gamma``).
    deltas, forces : 1-D arrays
        The measured curve: indentations and forces (m and N for a
        PhysicalScene); positive, forces increasing with delta.
    fit : sequence of parameter names, or None
        The parameters to fit (default: both, ``FIT_OPTIONS["params"]`` of
        Rust's ``FitOptions``); ``("compliance",)`` keeps ``beta`` fixed.
    weights : 1-D array or None
        Relative weights of the points (default equal).
    **options
        The options of the contact solves, those of :func:`wedgecontact.solve`
        (``SolveOptions.fields``: ``tol``, ``h``, ``method``, ...), with the
        fit's defaults (``FIT_OPTIONS["solve"]``, from Rust's ``FitOptions``:
        a looser ``tol`` and the paper's rectangle). ``tol`` is the target
        relative error of the model forces (it chooses the grid when ``h`` is
        None, and the kernel and iteration tolerances) and the convergence test
        of the fit; ``h`` a fixed dimensionless node spacing.

    Raises
    ------
    ValueError
        Bad input (the message names the argument).
    IdentifiabilityError
        A ValueError: the data do not determine the parameters (with a hint).
    ConvergenceError
        The fit or a contact solve did not converge.
    """
    if fit is not None and (isinstance(fit, str) or not all(isinstance(p, str) for p in fit)):
        raise TypeError(f"fit must be a sequence of str, e.g. {tuple(_core.FIT_OPTIONS['params'])}")
    d, p = _data(deltas, "deltas"), _data(forces, "forces")
    w = None if weights is None else _data(weights, "weights")
    for name in ("tol", "h"):
        if options.get(name) is not None:
            options[name] = as_real(options[name], name)
    if not isinstance(scene, SceneLike):
        raise TypeError(f"scene must be a Scene or PhysicalScene, got {type(scene).__name__}")
    raw, dim, fitted = scene._fit_coating(d, p, None if fit is None else list(fit), w, **options)
    # The result's fields are Rust's: the SI ones over the dimensionless ones.
    values = {**dim, **raw, "scene": fitted, "deltas": d.copy(), "forces": p.copy()}
    kw: dict[str, Any] = {f.name: values.get(f.name) for f in dataclasses.fields(CoatingFit)}
    for name, v in kw.items():
        if isinstance(v, (list, np.ndarray)) and name != "stderr":
            v = np.array(v, dtype=np.float64)
            v.flags.writeable = False
            kw[name] = v
    kw.update(stderr=tuple(float(v) for v in kw["stderr"]), units=scene.units)
    return CoatingFit(**kw)
