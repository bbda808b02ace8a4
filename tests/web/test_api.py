"""Every endpoint of the web API, with bad input, the limits and the time limit."""

from __future__ import annotations

import json

import pytest
from fastapi.testclient import TestClient

from jawopt import load_instance
from jawopt.design import design_jaws
from jawopt.web import ServerConfig, create_app

from ..conftest import ROOT

SQUARE = json.loads((ROOT / "instances" / "square.json").read_text(encoding="utf-8"))
# an instance with designs (the square's one design pushed on the pivot vertex; with the
# tips kept off the vertices by default it has none)
HEXAGON = json.loads((ROOT / "instances" / "hexagon-regular.json").read_text(encoding="utf-8"))


@pytest.fixture(scope="module")
def client():
    with TestClient(create_app(ServerConfig(workers=0, solve_timeout=60.0))) as c:
        yield c


def err(response):
    body = response.json()
    assert set(body) == {"error"} and {"field", "message"} <= set(body["error"])
    # and, when it says more than the field, the full dotted field it is about
    assert set(body["error"]) <= {"field", "message", "path"}
    if "path" in body["error"]:
        assert body["error"]["path"].startswith(body["error"]["field"] + ".")
    return body["error"]


def test_page_and_static_files_with_a_content_security_policy(client):
    r = client.get("/")
    assert r.status_code == 200 and "text/html" in r.headers["content-type"]
    assert "script-src 'self'" in r.headers["content-security-policy"]
    assert "<script" in r.text and "<script>" not in r.text  # no inline script
    assert client.get("/static/app.js").status_code == 200
    assert client.get("/static/style.css").status_code == 200


@pytest.mark.parametrize(
    "path",
    [
        "/static/../app.py",
        "/static/%2e%2e/app.py",
        "/static/..%2F..%2F..%2Fpyproject.toml",
        "/api/examples/..%2F..%2Fpyproject",
        "/api/examples/%2e%2e",
    ],
)
def test_path_traversal_is_refused(client, path):
    r = client.get(path)
    assert r.status_code == 404
    assert "jawopt" not in r.text or "error" in r.text


def test_openapi_schema_is_published(client):
    schema = client.get("/openapi.json").json()
    assert {"/api/health", "/api/examples", "/api/part", "/api/design"} <= set(schema["paths"])


def test_health_reports_the_limits(client):
    body = client.get("/api/health").json()
    assert body["status"] == "ok"
    assert body["limits"]["max_vertices"] == 64 and body["limits"]["max_top"] == 20


def test_examples_list_and_fetch(client):
    names = [e["name"] for e in client.get("/api/examples").json()]
    assert "square" in names and "triangle-obtuse" in names
    doc = client.get("/api/examples/square").json()
    assert doc["vertices"] == SQUARE["vertices"]
    r = client.get("/api/examples/nonexistent")
    assert r.status_code == 404 and "no bundled instance" in err(r)["message"]


def test_part_lists_stable_poses_placed(client):
    body = client.post("/api/part", json={"vertices": SQUARE["vertices"]}).json()
    assert [p["edge"] for p in body["poses"]] == [0, 3, 2, 1]
    first = body["poses"][0]
    assert first["placed"][0] == [0.0, 0.0] and first["theta_t_deg"] == pytest.approx(45)
    assert first["ccw_limit_deg"] == pytest.approx(90)


@pytest.mark.parametrize(
    ("body", "field", "words"),
    [
        ({"vertices": [[0, 0], [1, 0]]}, "vertices", "at least 3"),
        ({"vertices": [[0, 0], [2, 0], [1, 0.2], [1, 2]]}, "vertices", "convex"),
        ({"vertices": [[0, 0], [1, 0], [0, 1]], "com": [5, 5]}, "com", "com"),
        ({"vertices": [[0, 0]] * 65}, "vertices", "at most 64"),
        ({"vertices": "square"}, None, None),
    ],
)
def test_part_rejects_bad_outlines(client, body, field, words):
    r = client.post("/api/part", json=body)
    assert r.status_code == 422
    if field is not None:
        e = err(r)
        assert e["field"] == field and words in e["message"]


def test_design_returns_ranked_designs_with_drawings(client):
    r = client.post("/api/design", json={"instance": HEXAGON, "top": 2})
    assert r.status_code == 200
    body = r.json()
    assert body["result"]["status"] == "designs"
    assert len(body["scenes"]) == len(body["result"]["designs"]) >= 1
    scene = body["scenes"][0]
    assert scene["left"]["modules"] and scene["right"]["modules"]
    assert {f["phase"] for f in scene["frames"]} >= {"approach", "topple", "close"}
    # the final frame puts the jaws at their final positions
    assert scene["frames"][-1]["left"] == pytest.approx(scene["left"]["final"])
    assert scene["frames"][-1]["right"] == pytest.approx(scene["right"]["final"])


