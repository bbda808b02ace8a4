"""Why something fails, as a value: what failed, in which phase, on which edges, where.

A :class:`Reason` names the edges it is about by their canonical index (the engine's
frame) and is put into words only at the edges of the program — the CLI, the web tool,
the JSON result — with the user's edge numbering applied once, by :meth:`Reason.text`.

>>> r = Reason.of(Phase.SETUP, "not-facing", Edge(2), " does not face the left jaw at θ = 0",
...               edges=(2,))
>>> r.text(), r.text({2: 5}.__getitem__)
('e_2 does not face the left jaw at θ = 0', 'e_5 does not face the left jaw at θ = 0')
"""

from __future__ import annotations

import enum
from collections.abc import Callable
from dataclasses import dataclass

__all__ = ["Edge", "Phase", "Reason"]


class Phase(enum.Enum):
    """Where in the closing a condition belongs (docs/model.md §3), in the order the
    analysis and the design search decide them."""

    SETUP = "set-up"  # the tip edges face their jaws; a tip height stays on its edge
    PUSHING = "pushing"  # θ = 0: the part slides, neither rolls early nor jams
    TOPPLING = "toppling"  # 0 < θ < θ_f: rolling about P, no wedge, no lift-off
    FALL = "fall"  # θ_f < θ < θ_d: the part falls on without coming to rest
    JAWS = "jaws"  # the modules: flush faces, tip modules, manufacturing limits
    FINAL_PUSH = "final push"  # at θ_d: the left jaw's faces push the part on the table
    GRASP = "grasp"  # at θ_d: the modules' contacts hold the part in form closure


@dataclass(frozen=True)
class Edge:
    """A reference to a canonical edge inside a reason's words."""

    index: int


@dataclass(frozen=True)
class Reason:
    """Why a tip pair, a height or a design fails.

    Attributes
    ----------
    phase : Phase, where the failing condition belongs
    what : str, a short stable code for the condition (e.g. "wedge", "fall-stops")
    words : tuple of str and Edge, the explanation; each Edge is rendered ``e_k`` in the
        caller's numbering
    edges : tuple of int, the canonical edges it is about
    theta : float or None, radians, the angle where it fails
    heights : (float, float) or None, the height range concerned (z_A′ or z_A)
    friction : float or None, the jaw friction coefficient of the failing case
    details : tuple of Reason, the failures it sums up (e.g. each pushing failure)
    """

    phase: Phase
    what: str
    words: tuple[str | Edge, ...]
    edges: tuple[int, ...] = ()
    theta: float | None = None
    heights: tuple[float, float] | None = None
    friction: float | None = None
    details: tuple[Reason, ...] = ()

    @classmethod
    def of(
        cls,
        phase: Phase,
        what: str,
        *words: str | Edge,
        edges: tuple[int, ...] = (),
        theta: float | None = None,
        heights: tuple[float, float] | None = None,
        friction: float | None = None,
        details: tuple[Reason, ...] = (),
    ) -> Reason:
        """A reason from its words given as separate arguments."""
        return cls(phase, what, tuple(words), edges, theta, heights, friction, details)

    @classmethod
    def of_edge(
        cls, phase: Phase, what: str, k: int, words: str, *, theta: float | None = None
    ) -> Reason:
        """A reason about edge ``k`` alone, in words that start with it (``e_k …``)."""
        return cls(phase, what, (Edge(k), words), (k,), theta)

    def text(self, label: Callable[[int], int] | None = None) -> str:
        """The reason in words, canonical edge k written ``e_{label(k)}`` (``e_k`` when
        ``label`` is None)."""
        return "".join(
            w if isinstance(w, str) else f"e_{w.index if label is None else label(w.index)}"
            for w in self.words
        )

    def __str__(self) -> str:
        return self.text()
