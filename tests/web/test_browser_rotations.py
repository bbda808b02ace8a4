"""The rotation map on the page (issue 20): the θ_d ranges with a design drawn on the drag
arc and beside the rotation read-out, the snap into the nearest range on release, "Design
jaws" outside every range, and the map's request aborted (and stopped on the server) when
the part changes.  Headless Chromium, the fixtures of conftest.py.

The maps here are quick: rectangle-1x4's counter-clockwise map (ranges 23.9–37.25° and
71.75–81.6°, its own θ_d = 52° between them) takes ~5–10 s in one solver process and is
then in the session server's cache for the other tests."""

from __future__ import annotations

import math
import time

import pytest

from .test_browser import drag_world, load_example, wait_until

pytestmark = [pytest.mark.browser, pytest.mark.slow]

MAP_TIMEOUT = 60.0


def wait_for_map(page, timeout=MAP_TIMEOUT):
    wait_until(page, lambda: page.get_attribute("#ranges", "data-state") == "ready", timeout)


def server_map(page, direction="ccw"):
    """The server's map for the request the page sends (answered from its cache)."""
    body = page.evaluate("(d) => window.jawoptRotationRequest(d)", direction)
    r = page.request.post(page.url.split("#")[0] + "api/rotations", data=body)
    assert r.ok, r.text()
    return r.json()


def rotation(page) -> float:
    return float(page.get_attribute("[data-role=part]", "data-rotation"))


def turn(p, deg):
    t = math.radians(deg)
    return (p[0] * math.cos(t) - p[1] * math.sin(t), p[0] * math.sin(t) + p[1] * math.cos(t))


# a point of rectangle-1x4 (10 × 40, resting on its short side, pivot at the origin) that
# is neither a vertex nor its centre of mass: dragging it turns the part about the pivot
GRIP = (5.0, 30.0)


def drag_rotation(page, start_deg, end_deg, shift=False):
    drag_world(page, turn(GRIP, start_deg), turn(GRIP, end_deg), steps=15, shift=shift)


def test_the_feasible_ranges_are_drawn_on_the_drag_arc(page):
    load_example(page, "rectangle-1x4")
    assert page.get_attribute("#ranges", "data-state") in ("computing", "ready")
    wait_for_map(page)
    data = server_map(page)
    assert data["intervals"] and data["gaps"]
    bands = page.locator("[data-role=feasible-range]")
    assert bands.count() == len(data["intervals"])
    for k, i in enumerate(data["intervals"]):
        assert float(bands.nth(k).get_attribute("data-lo")) == pytest.approx(i["lo_deg"])
        assert float(bands.nth(k).get_attribute("data-hi")) == pytest.approx(i["hi_deg"])
    assert page.locator("[data-role=gap-range]").count() == len(data["gaps"])
    # θ_t and θ_max on the arc: at θ_t the centre of mass is straight above the pivot
    ticks = {
        w: page.locator(f"[data-role=gauge-tick][data-what={w}]") for w in ("theta_t", "theta_max")
    }
    assert float(ticks["theta_t"].get_attribute("data-theta")) == pytest.approx(
        data["theta_t_deg"], abs=1e-4
    )
    assert float(ticks["theta_max"].get_attribute("data-theta")) == pytest.approx(
        data["theta_max_deg"], abs=1e-4
    )
    x1, x2 = (float(ticks["theta_t"].get_attribute(a)) for a in ("x1", "x2"))
    assert x1 == pytest.approx(0, abs=1e-6) and x2 == pytest.approx(0, abs=1e-6)
    labels = " ".join(page.locator("[data-role=gauge-label]").all_text_contents())
    assert "θ_t 14.04°" in labels and "θ_max 90°" in labels
    # beside the rotation read-out: the ranges, θ_t and θ_max, in one line
    text = page.inner_text("#ranges")
    assert "counter-clockwise" in text and "23.88–37.25°" in text and "71.75–81.56°" in text
    assert "θ_t 14.04°" in text and "θ_max 90°" in text
    assert page.get_attribute("#ranges", "data-direction") == "ccw"
    # its own θ_d = 52° lies in the gap: the marker on the arc says so
    assert rotation(page) == pytest.approx(52)
    assert page.get_attribute("[data-role=rotation-marker]", "data-feasible") == "0"


def test_a_drag_into_a_gap_snaps_into_the_nearest_range_on_release(page):
    load_example(page, "rectangle-1x4")
    wait_for_map(page)
    # from 52° to 60°, inside the gap 37.25–71.75°: released, it moves to 71.75° (the
    # nearer end), the θ_d the map found a design at
    drag_rotation(page, 52, 60)
    assert rotation(page) == pytest.approx(71.75, abs=1e-6)
    assert float(page.get_attribute("#canvas", "data-snapped-from")) == pytest.approx(60, abs=0.3)
    msg = page.inner_text("#pose-msg")
    assert "no design at" in msg and "moved to 71.75°" in msg
    assert page.get_attribute("[data-role=rotation-marker]", "data-feasible") == "1"
    # with Shift: whole degrees, the nearest whole degree inside a range
    drag_rotation(page, 71.75, 45, shift=True)
    assert rotation(page) == 37  # the gap's lower side: 37 lies in 23.9–37.25°
    assert "(whole degrees)" in page.inner_text("#pose-msg")
    # released inside a range: left where it is (and Shift rounds as before)
    drag_rotation(page, 37, 30.2, shift=True)
    assert rotation(page) == 30
    assert page.inner_text("#pose-msg") == ""
    assert page.get_attribute("#canvas", "data-snapped-from") is None


