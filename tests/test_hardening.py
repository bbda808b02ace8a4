"""Hardening: fuzzed instance documents and command lines, determinism across processes,
and numerical edge cases (issue 9).  Every rejection must be a JawoptError with a message
naming the field; no other exception may escape."""

from __future__ import annotations

import json
import math
import os
import re
import subprocess
import sys

import hypothesis.strategies as st
import numpy as np
import pytest
from hypothesis import HealthCheck, given

from jawopt import load_instance
from jawopt.cli import main
from jawopt.design import design_jaws
from jawopt.errors import JawoptError
from jawopt.io import load_instance_text

from .conftest import ROOT, fuzz_settings

SQUARE = json.loads((ROOT / "instances" / "square.json").read_text(encoding="utf-8"))

json_values = st.recursive(
    st.none()
    | st.booleans()
    | st.integers(-(10**6), 10**6)
    | st.floats(allow_nan=False)
    | st.text(max_size=8),
    lambda kids: (
        st.lists(kids, max_size=5) | st.dictionaries(st.text(max_size=8), kids, max_size=5)
    ),
    max_leaves=20,
)
FIELDS = [
    "vertices",
    "initial_edge",
    "rotation_deg",
    "target_edge",
    "epsilon",
    "friction",
    "com",
    "format",
    "version",
    "units",
    "target_direction",
    "name",
]


def _check_load(text):
    try:
        load_instance_text(text)
    except JawoptError as exc:
        assert str(exc).strip()  # a message, never empty


@pytest.mark.slow
@fuzz_settings(300)
@given(json_values)
def test_random_json_documents_are_rejected_cleanly(value):
    _check_load(json.dumps(value))


@fuzz_settings(300)
@given(st.sampled_from(FIELDS), json_values)
def test_mutated_instances_are_loaded_or_rejected_cleanly(field, value):
    doc = {**SQUARE, field: value}
    _check_load(json.dumps(doc))


@fuzz_settings(200)
@given(st.binary(max_size=200))
def test_random_bytes_are_rejected_cleanly(data):
    _check_load(data)