def test_the_table_fixture_option_is_a_flag(client):
    r = client.post("/api/design", json={"instance": SQUARE, "options": {"table_fixture": True}})
    assert r.status_code == 200, r.text
    r = client.post("/api/design", json={"instance": SQUARE, "options": {"tip_margin": True}})
    assert r.status_code == 422 and err(r)["path"] == "options.tip_margin"


def test_the_next_face_is_reached_by_the_landing_with_the_table_as_a_fixture(client):
    """A target on the next face (target_edge, as the web page sends it): the isosceles
    triangle onto its next face lands there with ``landing`` true (the experimental mode)
    and is held with the table as a fixture; without the fixture the diagnosis names it,
    and without ``landing`` the pushing tip on the landing edge is refused as before."""
    doc = json.loads((ROOT / "instances" / "triangle-isosceles.json").read_text("utf-8"))
    doc.pop("rotation_deg")
    doc["target_edge"] = 2  # the left edge, toppled over the left base vertex
    body = client.post(
        "/api/design",
        json={"instance": doc, "top": 1, "options": {"table_fixture": True, "landing": True}},
    ).json()
    (design,) = body["result"]["designs"]
    assert design["landing"]["table_fixture"] and design["landing"]["slide_off_deg"] > 90
    assert body["scenes"]
    assert body["result"]["theta_d_deg"] == pytest.approx(112.62, abs=0.01)
    assert any("a landing on the next face" in n for n in design["notes"])
    body = client.post(
        "/api/design", json={"instance": doc, "top": 1, "options": {"landing": True}}
    ).json()
    assert body["result"]["status"] == "no design"
    assert "table_fixture" in body["result"]["diagnosis"]
    assert "options.table_fixture" in body["summary"]["headline"]
    body = client.post(
        "/api/design", json={"instance": doc, "top": 1, "options": {"table_fixture": True}}
    ).json()
    assert body["result"]["status"] == "no design"
    assert "--landing" in body["result"]["diagnosis"]
    r = client.post("/api/design", json={"instance": doc, "options": {"landing": 1}})
    assert r.status_code == 422 and err(r)["path"] == "options.landing"


def test_design_without_solution_gives_the_reason(client):
    doc = json.loads((ROOT / "instances" / "triangle-obtuse.json").read_text(encoding="utf-8"))
    body = client.post("/api/design", json={"instance": doc}).json()
    assert body["result"]["status"] == "no design" and "Thales" in body["result"]["diagnosis"]
    assert body["part"]["thales"]["apex_inside"] is True and body["scenes"] == []


@pytest.mark.parametrize(
    ("change", "field", "words"),
    [
        (
            {"friction": {"table_max_deg": 10, "jaw_min_deg": 20, "jaw_max_deg": 10}},
            "friction",
            "jaw_max",
        ),
        ({"rotation_deg": 170}, "rotation_deg", "at most"),
        ({"rotation_deg": 0}, "rotation_deg", "non-zero"),
        ({"initial_edge": 9}, "initial_edge", "initial_edge"),
        ({"vertices": [[0, 0], [1, 0], [1, 1], [0, 1]] * 20}, "vertices", "at most 64"),
        ({"epsilon": -1}, "epsilon", "epsilon"),
    ],
)
def test_design_rejects_bad_instances_naming_the_field(client, change, field, words):
    doc = {**SQUARE, **change}
    r = client.post("/api/design", json={"instance": doc})
    assert r.status_code == 422, r.text
    e = err(r)
    assert e["field"] == field and words in e["message"], e


@pytest.mark.parametrize(
    ("extra", "field"),
    [
        ({"top": 21}, "top"),
        ({"options": {"max_modules": 0}}, "options"),
        ({"options": {"colour": 1}}, "options"),
    ],
)
def test_design_limits_and_options(client, extra, field):
    r = client.post("/api/design", json={"instance": SQUARE, **extra})
    assert r.status_code == 422 and err(r)["field"] == field


def test_non_finite_numbers_are_refused(client):
    text = json.dumps({"instance": SQUARE}).replace("40.0", "NaN", 1)
    r = client.post("/api/design", content=text, headers={"content-type": "application/json"})
    assert r.status_code == 422


def test_request_body_limit():
    with TestClient(create_app(ServerConfig(workers=0, max_body_bytes=1000))) as c:
        r = c.post("/api/design", json={"instance": SQUARE, "pad": "x" * 2000})
    assert r.status_code == 413 and "at most 1000 bytes" in err(r)["message"]


