"""Pictures of a design (matplotlib): one frame, a strip of the motion, an animated GIF.

Drawn from :func:`jawopt.design.scene.design_scene` — the same geometry the web page
draws — in the user's frame (mirrored back for a clockwise rotation), pivot P at the
origin.  Each module is labelled with its dimensions: heights z_lo–z_hi, the face's angle
from the vertical, and its protrusion from the plate.
"""

from __future__ import annotations

import math
import os

import numpy as np

from jawopt.design.engine import DesignResult
from jawopt.design.scene import DesignScene, Frame, design_scene, part_scene, plate_thickness
from jawopt.geometry.transforms import rotation_matrix

__all__ = ["draw_frame", "frame_at", "render", "render_gif", "render_strip", "spread_labels"]

_FLUSH = ("#8fb8ff", "#1c4fa8")
_TIP = ("#ffd8a8", "#d9480f")


def frame_at(scene: DesignScene, theta_deg: float | None) -> Frame:
    """The jaws' positions at θ (degrees) over the toppling and fall, or the final grasp
    when ``theta_deg`` is None; θ = 0 gives the moment the pushing tip first touches."""
    if theta_deg is None:
        return scene.final_frame()
    motion = scene.motion_frames
    th = np.array([f.theta_deg for f in motion])
    if not th[0] - 1e-9 <= theta_deg <= th[-1] + 1e-9:
        raise ValueError(
            f"theta-deg: expected an angle in [{th[0]:g}, {th[-1]:g}]° (the motion), got "
            f"{theta_deg:g}"
        )
    k = int(np.clip(np.searchsorted(th, theta_deg), 1, len(th) - 1))
    a = 0.0 if th[k] == th[k - 1] else (theta_deg - th[k - 1]) / (th[k] - th[k - 1])
    left = (1 - a) * motion[k - 1].left + a * motion[k].left
    right = (1 - a) * motion[k - 1].right + a * motion[k].right
    phase = motion[k].phase if a > 0.5 else motion[k - 1].phase
    return Frame(theta_deg, left, right, phase, of_motion=True)


def _rot(points, deg):
    return np.asarray(points, dtype=float) @ rotation_matrix(math.radians(deg)).T


