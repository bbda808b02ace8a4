"""The web page's rough edges found by trying it as a new user (issue 22): one test per
item, each failing before its fix.  Headless Chromium, the fixtures of conftest.py."""

from __future__ import annotations

import base64
import json
import math

import pytest

from .test_browser import at, click_world, drag_world, draw, load_example, part_points, wait_until

pytestmark = [pytest.mark.browser, pytest.mark.slow]


def attr(page, selector, name):
    return page.get_attribute(selector, name)


def com_marker(page):
    c = page.locator("[data-role=com]")
    return float(c.get_attribute("data-x")), float(c.get_attribute("data-z"))


def link_doc(page):
    """The instance document the permalink holds."""
    href = page.get_attribute("#permalink", "href")
    assert href.startswith("#i="), href
    text = href[3:].split("&", 1)[0]
    return json.loads(base64.urlsafe_b64decode(text + "=" * (-len(text) % 4)))


def b64(doc) -> str:
    return base64.urlsafe_b64encode(json.dumps(doc).encode()).decode().rstrip("=")


def design_and_wait(page, timeout=60000):
    page.click("#design")
    page.wait_for_selector(
        "#canvas[data-view=design], #canvas[data-view=diagnosis]", timeout=timeout
    )


def allow_422(page):
    """Chromium logs a rejected request (422) itself as a console error: nothing else."""
    assert all("status of 422" in e for e in page.errors), page.errors
    page.errors.clear()


TRIANGLE = [(-30, 3), (35, 3), (5, 55)]


# --- 1. a custom centre of mass is kept, and the poses are those of that COM -----------


def test_custom_com_survives_next_stable_pose(page):
    draw(page, TRIANGLE)
    # placed on its lowest edge: (−30, 3) → (0, 0); the (12, 8) is in that frame
    drag_world(page, com_marker(page), (12, 8))
    wait_until(page, lambda: "(12" in page.inner_text("#com-readout"))
    page.click("#next-pose")
    page.wait_for_timeout(450)
    x, z = com_marker(page)
    readout = page.inner_text("#com-readout")
    assert readout.startswith(f"({x:.4g}") or readout.startswith(f"({float(f'{x:.4g}'):g}")
    doc = link_doc(page)
    assert doc["com"] == pytest.approx([x, z], abs=1e-3)  # the permalink holds it
    # it is the dragged COM carried into the new pose, not the centroid
    v = part_points(page)
    cx, cz = sum(p[0] for p in v) / 3, sum(p[1] for p in v) / 3
    assert math.hypot(x - cx, z - cz) > 1.0
    # and the stable poses are the server's for that COM
    info = page.request.post(
        page.url.split("#")[0] + "api/part", data={"vertices": doc["vertices"], "com": doc["com"]}
    ).json()
    assert f"of {len(info['poses'])} stable poses" in page.inner_text("#pose-readout")


def test_com_outside_after_a_vertex_drag_is_not_undone_silently(page):
    draw(page, [(-20, 5), (20, 5), (20, 45), (-20, 45)])  # placed: (0,0)–(40,40)
    drag_world(page, com_marker(page), (36, 36))
    wait_until(page, lambda: "(36" in page.inner_text("#com-readout"))
    drag_world(page, (40, 40), (40, 20))  # the corner moves: (36, 36) is now outside
    wait_until(page, lambda: "outside the part" in page.inner_text("#com-msg"))
    edited = part_points(page)
    page.click("#next-pose")
    page.wait_for_timeout(450)
    assert part_points(page) == edited  # the old outline does not come back
    assert "outside the part" in page.inner_text("#com-msg")


# --- 2. dragging onto the next pose designs without a rotation error --------------------


def test_snapping_onto_the_next_pose_is_a_valid_rotation(page):
    draw(page, [(-20, 5), (20.3, 5), (28.7, 30.1), (0.4, 50.3), (-28.1, 30.2)])
    # far past the neighbouring edge's landing angle, with Shift (whole degrees)
    drag_world(page, (30, 20), (-60, 5), steps=30, shift=True)
    assert "lands on" in page.inner_text("#rotation")
    design_and_wait(page)
    assert page.inner_text("#pose-msg") == ""
    assert "rotation_deg" not in page.inner_text("body")
    assert link_doc(page)["target_direction"] == "ccw"