def test_solve_time_limit_answers_504():
    with TestClient(create_app(ServerConfig(workers=0, solve_timeout=0.01))) as c:
        r = c.post("/api/design", json={"instance": SQUARE})
    assert r.status_code == 504 and "limit of 0.01 s" in err(r)["message"]


def test_no_endpoint_writes(client):
    paths = client.get("/openapi.json").json()["paths"]
    assert all(set(ops) <= {"get", "post"} for ops in paths.values())


@pytest.mark.parametrize(
    ("fmt", "magic"), [("dxf", b"SECTION"), ("stl", None), ("svg", b"<svg"), ("png", b"\x89PNG")]
)
def test_export_returns_the_file(client, fmt, magic):
    r = client.post("/api/export", json={"instance": HEXAGON, "format": fmt})
    assert r.status_code == 200, r.text
    assert "attachment" in r.headers["content-disposition"]
    if magic:
        assert magic in r.content[:400]
    else:
        assert len(r.content) == 84 + 50 * int.from_bytes(r.content[80:84], "little")  # binary STL


def test_export_without_design_or_bad_format(client):
    doc = json.loads((ROOT / "instances" / "triangle-obtuse.json").read_text(encoding="utf-8"))
    r = client.post("/api/export", json={"instance": doc, "format": "dxf"})
    assert r.status_code == 422 and "no design" in err(r)["message"]
    bad_format = {"instance": HEXAGON, "format": "exe"}
    assert client.post("/api/export", json=bad_format).status_code == 422
    rect = json.loads((ROOT / "instances" / "rectangle-1x2.json").read_text(encoding="utf-8"))
    r = client.post("/api/export", json={"instance": rect, "format": "dxf", "design": 9})
    n = len(design_jaws(load_instance(ROOT / "instances" / "rectangle-1x2.json")).designs)
    assert r.status_code == 422 and f"rank from 1 to {n}" in err(r)["message"]


def test_streamed_body_limit_without_a_length():
    def chunks():
        for _ in range(20):
            yield b" " * 100

    with TestClient(create_app(ServerConfig(max_body_bytes=1000))) as c:
        r = c.post("/api/part", content=chunks(), headers={"content-type": "application/json"})
    assert r.status_code == 413 and "at most 1000 bytes" in err(r)["message"]


def test_cors_is_closed_by_default(client):
    r = client.options(
        "/api/design",
        headers={"Origin": "https://elsewhere.example", "Access-Control-Request-Method": "POST"},
    )
    assert "access-control-allow-origin" not in {k.lower() for k in r.headers}
    r = client.get("/api/health", headers={"Origin": "https://elsewhere.example"})
    assert "access-control-allow-origin" not in {k.lower() for k in r.headers}


def test_serve_says_when_it_listens_beyond_this_machine():
    from jawopt.web.app import listen_message

    assert "reachable" not in listen_message("127.0.0.1", 8000)
    assert "reachable from other machines" in listen_message("0.0.0.0", 8000)


def test_serve_passes_the_cache_size_and_refuses_a_negative_one(monkeypatch, capsys):
    import jawopt.web.app as web
    from jawopt.cli import main

    seen = {}
    monkeypatch.setattr(web, "serve", lambda host, port, **kw: seen.update(kw, host=host))
    assert main(["serve", "--cache-mib", "0"]) == 0
    assert seen == {"host": "127.0.0.1", "open_browser": False, "cache_bytes": 0}
    with pytest.raises(SystemExit) as exit_:
        main(["serve", "--cache-mib", "-1"])
    assert exit_.value.code == 2 and "expected a length" in capsys.readouterr().err


# the field of an error is data the page reads (never parsed from the message)
_FIELD_CASES = [
    ({"vertices": [[0, 0], [1, 0]]}, "vertices"),
    ({"vertices": [[0, 0], [1, "a"], [0, 1]]}, "vertices"),
    ({"vertices": [[0, 0], [40, 0], [40, 40], [20, 5], [0, 40]]}, "vertices"),
    ({"vertices": [[0, 0], [40, 0], [40, 0], [0, 40]]}, "vertices"),
    ({"com": [100, 100]}, "com"),
    ({"com": [20, "x"]}, "com"),
    ({"friction": {"jaw_min_deg": 20, "jaw_max_deg": 10}}, "friction"),
    ({"friction": {"table_max": -1}}, "friction"),
    ({"friction": {"table_max": 0.1, "jaw_max_deg": 5}}, "friction"),
    (
        {"vertices": [[0, 0], [10, 0], [9, 1]], "initial_edge": 1, "rotation_deg": 10},
        "initial_edge",
    ),
    ({"initial_edge": 9}, "initial_edge"),
    ({"rotation_deg": 95}, "rotation_deg"),
    ({"rotation_deg": -95}, "rotation_deg"),
    ({"rotation_deg": None}, "rotation_deg"),
    ({"rotation_deg": None, "target_edge": 1}, "target_edge"),
    ({"target_direction": "up"}, "target_direction"),
    ({"epsilon": -1}, "epsilon"),
    ({"epsilon": "wide"}, "epsilon"),
]


