"""Exceptions raised by jawopt.

An answer is never an exception: "not form-closed" and "no design" are statuses on
result values.  These exceptions are for bad input, a missing backend or a broken
solver.  Each refines the built-in exception a caller would naturally catch, so
``except ValueError`` keeps working for input problems.
"""

from __future__ import annotations

__all__ = [
    "InstanceFormatError",
    "InvalidArgumentError",
    "InvalidFrictionError",
    "InvalidInstanceError",
    "InvalidPartError",
    "InvalidRotationError",
    "JawoptError",
    "NonConvexPartError",
    "SolverError",
    "UnknownMethodError",
    "UnstablePoseError",
]


class JawoptError(Exception):
    """Base class of every error jawopt raises on purpose."""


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

    def __init__(self, message: str, hull):
        super().__init__(message)
        self.hull = hull


class InvalidInstanceError(JawoptError, ValueError):
    """A field of an instance other than the part, the pose or the friction is unusable."""


class UnstablePoseError(JawoptError, ValueError):
    """The part cannot rest on the requested edge."""


class InvalidRotationError(JawoptError, ValueError):
    """The desired rotation is zero or outside what the geometry allows."""


class InvalidFrictionError(JawoptError, ValueError):
    """A friction range is empty, negative or not finite."""


class InstanceFormatError(JawoptError, ValueError):
    """An instance file or document does not match the instance schema.

    Attributes
    ----------
    problems : tuple of str
        One line per problem, each starting with the dotted path of the field.
    """

    def __init__(self, message: str, problems: tuple[str, ...] = ()):
        super().__init__(message)
        self.problems = tuple(problems)


class UnknownMethodError(JawoptError, ValueError):
    """A backend name that jawopt does not know."""


class SolverError(JawoptError, RuntimeError):
    """A numerical solver failed to answer (as opposed to answering "no")."""
