"""A part without a design, on the page: "What would give a design?" asks the engine again
with one friction changed at a time (POST /api/suggest), lists what works, and "Use this
friction" sets the friction fields and designs.  Headless Chromium, the fixtures of
conftest.py."""

from __future__ import annotations

import pytest

from .test_browser import load_example, wait_until

pytestmark = [pytest.mark.browser, pytest.mark.slow]


def no_design(page):
    """Design jaws, and past the offer of the nearest θ_d when the map is ready by then:
    the diagnosis."""
    page.click("#design")
    offer, diagnosis = page.locator("#offer"), page.locator("#diagnosis")
    wait_until(page, lambda: offer.is_visible() or diagnosis.is_visible(), timeout=60)
    if offer.is_visible():
        page.click("#offer-anyway")
        diagnosis.wait_for(state="visible", timeout=60_000)


def test_a_part_without_a_design_is_offered_the_friction_that_gives_one(page):
    # rectangle-1x4 at its own 52°: no design at the paper's 10° (between its two ranges);
    # on a table of up to 15° the engine finds one
    load_example(page, "rectangle-1x4")
    no_design(page)
    assert page.inner_text("#suggest-msg") == ""
    page.click("#suggest")
    wait_until(page, lambda: page.locator("[data-role=suggestion]").count() > 0, timeout=60)
    msg = page.inner_text("#suggest-msg")
    assert "closest tip pair" in msg and "With one change" in msg
    table = page.locator("[data-role=suggestion][data-what='table friction']")
    assert table.count() == 1 and "15°" in table.inner_text()
    assert page.input_value("#mu-s") == "10"
    table.locator("button").click()
    page.locator("#results").wait_for(state="visible", timeout=60_000)
    assert page.input_value("#mu-s") == "15"
    assert page.locator("#diagnosis").is_hidden()
    assert "design 1 of" in page.inner_text("#design-index")


def test_a_triangle_inside_the_thales_circle_is_told_why_nothing_helps(page):
    load_example(page, "triangle-obtuse")
    no_design(page)
    page.click("#suggest")
    wait_until(page, lambda: "Thales" in page.inner_text("#suggest-msg"), timeout=60)
    assert page.locator("[data-role=suggestion]").count() == 0
