"""Toppling mechanics: contacts, contact-mode LPs, geometric functions, feasible heights.

* :mod:`~jawopt.mechanics.modes` — the reference model: contact modes as LPs (Clarabel).
* :mod:`~jawopt.mechanics.functions` — rolling, wedge and pinch height sets in closed form
  (the fast path), with H_j(θ) and J_j(θ).
* :mod:`~jawopt.mechanics.phases` — pushing limits, θ_f, the rest windows of the fall and
  the final push, in closed form.
* :mod:`~jawopt.mechanics.backends` — :data:`BACKENDS`: the closed forms or the LPs, by name.
* :mod:`~jawopt.mechanics.height_sets` — the per-angle feasible sets of the toppling tip.
* :mod:`~jawopt.mechanics.sequence` — the phases of the closing as types, walked in order.
* :mod:`~jawopt.mechanics.feasible` — feasible tip heights of a pair over the motion (the
  front ends), with the result types of :mod:`~jawopt.mechanics.heights`.
* :mod:`~jawopt.mechanics.reasons` — why something fails, as a value.
* :mod:`~jawopt.mechanics.memo` — answers kept for later analyses of the same part.
* :mod:`~jawopt.mechanics.analysis` — every pair of an instance, with the diagnosis.

See ``docs/mechanics.md`` for the model as implemented.
"""

from jawopt.mechanics.analysis import ToppleReport, analyse_toppling, geometric_functions
from jawopt.mechanics.backends import BACKENDS, MechanicsBackend
from jawopt.mechanics.contacts import edge_at, left_chain, right_chain, theta_t, twist_two_tips
from jawopt.mechanics.feasible import (
    FeasibilityOptions,
    HeightSample,
    PairFeasibility,
    feasible_tip_heights,
    tip_heights_at,
)
from jawopt.mechanics.functions import (
    TipPair,
    jamming_height,
    pinch_set,
    rolling_height,
    rolling_set,
    wedge_set,
)
from jawopt.mechanics.intervals import Intervals
from jawopt.mechanics.modes import possible_modes, pushing_modes, rest_possible
from jawopt.mechanics.phases import pushing_safe_set, rest_windows, theta_f

__all__ = [
    "BACKENDS",
    "FeasibilityOptions",
    "HeightSample",
    "Intervals",
    "MechanicsBackend",
    "PairFeasibility",
    "TipPair",
    "ToppleReport",
    "analyse_toppling",
    "edge_at",
    "feasible_tip_heights",
    "geometric_functions",
    "jamming_height",
    "left_chain",
    "pinch_set",
    "possible_modes",
    "pushing_modes",
    "pushing_safe_set",
    "rest_possible",
    "rest_windows",
    "right_chain",
    "rolling_height",
    "rolling_set",
    "theta_f",
    "theta_t",
    "tip_heights_at",
    "twist_two_tips",
    "wedge_set",
]
