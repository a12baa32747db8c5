"""Exceptions of wedgecontact: defined in Rust (``wedgecontact._core``, where
the solver's errors are mapped onto them) and re-exported here."""

from __future__ import annotations

from ._core import ConvergenceError, DomainError, IdentifiabilityError, ToleranceError

__all__ = ["ConvergenceError", "DomainError", "IdentifiabilityError", "ToleranceError"]
