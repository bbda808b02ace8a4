"""Plots of the geometric functions (matplotlib, imported lazily, Agg backend)."""

from __future__ import annotations

import math
import os

import numpy as np

from jawopt.mechanics.analysis import ToppleReport, geometric_functions
from jawopt.mechanics.contacts import edge_at
from jawopt.mechanics.feasible import PairFeasibility

__all__ = ["plot_geometric_functions"]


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
) -> None:
    """Draw H_j(θ) and J_j(θ) against θ with the chosen tip heights, like the paper's figures.

    The curves are drawn at the chosen z_A′ (the best sample, or the lowest candidate)
    over [0, θ_end]; the band between the lowest and highest usable heights of e_j is
    shaded, and θ_t, θ_f and the chosen z_A are marked.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    best = pair.best()
    sample = None
    if best is not None:
        sample = next(s for s in pair.samples if s.z_ap == best[0])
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
    ax.plot(
        deg,
        np.where(np.isfinite(j), j, np.nan),
        color="#2c3e50",
        lw=2,
        ls="--",
        label="jamming function J_j(θ)",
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
