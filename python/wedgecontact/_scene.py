"""What ``solve``, ``curve``, ``sweep`` and the CLI need of a scene: the protocol
that :class:`Scene` (dimensionless) and :class:`PhysicalScene` (SI units) share."""

from __future__ import annotations

from typing import Any, ClassVar, Dict, List, Optional, Protocol, Tuple, runtime_checkable

__all__ = ["SceneLike"]


@runtime_checkable
class SceneLike(Protocol):
    """A contact scene in some units."""

    #: ``"dimensionless"`` or ``"physical"``: how :func:`sweep` rows name it.
    kind: ClassVar[str]
    #: ``"dimensionless"`` or ``"SI"``: the units of its solutions.
    units: ClassVar[str]

    @property
    def force_control(self) -> bool:
        """True when the force is given (the indentation is then an unknown)."""

    def solve(self, **options: Any) -> Any:
        """The solution, in the scene's units (see :func:`wedgecontact.solve`;
        ``options`` are those of :class:`wedgecontact.SolveOptions`)."""

    def with_load(
        self, *, delta: Optional[float] = None, force: Optional[float] = None
    ) -> SceneLike:
        """A copy under displacement control at ``delta`` or force control at ``force``."""

    def _solve_curve(self, scenes: List[Any], warm: bool, **options: Any) -> List[Any]:
        """Solve ``scenes`` (copies of this scene at other loads) in order, each
        warm-started from the previous one when ``warm`` (for :func:`wedgecontact.curve`)."""

    def _fit_coating(
        self, deltas: Any, forces: Any, fit: Optional[List[str]], weights: Any, **options: Any
    ) -> Tuple[Dict[str, Any], Dict[str, Any], SceneLike]:
        """The Rust coating fit on this scene (for :func:`wedgecontact.fit_coating`):
        the raw result, its dimensionless part and the fitted scene."""

    def to_json(self) -> str:
        """The Rust crate's serde JSON of the scene."""

    def to_dict(self) -> Dict[str, Any]:
        """The fields as a dict."""
