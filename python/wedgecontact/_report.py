"""Typed reports of method runs: the Rust ``method::Attempt`` as a class of
``wedgecontact._core`` (its serde fields as attributes)."""

from __future__ import annotations

from ._core import Attempt

__all__ = ["Attempt"]