def test_a_rotation_error_goes_when_the_pose_changes(page):
    load_example(page, "square")
    page.click("#next-pose")
    page.wait_for_timeout(450)
    page.click("#design")  # rotation 0: an error next to the pose
    wait_until(page, lambda: page.inner_text("#pose-msg") != "")
    page.click("#next-pose")
    page.wait_for_timeout(450)
    assert page.inner_text("#pose-msg") == ""


# --- 3. Undo works after closing, a vertex drag and the convex hull ---------------------


def test_undo_after_a_vertex_drag_closing_and_the_hull(page):
    draw(page, [(-20, 5), (20, 5), (20, 45), (-20, 45)])
    before = part_points(page)
    drag_world(page, (40, 40), (46, 44))
    wait_until(page, lambda: part_points(page) != before)
    page.click("#undo")
    assert part_points(page) == before
    page.click("#undo")  # the closing
    assert page.get_attribute("#canvas", "data-mode") == "draw"
    assert page.locator("[data-role=outline-open]").count() == 1
    page.click("#clear")
    draw(page, [(-30, 5), (30, 5), (30, 40), (0, 15), (-30, 40)], placed=False)
    page.click("#use-hull")
    page.wait_for_selector("#canvas[data-pose-edge]")
    assert len(part_points(page)) == 4
    page.click("#undo")
    assert len(part_points(page)) == 5
    assert "not convex" in page.inner_text("#part-msg")


# --- 4. back to editing after a design ---------------------------------------------------


def test_back_to_editing_after_a_design(page):
    load_example(page, "pentagon-regular")
    design_and_wait(page)
    assert page.locator("[data-role=module]").count() > 0
    page.keyboard.press("Escape")
    assert page.locator("[data-role=module]").count() == 0
    assert page.locator("[data-role=vertex]").count() == 5
    design_and_wait(page)
    page.click("#edit-part")
    assert page.get_attribute("#canvas", "data-view") == "edit"
    design_and_wait(page)
    # dragging the part turns it again (from the design's pose: turned 54° about P)
    drag_world(page, (-10, 18), (-4, 24), steps=10)
    assert page.locator("[data-role=module]").count() == 0
    assert page.locator("[data-role=vertex]").count() == 5
    assert float(page.get_attribute("[data-role=part]", "data-rotation")) != 54
    page.click("#undo")  # and Undo puts the rotation back
    assert float(page.get_attribute("[data-role=part]", "data-rotation")) == 54


# --- 5. a bow-tie outline draws no NaN ---------------------------------------------------


def test_a_bow_tie_outline_draws_no_nan(page):
    for x, z in [(-30, 3), (30, 40), (30, 3), (-30, 40)]:
        click_world(page, x, z)
    page.click("#close")
    wait_until(page, lambda: "crosses itself" in page.inner_text("#part-msg"))
    svg = page.inner_html("#canvas")
    assert "NaN" not in svg
    assert page.locator("[data-role=com]").count() == 0  # no centre of mass for no part


# --- 6. switching the friction units converts the values --------------------------------


def test_switching_friction_units_converts(page):
    load_example(page, "pentagon-regular")
    typed = page.input_value("#mu-t-min")
    page.check("input[name=units][value=coef]")
    mu = float(page.input_value("#mu-t-min"))
    assert mu == pytest.approx(math.tan(math.radians(float(typed))), rel=1e-5)
    assert "converted" in page.inner_text("#friction-msg")
    page.check("input[name=units][value=deg]")
    assert page.input_value("#mu-t-min") == typed  # exactly what was there
    page.check("input[name=units][value=coef]")
    page.fill("#mu-t-max", "0.5")
    page.dispatch_event("#mu-t-max", "change")
    page.check("input[name=units][value=deg]")
    assert float(page.input_value("#mu-t-max")) == pytest.approx(
        math.degrees(math.atan(0.5)), rel=1e-5
    )


# --- 7. fit, zoom and pan ------------------------------------------------------------------


def inside_canvas(page, x, z):
    box = page.locator("#canvas").bounding_box()
    cx, cy = at(page, x, z)
    return box["x"] <= cx <= box["x"] + box["width"] and box["y"] <= cy <= box["y"] + box["height"]


