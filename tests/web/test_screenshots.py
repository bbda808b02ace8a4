"""Screenshots of the page at a laptop's and a phone's size: the first view, a design and a
no-design diagnosis, with checks on the layout (nothing wider than the screen, the drawing
visible).  They go to test-artifacts/; with ``JAWOPT_DOC_IMAGES=1`` also to docs/img/ (the
pictures docs/web.md shows, looked at by hand when the page changes)."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from .conftest import ARTIFACTS
from .test_browser import load_example

pytestmark = [pytest.mark.browser, pytest.mark.slow]

DOC_IMG = Path(__file__).resolve().parents[2] / "docs" / "img"
SIZES = {"1366": (1366, 768), "390": (390, 844)}


def shoot(pg, name: str, full: bool):
    ARTIFACTS.mkdir(exist_ok=True)
    pg.screenshot(path=str(ARTIFACTS / f"{name}.png"), full_page=full)
    if os.environ.get("JAWOPT_DOC_IMAGES") == "1":
        pg.screenshot(path=str(DOC_IMG / f"{name}.png"), full_page=full)


def _open(browser, server, width, height):
    """A new page at this viewport, ready, with its console and page errors collected."""
    context = browser.new_context(viewport={"width": width, "height": height})
    pg = context.new_page()
    errors: list[str] = []
    pg.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
    pg.on("pageerror", lambda e: errors.append(str(e)))
    pg.goto(server.url + "/")
    pg.wait_for_selector("body[data-ready='1']")
    return context, pg, errors


@pytest.mark.parametrize("size", sorted(SIZES))
def test_screenshots_of_the_page(browser, server, size):
    width, height = SIZES[size]
    context, pg, errors = _open(browser, server, width, height)
    mobile = width < 700

    def layout_ok():
        assert pg.evaluate("() => document.documentElement.scrollWidth") <= width + 1
        box = pg.locator("#canvas").bounding_box()
        assert box["width"] >= width * (0.95 if mobile else 0.6) and box["height"] >= 250

    layout_ok()
    shoot(pg, f"web-first-view-{size}", mobile)
    load_example(pg, "pentagon-regular")
    pg.click("#design")
    pg.wait_for_selector("#canvas[data-view=design]", timeout=60000)
    layout_ok()
    shoot(pg, f"web-design-{size}", mobile)
    load_example(pg, "triangle-obtuse")
    pg.wait_for_selector("#canvas[data-view=edit]")
    for _ in range(100):
        if pg.locator("[data-role=vertex]").count() == 3:
            break
        pg.wait_for_timeout(50)
    pg.click("#design")
    pg.wait_for_selector("#canvas[data-view=diagnosis]", timeout=60000)
    layout_ok()
    assert pg.locator("[data-role=thales]").count() == 1
    shoot(pg, f"web-no-design-{size}", mobile)
    context.close()
    assert not errors, errors


def test_screenshot_of_the_rotation_ranges(browser, server):
    """The θ_d ranges with a design on the drag arc and in the read-out, after a drag into
    the gap was moved into the nearest range on release (rectangle-1x4: a quick map)."""
    import math

    from .test_browser import drag_world, wait_until

    width, height = SIZES["1366"]
    context, pg, errors = _open(browser, server, width, height)
    load_example(pg, "rectangle-1x4")
    wait_until(pg, lambda: pg.get_attribute("#ranges", "data-state") == "ready", 60)

    def turned(deg):
        t = math.radians(deg)
        return (5 * math.cos(t) - 30 * math.sin(t), 5 * math.sin(t) + 30 * math.cos(t))

    drag_world(pg, turned(52), turned(62), steps=15)  # into the gap: moved to 71.75°
    assert "moved to 71.75°" in pg.inner_text("#pose-msg")
    assert pg.evaluate("() => document.documentElement.scrollWidth") <= width + 1
    box = pg.locator("[data-role=gauge]").bounding_box()
    canvas = pg.locator("#canvas").bounding_box()
    assert box["x"] >= canvas["x"] and box["y"] >= canvas["y"]  # the arc is in view
    assert box["x"] + box["width"] <= canvas["x"] + canvas["width"]
    shoot(pg, "web-rotation-ranges-1366", False)
    context.close()
    assert not errors, errors
