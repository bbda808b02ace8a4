"""`jawopt render`'s pictures (issue 22): the strip's titles, the legend of --functions, the
band of --intervals, the module labels of a design with modules close together."""

from __future__ import annotations

import itertools

import matplotlib

matplotlib.use("Agg")

import matplotlib.figure
import matplotlib.pyplot as plt
import numpy as np
import pytest

import jawopt
from jawopt.cli import main
from jawopt.exports import drawing
from jawopt.plots import plot_geometric_functions, plot_tip_intervals

from .conftest import INSTANCES

HEXAGON = next(p for p in INSTANCES if p.stem == "hexagon-regular")
RECTANGLE = next(p for p in INSTANCES if p.stem == "rectangle-1x2")


@pytest.fixture(scope="module")
def hexagon():
    inst = jawopt.load_instance(HEXAGON)
    return inst, jawopt.design_jaws(inst, top=10)


@pytest.fixture
def saved(monkeypatch):
    """The figures the code under test saves, kept open for inspection."""
    figures: list[matplotlib.figure.Figure] = []
    original = matplotlib.figure.Figure.savefig

    def savefig(self, *args, **kwargs):
        figures.append(self)
        return original(self, *args, **kwargs)

    monkeypatch.setattr(matplotlib.figure.Figure, "savefig", savefig)
    monkeypatch.setattr(plt, "close", lambda *a, **k: None)
    yield figures
    for fig in figures:
        plt.close(fig)


def _pair(result, k=0):
    d = result.designs[k]
    rep = result.report
    return next(p for p in rep.pairs if (rep.label(p.i), rep.label(p.j)) == d.pair)


def _friction(inst):
    f = inst.friction
    return {"mu_s_max": f.mu_s_max, "mu_t_min": f.mu_t_min, "mu_t_max": f.mu_t_max}


# 1. the strip's titles


def test_each_picture_of_a_strip_is_titled_with_its_own_angle_and_phase(tmp_path, saved, capsys):
    assert main(["render", str(HEXAGON), "-o", str(tmp_path / "s.png"), "--frames", "5"]) == 0
    (fig,) = saved
    suptitle = fig._suptitle.get_text()
    assert "final grasp" not in suptitle  # the strip is the motion, not the final grasp
    assert "5 pictures" in suptitle
    titles = [ax.get_title() for ax in fig.axes if ax.axison]
    assert len(titles) == 5 and len(set(titles)) == 5
    # θ from 0 to θ_d = 45°, each with its phase; the last is the final grasp
    assert titles[0].startswith("θ = 0°") and "topple" in titles[0]
    assert "fall" in titles[3]
    assert titles[-1] == "θ = 45° · final grasp"
    assert all("final grasp" not in t for t in titles[:-1])


# 2. the legend of --functions


def _legend(ax) -> list[str]:
    legend = ax.get_legend()
    return [t.get_text() for t in legend.get_texts()] if legend else []


def _plot_functions(inst, result, path):
    """``render --functions`` of the best design's tip pair, at its tips' heights."""
    d = result.designs[0]
    plot_geometric_functions(
        result.report, _pair(result), path, tips=(d.z_ap, d.z_a, d.tolerance), **_friction(inst)
    )


def test_the_functions_legend_lists_only_the_curves_drawn(tmp_path, hexagon, saved):
    """On the hexagon's tip pair no wedge exists at any height, so J_j(θ) = −∞ over the
    whole motion: there is no curve to draw, and the legend must not show one — the plot
    says in words that J is −∞ instead."""
    inst, result = hexagon
    _plot_functions(inst, result, tmp_path / "f.png")
    (fig,) = saved
    ax = fig.axes[0]
    drawn = {ln.get_label() for ln in ax.lines if np.isfinite(ln.get_ydata()).any()}
    entries = _legend(ax)
    assert not any("J_j" in e for e in entries), entries
    assert all(e in drawn or "clearance" in e for e in entries), (entries, drawn)
    notes = " ".join(t.get_text() for t in ax.texts)
    assert "J_j(θ) = −∞" in notes and "no wedge" in notes


def test_the_functions_legend_keeps_j_where_it_is_drawn(tmp_path, saved):
    """Where a wedge exists (rectangle-1x2), J_j(θ) is drawn and listed."""
    inst = jawopt.load_instance(RECTANGLE)
    result = jawopt.design_jaws(inst, top=1)
    _plot_functions(inst, result, tmp_path / "f.png")
    ax = saved[0].axes[0]
    j = next(ln for ln in ax.lines if "J_j" in ln.get_label())
    assert np.isfinite(j.get_ydata()).any()
    assert any("J_j" in e for e in _legend(ax))


# 3. the band of --intervals


def test_the_intervals_band_is_outlined_labelled_and_over_the_bars(tmp_path, hexagon, saved):
    inst, result = hexagon
    d = result.designs[0]
    pair = _pair(result)
    plot_tip_intervals(
        result.report, pair, tmp_path / "i.png", z_ap=d.z_ap, z_a=d.z_a, **_friction(inst)
    )
    ax = saved[0].axes[0]
    sample = min(pair.samples, key=lambda s: abs(s.z_ap - d.z_ap))
    (a, b), *_ = sample.z_a
    bars = [p for p in ax.patches if p.get_gid() != "band"]
    band = [p for p in ax.patches if p.get_gid() == "band"]
    assert band, "the band over the motion is drawn"
    assert band[0].get_facecolor()[3] >= 0.3  # it was 0.15 opaque, under the bars' blue
    assert band[0].get_hatch()
    assert band[0].get_zorder() > max(p.get_zorder() for p in bars)
    # its edges are drawn as lines at a and b, and the legend gives its numbers
    levels = [ln.get_ydata()[0] for ln in ax.lines if np.ptp(ln.get_ydata()) == 0]
    assert any(abs(y - a) < 1e-9 for y in levels) and any(abs(y - b) < 1e-9 for y in levels)
    entries = " ".join(_legend(ax))
    assert f"{a:.4g}" in entries and f"{b:.4g}" in entries


# 4. module labels


def _label_boxes(fig, ax):
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    return [t.get_window_extent(renderer) for t in ax.texts if "z " in t.get_text()]


@pytest.mark.parametrize("k", [0, 4, 9])
def test_module_labels_do_not_overlap(tmp_path, hexagon, saved, k):
    """Design 1 of the hexagon has R4 (32.07–33.27) and R5 (33.51–34.52) 1.4 apart: their
    labels were drawn over each other.  No two labels' boxes may overlap."""
    _, result = hexagon
    drawing.render(result, tmp_path / "d.png", design=k)
    fig = saved[0]
    ax = fig.axes[0]
    boxes = _label_boxes(fig, ax)
    d = result.designs[k]
    assert len(boxes) == len(d.left) + len(d.right)
    for p, q in itertools.combinations(boxes, 2):
        assert not p.overlaps(q), (p, q)