def draw_frame(
    ax,
    result: DesignResult,
    k: int,
    frame: Frame | None = None,
    *,
    dims: bool = True,
    title: str | None = None,
    scene: DesignScene | None = None,
) -> list[list]:
    """Draw design ``k`` at one frame (default: the final grasp) on a matplotlib axes.

    With ``dims``, each module carries a label (its name, heights, face angle and
    protrusion); the labels of a jaw are spread apart where modules lie close together
    (:func:`spread_labels`).  Returns those labels, one list per jaw (empty without
    ``dims``), for a caller that changes the layout afterwards to spread them again.
    """
    from matplotlib.patches import FancyArrowPatch, Polygon

    scene = scene or design_scene(result, k)
    part = part_scene(result)
    frame = frame or frame_at(scene, None)
    mirrored = part.mirrored
    length = part.vertices[1][0]
    user = (lambda x: length - x) if mirrored else (lambda x: x)

    def pts(p):
        p = np.asarray(p, dtype=float)
        return np.column_stack([user(p[:, 0]), p[:, 1]])

    scale = part.scale
    th = frame.theta_deg
    ax.add_patch(
        Polygon(
            pts(part.vertices),
            closed=True,
            fill=True,
            fc="#f1f3f5",
            ec="#adb5bd",
            ls="--",
            lw=0.8,
            zorder=1,
        )
    )
    turned = pts(_rot(part.vertices, th))
    ax.add_patch(Polygon(turned, closed=True, fc="#dbe9ff", ec="#1f6feb", lw=1.4, zorder=3))
    com = pts(_rot([part.com], th))[0]
    ax.plot(*com, marker="o", color="#1d2733", ms=4, zorder=4)
    thick = plate_thickness(scale)
    all_x = list(turned[:, 0])
    labels: dict[str, list] = {}  # the module labels of each jaw, bottom to top
    for side, jaw, at in (("L", scene.left, frame.left), ("R", scene.right, frame.right)):
        sign = jaw.back
        x0 = at + jaw.plate
        plate = pts(jaw.plate_outline(scene.top, thick, at=at))
        ax.add_patch(Polygon(plate, closed=True, fc="#cfd6de", ec="#6b7785", lw=0.8, zorder=2))
        all_x += list(plate[:, 0])
        for n, m in enumerate(jaw.modules):
            poly = pts([(x + at, z) for x, z in m.polygon])
            fc, ec = _TIP if m.kind == "tip" else _FLUSH
            ax.add_patch(Polygon(poly, closed=True, fc=fc, ec=ec, lw=0.9, zorder=2))
            if dims:
                # the trapezoid: plate-bottom, face-bottom, face-top, plate-top
                (px, zlo), (fx_lo, _), (fx_hi, zhi) = m.polygon[:3]
                protrusion = max(abs(fx_lo - px), abs(fx_hi - px))
                angle = math.degrees(math.atan2(fx_hi - fx_lo, zhi - zlo)) if zhi > zlo else 0.0
                angle = round(angle, 1) or 0.0  # no "-0.0°"
                label = f"{side}{n + 1} z {zlo:.4g}–{zhi:.4g}\n{angle:+.1f}° · {protrusion:.3g}"
                lx = user(x0 + sign * thick) + (sign if not mirrored else -sign) * 0.05 * scale
                ann = ax.annotate(
                    label,
                    xy=(float(np.mean(poly[:, 0])), 0.5 * (zlo + zhi)),
                    xytext=(lx, 0.5 * (zlo + zhi)),
                    fontsize=6.5,
                    ha="left" if (sign > 0) != mirrored else "right",
                    va="center",
                    color=ec,
                    arrowprops={"arrowstyle": "-", "color": ec, "lw": 0.5},
                    zorder=6,
                )
                labels.setdefault(side, []).append(ann)
        tip = pts([(at + jaw.tip[0], jaw.tip[1])])[0]
        direction = (1.0 if side == "L" else -1.0) * (-1.0 if mirrored else 1.0)
        ax.add_patch(
            FancyArrowPatch(
                (tip[0] - direction * 0.18 * scale, tip[1]),
                tuple(tip),
                arrowstyle="-|>",
                mutation_scale=9,
                color="#d9480f",
                lw=1.3,
                zorder=5,
            )
        )
    lo, hi = min(all_x), max(all_x)
    pad = 0.45 * scale if dims else 0.1 * scale
    ax.plot([lo - pad, hi + pad], [0, 0], color="#4a5563", lw=1.2, zorder=2)
    ax.set_xlim(lo - pad, hi + pad)
    ax.set_ylim(-0.08 * scale, scene.top * 1.05)
    ax.set_aspect("equal")
    ax.set_xlabel("x")
    ax.set_ylabel("z")
    ax.tick_params(labelsize=7)
    ax.set_title(title or f"design {k + 1}: θ = {th:.4g}° ({frame.phase})", fontsize=9)
    placed = [column for column in labels.values() if column]
    spread_labels(ax, placed)
    return placed


def spread_labels(ax, columns: list[list], *, gap_pt: float = 1.5) -> None:
    """Move each column of labels (annotations of one jaw, one x, bottom to top) apart
    vertically so that no two overlap, each as near its module's height as it can be.

    The labels' heights are measured in the axes' current layout; call it again after the
    figure's layout changes (``render`` does, after ``tight_layout``).  Overlapping
    neighbours are merged into a block centred on the mean of their modules' heights
    (the usual 1-D label placement), blocks merged until none overlap, none below the
    table line z = 0; ``gap_pt`` points are kept between two labels.
    """
    if not columns:
        return
    fig = ax.figure
    renderer = fig.canvas.get_renderer()
    ax.apply_aspect()
    box = ax.get_window_extent(renderer)
    y0, y1 = ax.get_ylim()
    per_px = (y1 - y0) / box.height if box.height > 0 else 0.0
    gap = gap_pt * fig.dpi / 72.0 * per_px
    for column in columns:
        want = [float(a.xy[1]) for a in column]
        size = [a.get_window_extent(renderer).height * per_px + gap for a in column]
        order = sorted(range(len(column)), key=lambda n: want[n])
        # blocks of neighbouring labels: [their indices, bottom to top; their centre]
        blocks: list[list] = []
        for n in order:
            blocks.append([[n], want[n]])
            while len(blocks) > 1:
                (lo_ns, lo_c), (hi_ns, hi_c) = blocks[-2], blocks[-1]
                lo_top = lo_c + sum(size[m] for m in lo_ns) / 2
                hi_bottom = hi_c - sum(size[m] for m in hi_ns) / 2
                if lo_top <= hi_bottom:
                    break
                ns = lo_ns + hi_ns
                blocks[-2:] = [[ns, sum(want[m] for m in ns) / len(ns)]]
        y = max(min(y0, y1), 0.0)  # no label below the table (z = 0) or the axes
        for ns, centre in blocks:
            y = max(y, centre - sum(size[m] for m in ns) / 2)
            for m in ns:
                column[m].set_position((column[m].get_position()[0], y + size[m] / 2))
                y += size[m]


