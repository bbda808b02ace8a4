"""POST /api/suggest: for a part without a design, the pair that got furthest and the
friction changes that give one — the library's answer (jawopt.suggest), computed in a
solver process."""

from __future__ import annotations

import json
import math

import pytest
from fastapi.testclient import TestClient

from jawopt import load_instance_text
from jawopt.design import design_jaws
from jawopt.suggest import furthest, suggest_changes
from jawopt.web import ServerConfig, create_app

from ..conftest import ROOT


def _doc(name: str) -> dict:
    return json.loads((ROOT / "instances" / f"{name}.json").read_text(encoding="utf-8"))


@pytest.fixture(scope="module")
def client():
    with TestClient(create_app(ServerConfig(workers=1, solve_timeout=60.0))) as c:
        yield c


def test_a_part_without_a_design_is_told_which_friction_gives_one(client):
    doc = _doc("rectangle-1x4")  # no design at its 52°; one on a table of up to 15°
    r = client.post("/api/suggest", json={"instance": doc})
    assert r.status_code == 200, r.text
    data = r.json()
    assert (data["format"], data["version"], data["found"]) == ("jawopt-suggestions", 1, False)
    assert not data["inside_thales"]
    inst = load_instance_text(json.dumps(doc), source="test")
    want = suggest_changes(inst, rotations=False)
    assert [s["words"] for s in data["suggestions"]] == [s.words for s in want]
    table = next(s for s in data["suggestions"] if s["what"] == "table friction")
    assert table["friction_deg"]["table_max"] == pytest.approx(15.0)
    assert table["friction_deg"]["jaw_max"] == pytest.approx(
        math.degrees(math.atan(inst.friction.mu_t_max))
    )
    closest = furthest(design_jaws(inst, top=1))
    assert data["closest"]["words"] == closest.words
    assert data["closest"]["phase"] == closest.phase.value


def test_a_part_with_a_design_needs_no_suggestion(client):
    r = client.post("/api/suggest", json={"instance": _doc("pentagon-regular")})
    assert r.status_code == 200, r.text
    assert r.json()["found"] is True and r.json()["suggestions"] == []


def test_a_triangle_inside_the_thales_circle_gets_none(client):
    r = client.post("/api/suggest", json={"instance": _doc("triangle-obtuse")})
    data = r.json()
    assert r.status_code == 200 and data["inside_thales"] and data["suggestions"] == []


def test_a_bad_instance_is_refused_with_its_field(client):
    r = client.post("/api/suggest", json={"instance": {"vertices": "x"}})
    assert r.status_code == 422
    assert "vertices" in r.text