@fuzz_settings(60, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(
    st.lists(
        st.sampled_from(
            [
                "validate",
                "poses",
                "solve",
                "topple",
                "render",
                "export",
                "simulate",
                "bench",
                "--top",
                "0",
                "-1",
                "x",
                "--json",
                "--closure",
                "nope",
                "--theta-deg",
                "1e999",
                "-o",
                "out.txt",
                "--design",
                "99",
                "--tip-margin",
                "-3",
                "missing.json",
                "-",
                str(ROOT / "instances" / "triangle-obtuse.json"),
            ]
        ),
        max_size=6,
    )
)
def test_random_command_lines_never_show_a_traceback(capsys, monkeypatch, tmp_path, argv):
    import io

    monkeypatch.chdir(tmp_path)
    monkeypatch.setattr(sys, "stdin", io.TextIOWrapper(io.BytesIO(b"{not json")))
    try:
        code = main(argv)
    except SystemExit as exc:  # argparse's own usage errors
        code = exc.code
    out = capsys.readouterr()
    assert code in (0, 1, 2), (argv, code)
    assert "Traceback" not in out.err + out.out


@pytest.mark.slow
def test_solve_json_is_byte_identical_across_processes():
    path = str(ROOT / "instances" / "pentagon-regular.json")
    outs = [
        subprocess.run(
            [sys.executable, "-m", "jawopt", "solve", path, "--json"],
            capture_output=True,
            check=True,
            env={**os.environ, "PYTHONHASHSEED": seed},
        ).stdout
        for seed in ("1", "2")
    ]
    assert outs[0] == outs[1] and b'"designs"' in outs[0]


@pytest.mark.parametrize("factor", [1e-4, 1e4])
def test_verdicts_do_not_change_with_the_units(factor):
    inst = load_instance(ROOT / "instances" / "pentagon-regular.json")
    base = design_jaws(inst, top=1)
    scaled = design_jaws(
        inst.replace(vertices=tuple(map(tuple, np.array(inst.vertices) * factor))), top=1
    )
    assert scaled.found == base.found
    assert scaled.designs[0].objective == pytest.approx(
        base.designs[0].objective * factor, rel=1e-6
    )


def test_many_sided_regular_polygon_and_tiny_rotation_are_answered():
    from jawopt.generate import regular_polygon

    verts = regular_polygon(40, radius=20.0)
    inst = load_instance(ROOT / "instances" / "square.json").replace(
        vertices=tuple(map(tuple, verts)), rotation_deg=0.5, expected=None
    )
    r = design_jaws(inst, top=1)
    assert r.found or r.diagnosis()


def test_rotation_at_the_geometric_limit_is_diagnosed_in_words():
    inst = load_instance(ROOT / "instances" / "square.json").replace(rotation_deg=90.0)
    r = design_jaws(inst, top=1)
    assert not r.found and r.diagnosis()


def test_epsilon_larger_than_an_edge_is_diagnosed():
    inst = load_instance(ROOT / "instances" / "square.json").replace(epsilon=25.0)
    r = design_jaws(inst, top=1)
    assert not r.found and "ε" in r.diagnosis()


@pytest.mark.parametrize("deg", [0.0, 60.0])
def test_friction_zero_and_very_large_are_answered(deg):
    from jawopt.instance import Friction

    inst = load_instance(ROOT / "instances" / "pentagon-regular.json").replace(
        friction=Friction.from_degrees(deg, deg, deg)
    )
    r = design_jaws(inst, top=1)
    assert r.found or r.diagnosis()


def test_com_on_the_edge_of_stability_is_rejected_with_the_field():
    doc = {**SQUARE, "com": [0.0, 20.0]}  # above the pivot: at the stability limit
    with pytest.raises(JawoptError, match=r"com|initial_edge"):
        load_instance_text(json.dumps(doc))


def test_nearly_collinear_vertex_is_dropped_with_a_warning():
    doc = {**SQUARE, "vertices": [[0, 0], [20, 1e-12], [40, 0], [40, 40], [0, 40]]}
    with pytest.warns(UserWarning):
        inst = load_instance_text(json.dumps(doc))
    assert inst.part.n == 4 and math.isclose(
        inst.part.scale, load_instance_text(json.dumps(SQUARE)).part.scale
    )


def test_regression_invalid_utf8_bytes_raised_unicode_decode_error():
    """Found by fuzzing: bytes that are not UTF-8 escaped as UnicodeDecodeError."""
    with pytest.raises(JawoptError, match="not UTF-8"):
        load_instance_text(b"\x80\x81{")


@pytest.mark.parametrize("field", ["table_max", "jaw_min", "jaw_max", "jaw"])
def test_regression_huge_friction_coefficient_exhausted_memory(field):
    """Found by fuzzing the mechanics: a coefficient of 1e9 (no limit, unlike the 89° of an
    angle) made the jaw-friction sampling allocate 75 GiB and crash with a traceback."""
    doc = {k: v for k, v in SQUARE.items() if k != "friction"}
    doc["friction"] = {"table_max": 0.2, "jaw_min": 0.1, "jaw_max": 0.3}
    if field == "jaw":
        doc["friction"] = {"table_max": 0.2, "jaw": 1e9}
    else:
        doc["friction"][field] = 1e9
    with pytest.raises(JawoptError, match=f"friction.{field}: .*less than or equal to 57.289"):
        load_instance_text(json.dumps(doc))


def test_friction_coefficient_limit_is_that_of_the_angles():
    from jawopt.instance import MAX_FRICTION_COEFFICIENT, Friction

    assert math.isclose(MAX_FRICTION_COEFFICIENT, math.tan(math.radians(89)))
    Friction.from_coefficients(0.2, 0.1, MAX_FRICTION_COEFFICIENT)  # the limit itself is fine
    with pytest.raises(JawoptError, match=r"friction.jaw_max: a coefficient must be ≤ 57.29"):
        Friction.from_coefficients(0.2, 0.1, 1e9)


coords = st.floats(-1e4, 1e4) | st.sampled_from([math.nan, math.inf, -math.inf, 0.0, 1e-300])


@fuzz_settings(300)
@given(st.lists(st.tuples(coords, coords), max_size=12), st.none() | st.tuples(coords, coords))
def test_random_outlines_build_a_part_or_are_rejected_cleanly(vertices, com):
    """The Python API's entry for parts: any list of points gives a Part or a JawoptError."""
    import warnings

    from jawopt import Part

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # dropped collinear vertices
        try:
            part = Part.from_vertices(vertices, com)
        except JawoptError as exc:
            assert str(exc)
            return
    assert part.n >= 3 and np.isfinite(part.vertices).all()


@pytest.mark.slow
@fuzz_settings(300)
@given(
    st.integers(0, 12).flatmap(
        lambda m: st.tuples(
            st.lists(st.tuples(coords, coords), min_size=m, max_size=m),
            st.lists(st.tuples(coords, coords), min_size=m, max_size=m),
        )
    ),
    st.sampled_from(["lp", "hull", "lp-inradius"]),
)
def test_random_contact_sets_get_a_verdict_or_a_clean_error(contacts, method):
    """The closure API: any contact set gets a status (closed, not closed, marginal) or a
    JawoptError saying what is wrong with it; the backends never crash."""
    from jawopt.closure import ClosureStatus, form_closure

    points, normals = contacts
    try:
        r = form_closure(
            np.array(points).reshape(-1, 2), np.array(normals).reshape(-1, 2), method=method
        )
    except JawoptError as exc:
        assert str(exc)
        return
    assert r.status in set(ClosureStatus)


@fuzz_settings(15)
@given(
    st.integers(3, 9),
    st.integers(0, 10**6),
    st.floats(0.0, 40.0),
    st.floats(0.0, 40.0),
    st.floats(0.05, 0.95),
    st.floats(0.0, 2.0),
)
def test_random_problems_through_the_whole_engine_get_an_answer(n, seed, mu_s, mu_t, frac, eps):
    """The mechanics and design entry points on random parts, friction, rotations and
    clearances: a ranked result or a diagnosis in words, never another exception."""
    from jawopt.generate import random_instance
    from jawopt.instance import Friction

    try:
        inst = random_instance(
            n,
            seed,
            friction=Friction.from_degrees(mu_s, mu_t, mu_t + 5.0),
            epsilon=eps,
            rotation_fraction=frac,
        )
    except JawoptError:
        return
    r = design_jaws(inst, top=2)
    assert r.found or r.diagnosis()


@pytest.mark.parametrize(
    ("kwargs", "words"),
    [
        ({"top": 0}, "top: expected a whole number of designs >= 1, got 0"),
        ({"top": -1}, "top: expected a whole number"),
        ({"top": 2.5}, "top: expected a whole number"),
        ({"top": True}, "top: expected a whole number"),
        ({"top": "3"}, "top: expected a whole number"),
        ({"closure": "nope"}, "closure: expected one of"),
        ({"closure": ["lp"]}, "closure: expected one of"),
        ({"options": {"min_gap": 1}}, "options: expected a DesignOptions"),
    ],
)
def test_regression_design_jaws_read_a_bad_top_as_no_design(kwargs, words):
    """top=0 (or -1) came back as an empty result — "no design" — and top=2.5 raised a
    bare TypeError from a slice; an unknown closure backend went unnoticed when no pair was
    feasible. Each is now a JawoptError naming the argument."""
    inst = load_instance(ROOT / "instances" / "triangle-obtuse.json")
    with pytest.raises(JawoptError, match=re.escape(words)):
        design_jaws(inst, **kwargs)


def test_design_jaws_names_a_path_given_for_an_instance():
    with pytest.raises(JawoptError, match="instance: expected a jawopt Instance, got str"):
        design_jaws("instances/square.json")


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"tip_grid": 0}, "tip_grid"),
        ({"max_modules": 2.5}, "max_modules"),
        ({"grid_pairs": -1}, "grid_pairs"),
        ({"min_gap": "1"}, "min_gap"),
        ({"tip_margin": math.nan}, "tip_margin"),
    ],
)
def test_design_options_name_the_bad_field(kwargs, field):
    from jawopt.design import DesignOptions

    with pytest.raises(JawoptError, match=f"^{field}: expected"):
        DesignOptions(**kwargs)


