"""The rotation map drawn: contact length and closure margin against θ_d (matplotlib,
imported lazily, Agg backend), for ``jawopt rotations --plot``."""

from __future__ import annotations

import math
import os

from jawopt.rotations import RotationMap

__all__ = ["plot_rotation_map"]

_GREEN, _BLUE, _ORANGE, _GREY = "#2e8b57", "#1f4e79", "#d9822b", "#7f8c8d"


def plot_rotation_map(m: RotationMap, path: str | os.PathLike[str], *, title: str = "") -> None:
    """Draw the map: the θ_d with a design shaded green across the plot, the best design's
    contact length (left axis, solid; hollow markers where it is not certified for the
    instance's whole friction ranges) and closure margin (right axis, dashed) at every
    sample with a design, and θ_t, θ_f (the best designs' range), θ_max and the instance's
    own θ_d marked.  The output format follows ``path``'s suffix."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    deg = math.degrees
    fig, ax = plt.subplots(figsize=(9.0, 5.4), dpi=120)
    right = ax.twinx()
    top = deg(m.theta_max)
    for k, i in enumerate(m.intervals):  # a lone sample still shows as a band
        lo, hi = deg(i.lo), deg(i.hi)
        pad = max(0.0, 0.004 * top - 0.5 * (hi - lo))  # at least 0.8 % of the axis wide
        ax.axvspan(
            lo - pad,
            hi + pad,
            color=_GREEN,
            alpha=0.16,
            lw=0,
            label="θ_d with a design" if k == 0 else None,
        )
    # the curves, broken at the gaps (a run of samples without design)
    xs, length, margin, hollow = [], [], [], []
    for s in m.samples:
        xs.append(deg(s.theta_d))
        length.append(s.objective if s.found else np.nan)
        margin.append(s.closure_margin if s.found else np.nan)
        hollow.append(s.found and not s.certified)
    x = np.asarray(xs)
    y = np.asarray(length, dtype=float)
    z = np.asarray(margin, dtype=float)
    ax.plot(x, y, color=_BLUE, lw=2, marker="o", ms=3, label="contact length (best design)")
    h = np.asarray(hollow)
    if h.any():
        ax.plot(
            x[h],
            y[h],
            ls="none",
            marker="o",
            ms=6,
            mfc="white",
            mec=_BLUE,
            label="not certified for the whole friction range",
        )
    right.plot(x, z, color=_ORANGE, lw=1.6, ls="--", label="closure margin")
    ymax = np.nanmax(y) if np.isfinite(y).any() else 1.0
    ax.set_ylim(0, 1.15 * ymax)
    zmax = np.nanmax(z) if np.isfinite(z).any() else 1.0
    right.set_ylim(0, max(1.15 * zmax, 1e-3))
    marks = [(deg(m.theta_t), "θ_t", _GREY, ":")]
    if m.theta_f is not None:
        lo, hi = (deg(v) for v in m.theta_f)
        if hi - lo > 0.05:
            ax.axvspan(lo, hi, color="#8e44ad", alpha=0.12, lw=0)
        marks.append((0.5 * (lo + hi), "θ_f" if hi - lo <= 0.05 else "θ_f (mid)", "#8e44ad", "-."))
    marks += [(top, "θ_max", "black", "-"), (deg(m.theta_d), "θ_d of the file", "#c0392b", ":")]
    for at, name, color, style in marks:
        ax.axvline(at, color=color, lw=1.4, ls=style, label=f"{name} = {at:.1f}°")
    for g in m.gaps:  # why, in a word, where a gap is wide enough to say it
        cause = max(g.causes, key=lambda c: c.hi - c.lo)
        if cause.phase is not None and deg(g.hi - g.lo) > 0.08 * top:
            ax.text(
                0.5 * deg(g.lo + g.hi),
                0.03,
                f"no design:\n{cause.phase.value}",
                transform=ax.get_xaxis_transform(),
                ha="center",
                va="bottom",
                fontsize=8,
                color="#555555",
            )
    ax.set_xlim(0, top * 1.02)
    ax.set_xlabel(
        f"desired rotation θ_d (degrees, {'clockwise' if m.clockwise else 'counter-clockwise'})"
    )
    ax.set_ylabel("contact length of the best design", color=_BLUE)
    right.set_ylabel("form-closure margin", color=_ORANGE)
    ranges = ", ".join(
        f"{deg(i.lo):.1f}°" if deg(i.hi - i.lo) < 0.05 else f"{deg(i.lo):.1f}–{deg(i.hi):.1f}°"
        for i in m.intervals
    )
    ax.set_title(
        (title or m.name or "rotation map")
        + (f": designs for θ_d in {ranges}" if ranges else ": no θ_d has a design"),
        fontsize=10,
    )
    if not m.intervals:
        cause = max((c for g in m.gaps for c in g.causes), key=lambda c: c.hi - c.lo, default=None)
        if cause is not None:
            ax.text(
                0.5,
                0.5,
                _wrapped(f"no design at any θ_d; mostly: {cause.words}", 70),
                transform=ax.transAxes,
                ha="center",
                va="center",
                fontsize=9,
                bbox={"boxstyle": "round,pad=0.4", "fc": "white", "ec": "#adb5bd"},
            )
    handles, labels = ax.get_legend_handles_labels()
    h2, l2 = right.get_legend_handles_labels()
    if handles or h2:
        ax.legend(
            handles + h2,
            labels + l2,
            loc="upper center",
            bbox_to_anchor=(0.5, -0.13),
            ncol=3,
            fontsize=8,
            frameon=False,
        )
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def _wrapped(text: str, width: int) -> str:
    import textwrap

    return "\n".join(textwrap.wrap(text, width))
