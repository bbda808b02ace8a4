"""Errors carry the field they are about as data (``exc.field``, ``InstanceFormatError.issues``),
with their messages unchanged; programs read the field, never the text."""

from __future__ import annotations

import ast
import json
import math
import pickle
from pathlib import Path

import hypothesis.strategies as st
import numpy as np
import pytest
from hypothesis import given

from jawopt import Friction, Instance, load_instance, load_instance_text
from jawopt.errors import (
    InstanceFormatError,
    InvalidArgumentError,
    InvalidFrictionError,
    InvalidInstanceError,
    InvalidPartError,
    InvalidRotationError,
    JawoptError,
    NonConvexPartError,
    Problem,
    UnknownMethodError,
    UnstablePoseError,
)

from .conftest import ROOT, fuzz_settings

SRC = ROOT / "src" / "jawopt"
BASE = {"vertices": [[0, 0], [1, 0], [1, 1], [0, 1]], "initial_edge": 0, "rotation_deg": 60}


def _doc(**changes):
    d = json.loads(json.dumps(BASE))
    for k, v in changes.items():
        if v is None:
            d.pop(k, None)
        else:
            d[k] = v
    return json.dumps(d)


def _raised(text, error=JawoptError):
    with pytest.raises(error) as info:
        load_instance_text(text, source="case.json")
    return info.value


# -- the error class ---------------------------------------------------------------------


def test_field_is_an_optional_keyword_kept_as_an_attribute():
    e = InvalidArgumentError("theta: expected a finite angle, got nan", field="theta")
    assert e.field == "theta" and str(e) == "theta: expected a finite angle, got nan"
    assert isinstance(e, ValueError) and isinstance(e, JawoptError)
    assert JawoptError("no field").field is None


def test_field_and_issues_survive_pickling():
    """Errors cross process boundaries (the web server's solver processes)."""
    for e in (
        InvalidPartError("com: outside", field="com"),
        NonConvexPartError("vertices: not convex", hull=np.eye(2), field="vertices"),
        InstanceFormatError("x: bad", ("a.b: bad",), issues=(Problem("a.b", "bad"),)),
    ):
        back = pickle.loads(pickle.dumps(e))
        assert type(back) is type(e) and str(back) == str(e) and back.field == e.field
    assert back.issues == (Problem("a.b", "bad"),) and back.problems == ("a.b: bad",)


def test_instance_format_error_takes_its_field_from_the_first_issue_with_one():
    e = InstanceFormatError(
        "m", ("(document): x", "epsilon: y"), issues=(Problem(None, "x"), Problem("epsilon", "y"))
    )
    assert e.field == "epsilon"
    assert InstanceFormatError("m", field="top").field == "top"
    assert InstanceFormatError("m").field is None and InstanceFormatError("m").issues == ()


# -- schema problems: (field, message) from pydantic's loc ------------------------------


@pytest.mark.parametrize(
    ("changes", "field", "issue", "line"),
    [
        (
            {"vertices": [[0, 0], [1, 0]]},
            "vertices",
            Problem(
                "vertices",
                "List should have at least 3 items after validation, not 2, got [[0, 0], [1, 0]]",
            ),
            None,
        ),
        ({"vertices": [[0, 0], [1, "a"], [0, 1]]}, "vertices.1.1", None, None),
        ({"com": [0.5, "x"]}, "com.1", None, None),
        (
            {"friction": {"jaw_min_deg": 20, "jaw_max_deg": 10}},
            "friction.jaw_max_deg",
            Problem("friction.jaw_max_deg", "must be ≥ jaw_min_deg, got 10.0 < 20.0"),
            "friction.jaw_max_deg: must be ≥ jaw_min_deg, got 10.0 < 20.0",
        ),
        ({"friction": {"table_max": -0.1}}, "friction.table_max", None, None),
        ({"friction": {"table_max": 0.1, "jaw_max_deg": 5}}, "friction", None, None),
        (
            {"initial_edge": 7},
            "initial_edge",
            Problem("initial_edge", "must be < the number of vertices (4), got 7"),
            "(document): initial_edge: must be < the number of vertices (4), got 7",
        ),
        ({"initial_edge": -1}, "initial_edge", None, None),
        (
            {"rotation_deg": None},
            "rotation_deg",
            None,
            "(document): give exactly one of rotation_deg (signed degrees, counter-clockwise "
            "positive) or target_edge (the edge to rest on)",
        ),
        (
            {"epsilon": -1},
            "epsilon",
            Problem("epsilon", "Input should be greater than or equal to 0, got -1"),
            None,
        ),
        ({"target_direction": "up"}, "target_direction", None, None),
        ({"colour": "red"}, "colour", None, None),
    ],
)
def test_schema_problems_carry_their_field(changes, field, issue, line):
    e = _raised(_doc(**changes), InstanceFormatError)
    assert e.field == field
    assert len(e.issues) == len(e.problems) >= 1
    assert e.issues[0].field == field
    assert e.problems[0] == f"{field}: {e.issues[0].message}" or e.problems[0].startswith(
        "(document): "
    )
    if issue is not None:
        assert e.issues[0] == issue
    if line is not None:
        assert e.problems[0] == line