def test_a_tall_part_fits_and_the_view_zooms_and_pans(page):
    load_example(page, "rectangle-1x4")
    top = max(z for _, z in part_points(page))
    assert inside_canvas(page, 0, 0) and inside_canvas(page, 0, top)  # table, base and top
    assert inside_canvas(page, 5, -1)  # the table under it
    box = page.locator("#canvas").bounding_box()
    vb0 = [float(x) for x in attr(page, "#canvas", "viewBox").split()]
    page.mouse.move(box["x"] + 20, box["y"] + 20)
    page.mouse.wheel(0, -300)
    wait_until(page, lambda: float(attr(page, "#canvas", "viewBox").split()[2]) < vb0[2])
    page.click("#zoom-fit")
    assert [float(x) for x in attr(page, "#canvas", "viewBox").split()] == pytest.approx(vb0)
    # drag the background: the view moves by as much
    sx, sy = box["x"] + 30, box["y"] + box["height"] - 60
    page.mouse.move(sx, sy)
    page.mouse.down()
    page.mouse.move(sx + 100, sy, steps=5)
    page.mouse.up()
    vb1 = [float(x) for x in attr(page, "#canvas", "viewBox").split()]
    assert vb1[0] < vb0[0] and vb1[2] == pytest.approx(vb0[2])
    page.click("#zoom-in")
    assert float(attr(page, "#canvas", "viewBox").split()[2]) < vb1[2]


def test_the_first_view_says_what_to_do(page):
    assert page.locator("[data-role=empty-hint]").count() == 1
    assert "Click above the table" in page.text_content("#canvas")
    assert page.locator("[data-role=grid]").count() > 5
    labels = " ".join(page.locator("[data-role=axis-label]").all_text_contents())
    assert "x (mm)" in labels and "z (mm)" in labels
    assert "mm" in page.text_content("[data-role=scale-bar]")
    draw(page, TRIANGLE)
    assert page.locator("[data-role=empty-hint]").count() == 0


# --- 8. the permalink keeps everything, and says when it cannot be read -----------------


def test_permalink_keeps_options_design_and_pose(page, browser, server):
    load_example(page, "hexagon-regular")
    page.click("#next-pose")  # another pose, turned back onto the first one's edge
    page.wait_for_timeout(450)
    drag_world(page, (15, 10), (5, 25), steps=10)
    page.click("#options-fold summary")
    page.fill("#top", "3")
    page.dispatch_event("#top", "change")
    page.select_option("#closure", "hull")
    page.fill("#min-gap", "0.5")
    page.dispatch_event("#min-gap", "change")
    page.fill("#max-modules", "4")
    page.dispatch_event("#max-modules", "change")
    page.check("#show-all")
    design_and_wait(page)
    page.click("#next")
    index = page.inner_text("#design-index")
    assert index.startswith("design 2 of 3")
    pose = page.inner_text("#pose-readout")
    link = page.get_attribute("#permalink", "href")
    other = browser.new_page(viewport={"width": 1400, "height": 900})
    errors = []
    other.on("pageerror", lambda e: errors.append(str(e)))
    other.goto(server.url + "/" + link)
    other.wait_for_selector("body[data-ready='1']")
    other.wait_for_selector("#canvas[data-view=design]", timeout=60000)
    assert other.input_value("#top") == "3" and other.input_value("#closure") == "hull"
    assert other.input_value("#min-gap") == "0.5" and other.input_value("#max-modules") == "4"
    assert other.inner_text("#design-index") == index
    assert other.inner_text("#pose-readout") == pose
    assert other.inner_text("#rotation") == page.inner_text("#rotation")
    assert other.is_checked("#show-all")
    other.close()
    assert not errors


@pytest.mark.parametrize(
    ("hash_", "words"),
    [
        ("#i=@@not-base64", "permalink"),
        ("#i=" + b64({"vertices": 5}), "vertices"),
        ("#i=" + b64([1, 2]), "expected a jawopt-instance"),
        ("#i=" + b64({"vertices": [[0, 0], [1, 0], [0, 1]], "friction": "x"}), "friction"),
    ],
)
def test_a_bad_permalink_is_reported(page, server, hash_, words):
    page.goto(server.url + "/" + hash_)
    page.reload()
    page.wait_for_selector("body[data-ready='1']")
    text = page.inner_text("#export-msg")
    assert "permalink" in text and words in text
    allow_422(page)


# --- 9. no stale read-outs -----------------------------------------------------------------


