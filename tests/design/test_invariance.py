"""Invariances of the design engine, and a brute-force check of the profile optimiser."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from jawopt import load_instance
from jawopt.design import design_jaws
from jawopt.design.graph import Profile, best_profiles
from jawopt.design.grasp import closure_of, grasp_contacts

from ..conftest import ROOT


@pytest.fixture(scope="module")
def base():
    inst = load_instance(ROOT / "instances" / "pentagon-regular.json")
    return inst, design_jaws(inst, top=3)


def _variant(inst, vertices, **kw):
    return inst.replace(vertices=tuple(map(tuple, vertices)), **kw)


def test_scaling_scales_the_design(base):
    inst, result = base
    big = design_jaws(_variant(inst, np.array(inst.vertices) * 3.0), top=3)
    assert [d.objective for d in big.designs] == pytest.approx(
        [3 * d.objective for d in result.designs], rel=1e-6
    )
    assert big.designs[0].z_a == pytest.approx(3 * result.designs[0].z_a, rel=1e-6)


def test_translating_changes_nothing(base):
    inst, result = base
    moved = design_jaws(_variant(inst, np.array(inst.vertices) + np.array([5.0, 7.0])), top=3)
    assert [d.objective for d in moved.designs] == pytest.approx(
        [d.objective for d in result.designs], rel=1e-9
    )


def test_reindexing_changes_nothing(base):
    inst, result = base
    n = len(inst.vertices)
    rolled = np.roll(np.array(inst.vertices), 2, axis=0)  # input vertex k becomes k + 2
    again = design_jaws(_variant(inst, rolled, initial_edge=(inst.initial_edge + 2) % n), top=3)
    assert [d.objective for d in again.designs] == pytest.approx(
        [d.objective for d in result.designs], rel=1e-9
    )
    assert again.designs[0].pair == tuple((k + 2) % n for k in result.designs[0].pair)


def test_mirroring_the_part_and_the_rotation_mirrors_the_design(base):
    inst, result = base
    mirrored = np.array(inst.vertices) * (-1.0, 1.0)
    m = design_jaws(_variant(inst, mirrored, rotation_deg=-inst.rotation_deg), top=3)
    assert m.report.mirrored
    assert [d.objective for d in m.designs] == pytest.approx(
        [d.objective for d in result.designs], rel=1e-9
    )


def test_optimiser_matches_brute_force_over_segment_subsets(base):
    """For the engine's tip heights, every subset of each jaw's candidate segments that
    contains the tip modules and fits (no overlaps) is tried; the best form-closed total
    must equal the optimiser's best objective."""
    _, result = base
    best = result.designs[0]
    part, theta_d = result.report.part, result.report.theta_d
    from jawopt.design.segments import candidate_segments

    segs = candidate_segments(
        part,
        best.motion,
        theta_d,
        result.vertex_clearance,  # the instance's ε or min_clearance, as the engine ran
        x_final_left=best.x_final[0],
        x_final_right=best.x_final[1],
        min_height=0.01 * part.scale,
        clearance=result.module_clearance,  # the module clearance, as the engine ran
    )
    lefts = [s for s in segs if s.jaw == "L"]
    # the right jaw's modules clear both falls the engine checks (design/search.py)
    from jawopt.design.search import _free_fall
    from jawopt.design.segments import JawCandidates

    rights = JawCandidates(
        part,
        best.motion,
        theta_d,
        result.vertex_clearance,
        +1,
        best.x_final[1],
        0.01 * part.scale,
        None,
        result.module_clearance,
        also=_free_fall(part, best.motion),
    ).refined()
    a_mod, t_mod = best.left[0], next(s for s in best.right if s.is_tip or s.z_hi == best.z_a)

    def subsets(pool, required):
        free = [s for s in pool if not (s.z_lo < required.z_hi and required.z_lo < s.z_hi)]
        for r in range(len(free) + 1):
            for combo in itertools.combinations(free, r):
                chosen = sorted((*combo, required), key=lambda s: s.z_lo)
                if all(a.z_hi <= b.z_lo + 1e-12 for a, b in itertools.pairwise(chosen)):
                    yield Profile(tuple(chosen), sum(s.length for s in chosen))

    brute = max(
        (
            lp.length + rp.length
            for lp in subsets(lefts, a_mod)
            for rp in subsets(rights, t_mod)
            if closure_of(part, grasp_contacts(part, theta_d, lp, rp), "hull").is_closed
        ),
        default=None,
    )
    # the longest design at these tip heights (ranking may put a shorter one with more
    # margin first when the lengths tie within 3 %)
    same = [
        d.objective
        for d in result.designs
        if (d.pair, d.z_ap, d.z_a) == (best.pair, best.z_ap, best.z_a)
    ]
    assert brute == pytest.approx(max(same), rel=1e-9)
    # the DP lists the same heaviest profiles as the enumeration
    dp = best_profiles(lefts, required=[a_mod], k=50)
    enum = sorted((p.length for p in subsets(lefts, a_mod)), reverse=True)
    assert [p.length for p in dp] == pytest.approx(enum[: len(dp)])


@pytest.mark.parametrize("name", ["hexagon-regular", "rectangle-1x2", "pentagon-regular"])
def test_optimiser_matches_brute_force_over_tip_heights(name):
    """Brute force over the tips: every feasible pushing-tip sample of every pair, the
    toppling tip on a 17-point grid over each span (within the tip margin), each set up
    and finished like the engine's own choices (whose profile search is checked against
    every segment subset above).  The engine's best objective must be the grid's best."""
    from jawopt.design import DesignOptions
    from jawopt.design.grasp import pair_profiles
    from jawopt.design.search import PairSearch, SearchContext

    inst = load_instance(ROOT / "instances" / f"{name}.json")
    result = design_jaws(inst, top=1)
    work = inst.replace(epsilon=result.vertex_clearance)  # as the engine ran it
    report, options = result.report, DesignOptions()
    margin = 0.01 * report.part.scale
    best = -np.inf
    for pair in report.pairs:
        for sample in pair.samples if pair.feasible else ():
            for lo, hi in sample.z_a:
                if hi - lo < 2 * margin:
                    continue
                for z in np.linspace(lo + margin, hi - margin, 17):
                    resolved = options.resolve(report.part.scale)
                    ctx = SearchContext.create(work, report, resolved, 1, "lp")  # fresh
                    st, _ = PairSearch(ctx, pair).tip_setup(sample, float(z), (lo, hi))
                    found = pair_profiles(st, 1, ctx.grasps)[0] if st is not None else []
                    best = max([best, *(c.design.objective for c in found)])
    assert result.found
    assert result.designs[0].objective >= best * (1 - 1e-9)
