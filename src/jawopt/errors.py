"""Exceptions raised by jawopt.

An answer is never an exception: "not form-closed" and "no design" are statuses on
result values.  These exceptions are for bad input, a missing backend or a broken
solver.  Each refines the built-in exception a caller would naturally catch, so
``except ValueError`` keeps working for input problems.

Every error about something the user supplied says which field as data: ``exc.field`` is
the dotted instance field or argument name (``"vertices"``, ``"com"``,
``"friction.jaw_max_deg"``, ``"rotation_deg"``, ``"epsilon"``, ``"top"`` …), or None when
the error is about no one field.  A raise site states it with the ``field=`` keyword::

    raise InvalidInstanceError(f"epsilon: expected a finite number, got {x!r}", field="epsilon")

The message is for people; programs (the web page, a form) read ``field``, never the text.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

if TYPE_CHECKING:  # annotations only: this module imports nothing at run time
    import numpy as np
    from numpy.typing import NDArray

__all__ = [
    "InstanceFormatError",
    "InvalidArgumentError",
    "InvalidFrictionError",
    "InvalidInstanceError",
    "InvalidPartError",
    "InvalidRotationError",
    "JawoptError",
    "NonConvexPartError",
    "Problem",
    "SolverError",
    "UnknownMethodError",
    "UnstablePoseError",
]


class JawoptError(Exception):
    """Base class of every error jawopt raises on purpose.

    Parameters
    ----------
    *args
        As for :class:`Exception` (the message first).
    field : str, optional (keyword only)
        The dotted instance field or argument name the error is about, kept as
        :attr:`field`.

    Attributes
    ----------
    field : str or None
        What the error is about, as data: a dotted instance field (``"vertices"``,
        ``"friction.table_max"``, ``"rotation_deg"``) or an argument name (``"theta"``,
        ``"TipPair.mu_s"``); None when it is about no single field (a solver failure, a
        file that is not JSON).
    """

    field: str | None = None

    def __init__(self, *args: object, field: str | None = None) -> None:
        super().__init__(*args)
        self.field = field


class InvalidArgumentError(JawoptError, ValueError):
    """An argument of a library function is outside its domain (an edge index that is not
    the part's, an angle or height that is not a finite number, a negative friction
    coefficient); the message names the argument, what it must be and what came."""


class InvalidPartError(JawoptError, ValueError):
    """The part outline or its centre of mass is not usable."""


class NonConvexPartError(InvalidPartError):
    """The outline is a simple polygon but not convex.

    Attributes
    ----------
    hull : (h, 2) float ndarray
        Counter-clockwise vertices of the convex hull, offered as the convex projection
        the model needs.
    """

    def __init__(
        self,
        message: str,
        hull: NDArray[np.float64] | None = None,
        *,
        field: str | None = None,
    ) -> None:
        super().__init__(message, field=field)
        self.hull = hull


class InvalidInstanceError(JawoptError, ValueError):
    """A field of an instance other than the part, the pose or the friction is unusable."""


class UnstablePoseError(JawoptError, ValueError):
    """The part cannot rest on the requested edge."""


class InvalidRotationError(JawoptError, ValueError):
    """The desired rotation is zero or outside what the geometry allows."""


class InvalidFrictionError(JawoptError, ValueError):
    """A friction range is empty, negative or not finite."""


@dataclass(frozen=True)
class Problem:
    """One problem of an instance document, as data.

    Attributes
    ----------
    field : str or None
        Dotted path of the field in the document (``"vertices.1.1"``,
        ``"friction.jaw_max_deg"``, ``"initial_edge"``); None when the problem is the
        document as a whole (not JSON, not UTF-8, an unreadable file).
    message : str
        What is wrong with it, without the field (``"Input should be a valid number,
        got 'a'"``).
    """

    field: str | None
    message: str


class InstanceFormatError(JawoptError, ValueError):
    """An instance file or document does not match the instance schema.

    Attributes
    ----------
    problems : tuple of str
        One line per problem, each starting with the dotted path of the field.
    issues : tuple of Problem
        The same problems as data: (field, message) pairs, in the same order.
    field : str or None
        The field of the first problem that has one (unless given).
    """

    def __init__(
        self,
        message: str,
        problems: tuple[str, ...] = (),
        *,
        issues: tuple[Problem, ...] = (),
        field: str | None = None,
    ):
        issues = tuple(issues)
        if field is None:
            field = next((p.field for p in issues if p.field is not None), None)
        super().__init__(message, field=field)
        self.problems = tuple(problems)
        self.issues = issues


class UnknownMethodError(JawoptError, ValueError):
    """A backend name that jawopt does not know."""


class SolverError(JawoptError, RuntimeError):
    """A numerical solver failed to answer (as opposed to answering "no")."""