def test_readouts_do_not_go_stale(page):
    for x, z in TRIANGLE:
        click_world(page, x, z)
    page.hover("[data-role=vertex][data-index='0']")
    assert "vertex 0" in page.inner_text("#hover")
    page.click("[data-role=vertex][data-index='0']")  # closes the outline
    page.wait_for_selector("#canvas[data-pose-edge]")
    assert page.inner_text("#hover") == ""
    vb = attr(page, "#canvas", "viewBox")
    page.click("#zoom-in")
    drag_world(page, com_marker(page), (12, 8))
    wait_until(page, lambda: "(12" in page.inner_text("#com-readout"))
    page.click("#next-pose")
    page.wait_for_timeout(450)
    x, _ = com_marker(page)
    assert page.inner_text("#com-readout").startswith(f"({x:.4g}"[:4])
    page.click("#clear")
    assert page.inner_text("#pose-readout") == ""
    assert page.inner_text("#rotation") == "0°"
    assert page.inner_text("#com-readout") == "centroid"
    assert attr(page, "#canvas", "viewBox") != vb  # (zoomed in, then Clear resets the view)
    assert [float(v) for v in attr(page, "#canvas", "viewBox").split()] == [-100, -110, 200, 130]


# --- 10. errors next to their field -------------------------------------------------------


def test_errors_stay_next_to_their_field(page):
    draw(page, [(-30, 5), (30, 5), (30, 40), (0, 15), (-30, 40)], placed=False)
    page.click("#design")
    assert "not convex" in page.inner_text("#part-msg")
    assert page.inner_text("#pose-msg") == ""
    page.click("#next-pose")
    assert "not convex" in page.inner_text("#part-msg")
    assert "close the outline" not in page.inner_text("body")


def test_a_rejected_option_outlines_that_option_only(page):
    load_example(page, "pentagon-regular")
    page.click("#options-fold summary")
    page.fill("#min-gap", "-2")
    page.dispatch_event("#min-gap", "change")
    page.click("#design")
    wait_until(page, lambda: page.inner_text("#options-msg") != "")
    assert "min_gap" in page.inner_text("#options-msg")
    assert page.locator("input.invalid").evaluate_all("es => es.map(e => e.id)") == ["min-gap"]
    assert page.input_value("#min-gap") == "-2"  # as typed
    page.fill("#min-gap", "0")
    page.fill("#top", "0")
    page.click("#design")
    wait_until(page, lambda: page.inner_text("#options-msg") != "")
    assert "designs to keep" in page.inner_text("#options-msg")
    assert "expected" in page.inner_text("#options-msg") and '"0"' in page.inner_text(
        "#options-msg"
    )
    assert page.locator("input.invalid").evaluate_all("es => es.map(e => e.id)") == ["top"]
    allow_422(page)


# --- 11. absurd lengths are refused against the part's size -----------------------------


@pytest.mark.parametrize(
    ("field", "value", "msg", "why"),
    [
        ("#epsilon", "1000", "#friction-msg", "half the part's longest edge"),
        ("#tip-margin", "1e9", "#options-msg", "half the part's longest edge"),
        ("#min-height", "500", "#options-msg", "the part's size"),
    ],
)
def test_absurd_lengths_are_refused_with_the_reason(page, field, value, msg, why):
    load_example(page, "pentagon-regular")
    page.click("#options-fold summary")
    page.fill(field, value)
    page.dispatch_event(field, "change")
    page.click("#design")
    wait_until(page, lambda: page.inner_text(msg) != "")
    text = page.inner_text(msg)
    assert why in text and "expected at most" in text and "got" in text
    assert "invalid" in page.get_attribute(field, "class")
    assert page.locator("[data-role=module]").count() == 0
    allow_422(page)


# --- 12. the read-out bar keeps one line; icons are drawn ---------------------------------


def test_a_long_hover_text_does_not_move_the_drawing(page):
    load_example(page, "pentagon-regular")
    before = page.locator("#canvas").bounding_box()
    bar = page.locator(".readout").first.bounding_box()
    page.evaluate("() => { document.getElementById('hover').textContent = 'x '.repeat(400); }")
    assert page.locator("#canvas").bounding_box() == before
    assert page.locator(".readout").first.bounding_box()["height"] == bar["height"]


