"""The web CAD page in headless Chromium: the paper's workflow and its error paths.

Screenshots of every test go to test-artifacts/ (looked at by hand, not compared)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

pytestmark = [pytest.mark.browser, pytest.mark.slow]


def at(page, x, z):
    """The client position of world point (x, z)."""
    return page.evaluate("([x, z]) => window.jawoptWorldToClient(x, z)", [x, z])


def click_world(page, x, z, **kw):
    cx, cy = at(page, x, z)
    page.mouse.click(cx, cy, **kw)


def drag_world(page, start, end, steps=12, shift=False):
    sx, sy = at(page, *start)
    ex, ey = at(page, *end)
    if shift:
        page.keyboard.down("Shift")
    page.mouse.move(sx, sy)
    page.mouse.down()
    page.mouse.move(ex, ey, steps=steps)
    page.mouse.up()
    if shift:
        page.keyboard.up("Shift")


def wait_until(page, predicate, timeout=30.0):
    """Poll from Python (the page's CSP forbids the string evaluation that
    ``wait_for_function`` needs)."""
    import time

    deadline = time.monotonic() + timeout
    while not predicate():
        if time.monotonic() > deadline:
            raise AssertionError("condition not met within the timeout")
        page.wait_for_timeout(50)


def draw(page, points, *, placed=True):
    for x, z in points:
        click_world(page, x, z)
    click_world(page, *points[0])  # clicking the first vertex closes the outline
    page.wait_for_selector("#canvas[data-mode='closed']")
    if placed:
        page.wait_for_selector("#canvas[data-pose-edge]")


def part_points(page):
    pts = page.get_attribute("[data-role=part]", "points")
    return [tuple(map(float, p.split(","))) for p in pts.split()]


def load_example(page, name):
    page.select_option("#examples", name)
    page.click("#load-example")
    page.wait_for_selector("#canvas[data-pose-edge]")


def test_draw_a_triangle_by_clicking(page):
    draw(page, [(-30, 5), (30, 5), (0, 40)])
    assert len(part_points(page)) == 3
    assert "stable poses" in page.inner_text("#pose-readout")
    # placed on its lowest edge: the support edge lies on the table
    zs = sorted(z for _, z in part_points(page))
    assert zs[0] == pytest.approx(0, abs=1e-6) and zs[1] == pytest.approx(0, abs=1e-6)


def test_draw_a_pentagon_and_drag_its_com(page):
    draw(page, [(-20, 5), (20, 5), (28, 30), (0, 50), (-28, 30)])
    assert len(part_points(page)) == 5
    com = page.locator("[data-role=com]")
    x0, z0 = float(com.get_attribute("data-x")), float(com.get_attribute("data-z"))
    drag_world(page, (x0, z0), (x0 + 5, z0 + 4))
    assert page.inner_text("#com-readout") != "centroid"
    moved = float(com.get_attribute("data-x"))
    assert moved == pytest.approx(x0 + 5, abs=0.6)
    # dragged outside the part: an error, and the COM stays inside
    drag_world(page, (moved, z0 + 4), (x0 + 400, z0))
    assert "cannot leave the part" in page.inner_text("#com-msg")
    assert float(com.get_attribute("data-x")) < x0 + 60


def test_cycle_the_stable_poses(page):
    load_example(page, "hexagon-irregular")
    seen = {page.get_attribute("#canvas", "data-pose-edge")}
    for _ in range(3):
        page.click("#next-pose")
        page.wait_for_timeout(450)  # the settle animation
        seen.add(page.get_attribute("#canvas", "data-pose-edge"))
    assert len(seen) >= 3


def test_drag_to_a_desired_pose_snaps_to_whole_degrees(page):
    load_example(page, "square")
    page.click("#clear")
    draw(page, [(0, 1), (40, 1), (40, 41), (0, 41)])
    drag_world(page, (35, 30), (20, 45), shift=True)
    rot = float(page.get_attribute("[data-role=part]", "data-rotation"))
    assert 1 <= rot <= 90 and rot == round(rot)
    assert page.locator("[data-role=ghost]").count() == 1
    assert page.inner_text("#rotation").startswith(f"{rot:g}")


def test_design_step_and_animate(page):
    load_example(page, "pentagon-regular")
    page.click("#design")
    page.wait_for_selector("[data-role=module]", timeout=60000)
    assert page.locator("[data-role=jaw]").count() == 2
    assert page.locator("[data-role=tip-arrow]").count() == 2
    assert "design 1 of" in page.inner_text("#design-index")
    first = page.inner_text("#design-table")
    # each design states the friction it is certified for, and its margins
    assert "certified for" in first and "table friction μ_s" in first
    assert "rear support can keep up to" in first
    assert "certified from table friction μ_s ≥" in page.inner_text("#design-index")
    page.click("#next")
    assert "design 2 of" in page.inner_text("#design-index")
    assert page.inner_text("#design-table") != first
    page.click("#prev")
    assert "design 1 of" in page.inner_text("#design-index")
    # the slider scrubs θ; Play runs the motion to the end
    page.fill("#theta-slider", "0")
    page.dispatch_event("#theta-slider", "input")
    assert float(page.get_attribute("[data-role=part]", "data-theta")) == 0
    page.click("#play")
    wait_until(page, lambda: "Play" in page.inner_text("#play"))
    assert "close" in page.inner_text("#phase")


def test_permalink_restores_the_state(page, browser, server):
    load_example(page, "hexagon-regular")
    page.fill("#mu-s", "12")
    page.dispatch_event("#mu-s", "change")
    link = page.get_attribute("#permalink", "href")
    assert link.startswith("#i=")
    before = part_points(page)
    other = browser.new_page()
    errors = []
    other.on("pageerror", lambda e: errors.append(str(e)))
    other.goto(server.url + "/" + link)
    other.wait_for_selector("body[data-ready='1']")
    other.wait_for_selector("[data-role=part]")
    assert other.input_value("#mu-s") == "12"
    after = [
        tuple(map(float, p.split(",")))
        for p in other.get_attribute("[data-role=part]", "points").split()
    ]
    assert sum(after, ()) == pytest.approx(sum(before, ()), abs=1e-3)
    assert other.inner_text("#rotation") == page.inner_text("#rotation")
    other.close()
    assert not errors


def test_a_crossing_side_is_flagged_while_drawing(page):
    for x, z in [(-30, 5), (30, 5), (0, 40), (0, 1)]:
        click_world(page, x, z)
    assert "crosses the outline" in page.inner_text("#part-msg")
    page.click("#undo")
    assert page.locator("[data-role=vertex]").count() == 3


def test_non_convex_outline_offers_its_hull(page):
    draw(page, [(-30, 5), (30, 5), (30, 40), (0, 15), (-30, 40)], placed=False)
    assert "not convex" in page.inner_text("#part-msg")
    assert page.is_visible("#use-hull")
    page.click("#use-hull")
    page.wait_for_selector("#canvas[data-pose-edge]")
    wait_until(page, lambda: page.inner_text("#part-msg") == "")
    assert len(part_points(page)) == 4


def test_empty_friction_range_is_reported_next_to_friction(page):
    load_example(page, "pentagon-regular")
    before = part_points(page)
    page.fill("#mu-t-min", "20")
    page.dispatch_event("#mu-t-min", "change")
    page.click("#design")
    wait_until(page, lambda: page.inner_text("#friction-msg") != "")
    assert "jaw_max" in page.inner_text("#friction-msg")
    assert part_points(page) == before  # the drawing and settings stay
    assert page.input_value("#mu-t-min") == "20"
    # Chromium logs the 422 answer itself as a console error; nothing else may appear
    assert all("status of 422" in e for e in page.errors), page.errors
    page.errors.clear()


def test_a_server_error_outlines_the_input_its_field_names(page):
    """The server's error names its field as data; the page puts the message next to it
    and outlines the input (until it is edited)."""
    load_example(page, "pentagon-regular")
    page.fill("#epsilon", "-1")
    page.click("#design")
    wait_until(page, lambda: page.inner_text("#friction-msg") != "")
    assert "epsilon" in page.inner_text("#friction-msg")
    assert "invalid" in page.get_attribute("#epsilon", "class")
    assert "invalid" not in (page.get_attribute("#mu-s", "class") or "")
    page.fill("#epsilon", "0")
    assert "invalid" not in page.get_attribute("#epsilon", "class")
    assert all("status of 422" in e for e in page.errors), page.errors
    page.errors.clear()


def test_no_design_shows_the_reason_and_the_thales_circle(page):
    load_example(page, "triangle-obtuse")
    page.click("#design")
    page.wait_for_selector("#diagnosis:not([hidden])", timeout=30000)
    assert "Thales" in page.inner_text("#diagnosis")
    assert page.locator("[data-role=thales]").count() == 1


def test_downloads_the_instance(page):
    load_example(page, "square")
    with page.expect_download() as info:
        page.click("#dl-instance")
    doc = json.loads(Path(info.value.path()).read_text(encoding="utf-8"))
    assert doc["format"] == "jawopt-instance" and len(doc["vertices"]) == 4


def test_drag_a_vertex_to_edit_the_outline(page):
    load_example(page, "square")  # stored rotation 68°: the handles sit on the ghost
    drag_world(page, (40, 40), (46, 44))

    def ghost():
        pts = page.get_attribute("[data-role=ghost]", "points") or ""
        return [tuple(map(float, p.split(","))) for p in pts.split()]

    wait_until(page, lambda: any(abs(x - 46) < 0.6 and abs(z - 44) < 0.6 for x, z in ghost()))
    assert page.inner_text("#part-msg") == ""  # still convex
    assert page.get_attribute("[data-role=part]", "data-rotation") == "68"  # kept


@pytest.mark.parametrize("fmt", ["dxf", "stl"])
def test_downloads_the_design_for_making(page, fmt, tmp_path):
    load_example(page, "hexagon-regular")
    page.click("#design")
    page.wait_for_selector("[data-role=module]", timeout=60000)
    with page.expect_download() as info:
        page.click(f"#dl-{fmt}")
    target = tmp_path / f"d.{fmt}"
    info.value.save_as(target)
    if fmt == "dxf":
        import ezdxf

        layers = {e.dxf.layer for e in ezdxf.readfile(target).modelspace()}
        assert {"JAW_L", "JAW_R"} <= layers
    else:
        import trimesh

        mesh = trimesh.load(target)
        assert mesh.is_watertight and mesh.body_count == 2


def test_regression_a_download_after_changing_an_option_was_another_design(page):
    """Changing designs-to-keep, the closure method or a manufacturing option left the
    design on screen while the downloads solved again with the new options: a DXF of a
    design the user never saw. The design is now cleared (and its downloads disabled)."""
    load_example(page, "hexagon-regular")
    page.click("#design")
    page.wait_for_selector("[data-role=module]", timeout=60000)
    assert not page.is_disabled("#dl-dxf")
    page.click("details summary")  # open "Manufacturing and search"
    page.fill("#max-modules", "2")
    page.dispatch_event("#max-modules", "change")
    assert page.locator("[data-role=module]").count() == 0
    assert page.is_disabled("#dl-dxf") and page.is_disabled("#dl-design")


def test_the_table_friction_range_is_set_on_the_page(page):
    """The page sets the table friction's lower end (format version 2): an inverted range
    is reported by the friction inputs; a range that starts high enough certifies the
    hexagon's designs, which then carry no 'certified for' note."""
    load_example(page, "hexagon-regular")
    assert page.input_value("#mu-s-min") == "2"  # the bundled hexagon's table: 2°–10°
    page.fill("#mu-s-min", "12")
    page.dispatch_event("#mu-s-min", "change")
    page.click("#design")
    wait_until(page, lambda: page.inner_text("#friction-msg") != "")
    assert "table friction range is empty" in page.inner_text("#friction-msg")
    assert all("status of 422" in e for e in page.errors), page.errors
    page.errors.clear()
    page.fill("#mu-s-min", "7.5")  # above twice the lean's 3.5° and the landing's need
    page.dispatch_event("#mu-s-min", "change")
    page.click("#design")
    page.wait_for_selector("[data-role=module]", timeout=60000)
    assert "certified for table friction" not in page.inner_text("body")
