"""Plots of the geometric functions (matplotlib, imported lazily, Agg backend)."""

from __future__ import annotations

import math
import os

import numpy as np

from jawopt.mechanics.analysis import ToppleReport, geometric_functions
from jawopt.mechanics.contacts import edge_at
from jawopt.mechanics.feasible import PairFeasibility

__all__ = ["plot_geometric_functions", "plot_tip_intervals"]


def plot_geometric_functions(
    report: ToppleReport,
    pair: PairFeasibility,
    path: str | os.PathLike[str],
    *,
    mu_s_max: float,
    mu_t_min: float,
    mu_t_max: float,
    epsilon: float = 0.0,
    samples: int = 121,
    title: str = "",
    tips: tuple[float, float, float] | None = None,
) -> None:
    """Draw H_j(θ) and J_j(θ) against θ with the chosen tip heights, like the paper's figures.

    ``tips`` = (z_A′, z_A, tolerance) draws a design's tips instead of the pair's best.

    The curves are drawn at the chosen z_A′ (the best sample, or the lowest candidate)
    over [0, θ_end]; the band between the lowest and highest usable heights of e_j is
    shaded, and θ_t, θ_f and the chosen z_A are marked.  H_j is +∞ where no height rolls
    and J_j −∞ where no wedge exists; neither is drawn there, and when J_j is −∞ over the
    whole motion the plot says so in words in place of a legend entry for a curve that
    is not there.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    best = tips if tips is not None else pair.best()
    sample = None
    if best is not None:
        sample = next((s for s in pair.samples if s.z_ap == best[0]), None)
    elif pair.samples:
        sample = pair.samples[0]
    z_ap = best[0] if best else (pair.z_ap_candidates.lo if not pair.z_ap_candidates.empty else 0.0)
    th_end = sample.theta_end if sample else report.theta_d
    th_f = sample.theta_f if sample else None
    thetas = np.linspace(0.0, th_end, samples)
    h, j = geometric_functions(
        report.part,
        pair.i,
        pair.j,
        thetas,
        z_ap,
        mu_s_max=mu_s_max,
        mu_t_min=mu_t_min,
        mu_t_max=mu_t_max,
    )
    lo, hi = np.array([edge_at(report.part, pair.j, float(t)).heights(epsilon) for t in thetas]).T
    deg = np.degrees(thetas)
    fig, ax = plt.subplots(figsize=(7.5, 4.6), dpi=120)
    ax.fill_between(
        deg, np.maximum(lo, 0), hi, color="#dfe8f3", label=f"e_{report.label(pair.j)} (ε clearance)"
    )
    ax.plot(
        deg,
        np.where(np.isfinite(h), h, np.nan),
        color="#c0392b",
        lw=2,
        label="rolling function H_j(θ)",
    )
    # J_j = −inf where no wedge exists at any height of e_j: nothing to draw there.  A
    # curve with no finite point would be an empty line with a legend entry, so the plot
    # says so in words instead (the hexagon's tip pair, e.g., never wedges).
    j_drawn = np.isfinite(j)
    if j_drawn.any():
        ax.plot(
            deg,
            np.where(j_drawn, j, np.nan),
            color="#2c3e50",
            lw=2,
            ls="--",
            label="jamming function J_j(θ)"
            + ("" if j_drawn.all() else " (−∞ where not drawn: no wedge)"),
        )
    else:
        ax.text(
            0.01,
            0.02,
            f"jamming function J_j(θ) = −∞ over the whole motion: no wedge on "
            f"e_{report.label(pair.j)} at any height",
            transform=ax.transAxes,
            ha="left",
            va="bottom",
            fontsize=8,
            color="#2c3e50",
            bbox={"boxstyle": "round,pad=0.3", "fc": "white", "ec": "#adb5bd", "alpha": 0.9},
        )
    if best:
        ax.axhline(best[1], color="#27ae60", lw=1.5, label=f"z_A = {best[1]:.4g} ± {best[2]:.3g}")
    ax.axvline(math.degrees(report.theta_t), color="#7f8c8d", lw=1, ls=":")
    ax.text(math.degrees(report.theta_t), ax.get_ylim()[1], " θ_t", va="top", color="#7f8c8d")
    if th_f is not None and th_f <= th_end + 1e-12:
        ax.axvline(math.degrees(th_f), color="#8e44ad", lw=1, ls=":")
        ax.text(math.degrees(th_f), ax.get_ylim()[0], " θ_f", va="bottom", color="#8e44ad")
    ax.set_xlabel("rotation θ (degrees)")
    ax.set_ylabel("height of the toppling tip z_A")
    ax.set_title(
        title
        or (f"A′ on e_{report.label(pair.i)} at z_A′ = {z_ap:.4g}, A on e_{report.label(pair.j)}")
    )
    ax.legend(loc="best", fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def plot_tip_intervals(
    report: ToppleReport,
    pair: PairFeasibility,
    path: str | os.PathLike[str],
    *,
    z_ap: float,
    mu_s_max: float,
    mu_t_min: float,
    mu_t_max: float,
    epsilon: float = 0.0,
    samples: int = 91,
    z_a: float | None = None,
) -> None:
    """The feasible toppling-tip heights at each θ for one pushing-tip height: per angle,
    the usable part of e_j that lies in the rolling set at every sampled jaw friction and
    outside the wedge and pinch sets (the sets the analysis intersects over θ).  Their
    intersection over the driven phase — the design's feasible span — is shaded across."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from jawopt.mechanics.feasible import feasible_sets_at

    sample = min(pair.samples, key=lambda s: abs(s.z_ap - z_ap)) if pair.samples else None
    th_end = sample.theta_end if sample else report.theta_d
    thetas = np.linspace(0.0, max(th_end - 1e-6, 0.0), samples)
    sets = feasible_sets_at(
        report.part,
        pair.i,
        pair.j,
        thetas,
        z_ap,
        epsilon=epsilon,
        mu_s_max=mu_s_max,
        mu_t_min=mu_t_min,
        mu_t_max=mu_t_max,
    )
    fig, ax = plt.subplots(figsize=(7.5, 4.6), dpi=120)
    deg = np.degrees(thetas)
    width = (deg[1] - deg[0]) * 0.8 if len(deg) > 1 else 1.0
    bars = "feasible z_A at this θ"
    for k, f in enumerate(sets):
        for a, b in f:
            ax.add_patch(
                plt.Rectangle(
                    (deg[k] - width / 2, a),
                    width,
                    max(b - a, 1e-9),
                    color="#a9c8ea",
                    lw=0,
                    zorder=1,
                    label=bars,
                )
            )
            bars = "_bars"  # one legend entry for them all
    if sample is not None:
        # the span over the whole motion, over the bars: filled, hatched, edged, labelled
        for n, (a, b) in enumerate(sample.z_a):
            words = "feasible over the whole motion: z_A ∈" if n == 0 else "and"
            ax.add_patch(
                plt.Rectangle(
                    (deg[0] - width, a),
                    deg[-1] - deg[0] + 2 * width,
                    b - a,
                    fc=(0.153, 0.682, 0.376, 0.35),  # #27ae60, a third opaque
                    ec="#1e7b45",
                    lw=0,
                    hatch="//",
                    zorder=2,
                    gid="band",
                    label=f"{words} [{a:.4g}, {b:.4g}]",
                )
            )
            for edge in (a, b):
                ax.axhline(edge, color="#1e7b45", lw=1.2, zorder=3)
    if z_a is not None:
        ax.axhline(
            z_a, color="#c0392b", lw=1.5, ls="--", zorder=4, label=f"the design's z_A = {z_a:.4g}"
        )
    ax.legend(loc="best", fontsize=8, framealpha=0.95)
    ax.set_xlim(deg[0] - width, deg[-1] + width)
    ax.autoscale(axis="y")
    ax.set_xlabel("rotation θ (degrees)")
    ax.set_ylabel("feasible height of the toppling tip z_A")
    ax.set_title(
        f"A′ on e_{report.label(pair.i)} at z_A′ = {z_ap:.4g}, A on e_{report.label(pair.j)}: "
        "feasible z_A per angle (blue), over the whole motion (green)",
        fontsize=9,
    )
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
