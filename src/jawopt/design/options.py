"""The design engine's options: what the user sets, and the same resolved against a part.

:class:`DesignOptions` is what a caller passes (lengths in the instance's units, or None
for a default that is a share of the part's size); :meth:`DesignOptions.resolve` turns
it into :class:`ResolvedOptions` once per call, so that no other code knows the shares.
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass, fields
from typing import Any

from jawopt.errors import InvalidArgumentError
from jawopt.mechanics.feasible import DEFAULT_OPTIONS, FeasibilityOptions

__all__ = ["DesignOptions", "PART_SHARES", "ResolvedOptions"]

# the defaults given as a share of the part's size (Part.scale), per length option
PART_SHARES: dict[str, float] = {
    "min_module_height": 0.01,
    "clearance": 0.02,
    "tip_module_height": 0.05,
    "plate_clearance": 0.02,
    "tip_margin": 0.01,
    "min_clearance": 0.01,
    "module_clearance": 0.005,
}
_LENGTHS = (
    "min_clearance",
    "module_clearance",
    "min_module_height",
    "min_gap",
    "clearance",
    "tip_module_height",
    "plate_clearance",
    "tip_margin",
)
_COUNTS = {"max_modules": 1, "profiles_per_jaw": 1, "tip_grid": 1, "grid_pairs": 0}


def _real(v: Any) -> bool:
    return isinstance(v, numbers.Real) and not isinstance(v, bool)


def _whole(v: Any) -> bool:
    return isinstance(v, numbers.Integral) and not isinstance(v, bool)


@dataclass(frozen=True)
class DesignOptions:
    """Manufacturing limits and search sizes (lengths in the instance's units).

    Attributes
    ----------
    min_module_height : float or None, shortest module (default 1 % of the part's size)
    min_gap : float, least vertical gap between two modules on one jaw
    max_modules : int, most modules per jaw
    clearance : float or None, gap between a dedicated tip module and the part in the final
        grasp (default 2 % of the part's size)
    tip_module_height : float or None, height of a dedicated tip module (default 5 %)
    plate_clearance : float or None, least gap between a bare jaw plate and the part at any
        time (default 2 % of the part's size)
    profiles_per_jaw : int, how many best profiles of each jaw are paired
    tip_margin : float or None, least distance from the toppling tip to the ends of its
        feasible interval that designs are built for (default 1 % of the part's size); see
        :func:`jawopt.design.search.tip_choices`
    tip_grid : int, toppling-tip heights searched per feasible span on the two pushing-tip
        samples with the longest left profiles, for the ``grid_pairs`` tip pairs whose
        designs at the spans' ends and centres are best
    grid_pairs : int, how many tip pairs get the full toppling-tip grid
    lean_safety : float, the safety factor on the table friction the lean after the fall
        needs (its static ladder condition, :func:`jawopt.mechanics.phases.lean_friction`):
        a design is certified down to the instance's μ_s,min only when μ_s,min ≥
        lean_safety × that friction. The simulation shows the falling part overshooting
        θ_d at up to ~1.9× the static friction (the impact), hence the default 2
    min_clearance : float or None, the least distance of the tips and module faces from
        the part's vertices (default 1 % of the part's size), applied when the instance's
        ε is smaller: a tip on (or within a hair of) a vertex — above all the pushing tip
        on the pivot vertex — is a contact the rigid-body simulation finds fragile, and a
        machined jaw cannot place it. 0 keeps the instance's ε as it is
    landing_friction : float, the table friction a falling part needs to land at θ_d
        without overshooting it, per unit of its centre of mass's drop from θ_t to θ_d
        (as a share of the part's size): a design is certified from that friction up
        (default 3, an empirical factor: on 120 generated parts every design simulated at
        the table's low corner with μ_s ≥ 3 × its drop landed, and designs at 0.75 × their
        drop still overshot; 0 turns the check off)
    module_clearance : float or None, the least distance between every module (the
        dedicated tip module's set-back face included) and the part over the whole motion
        (default 0.5 % of the part's size), apart from the contacts the design intends:
        a module's own edge, which closes onto its face at the end (and carries the pushing
        tip all along), and the toppling tip itself. A module cut exactly at the part's
        swept outline is grazed by the part's corner and, on a jaw mounted a hair off, hit
        by it. 0 cuts the segments at the swept outline itself
    table_fixture : bool, for a target on the next face (θ_d = θ_max): count the table
        under the landed edge (both its ends, frictionless) as contacts of the final grasp
        — a fixture that holds the part on the table, not a grasp to lift it (default
        False: the jaws alone must hold it in form closure). Ignored for other targets
    feasibility : FeasibilityOptions, the toppling analysis' sampling
    """

    min_module_height: float | None = None
    min_gap: float = 0.0
    max_modules: int = 6
    clearance: float | None = None
    tip_module_height: float | None = None
    plate_clearance: float | None = None
    profiles_per_jaw: int = 12
    tip_margin: float | None = None
    tip_grid: int = 8
    grid_pairs: int = 3
    feasibility: FeasibilityOptions = DEFAULT_OPTIONS
    min_clearance: float | None = None
    lean_safety: float = 2.0
    module_clearance: float | None = None
    landing_friction: float = 3.0
    table_fixture: bool = False

    def __post_init__(self) -> None:
        for name in _LENGTHS:
            v = getattr(self, name)
            if v is None:
                continue
            if not (_real(v) and math.isfinite(v) and v >= 0):
                raise InvalidArgumentError(f"{name}: expected a length >= 0, got {v!r}", field=name)
        for name, least in _COUNTS.items():
            v = getattr(self, name)
            if not _whole(v) or v < least:
                raise InvalidArgumentError(
                    f"{name}: expected a whole number >= {least}, got {v!r}", field=name
                )
        safety = self.lean_safety
        if not (_real(safety) and math.isfinite(safety)) or safety < 1:
            raise InvalidArgumentError(
                f"lean_safety: expected a factor >= 1, got {self.lean_safety!r}",
                field="lean_safety",
            )
        land = self.landing_friction
        if not (_real(land) and math.isfinite(land)) or land < 0:
            raise InvalidArgumentError(
                f"landing_friction: expected a factor >= 0, got {self.landing_friction!r}",
                field="landing_friction",
            )
        if not isinstance(self.table_fixture, bool):
            raise InvalidArgumentError(
                f"table_fixture: expected true or false, got {self.table_fixture!r}",
                field="table_fixture",
            )
        if not isinstance(self.feasibility, FeasibilityOptions):
            raise InvalidArgumentError(
                "feasibility: expected a FeasibilityOptions, got "
                f"{type(self.feasibility).__name__}",
                field="feasibility",
            )

    def resolve(self, scale: float) -> ResolvedOptions:
        """These options for a part of size ``scale``: every default that is a share of the
        part's size (:data:`PART_SHARES`) replaced by its length."""
        values = {f.name: getattr(self, f.name) for f in fields(self)}
        for name, share in PART_SHARES.items():
            if values[name] is None:
                values[name] = share * scale
        return ResolvedOptions(**values)


@dataclass(frozen=True)
class ResolvedOptions:
    """:class:`DesignOptions` for one part: every length known (see there)."""

    min_module_height: float
    min_gap: float
    max_modules: int
    clearance: float
    tip_module_height: float
    plate_clearance: float
    profiles_per_jaw: int
    tip_margin: float
    tip_grid: int
    grid_pairs: int
    feasibility: FeasibilityOptions
    min_clearance: float
    lean_safety: float
    module_clearance: float
    landing_friction: float
    table_fixture: bool = False
