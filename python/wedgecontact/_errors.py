"""Exceptions of wedgecontact."""

from __future__ import annotations

import math
from typing import Any, Iterable, List, Tuple

from ._report import Attempt

__all__ = ["ConvergenceError", "DomainError", "IdentifiabilityError", "ToleranceError"]


class ConvergenceError(RuntimeError):
    """The contact iteration did not converge.

    Attributes
    ----------
    method : str
        The iteration that failed (e.g. ``"picard"``, ``"newton"``).
    iterations : int
        Iterations done before giving up.
    residual : float
        Relative residual reached.
    hint : str
        What to try instead (another method, a larger tolerance, ...).
    attempts : list of Attempt
        Every method run that led here, as data (the last one failed).
    """

    def __init__(
        self,
        message: str,
        method: str = "",
        iterations: int = 0,
        residual: float = float("nan"),
        hint: str = "",
        attempts: Iterable[Any] = (),
    ) -> None:
        super().__init__(message)
        self.method = method
        self.iterations = iterations
        self.residual = residual
        self.hint = hint
        self.attempts: List[Attempt] = [
            a if isinstance(a, Attempt) else Attempt.from_serde(a) for a in attempts
        ]

    def __reduce__(self):
        return (
            type(self),
            (str(self), self.method, self.iterations, self.residual, self.hint, self.attempts),
        )


class IdentifiabilityError(ValueError):
    """The data do not determine the fitted coating parameters (too few points,
    a singular ``J^T J``, a coating too stiff to matter, a parameter at the end
    of its range).

    Attributes
    ----------
    reason : str
        Why not.
    hint : str
        What to do instead (e.g. fix ``beta`` with ``fit=("compliance",)``).
    """

    def __init__(self, message: str, reason: str = "", hint: str = "") -> None:
        super().__init__(message)
        self.reason = reason
        self.hint = hint

    def __reduce__(self):
        return (type(self), (str(self), self.reason, self.hint))


class ToleranceError(ConvergenceError):
    """The requested ``tol`` cannot be reached: the grid it needs (predicted
    from the error estimate falling at the theoretical rate) exceeds the memory
    budget or the grid limit. Raised before that grid is built, so within
    seconds of the start.

    Attributes
    ----------
    tol : float
        The tolerance asked for.
    best : Solution or None
        The finest solution computed (a ``PhysicalSolution`` for a
        ``PhysicalScene``), with its ``error_estimate``; None after unpickling.
    estimate : float
        ``best.error_estimate`` (NaN without ``best``).
    hint : str
        What to do instead. ``method`` is ``"refinement"``.
    """

    def __init__(
        self, message: str, tol: float = float("nan"), best: Any = None, hint: str = ""
    ) -> None:
        estimate = float("nan") if best is None else float(best.error_estimate)
        super().__init__(message, method="refinement", iterations=0, residual=estimate, hint=hint)
        self.tol = tol
        self.best = best

    @property
    def estimate(self) -> float:
        """The error estimate of ``best``."""
        return float("nan") if self.best is None else float(self.best.error_estimate)

    def __reduce__(self):
        # Solutions do not pickle: the message keeps the best force and estimate.
        return (type(self), (str(self), self.tol, None, self.hint))


class DomainError(ValueError):
    """The contact reaches a side of the computational rectangle (it would be
    returned cut off), or would reach the edge of the wedge.

    Raised with ``domain="fixed"`` when the paper's rectangle
    ``S = {|x| <= eps, |y| <= 1}`` is too small, and with ``domain="auto"``
    when a rectangle holding the contact would reach the edge.

    Attributes
    ----------
    rectangle : tuple of float
        ``(x_lo, x_hi, y_lo, y_hi)`` of the rectangle solved on.
    side : str
        ``"x_lo"``, ``"x_hi"``, ``"y"`` (both ``|y| = y_hi``) or ``"edge"``.
    suggested_eps : float
        An ``eps`` whose rectangle would hold the contact (for ``"y"``: after
        rescaling the length unit ``b``, as the message says); NaN when none can.
    """

    def __init__(
        self,
        message: str,
        rectangle: Tuple[float, float, float, float] = (math.nan,) * 4,
        side: str = "",
        suggested_eps: float = math.nan,
    ) -> None:
        super().__init__(message)
        self.rectangle = tuple(rectangle)
        self.side = side
        self.suggested_eps = suggested_eps

    def __reduce__(self):
        return (type(self), (str(self), self.rectangle, self.side, self.suggested_eps))