def test_design_outside_every_range_offers_the_nearest_theta(page):
    load_example(page, "rectangle-1x4")  # its own θ_d = 52°: no design there
    wait_for_map(page)
    page.click("#design")
    offer = page.locator("#offer")
    offer.wait_for(state="visible")
    text = page.inner_text("#offer-text")
    assert "52°" in text and "outside every range" in text and "37.25°" in text
    assert page.get_attribute("#canvas", "data-view") == "edit"  # nothing was solved
    assert page.inner_text("#offer-go") == "Go to 37.25° and design"
    page.click("#offer-go")  # one click: there, and designed
    page.wait_for_selector("#canvas[data-view=design]", timeout=60000)
    assert offer.is_hidden()
    assert "37.25°" in page.inner_text("#design-table")


def test_changing_the_part_aborts_the_map_and_the_server_stops(page, server):
    solver = server.server.config.app.state.solver
    failed = []
    page.on("requestfailed", lambda r: failed.append((r.url, r.failure)))
    load_example(page, "decagon-irregular")  # a map of tens of seconds
    wait_until(page, lambda: bool(solver.running), timeout=10)
    assert page.get_attribute("#ranges", "data-state") == "computing"
    assert "computing…" in page.inner_text("#ranges")
    # the page stays usable: the part turns while the map is computed, and is left where
    # it is released (nothing to snap to yet)
    before = page.get_attribute("[data-role=part]", "points")
    box = page.locator("[data-role=part]").bounding_box()
    page.mouse.move(box["x"] + box["width"] * 0.6, box["y"] + box["height"] * 0.4)
    page.mouse.down()
    page.mouse.move(box["x"] + box["width"] * 0.3, box["y"] + box["height"] * 0.1, steps=8)
    page.mouse.up()
    assert page.get_attribute("[data-role=part]", "points") != before
    turned = rotation(page)
    assert turned != 0 and page.get_attribute("[data-role=rotation-marker]", "data-feasible") == ""
    # another pose: the running request is aborted and the new pose's map asked for
    requests = int(page.get_attribute("#canvas", "data-map-requests"))
    page.click("#next-pose")
    wait_until(page, lambda: any("/api/rotations" in u for u, _ in failed), timeout=5)
    assert all("ABORTED" in (f or "") for u, f in failed if "/api/rotations" in u), failed
    wait_until(page, lambda: int(page.get_attribute("#canvas", "data-map-requests")) > requests)
    # a cleared page: aborted again, and the server stops the work within a second or two
    page.click("#clear")
    assert page.get_attribute("#ranges", "data-state") == "none"
    wait_until(page, lambda: sum("/api/rotations" in u for u, _ in failed) >= 2, timeout=5)
    t0 = time.monotonic()
    wait_until(page, lambda: not solver.running, timeout=5)
    assert time.monotonic() - t0 < 3.0
    page.wait_for_timeout(800)  # and no further batch is started
    assert not solver.running


def test_design_does_not_wait_for_a_map_still_computing(page, server):
    """Design jaws while the pose's rotation map is still being computed: the map's request
    is aborted (the server stops its batch) and the design comes back at once, instead of
    queueing behind the map's batches in the solver processes."""
    solver = server.server.config.app.state.solver
    load_example(page, "decagon-irregular")  # a map of tens of seconds, a design of 0.1 s
    wait_until(page, lambda: bool(solver.running), timeout=10)
    assert page.get_attribute("#ranges", "data-state") == "computing"
    t0 = time.monotonic()
    page.click("#design")
    page.wait_for_selector("#canvas[data-view=diagnosis]", timeout=20000)
    assert time.monotonic() - t0 < 10.0


def test_the_arc_follows_the_direction_dragged(page):
    load_example(page, "rectangle-1x4")
    wait_for_map(page)
    # clockwise: the arc about the right end of the support edge, its own map
    drag_rotation(page, 52, -10)
    assert rotation(page) < 0
    assert page.get_attribute("#ranges", "data-direction") == "cw"
    assert page.get_attribute("[data-role=gauge]", "data-direction") == "cw"
    assert "clockwise" in page.inner_text("#ranges")
    wait_for_map(page)
    tick = page.locator("[data-role=gauge-tick][data-what=theta_t]")
    assert float(tick.get_attribute("x1")) == pytest.approx(10, abs=1e-6)  # over the right pivot
    assert float(tick.get_attribute("data-theta")) == pytest.approx(
        server_map(page, "cw")["theta_t_deg"], abs=1e-4
    )
