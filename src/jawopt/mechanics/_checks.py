"""Argument checks of the mechanics' public functions.

The closed-form functions answer a geometric question for any numbers they are given: a
NaN angle or an edge index of another part would come back as an empty set, which reads
as a verdict ("rolling is impossible").  These checks turn such arguments into an
:class:`~jawopt.errors.InvalidArgumentError` naming the argument, what it must be, what
came and what to do.
"""

from __future__ import annotations

import math
import numbers
import operator
from typing import Any

import numpy as np
from numpy.typing import NDArray

from jawopt.errors import InvalidArgumentError

__all__ = ["angle", "edge_index", "finite", "finite_array", "friction", "height", "non_negative"]

_REACH = 1e3  # heights beyond this many part sizes from P are not heights on the part


def _show(value: object) -> str:
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def edge_index(value: Any, n: int, name: str, hint: str = "") -> int:
    """``value`` as an edge index 0 … n − 1 of an n-gon."""
    try:
        k = operator.index(value)
    except TypeError:
        raise InvalidArgumentError(
            f"{name}: expected an integer edge index 0 … {n - 1}, got {_show(value)}. {hint}",
            field=name,
        ) from None
    if not 0 <= k < n:
        raise InvalidArgumentError(
            f"{name}: expected an edge index of the part, 0 … {n - 1}; got {k}. {hint}".rstrip(),
            field=name,
        )
    return k


def finite(value: object, name: str, what: str = "a finite number") -> float:
    """``value`` as a finite float (a real number, not a string, a bool or a sequence)."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise InvalidArgumentError(f"{name}: expected {what}, got {_show(value)}", field=name)
    x = float(value)
    if not math.isfinite(x):
        raise InvalidArgumentError(f"{name}: expected {what}, got {x!r}", field=name)
    return x


def non_negative(value: object, name: str) -> float:
    """``value`` as a finite float >= 0."""
    x = finite(value, name, "a finite number >= 0")
    if x < 0:
        raise InvalidArgumentError(f"{name}: expected a finite number >= 0, got {x!r}", field=name)
    return x


def friction(value: object, name: str) -> float:
    """``value`` as a Coulomb coefficient, 0 <= μ <= tan 89° (the instances' limit)."""
    from jawopt.instance import MAX_FRICTION_COEFFICIENT

    x = non_negative(value, name)
    if x > MAX_FRICTION_COEFFICIENT:
        raise InvalidArgumentError(
            f"{name}: expected a friction coefficient <= {MAX_FRICTION_COEFFICIENT:.4f} "
            f"(tan 89°), got {x!r}",
            field=name,
        )
    return x


def angle(value: object, name: str, lo: float = -math.pi, hi: float = math.pi) -> float:
    """``value`` as a finite angle in radians within [lo, hi]."""
    x = finite(value, name, "a finite angle in radians")
    if not lo <= x <= hi:
        raise InvalidArgumentError(
            f"{name}: expected an angle in radians from {lo:.4g} to {hi:.4g}, got {x!r}",
            field=name,
        )
    return x


def height(value: object, scale: float, name: str) -> float:
    """``value`` as a finite height within reach of a part of size ``scale``."""
    x = finite(value, name, "a finite height")
    if abs(x) > _REACH * scale:
        raise InvalidArgumentError(
            f"{name}: expected a height on the part (within {_REACH:g} part sizes of P, "
            f"|z| <= {_REACH * scale:.4g}), got {x!r}",
            field=name,
        )
    return x


def finite_array(values: object, name: str) -> NDArray[np.float64]:
    """``values`` as a float array of finite real numbers (any shape)."""
    try:
        a = np.asarray(values)
    except (TypeError, ValueError):
        a = None
    if a is None or a.dtype.kind not in "iuf":
        raise InvalidArgumentError(
            f"{name}: expected finite real numbers, got {_show(values)}", field=name
        )
    a = a.astype(float, copy=False)
    if not np.isfinite(a).all():
        bad = float(a[~np.isfinite(a)].ravel()[0])
        raise InvalidArgumentError(
            f"{name}: expected finite numbers, got {bad!r} among them", field=name
        )
    return a