def test_play_and_step_buttons_use_drawn_icons(page):
    for sel in ("#play", "#prev", "#next"):
        assert page.locator(f"{sel} svg").count() == 1
        assert not any(c in page.inner_text(sel) for c in "⏸▶◀⏵⏴")
    load_example(page, "pentagon-regular")
    design_and_wait(page)
    page.click("#play")
    assert page.inner_text("#play").strip() in ("Pause", "Play")


# --- 13. /docs works under the CSP, with no CDN -------------------------------------------


def test_api_docs_page_loads(page, server):
    page.goto(server.url + "/docs")
    page.wait_for_selector("body[data-ready='1']")
    assert page.locator(".doc-op[data-path='/api/design']").count() == 1
    assert "DesignRequest" in page.inner_text("#doc-schemas")


# --- what an engineer misses --------------------------------------------------------------


def test_edges_are_labelled_with_one_numbering(page):
    load_example(page, "pentagon-regular")
    labels = sorted(page.locator("[data-role=edge-label]").all_text_contents())
    assert labels == ["e0", "e1", "e2", "e3", "e4"]

    def support_label():
        # the label drawn under the edge on the table is the pose read-out's edge
        for loc in page.locator("[data-role=edge-label]").all():
            if loc.get_attribute("data-placed") == "0":
                return loc.text_content()

    for _ in range(3):
        edge = page.get_attribute("#canvas", "data-pose-edge")
        assert support_label() == f"e{edge}"
        assert f"resting on e{edge}" in page.inner_text("#pose-readout")
        assert link_doc(page)["initial_edge"] == int(edge)
        page.click("#next-pose")
        page.wait_for_timeout(450)
    # designs speak of the same edges
    page.click("#next-pose")
    page.wait_for_timeout(450)
    drag_world(page, (20, 10), (0, 25), steps=10)
    design_and_wait(page)
    text = page.inner_text("#design-table") if page.is_visible("#design-table") else ""
    text += page.inner_text("#diagnosis") if page.is_visible("#diagnosis") else ""
    assert "e" in text
    assert sorted(page.locator("[data-role=edge-label]").all_text_contents()) == labels


def test_modules_are_labelled_and_hover_gives_the_jaw_frame(page):
    load_example(page, "pentagon-regular")
    design_and_wait(page)
    names = page.locator("[data-role=module-label]").all_text_contents()
    assert "L1" in names and "R1" in names
    assert page.locator("[data-role=module][data-name=L1]").count() == 1
    page.hover("[data-role=module][data-name=L2]")
    hover = page.inner_text("#hover")
    assert hover.startswith("L2") and "world (" in hover and "jaw frame (" in hover
    assert "L1 e4" in page.inner_text("#design-table")


def test_vertices_and_com_can_be_typed(page):
    page.click("#numeric-toggle")
    page.fill("#vertex-text", "0, 0\n40, 0\n40 30\n0; 30")
    page.click("#apply-vertices")
    page.wait_for_selector("#canvas[data-pose-edge]")
    assert sorted(part_points(page)) == [(0, 0), (0, 30), (40, 0), (40, 30)]
    page.fill("#com-x", "10")
    page.fill("#com-z", "12")
    page.click("#apply-com")
    wait_until(page, lambda: "(10, 12)" in page.inner_text("#com-readout"))
    assert com_marker(page) == pytest.approx((10, 12))
    # a bad line is reported, and what was typed stays
    page.fill("#vertex-text", "0, 0\n40, zero\n0, 30")
    page.click("#apply-vertices")
    assert "line 2" in page.inner_text("#part-msg") and '"40, zero"' in page.inner_text("#part-msg")
    assert page.input_value("#vertex-text") == "0, 0\n40, zero\n0, 30"
    assert sorted(part_points(page)) == [(0, 0), (0, 30), (40, 0), (40, 30)]
    page.fill("#com-x", "100")
    page.click("#apply-com")
    assert "inside the part" in page.inner_text("#com-msg")
    assert page.input_value("#com-x") == "100"