@pytest.mark.parametrize("tilt", [1e-9, 1e-14])
@pytest.mark.parametrize("where", ["sides nearly vertical", "top nearly horizontal"])
def test_nearly_vertical_or_horizontal_edges_keep_the_verdict(where, tilt):
    """The 1×2 rectangle's design survives tilting its sides off vertical (or its top off
    horizontal) by a relative 1e-9 or 1e-14: same tip pair, objective within 1e-6."""
    path = ROOT / "instances" / "rectangle-1x2.json"
    doc = {k: v for k, v in json.loads(path.read_text(encoding="utf-8")).items()}
    doc.pop("expected", None)
    a = 40.0 * tilt
    doc["vertices"] = (
        [[0, 0], [20, 0], [20 + a, 40], [-a, 40]]
        if where.startswith("sides")
        else [[0, 0], [20, 0], [20, 40 + a], [0, 40]]
    )
    exact = design_jaws(load_instance(path), top=1).designs[0]
    got = design_jaws(load_instance_text(json.dumps(doc)), top=1)
    assert got.found, got.diagnosis()
    assert got.designs[0].pair == exact.pair
    assert got.designs[0].objective == pytest.approx(exact.objective, rel=1e-6)


def test_regression_the_server_kept_every_instance_name_it_was_sent():
    """Found by tracing the soak's memory: pydantic keeps JSON strings in a process-wide
    cache, so every unique instance name and description validated by the server stayed
    in memory (~2 strings per request, up to 16 384).  Only field names are cached now."""
    import gc
    import tracemalloc

    from jawopt.io.schema import InstanceDocument

    doc = {k: v for k, v in SQUARE.items() if k != "expected"}
    texts = [json.dumps(dict(doc, name=f"p{k:06d}", description=f"d{k:06d}")) for k in range(5000)]
    InstanceDocument.model_validate_json(texts[0])
    gc.collect()
    tracemalloc.start()
    try:
        before = tracemalloc.get_traced_memory()[0]
        for text in texts[1:]:
            InstanceDocument.model_validate_json(text)
        gc.collect()
        kept = tracemalloc.get_traced_memory()[0] - before
    finally:
        tracemalloc.stop()
    assert kept < 50_000, f"{kept} bytes kept after validating 5000 named instances"
