"""Parts and instances for tests and benchmarks: regular polygons and random convex parts.

Randomness comes in through ``rng`` (a seed or a :class:`numpy.random.Generator`); the
generated instance records its seed so that it can be reproduced.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from jawopt.instance import Friction, Instance
from jawopt.mechanics.contacts import theta_t as contact_theta_t
from jawopt.part import Part
from jawopt.poses import place_on_edge, stable_poses

__all__ = ["random_convex_polygon", "random_instance", "regular_polygon"]


def regular_polygon(n: int, radius: float = 1.0) -> NDArray[np.float64]:
    """A regular n-gon with one edge on the table, (n, 2) float, counter-clockwise.

    Edge 0 runs from (0, 0) along +x.
    """
    if n < 3:
        raise ValueError(f"n: a polygon needs at least 3 sides, got {n}")
    k = np.arange(n)
    ang = -np.pi / 2 - np.pi / n + 2 * np.pi * k / n
    v = radius * np.column_stack([np.cos(ang), np.sin(ang)])
    return v - v[0]


def random_convex_polygon(
    n: int, rng: int | np.random.Generator | None = None, *, min_turn_deg: float | None = None
) -> NDArray[np.float64]:
    """A random convex polygon with exactly ``n`` vertices (Valtr's algorithm).

    P. Valtr, "Probability that n random points are in convex position", 1995: random
    x- and z-chains combined into edge vectors sorted by angle give a uniformly random
    convex polygon from the unit square's points.  Polygons with a turn below
    ``min_turn_deg`` (default a tenth of the mean turn, 36°/n) at some vertex, or a very
    short edge, are re-drawn so that benchmark parts are not nearly degenerate.

    Returns
    -------
    (n, 2) float, counter-clockwise, centred near the origin, scaled to unit size.
    """
    if n < 3:
        raise ValueError(f"n: a polygon needs at least 3 sides, got {n}")
    gen = np.random.default_rng(rng)
    if min_turn_deg is None:
        min_turn_deg = 36.0 / n
    min_turn = math.sin(math.radians(min_turn_deg))
    for _ in range(1000):
        vec = np.column_stack([_chain(gen, n), _chain(gen, n)])
        gen.shuffle(vec[:, 1])
        vec = vec[np.argsort(np.arctan2(vec[:, 1], vec[:, 0]))]
        v = np.cumsum(vec, axis=0)
        v -= v.mean(axis=0)
        v /= np.max(np.linalg.norm(v, axis=1))
        d = np.roll(v, -1, axis=0) - v
        lengths = np.linalg.norm(d, axis=1)
        u = d / lengths[:, None]
        turns = np.roll(u, 1, axis=0)[:, 0] * u[:, 1] - np.roll(u, 1, axis=0)[:, 1] * u[:, 0]
        if turns.min() > min_turn and lengths.min() > 0.02 * (2 * np.pi / n):
            return v
    raise RuntimeError(f"could not draw a well-shaped convex {n}-gon")  # pragma: no cover


def _chain(gen: np.random.Generator, n: int) -> NDArray[np.float64]:
    x = np.sort(gen.random(n))
    lo, hi = x[0], x[-1]
    inner = x[1:-1]
    side = gen.random(inner.size) < 0.5
    a = np.concatenate([[lo], inner[side], [hi]])
    b = np.concatenate([[lo], inner[~side], [hi]])
    return np.concatenate([np.diff(a), -np.diff(b)])


def random_instance(
    n: int,
    seed: int,
    *,
    size: float = 50.0,
    friction: Friction | None = None,
    epsilon: float = 0.0,
    rotation_fraction: float = 0.5,
) -> Instance:
    """A random benchmark instance on a convex n-gon, reproducible from ``seed``.

    The part rests on its most stable edge (the largest COM margin) and the desired
    rotation is ``rotation_fraction`` of the way from θ_t (the COM above the pivot) to
    θ_max, the angle at which the next edge lands (of the way from 0 to θ_max when
    θ_t ≥ θ_max).
    Vertices are rounded to 1e-6 of the unit so that the file reproduces them exactly.
    """
    v = np.round(random_convex_polygon(n, rng=seed) * size, 6)
    part = Part.from_vertices(v)
    poses = stable_poses(part)
    best = max(poses, key=lambda p: p.margin)
    placed = place_on_edge(part, best.edge)
    theta_t = contact_theta_t(placed)
    theta_max = placed.exterior_angle(0)
    if theta_t < theta_max:
        theta_d = theta_t + rotation_fraction * (theta_max - theta_t)
    else:  # the next face is unstable: the part would fall back, stay short of it
        theta_d = rotation_fraction * theta_max
    return Instance(
        vertices=tuple(map(tuple, v)),
        initial_edge=part.input_edge(best.edge)[0],
        rotation_deg=round(math.degrees(theta_d), 6),
        epsilon=epsilon,
        friction=friction if friction is not None else Friction(),
        name=f"random-{n}-gon-seed{seed}",
        description=f"random convex {n}-gon (Valtr), seed {seed}, size {size}",
        generator={"kind": "random_convex_polygon", "n": n, "seed": seed, "size": size},
    )
