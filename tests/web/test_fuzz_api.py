"""Fuzzing the HTTP API with schemathesis against the app's own OpenAPI schema, and with
hypothesis from a real instance with one thing wrong: whatever a client sends, the answer
is never a 5xx (504, the documented time limit, aside) and every rejection is a clear
error naming the field."""

from __future__ import annotations

import json

import hypothesis
import pytest
import schemathesis
from fastapi.testclient import TestClient
from hypothesis import strategies as st

from jawopt.web import ServerConfig, create_app

from ..conftest import ROOT, fuzz_settings
from ..test_hardening import FIELDS, json_values

APP = create_app(ServerConfig(workers=0, solve_timeout=2.0))
schema = schemathesis.openapi.from_asgi("/openapi.json", APP)

pytestmark = pytest.mark.slow


@schema.parametrize()
@fuzz_settings(60, suppress_health_check=list(hypothesis.HealthCheck))
def test_no_server_errors_and_clear_rejections(case):
    response = case.call()
    assert response.status_code < 500 or response.status_code == 504, response.text
    if response.status_code >= 400:  # one error shape everywhere, naming the field
        error = response.json()["error"]
        assert error["field"] and error["message"]


# --- hypothesis, beside schemathesis: bodies built from a real instance, one thing wrong ---

_DOC = {
    k: v
    for k, v in json.loads((ROOT / "instances" / "square.json").read_text("utf-8")).items()
    if k != "expected"
}
_EXTRA = {
    "top": st.integers(-3, 30),
    "closure": st.sampled_from(["lp", "hull", "qhull", ""]),
    "options": st.dictionaries(
        st.sampled_from(["min_gap", "max_modules", "tip_margin", "min_module_height", "x"]),
        st.floats(-10, 100) | st.integers(-3, 50),
        max_size=2,
    ),
    "design": st.integers(-2, 8),
    "format": st.sampled_from(["dxf", "stl", "svg", "png", "exe", "../x"]),
}


@st.composite
def requests(draw):
    path = draw(st.sampled_from(["/api/design", "/api/export", "/api/part"]))
    if path == "/api/part":
        body = {"vertices": _DOC["vertices"], "com": None}
        key = draw(st.sampled_from(["vertices", "com", "extra"]))
        body[key] = draw(json_values)
        return path, body
    doc = dict(_DOC)
    field = draw(st.sampled_from([None, *FIELDS]))
    if field is not None:
        doc[field] = draw(json_values)
    body = {"instance": doc, "format": "dxf"} if path == "/api/export" else {"instance": doc}
    for k in draw(st.sets(st.sampled_from(sorted(_EXTRA)), max_size=2)):
        body[k] = draw(_EXTRA[k] | json_values)
    return path, body


@pytest.fixture(scope="module")
def live():
    with TestClient(create_app(ServerConfig(workers=1, solve_timeout=10.0))) as c:
        yield c


@fuzz_settings(120, suppress_health_check=list(hypothesis.HealthCheck))
@hypothesis.given(requests())
def test_bodies_with_one_thing_wrong_get_an_answer_or_a_named_rejection(live, request_):
    path, body = request_
    # Python's encoder writes ±inf as Infinity (not JSON): the server must refuse it cleanly
    data = json.dumps(body).encode()
    r = live.post(path, content=data, headers={"Content-Type": "application/json"})
    assert r.status_code in (200, 413, 422, 504), (r.status_code, r.text)
    if r.status_code != 200:
        error = r.json()["error"]
        assert error["field"] and error["message"].strip()
