"""Typed reports of method runs: the Rust ``Attempt`` serde form as a dataclass."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Mapping, Optional

__all__ = ["Attempt"]


@dataclass(frozen=True)
class Attempt:
    """One run of an iteration on one grid (Rust ``method::Attempt``).

    Attributes
    ----------
    method : str
        ``"picard"``, ``"damped_picard"``, ``"newton"``, ``"active_set"``
        (the bare projected-CG active set) or ``"bare_start"`` (the bare
        problem solved as the start of coated Newton, for a stiff coating).
    termination : str
        ``"converged"``, ``"diverged"``, ``"stagnated"`` or ``"max_iter"``.
    iterations : int
    residual : float
        The last relative residual (inf when it was not finite).
    contraction : float or None
        The estimated contraction constant ``L`` of Picard's map, when known.
    h : float
        The grid step.
    """

    method: str
    termination: str
    iterations: int
    residual: float
    contraction: Optional[float]
    h: float

    @classmethod
    def from_serde(cls, d: Mapping[str, Any]) -> "Attempt":
        """From the Rust serde form (a non-finite residual arrives as None)."""
        r = d["residual"]
        return cls(
            method=d["method"],
            termination=d["termination"],
            iterations=int(d["iterations"]),
            residual=math.inf if r is None else float(r),
            contraction=d["contraction"],
            h=float(d["h"]),
        )

    def __str__(self) -> str:
        L = math.inf if self.contraction is None else self.contraction
        return (
            f"h = {self.h:g}: {self.method}: {self.termination} after {self.iterations} "
            f"iterations, residual {self.residual:.2e} (L = {L:.3f})"
        )