def test_every_schema_problem_is_listed_as_data_in_order():
    e = _raised(_doc(epsilon=-1, units=5, colour="red"), InstanceFormatError)
    assert [p.field for p in e.issues] == ["units", "epsilon", "colour"]
    assert [p.split(":", 1)[0] for p in e.problems] == [p.field for p in e.issues]


@pytest.mark.parametrize(
    "text", [b"\xff\xfe{", "{'vertices': ", "[1, 2]"], ids=["not-utf8", "not-json", "not-object"]
)
def test_a_document_that_is_not_an_instance_has_no_field(text):
    e = _raised(text, InstanceFormatError)
    assert e.field is None and e.issues and e.issues[0].field is None
    assert e.problems[0] == f"(document): {e.issues[0].message}"


def test_unreadable_file_has_no_field(tmp_path):
    with pytest.raises(InstanceFormatError) as info:
        load_instance(tmp_path / "missing.json")
    assert info.value.field is None and info.value.issues[0].field is None
    assert info.value.problems[0].startswith("(file): ")


# -- model errors: the field stated at the raise site -----------------------------------


@pytest.mark.parametrize(
    ("changes", "error", "field", "words"),
    [
        (
            {"vertices": [[0, 0], [2, 0], [2, 2], [1, 0.5], [0, 2]]},
            NonConvexPartError,
            "vertices",
            "not convex",
        ),
        ({"vertices": [[0, 0], [1, 0], [1, 0], [0, 1]]}, InvalidPartError, "vertices", "coincide"),
        ({"vertices": [[0, 0], [1, 0], [2, 0]]}, InvalidPartError, "vertices", "zero area"),
        (
            {"vertices": [[0, 0], [1, 1], [1, 0], [0, 1]]},
            InvalidPartError,
            "vertices",
            "intersects itself",
        ),
        ({"com": [3, 3]}, InvalidPartError, "com", "strictly inside"),
        ({"com": [1, 0.5]}, InvalidPartError, "com", "on the outline"),
        ({"rotation_deg": 0}, InvalidRotationError, "rotation_deg", "non-zero"),
        ({"rotation_deg": 95}, InvalidRotationError, "rotation_deg", "at most 90.0000°"),
        ({"rotation_deg": -91}, InvalidRotationError, "rotation_deg", "clockwise"),
        (
            {"rotation_deg": None, "target_edge": 1},
            InvalidRotationError,
            "target_edge",
            "neighbouring edge 3",
        ),
    ],
)
def test_model_errors_carry_their_field(changes, error, field, words):
    e = _raised(_doc(**changes), error)
    assert e.field == field and words in str(e)
    assert str(e).startswith(f"case.json: {field}: ")  # the message as before


def test_unstable_initial_edge_names_initial_edge():
    text = json.dumps(
        {"vertices": [[0, 0], [10, 0], [9, 1]], "initial_edge": 1, "rotation_deg": 10}
    )
    e = _raised(text, UnstablePoseError)
    assert e.field == "initial_edge"
    assert str(e).startswith("case.json: initial_edge: the part cannot rest on edge")


@pytest.mark.parametrize(
    ("args", "field", "words"),
    [
        ((0.1, 0.3, 0.2, "coefficient"), "friction.jaw_max", "range is empty"),
        ((-0.1, 0.1, 0.2, "coefficient"), "friction.table_max", "must be ≥ 0"),
        ((10, 95, 95, "degrees"), "friction.jaw_min_deg", "≤ 89.0°"),
        ((10, 10, 80.0, "coefficient"), "friction.jaw_max", "a coefficient must be"),
        ((math.nan, 10, 10, "degrees"), "friction.table_max_deg", "finite number"),
        ((10, 10, 10, "radians"), "friction.unit", "'degrees' or 'coefficient'"),
    ],
)
def test_friction_errors_name_the_bound(args, field, words):
    with pytest.raises(InvalidFrictionError) as info:
        Friction(*args)
    assert info.value.field == field and words in str(info.value)
    assert str(info.value).startswith(f"{field}: ")


@pytest.mark.parametrize(
    ("kwargs", "error", "field"),
    [
        ({"epsilon": -1.0}, InvalidInstanceError, "epsilon"),
        ({"epsilon": math.inf}, InvalidInstanceError, "epsilon"),
        ({"rotation_deg": None}, InvalidRotationError, "rotation_deg"),
        ({"rotation_deg": math.nan}, InvalidRotationError, "rotation_deg"),
        (
            {"target_direction": "up", "rotation_deg": None, "target_edge": 3},
            InvalidRotationError,
            "target_direction",
        ),
        ({"initial_edge": 9}, InvalidRotationError, "initial_edge"),
        ({"rotation_deg": None, "target_edge": 9}, InvalidRotationError, "target_edge"),
        ({"vertices": [(0, 0), (1, 0)]}, InvalidPartError, "vertices"),
        ({"vertices": [(0, 0), (1, math.nan), (0, 1)]}, InvalidPartError, "vertices"),
        ({"vertices": "square"}, InvalidPartError, "vertices"),
        ({"com": (1, 2, 3)}, InvalidPartError, "com"),
        pytest.param(
            {"com": ("a", "b")},
            InvalidPartError,
            "com",
            # regression: Instance.__post_init__ converted com with float() before the Part
            # checked it, a plain ValueError without a field
        ),
    ],
)
def test_instance_construction_errors_carry_their_field(kwargs, error, field):
    args = {
        "vertices": [(0, 0), (1, 0), (1, 1), (0, 1)],
        "initial_edge": 0,
        "rotation_deg": 60.0,
        **kwargs,
    }
    with pytest.raises(error) as info:
        Instance(**args)
    assert info.value.field == field
    assert str(info.value).split(":", 1)[0] in (field, "rotation")


