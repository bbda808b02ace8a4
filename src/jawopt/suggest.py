"""What would make a part without a design get one (docs/design.md, "Suggestions").

When :func:`jawopt.design_jaws` finds no design, :func:`suggest_changes` says how far the
closing got and what would make it work, by asking the engine again with one thing changed
at a time — never by judging a design itself:

* **another rotation**: the θ_d nearest the asked one that has a design, from the rotation
  map (:func:`jawopt.feasible_rotations`, with its sampling and what it can miss);
* **more table friction**: the instance with the table's cone half-angle raised to 15°, 20°
  and 30° (the first that gives a design is reported; a rubber mat or a rougher fixture);
* **other jaw friction**: the jaw range halved and doubled in angle (a coated or a bare
  jaw; the toppling is not monotone in the jaw friction, so both ways are tried).

Each suggestion names the change, the engine's best design under it, and whether that
design is certified for the changed instance's friction ranges.  The closest the asked
instance came is :func:`furthest`: the tip pair whose closing got furthest (the latest
phase, and within the toppling the largest angle), with the engine's reason in words.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from jawopt.design.engine import DesignOptions, DesignResult, design_jaws
from jawopt.instance import Friction, Instance
from jawopt.mechanics.analysis import inside_thales
from jawopt.mechanics.memo import AnalysisMemo
from jawopt.mechanics.reasons import Phase, Reason

__all__ = ["Closest", "Suggestion", "furthest", "suggest_changes"]

_PHASES = list(Phase)
_TABLE_DEG = (15.0, 20.0, 30.0)
_MAX_DEG = 60.0  # the largest cone half-angle a suggestion proposes


@dataclass(frozen=True)
class Closest:
    """The tip pair whose closing got furthest: its edges (the user's numbers), the phase
    it failed in, and the engine's words."""

    pair: tuple[int, int]
    phase: Phase
    words: str


@dataclass(frozen=True)
class Suggestion:
    """One change that gives a design.

    Attributes
    ----------
    what : "rotation", "table friction" or "jaw friction"
    words : str, the change and its design in a sentence
    instance : Instance, the changed instance (solve it to get the design)
    objective : float, the best design's contact length under the change
    certified : bool, whether that design is certified for the changed instance's
        friction ranges
    """

    what: str
    words: str
    instance: Instance
    objective: float
    certified: bool


def furthest(result: DesignResult) -> Closest | None:
    """The tip pair of a result without designs whose closing got furthest (None when
    no pair was analysed)."""

    def rank(item: tuple[tuple[int, int], Reason]) -> tuple[int, float]:
        why = item[1]
        return (_PHASES.index(why.phase), why.theta if why.theta is not None else 0.0)

    if not result.reasons:
        return None
    pair, why = max(result.reasons.items(), key=rank)
    return Closest(pair, why.phase, result.report.words(why))


def _friction_deg(f: Friction) -> tuple[float, float, float, float]:
    """(table_max, jaw_min, jaw_max, table_min) as cone half-angles in degrees."""

    def deg(mu: float) -> float:
        return math.degrees(math.atan(mu))

    return deg(f.mu_s_max), deg(f.mu_t_min), deg(f.mu_t_max), deg(f.mu_s_min)


def _variants(instance: Instance) -> list[tuple[str, str, Instance]]:
    f = instance.friction
    table_max, jaw_min, jaw_max, table_min = _friction_deg(f)
    out = []
    for deg in _TABLE_DEG:
        if deg > table_max + 1e-9:
            fr = Friction.from_degrees(deg, jaw_min, jaw_max, table_min)
            out.append(
                (
                    "table friction",
                    f"a table friction of up to {deg:g}° (μ_s,max = {fr.mu_s_max:.3g}, "
                    f"the instance's is {table_max:.3g}°)",
                    instance.replace(friction=fr),
                )
            )
    for k, how in ((0.5, "halved"), (2.0, "doubled")):
        lo, hi = min(jaw_min * k, _MAX_DEG), min(jaw_max * k, _MAX_DEG)
        if hi <= 0 or (lo, hi) == (jaw_min, jaw_max):
            continue
        fr = Friction.from_degrees(table_max, lo, hi, table_min)
        span = f"{lo:.3g}°" if lo == hi else f"{lo:.3g}°–{hi:.3g}°"
        out.append(
            (
                "jaw friction",
                f"the jaw friction {how} (cone {span})",
                instance.replace(friction=fr),
            )
        )
    return out


def suggest_changes(
    instance: Instance,
    *,
    closure: str = "lp",
    options: DesignOptions | None = None,
    rotations: bool = True,
) -> tuple[Suggestion, ...]:
    """The changes of one thing each that give ``instance`` a design (see the module
    docstring); empty when none of them does — at once for a triangle whose apex lies
    inside the Thales circle, which no rotation or friction can topple (docs/model.md §8,
    "Any contact").  ``rotations=False`` skips the rotation
    map (the costliest: a design_jaws call every ~2° of θ_d and more where answers
    change)."""
    opts = options if options is not None else DesignOptions()
    part = instance.canonical
    if part.n == 3 and inside_thales(part):  # no rotation or friction can (§8, any contact)
        return ()
    # one memo for the map and every call: the map's θ_d-independent answers serve the
    # re-solve at its nearest θ_d; another friction is another key
    memo = AnalysisMemo(size=1 << 16)

    def solved(what: str, words: str, changed: Instance) -> Suggestion | None:
        result = design_jaws(changed, top=1, closure=closure, options=opts, memo=memo)
        if not result.found:
            return None
        d = result.designs[0]
        return Suggestion(
            what,
            f"{words}: contact length {d.objective:.4g}"
            + ("" if d.certified else ", not certified for all of that range"),
            changed,
            float(d.objective),
            bool(d.certified),
        )

    out: list[Suggestion] = []
    if rotations:
        from jawopt.rotations import at_rotation, feasible_rotations

        rmap = feasible_rotations(instance, closure=closure, options=opts, memo=memo)
        theta = rmap.nearest(instance.theta_d)
        if theta is not None:
            got = solved(
                "rotation",
                f"a rotation of {math.degrees(theta):.1f}° instead of "
                f"{math.degrees(instance.theta_d):.1f}° (the nearest with a design)",
                at_rotation(instance, theta),
            )
            out += [got] if got is not None else []
    found_table = False  # the table frictions go up: the first that gives a design
    for what, words, changed in _variants(instance):
        if what == "table friction" and found_table:
            continue
        got = solved(what, words, changed)
        if got is not None:
            found_table = found_table or what == "table friction"
            out.append(got)
    return tuple(out)
