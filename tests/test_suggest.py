"""What would make a part without a design get one (jawopt.suggest)."""

from __future__ import annotations

import time

import pytest

from jawopt import load_instance
from jawopt.design import design_jaws
from jawopt.mechanics.reasons import Phase
from jawopt.suggest import furthest, suggest_changes

from .conftest import ROOT

INSTANCES = ROOT / "instances"


@pytest.fixture(scope="module")
def square():
    return load_instance(INSTANCES / "square.json")


def test_the_closest_pair_is_the_one_that_got_furthest_through_the_closing(square):
    result = design_jaws(square, top=1)
    assert not result.found
    closest = furthest(result)
    assert closest is not None
    assert closest.pair == (3, 1) and closest.phase is Phase.GRASP
    assert "form closure" in closest.words


def test_a_suggested_change_gives_the_design_it_names(square):
    """The square at the bundled friction fails in the grasp; with the jaw friction
    halved (5°) the engine finds a design — the suggestion's instance is the changed one,
    and solving it again gives the same best design."""
    found = suggest_changes(square, rotations=False)
    jaws = [s for s in found if s.what == "jaw friction"]
    assert jaws, [s.words for s in found]
    s = jaws[0]
    assert "halved" in s.words
    assert s.instance.friction.mu_t_max < square.friction.mu_t_max
    again = design_jaws(s.instance, top=1)
    assert again.found and again.designs[0].objective == pytest.approx(s.objective, rel=1e-12)
    assert again.designs[0].certified == s.certified
    # everything else about the instance is unchanged
    assert s.instance.vertices == square.vertices and s.instance.theta_d == square.theta_d


def test_a_triangle_inside_the_thales_circle_gets_no_suggestion_at_once():
    inst = load_instance(INSTANCES / "triangle-obtuse.json")
    t0 = time.process_time()
    assert suggest_changes(inst) == ()
    assert time.process_time() - t0 < 0.5  # the proof, not a search


def test_solve_suggest_on_the_command_line(capsys):
    from jawopt.cli import main

    assert main(["solve", str(INSTANCES / "triangle-obtuse.json"), "--suggest"]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[1].startswith("no design: the apex lies inside the Thales circle")
    assert out[2].startswith("closest: e_2/e_1 got as far as the toppling phase: ")
    assert out[3] == "no rotation or friction can change that (docs/model.md §8)"
    # without --suggest the answer says how to ask
    assert main(["solve", str(INSTANCES / "triangle-obtuse.json")]) == 0
    assert capsys.readouterr().out.splitlines()[-1] == "(--suggest says what would make it work)"
