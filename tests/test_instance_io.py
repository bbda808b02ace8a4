"""Instance validation, the schema and the round trip."""

from __future__ import annotations

import json
import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from numpy.testing import assert_allclose

from jawopt import (
    Friction,
    Instance,
    InstanceFormatError,
    InvalidFrictionError,
    InvalidPartError,
    InvalidRotationError,
    UnstablePoseError,
    dump_instance,
    load_instance,
    load_instance_text,
)
from jawopt.generate import random_instance
from jawopt.io import instance_json_schema

BASE = {
    "vertices": [[0, 0], [1, 0], [1, 1], [0, 1]],
    "initial_edge": 0,
    "rotation_deg": 60,
}


def _doc(**changes):
    d = json.loads(json.dumps(BASE))
    for k, v in changes.items():
        if v is None:
            d.pop(k, None)
        else:
            d[k] = v
    return json.dumps(d)


def test_minimal_document_gets_defaults():
    inst = load_instance_text(_doc())
    assert inst.friction == Friction.from_degrees(10, 10, 10)
    assert inst.friction.mu_s_max == pytest.approx(0.17632698)
    assert inst.epsilon == 0.0
    assert inst.rotation == pytest.approx(math.radians(60))


@pytest.mark.parametrize(
    ("changes", "match"),
    [
        (
            {"friction": {"jaw_min": 0.2, "jaw_max": 0.1}},
            r"friction.jaw_max: must be ≥ jaw_min, got 0.1 < 0.2",
        ),
        (
            {"friction": {"table_max": -0.1}},
            r"friction.table_max: Input should be greater than or equal to 0",
        ),
        ({"friction": {"table_max": 0.1, "jaw_max_deg": 5}}, "one unit"),
        (
            {"friction": {"jaw_deg": 95}},
            r"friction.jaw_deg: Input should be less than or equal to 89",
        ),
        ({"vertices": [[0, 0], [1, 0]]}, "vertices: List should have at least 3 items"),
        ({"vertices": [[0, 0], [1, "a"], [0, 1]]}, r"vertices.1.1: Input should be a valid number"),
        ({"initial_edge": 7}, "initial_edge: must be < the number of vertices"),
        ({"initial_edge": -1}, "initial_edge: Input should be greater than or equal to 0"),
        ({"rotation_deg": None}, "exactly one of rotation_deg"),
        ({"target_edge": 3}, "exactly one of rotation_deg"),
        ({"epsilon": -1}, "epsilon: Input should be greater than or equal to 0"),
        ({"colour": "red"}, "colour: Extra inputs are not permitted"),
        ({"version": 3}, "version: Input should be 1 or 2"),
        ({"rotation_deg": True}, "rotation_deg: Input should be a valid number"),
    ],
)
def test_schema_errors_point_at_the_field(changes, match):
    with pytest.raises(InstanceFormatError, match=match):
        load_instance_text(_doc(**changes))


def test_not_json_is_reported_as_such():
    with pytest.raises(InstanceFormatError, match="not valid JSON"):
        load_instance_text("{'vertices': ", source="x.json")


def test_missing_file():
    with pytest.raises(InstanceFormatError, match="cannot read"):
        load_instance("/nonexistent/instance.json")


@pytest.mark.parametrize(
    ("changes", "error", "match"),
    [
        ({"initial_edge": 0, "com": [0.05, 0.9]}, None, None),
        ({"com": [3, 3]}, InvalidPartError, "com: the centre of mass must lie strictly inside"),
        ({"vertices": [[0, 0], [2, 0], [2, 2], [1, 0.5], [0, 2]]}, InvalidPartError, "not convex"),
        ({"rotation_deg": 0}, InvalidRotationError, "must be non-zero"),
        ({"rotation_deg": 95}, InvalidRotationError, r"at most 90.0000°"),
        ({"rotation_deg": -91}, InvalidRotationError, "clockwise about the right end"),
        ({"rotation_deg": None, "target_edge": 1}, InvalidRotationError, "neighbouring edge 3"),
    ],
)
def test_model_errors(changes, error, match):
    text = _doc(**changes)
    if error is None:
        load_instance_text(text)
        return
    with pytest.raises(error, match=match):
        load_instance_text(text, source="case.json")


def test_unstable_initial_edge():
    text = json.dumps(
        {"vertices": [[0, 0], [10, 0], [9, 1]], "initial_edge": 1, "rotation_deg": 10}
    )
    with pytest.raises(
        UnstablePoseError, match=r"case.json: initial_edge: the part cannot rest on edge"
    ):
        load_instance_text(text, source="case.json")


def test_target_edge_gives_the_landing_rotation():
    inst = load_instance_text(_doc(rotation_deg=None, target_edge=3))
    assert inst.rotation == pytest.approx(math.pi / 2)
    cw = load_instance_text(_doc(rotation_deg=None, target_edge=1, target_direction="cw"))
    assert cw.rotation == pytest.approx(-math.pi / 2)


def test_friction_direct_construction_errors():
    with pytest.raises(InvalidFrictionError, match="range is empty"):
        Friction.from_coefficients(0.1, 0.3, 0.2)
    with pytest.raises(InvalidFrictionError, match="must be ≥ 0"):
        Friction.from_coefficients(-0.1, 0.1, 0.2)


