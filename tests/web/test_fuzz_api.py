"""Fuzzing the HTTP API with schemathesis against the app's own OpenAPI schema: whatever a
client sends, the answer is never a 5xx (504, the documented time limit, aside) and every
rejection is a clear error naming the field."""

from __future__ import annotations

import hypothesis
import schemathesis

from jawopt.web import ServerConfig, create_app

APP = create_app(ServerConfig(workers=0, solve_timeout=2.0))
schema = schemathesis.openapi.from_asgi("/openapi.json", APP)


@schema.parametrize()
@hypothesis.settings(
    max_examples=60,
    deadline=None,
    derandomize=True,
    suppress_health_check=list(hypothesis.HealthCheck),
)
def test_no_server_errors_and_clear_rejections(case):
    response = case.call()
    assert response.status_code < 500 or response.status_code == 504, response.text
    if response.status_code >= 400:  # one error shape everywhere, naming the field
        error = response.json()["error"]
        assert error["field"] and error["message"]