def _with(change):
    doc = {**SQUARE, **change}
    return {k: v for k, v in doc.items() if v is not None}


@pytest.mark.parametrize(("change", "field"), _FIELD_CASES)
def test_design_error_field_is_the_exceptions_field(client, change, field):
    """The API's field is the (top-level name of the) field the library's error states."""
    from jawopt.errors import JawoptError
    from jawopt.io import load_instance_text

    doc = _with(change)
    with pytest.raises(JawoptError) as info:
        load_instance_text(json.dumps(doc))
    assert info.value.field.split(".")[0] == field
    r = client.post("/api/design", json={"instance": doc})
    assert r.status_code == 422, r.text
    assert err(r)["field"] == field


@pytest.mark.parametrize(
    ("body", "field"),
    [
        ({"closure": "simplex"}, "closure"),
        ({"top": 0}, "top"),
        ({"options": {"tip_margin": "x"}}, "options"),
        ({"options": {"tip_margin": -1}}, "options"),
        ({"options": {"table_fixture": "yes"}}, "options"),
        ({"instance": "square"}, "instance"),
    ],
)
def test_request_errors_name_the_request_field(client, body, field):
    r = client.post("/api/design", json={"instance": SQUARE, **body})
    assert r.status_code == 422 and err(r)["field"] == field


def test_part_error_field_is_the_exceptions_field(client):
    r = client.post("/api/part", json={"vertices": [[0, 0], [1, 0], [0, 1]], "com": [0.5, 0.5]})
    assert (
        r.status_code == 422 and err(r)["field"] == "com" and "on the outline" in err(r)["message"]
    )
    r = client.post("/api/part", json={"vertices": [[0, 0], [1, 0], [1, 0], [0, 1]]})
    assert r.status_code == 422 and err(r)["field"] == "vertices"


def test_every_error_field_has_a_place_on_the_page(client):
    """Each field the API sends is a data-field target of a message on the page."""
    import re

    page = client.get("/").text
    targets = {w for group in re.findall(r'data-field="([^"]*)"', page) for w in group.split()}
    sent = {f for _, f in _FIELD_CASES} | {"closure", "top", "options", "instance", "design"}
    assert sent <= targets, sent - targets


def test_api_docs_are_served_from_the_package(client):
    """/docs is the package's own page (no CDN, no inline script); FastAPI's are off."""
    r = client.get("/docs")
    assert r.status_code == 200 and "/static/docs.js" in r.text
    assert "cdn" not in r.text.lower() and "<script>" not in r.text
    assert client.get("/static/docs.js").status_code == 200
    assert client.get("/redoc").status_code == 404


def test_instance_check_reports_the_rotation_without_refusing(client):
    r = client.post("/api/instance", json={"instance": {**SQUARE, "rotation_deg": 0}})
    assert r.status_code == 200 and r.json()["rotation_error"]["field"] == "rotation_deg"
    r = client.post("/api/instance", json={"instance": {**SQUARE, "vertices": "x"}})
    assert r.status_code == 422 and err(r)["field"] == "vertices"


@pytest.mark.parametrize(
    ("change", "field", "path"),
    [
        ({"instance": {**SQUARE, "epsilon": 1000}}, "epsilon", None),
        ({"instance": SQUARE, "options": {"tip_margin": 1e9}}, "options", "options.tip_margin"),
        ({"instance": SQUARE, "options": {"min_gap": 1e4}}, "options", "options.min_gap"),
    ],
)
def test_lengths_are_checked_against_the_part(client, change, field, path):
    r = client.post("/api/design", json=change)
    assert r.status_code == 422
    e = err(r)
    assert e["field"] == field and e.get("path") == path
    assert "expected at most" in e["message"] and "got" in e["message"]


def test_a_no_design_answer_leads_with_a_headline(client):
    r = client.post("/api/design", json={"instance": SQUARE})
    summary = r.json()["summary"]
    assert summary["headline"].startswith("No design:") and len(summary["headline"]) < 300
    assert sum(p["pairs"] for p in summary["phases"]) == len(
        r.json()["result"]["pairs_without_design"]
    )