def test_clockwise_rotation_is_solved_mirrored():
    tri = load_instance_text(
        json.dumps({"vertices": [[0, 0], [2, 0], [1.5, 1]], "initial_edge": 0, "rotation_deg": -30})
    )
    assert tri.clockwise
    assert_allclose(tri.canonical.vertices, [[0, 0], [2, 0], [0.5, 1]], atol=1e-12)
    assert tri.theta_d == pytest.approx(math.radians(30))


def test_round_trip_keeps_every_value_as_given():
    text = json.dumps(
        {
            "format": "jawopt-instance",
            "version": 1,
            "name": "rt",
            "units": "in",
            "vertices": [[0, 0], [0, 1], [1, 1], [1, 0.5], [1, 0]],  # clockwise, one collinear
            "com": [0.4, 0.45],
            "initial_edge": 4,
            "rotation_deg": -20.5,
            "epsilon": 0.01,
            "friction": {"table_max": 0.3, "jaw_min": 0.1, "jaw_max": 0.25},
            "expected": {"design_exists": True, "notes": "x"},
        }
    )
    with pytest.warns(UserWarning, match="collinear"):
        inst = load_instance_text(text)
    with pytest.warns(UserWarning, match="collinear"):
        again = load_instance_text(dump_instance(inst))
    assert json.loads(dump_instance(again)) == json.loads(dump_instance(inst))
    out = json.loads(dump_instance(inst))
    assert out["vertices"] == [[0, 0], [0, 1], [1, 1], [1, 0.5], [1, 0]]
    assert out["friction"] == {"table_max": 0.3, "jaw_min": 0.1, "jaw_max": 0.25}
    assert out["initial_edge"] == 4 and out["rotation_deg"] == -20.5


@settings(max_examples=25, deadline=None)
@given(n=st.integers(3, 20), seed=st.integers(0, 10_000))
def test_round_trip_of_generated_instances(n, seed):
    inst = random_instance(n, seed)
    again = load_instance_text(dump_instance(inst))
    assert dump_instance(again) == dump_instance(inst)
    assert again.vertices == inst.vertices


def test_json_schema_is_published():
    schema = instance_json_schema()
    assert schema["$id"].endswith("jawopt-instance-2.json")
    assert {"vertices", "initial_edge"} <= set(schema["required"])


def test_instance_constructor_validates():
    with pytest.raises(InvalidRotationError):
        Instance(vertices=BASE["vertices"], initial_edge=0)
    inst = Instance(vertices=BASE["vertices"], initial_edge=0, rotation_deg=30)
    assert inst.placed.vertices[0].tolist() == [0, 0]


def test_version_1_files_load_with_the_table_friction_from_zero():
    """Format version 2 adds friction.table_min (the table's range [table_min, table_max]);
    a version-1 document still loads and means table_min = 0, the paper's problem; saving
    writes version 2 and keeps a given table_min."""
    one = load_instance_text(_doc(version=1))
    assert one.friction.table_min == 0.0 and one.friction.mu_s_min == 0.0
    two = load_instance_text(_doc(version=2, friction={"table_min_deg": 2, "table_max_deg": 10}))
    assert two.friction.mu_s_min == pytest.approx(math.tan(math.radians(2)))
    again = load_instance_text(dump_instance(two))
    assert again.friction.table_min == 2 and json.loads(dump_instance(two))["version"] == 2


@pytest.mark.parametrize(
    "friction",
    [{"table_min_deg": 12, "table_max_deg": 10}, {"table_min": 0.3, "table_max": 0.2}],
)
def test_an_inverted_table_range_is_named(friction):
    with pytest.raises(InstanceFormatError, match=r"table_max.*must be ≥ table_min") as info:
        load_instance_text(_doc(friction=friction))
    assert info.value.field is not None and "table_max" in info.value.field


def test_an_empty_or_inverted_table_range_from_the_api_is_named():
    from jawopt import Friction, InvalidFrictionError

    with pytest.raises(InvalidFrictionError, match="table friction range is empty") as info:
        Friction.from_degrees(10, 10, 10, table_min=12)
    assert info.value.field == "friction.table_max_deg"
    with pytest.raises(InvalidFrictionError, match="must be ≥ 0") as info:
        Friction.from_coefficients(0.2, 0.1, 0.1, table_min=-0.1)
    assert info.value.field == "friction.table_min"


def test_instances_of_one_outline_share_one_validated_part_and_tell_every_float_apart():
    # a rotation map makes dozens of instances of one part: they share its validated Part
    # (and its placement), keyed by the exact floats — −0.0 is not 0.0
    from jawopt.instance import Instance

    square = ((0.0, 0.0), (10.0, 0.0), (10.0, 10.0), (0.0, 10.0))
    a = Instance(vertices=square, initial_edge=0, rotation_deg=30.0)
    b = a.replace(rotation_deg=40.0)
    assert a.part is b.part and a.placed is b.placed
    c = Instance(vertices=((-0.0, 0.0), *square[1:]), initial_edge=0, rotation_deg=30.0)
    assert c.part is not a.part
    assert str(c.part.vertices.tolist()) != str(a.part.vertices.tolist())  # −0.0 kept
