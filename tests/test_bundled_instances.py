"""Every bundled instance validates and matches its recorded known answers."""

from __future__ import annotations

import math
import warnings

import pytest

from jawopt import load_instance, stable_poses
from jawopt.generate import random_instance
from jawopt.io import dump_instance

from .conftest import INSTANCES


def test_there_are_enough_instances():
    names = {p.stem for p in INSTANCES}
    assert len(names) >= 15
    assert {"triangle-obtuse", "square", "random-16-gon-seed16", "random-64-gon-seed64"} <= names


@pytest.mark.parametrize("path", INSTANCES, ids=lambda p: p.stem)
def test_instance_validates_and_matches_expected(path):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        inst = load_instance(path)
    exp = inst.expected or {}
    if "stable_edges" in exp:
        got = [
            inst.part.input_edge(p.edge)[0]
            for p in stable_poses(inst.part, start=inst.support_edge)
        ]
        assert got == exp["stable_edges"]
    if "theta_t_deg" in exp:
        com = inst.placed.com
        assert math.degrees(math.pi / 2 - math.atan2(com[1], com[0])) == pytest.approx(
            exp["theta_t_deg"], abs=1e-6
        )
    # the file is in canonical form: saving it again reproduces it byte for byte
    assert dump_instance(inst) == path.read_text(encoding="utf-8")


@pytest.mark.parametrize(
    "path", [p for p in INSTANCES if p.stem.startswith("random-")], ids=lambda p: p.stem
)
def test_generated_instances_reproduce_from_their_seed(path):
    inst = load_instance(path)
    g = inst.generator
    again = random_instance(g["n"], g["seed"], size=g["size"])
    assert again.vertices == inst.vertices
    assert again.rotation_deg == inst.rotation_deg


def test_known_theta_t():
    sq = load_instance(next(p for p in INSTANCES if p.stem == "square"))
    assert sq.expected["theta_t_deg"] == pytest.approx(45.0)
    tall = load_instance(next(p for p in INSTANCES if p.stem == "rectangle-1x2"))
    assert tall.expected["theta_t_deg"] == pytest.approx(26.5651, abs=1e-4)  # tests/data/vectors.md
    flat = load_instance(next(p for p in INSTANCES if p.stem == "rectangle-2x1"))
    assert flat.expected["theta_t_deg"] == pytest.approx(63.4349, abs=1e-4)