def render(
    result: DesignResult,
    path,
    *,
    design: int = 0,
    theta_deg: float | None = None,
    dims: bool = True,
    fmt: str | None = None,
) -> None:
    """One picture of a design: SVG or PNG by the file's suffix (``path`` a file name), or
    ``fmt`` into a binary stream."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    _check(result, design)
    scene = design_scene(result, design)
    fig, ax = plt.subplots(figsize=(8, 5.5))
    labels = draw_frame(
        ax,
        result,
        design,
        frame_at(scene, theta_deg),
        dims=dims,
        scene=scene,
        title=_title(result, design, theta_deg),
    )
    fig.tight_layout()
    spread_labels(ax, labels)  # the axes moved: their heights in data units changed
    _save(fig, path if hasattr(path, "write") else os.fspath(path), dpi=160, fmt=fmt)
    plt.close(fig)


def _save(fig, target, *, dpi: int, fmt: str | None = None) -> None:
    """Save without the time of writing or random ids (matplotlib puts a date into SVG and
    PDF metadata and salts SVG ids at random): the same design gives the same bytes."""
    import matplotlib

    kind = fmt or os.path.splitext(str(target))[1].lstrip(".").lower()
    metadata = {"Date": None} if kind in ("svg", "pdf") else None
    if kind == "pdf":
        metadata = {"CreationDate": None, "ModDate": None}
    with matplotlib.rc_context({"svg.hashsalt": "jawopt"}):
        fig.savefig(target, dpi=dpi, format=fmt, metadata=metadata)


def render_strip(
    result: DesignResult, path: str | os.PathLike[str], *, design: int = 0, frames: int = 6
) -> None:
    """A strip of ``frames`` pictures over the motion, from θ = 0 to the final grasp."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    _check(result, design)
    if frames < 2:
        raise ValueError(f"frames: expected at least 2, got {frames}")
    scene = design_scene(result, design)
    motion = scene.motion_frames
    angles = np.linspace(motion[0].theta_deg, motion[-1].theta_deg, frames - 1)
    cols = min(frames, 4)
    rows = math.ceil(frames / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(3.2 * cols, 2.8 * rows), squeeze=False)
    for ax, th in zip(axes.flat, [*angles, None], strict=False):
        frame = frame_at(scene, th)
        draw_frame(
            ax,
            result,
            design,
            frame,
            dims=False,
            scene=scene,
            title=f"θ = {frame.theta_deg:.4g}° · {frame.phase}",
        )
    for ax in list(axes.flat)[frames:]:
        ax.axis("off")
    fig.suptitle(_title(result, design, None, when=f"the motion in {frames} pictures"), fontsize=10)
    fig.tight_layout()
    _save(fig, os.fspath(path), dpi=130)
    plt.close(fig)


def render_gif(
    result: DesignResult, path: str | os.PathLike[str], *, design: int = 0, frames: int = 40
) -> None:
    """An animated GIF of the approach, toppling, fall and final closing."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.animation import FuncAnimation, PillowWriter

    _check(result, design)
    scene = design_scene(result, design)
    seq = scene.frames
    idx = np.unique(np.linspace(0, len(seq) - 1, max(2, frames)).round().astype(int))
    fig, ax = plt.subplots(figsize=(6, 4))

    def show(i):
        ax.clear()
        draw_frame(ax, result, design, seq[int(i)], dims=False, scene=scene)

    anim = FuncAnimation(fig, show, frames=idx, interval=80)
    anim.save(os.fspath(path), writer=PillowWriter(fps=12))
    plt.close(fig)


def _check(result: DesignResult, design: int) -> None:
    if not result.designs:
        raise ValueError("no design to draw: " + result.diagnosis())
    if not 0 <= design < len(result.designs):
        raise ValueError(
            f"design: expected a rank from 1 to {len(result.designs)}, got {design + 1}"
        )


def _title(
    result: DesignResult, k: int, theta_deg: float | None, *, when: str | None = None
) -> str:
    d = result.designs[k]
    if when is None:
        when = "final grasp" if theta_deg is None else f"θ = {theta_deg:g}°"
    return (
        f"design {k + 1}: contact {d.objective:.4g}, closure margin {d.closure.margin:.3g}, "
        f"A′ e_{d.pair[0]} z {d.z_ap:.4g}, A e_{d.pair[1]} z {d.z_a:.4g} ± "
        f"{d.tolerance:.3g} — {when}"
    )
