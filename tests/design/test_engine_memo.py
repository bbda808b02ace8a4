"""The design engine's lazily filtered left profiles (final push decided on demand)."""

from __future__ import annotations

import pytest

from jawopt.design.search import PassingProfiles


def test_passing_profiles_decide_pushes_only_as_far_as_asked():
    asked = []

    def push(p):
        asked.append(p)
        return None if p % 2 == 0 else "fails"

    lazy = PassingProfiles([1, 2, 3, 4, 6, 7], push)
    assert lazy.has(0) and lazy[0] == 2 and asked == [1, 2]
    assert lazy[1] == 4 and asked == [1, 2, 3, 4]
    assert lazy.has(2) and not lazy.has(3) and asked == [1, 2, 3, 4, 6, 7]
    assert [lazy[k] for k in range(3)] == [p for p in [1, 2, 3, 4, 6, 7] if not push(p)]
    with pytest.raises(IndexError):
        lazy[3]


def test_closure_from_each_jaws_columns_equals_closure_of_the_contacts(instance_paths):
    """The engine builds a pair's wrench matrix from each jaw's cached columns; the
    verdict and margin equal form_closure on the design's contacts."""
    from jawopt import load_instance
    from jawopt.closure import form_closure
    from jawopt.design import design_jaws

    inst = load_instance(next(p for p in instance_paths if p.stem == "pentagon-regular"))
    result = design_jaws(inst, top=3)
    assert result.designs
    for d in result.designs:
        points, normals = d.contacts
        again = form_closure(points, normals, center=(0.0, 0.0), length=result.report.part.scale)
        assert again.status is d.closure.status and again.margin == d.closure.margin


@pytest.mark.parametrize("seed", [0, 3, 7, 11])
def test_bounded_set_up_designs_what_setting_every_choice_up_designs(seed):
    """Tip choices and z_A′ samples are set up only when their upper bound (candidate
    segments clear at the motion's samples) can still matter; with every bound infinite
    every one is set up first, as before the bounds — same designs, same reasons, byte
    for byte."""
    import math

    from jawopt.design import design_jaws, result_to_json
    from jawopt.design.search import PairSearch
    from jawopt.generate import random_instance

    inst = random_instance(10, seed=seed)
    bounded = result_to_json(design_jaws(inst))
    with pytest.MonkeyPatch.context() as mp:
        tip, left = PairSearch.tip_bound, PairSearch.left_bound
        mp.setattr(PairSearch, "tip_bound", lambda *a: (math.inf, tip(*a)[1]))
        mp.setattr(PairSearch, "left_bound", lambda *a: (math.inf, left(*a)[1]))
        every = result_to_json(design_jaws(inst))
    assert bounded == every


def test_a_kept_memo_gives_the_same_design(instance_paths):
    """A caller may keep the analysis's answers across calls (an AnalysisMemo, as the web
    tool's solver processes do); the design is byte for byte that of a fresh call, which
    starts with an empty memo of its own."""
    from jawopt import load_instance
    from jawopt.design import design_jaws, result_to_json
    from jawopt.mechanics.memo import AnalysisMemo

    inst = load_instance(next(p for p in instance_paths if p.stem == "square"))
    memo = AnalysisMemo()
    first = result_to_json(design_jaws(inst, memo=memo))
    assert len(memo) > 0
    kept = len(memo)
    remembered = result_to_json(design_jaws(inst, memo=memo))
    assert len(memo) == kept  # every answer came from the memo
    assert result_to_json(design_jaws(inst)) == first == remembered


def test_the_memo_is_bounded():
    from jawopt.mechanics.memo import AnalysisMemo

    memo = AnalysisMemo(size=3)
    for k in range(5):
        memo.remember((k,), k)
    assert len(memo) == 3 and (0,) not in memo and memo[(4,)] == 4