def test_unknown_closure_method_names_the_argument():
    from jawopt.closure import form_closure

    pts = [(0, 0.2), (1, 0.7), (0.3, 0), (0.6, 1)]
    nrm = [(1, 0), (-1, 0), (0, 1), (0, -1)]
    with pytest.raises(UnknownMethodError) as info:
        form_closure(pts, nrm, method="simplex")
    assert info.value.field == "method" and str(info.value).startswith("method: expected one of")


@pytest.mark.parametrize(
    ("check", "args", "field"),
    [
        ("finite", (math.nan, "theta"), "theta"),
        ("finite", ("1", "z_ap"), "z_ap"),
        ("non_negative", (-1.0, "v_l"), "v_l"),
        ("friction", (100.0, "mu_s"), "mu_s"),
        ("angle", (4.0, "theta"), "theta"),
        ("height", (1e9, 1.0, "z_ap"), "z_ap"),
        ("edge_index", (7, 4, "TipPair.i"), "TipPair.i"),
        ("edge_index", ("a", 4, "TipPair.j"), "TipPair.j"),
        ("finite_array", ([1.0, math.inf], "thetas"), "thetas"),
        ("finite_array", (["a"], "thetas"), "thetas"),
    ],
)
def test_argument_checks_name_the_argument(check, args, field):
    from jawopt.mechanics import _checks

    with pytest.raises(InvalidArgumentError) as info:
        getattr(_checks, check)(*args)
    assert info.value.field == field and str(info.value).startswith(f"{field}: ")


def test_a_public_mechanics_function_reports_the_argument_as_data():
    from jawopt.mechanics import TipPair
    from jawopt.part import Part
    from jawopt.poses import place_on_edge

    part = place_on_edge(Part.from_vertices([(0, 0), (1, 0), (1, 1), (0, 1)]), 0)
    with pytest.raises(InvalidArgumentError) as info:
        TipPair(part, 1, 9, 0.2, 0.2)
    assert info.value.field == "TipPair.j"


# -- every error of a mutated instance names a field -----------------------------------

SQUARE = json.loads((ROOT / "instances" / "square.json").read_text(encoding="utf-8"))
KEYS = [
    "vertices",
    "initial_edge",
    "rotation_deg",
    "target_edge",
    "epsilon",
    "friction",
    "com",
    "target_direction",
]
values = st.recursive(
    st.none() | st.booleans() | st.integers(-10, 200) | st.floats(-1e3, 1e3) | st.text(max_size=4),
    lambda inner: (
        st.lists(inner, max_size=5)
        | st.dictionaries(
            st.sampled_from(["table_max", "jaw_min_deg", "jaw_max_deg", "jaw", "x"]),
            inner,
            max_size=3,
        )
    ),
    max_leaves=12,
)


@fuzz_settings(300)
@given(st.sampled_from(KEYS), values)
def test_every_error_about_an_instance_names_a_field_of_it(key, value):
    doc = {**SQUARE, key: value}
    if value is None:
        doc.pop(key)
    try:
        load_instance_text(json.dumps(doc))
    except JawoptError as exc:
        assert exc.field, f"no field: {exc}"
        top = exc.field.split(".", 1)[0]
        assert top in {*SQUARE, *KEYS, "friction"}, exc.field


# -- every raise site about a user's field states it ------------------------------------

ANNOTATED = [
    "instance.py",
    "part.py",
    "poses.py",
    "geometry/polygon.py",
    "io/instances.py",
    "mechanics/_checks.py",
]


def _jawopt_errors() -> set[str]:
    import jawopt.errors as errors

    return {
        name
        for name in dir(errors)
        if isinstance(getattr(errors, name), type)
        and issubclass(getattr(errors, name), JawoptError)
    }


@pytest.mark.parametrize("module", ANNOTATED)
def test_every_raise_site_states_its_field(module):
    """A new raise of a jawopt error in these modules must say which field it is about
    (``field=``; an InstanceFormatError its ``issues=``)."""
    errors = _jawopt_errors()
    tree = ast.parse(Path(SRC / module).read_text(encoding="utf-8"))
    missing = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Raise) and isinstance(node.exc, ast.Call):
            name = getattr(node.exc.func, "id", None)
            if name in errors:
                given_kw = {k.arg for k in node.exc.keywords}
                if not given_kw & {"field", "issues"}:
                    missing.append(f"{module}:{node.lineno} {name}")
    assert not missing, missing
