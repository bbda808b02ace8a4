"""Remembered answers of the toppling analysis, owned by whoever runs it.

The pushing phase and the fall depend on the pushing edge e_i, never on e_j, so every
pair sharing e_i asks the same questions: their answers are remembered, keyed exactly by
what they depend on (the outline and COM, e_i, the friction values, the heights and
angles; an answer is that of computing again).  A :func:`jawopt.design_jaws` call makes a
fresh :class:`AnalysisMemo` unless it is given one: a long-lived caller (the web tool's
solver processes) keeps one across calls, so a part designed again with other options
finds its answers.
"""

from __future__ import annotations

from typing import Any

from jawopt.part import Part

__all__ = ["AnalysisMemo"]


class AnalysisMemo:
    """A bounded map of analysis answers (the oldest forgotten first).

    Parameters
    ----------
    size : int, most answers kept
    """

    def __init__(self, size: int = 4096):
        self.size = size
        self._answers: dict[tuple[Any, ...], Any] = {}

    def __len__(self) -> int:
        return len(self._answers)

    def __contains__(self, key: tuple[Any, ...]) -> bool:
        return key in self._answers

    def __getitem__(self, key: tuple[Any, ...]) -> Any:
        return self._answers[key]

    def remember(self, key: tuple[Any, ...], value: Any) -> Any:
        """Keep ``value`` under ``key`` (forgetting the oldest when full); returns it."""
        if len(self._answers) >= self.size:
            self._answers.pop(next(iter(self._answers)))  # the oldest
        self._answers[key] = value
        return value

    def clear(self) -> None:
        """Forget every answer."""
        self._answers.clear()

    @staticmethod
    def part_key(part: Part) -> tuple[bytes, bytes]:
        """What of a part its answers depend on: the outline and the COM, exactly."""
        return part.vertices.tobytes(), part.com.tobytes()