def test_an_instance_file_can_be_opened_or_dropped(page, tmp_path):
    from pathlib import Path

    doc = json.loads(
        (Path(__file__).resolve().parents[2] / "instances" / "hexagon-regular.json").read_text()
    )
    path = tmp_path / "hex.json"
    path.write_text(json.dumps(doc))
    page.set_input_files("#file", str(path))
    page.wait_for_selector("#canvas[data-pose-edge]")
    assert len(part_points(page)) == 6
    assert "loaded hex.json" in page.inner_text("#file-msg")
    # drag and drop, a triangle
    tri = {**doc, "vertices": [[0, 0], [30, 0], [10, 25]], "rotation_deg": 40}
    handle = page.evaluate_handle(
        """(text) => { const dt = new DataTransfer();
        dt.items.add(new File([text], 'tri.json', {type: 'application/json'})); return dt; }""",
        json.dumps(tri),
    )
    page.dispatch_event("#canvas", "drop", {"dataTransfer": handle})
    wait_until(page, lambda: len(part_points(page)) == 3)
    # not JSON: said so, nothing changes
    handle = page.evaluate_handle(
        """() => { const dt = new DataTransfer();
        dt.items.add(new File(['{oops'], 'bad.json')); return dt; }"""
    )
    page.dispatch_event("#canvas", "drop", {"dataTransfer": handle})
    wait_until(page, lambda: "not JSON" in page.inner_text("#file-msg"))
    assert len(part_points(page)) == 3


def test_the_examples_are_described(page):
    texts = page.locator("#examples option").all_text_contents()
    assert any("regular pentagon" in t for t in texts)
    page.select_option("#examples", "rectangle-1x4")
    page.dispatch_event("#examples", "change")
    assert "slender rectangle" in page.inner_text("#example-desc")


def test_a_diagnosis_leads_with_one_sentence(page):
    load_example(page, "decagon-irregular")
    design_and_wait(page)
    head = page.inner_text("#diag-headline")
    assert head.startswith("No design:") and len(head) < 300 and head.count(". ") == 0
    assert page.get_attribute("#diag-details", "open") is None  # folded
    assert "20 pairs" in page.inner_text("#diag-count")
    assert len(page.inner_text("#diagnosis")) < 1000
    page.click("#diag-details summary")
    items = page.locator("#diag-list [data-role=pair-reason]").all_text_contents()
    assert 1 <= len(items) <= 30 and all(len(t) <= 400 for t in items)


def test_near_duplicate_designs_are_merged(page):
    load_example(page, "hexagon-regular")
    page.click("#options-fold summary")
    page.fill("#top", "10")
    page.dispatch_event("#top", "change")
    design_and_wait(page)
    index = page.inner_text("#design-index")
    shown = int(index.split(" of ")[1].split()[0])
    assert shown < 10
    assert f"{10 - shown} near-duplicates merged" in page.inner_text("#merged")
    page.check("#show-all")
    assert "of 10" in page.inner_text("#design-index")
    # the rule itself: same tips, one short module more
    base = {
        "tips": {"pushing_edge": 1, "toppling_edge": 3, "z_pushing": 1.0, "z_toppling": 9.0},
        "left_jaw": [{"kind": "flush", "edge": 1, "z_lo": 1, "z_hi": 8}],
        "right_jaw": [{"kind": "tip", "z_lo": 8, "z_hi": 9}],
    }
    extra = {
        **base,
        "right_jaw": [*base["right_jaw"], {"kind": "flush", "edge": 2, "z_lo": 10, "z_hi": 11}],
    }
    other = {**base, "tips": {**base["tips"], "z_toppling": 15.0}}
    groups = page.evaluate("(d) => window.jawoptNearDuplicates(d, 20)", [base, extra, other])
    assert groups == [{"keep": 0, "merged": [1]}, {"keep": 2, "merged": []}]


def test_design_pressed_while_the_part_is_still_loading_waits_for_it(page):
    """Design jaws pressed right after loading an example, while the server is still
    placing the part (its stable poses, then the document's rotation): the page waits for
    the load and designs the part it becomes. Before, the click found the part half loaded
    and did nothing ("still being placed", or a rotation of 0°) — the screenshot test lost
    a design that way one run in two. The placement's answer is held back here for a
    second, so that the click surely lands while it is in flight."""
    import time

    def slow(route):
        time.sleep(1.0)
        route.continue_()

    page.route("**/api/part", slow)
    page.select_option("#examples", "triangle-obtuse")
    page.click("#load-example")
    page.click("#design")  # at once: the placement is still being answered
    page.wait_for_selector("#canvas[data-view=diagnosis]", timeout=20000)
    assert "Thales" in page.inner_text("body")
