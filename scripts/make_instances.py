"""Write the bundled benchmark instances into instances/ (re-run to regenerate).

The hand-made parts are in millimetres; the generated n-gons record their seed.  The
desired rotation of each hand-made part is the whole degree nearest the midpoint between
θ_t (COM above the pivot) and the angle at which the next edge lands, unless stated.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

from jawopt.generate import random_instance, regular_polygon
from jawopt.instance import Instance
from jawopt.io import save_instance
from jawopt.mechanics.contacts import theta_t as contact_theta_t
from jawopt.poses import stable_poses

OUT = Path(__file__).resolve().parent.parent / "instances"


def _midway(vertices, edge=0, com=None) -> float:
    inst = Instance(vertices=vertices, initial_edge=edge, com=com, rotation_deg=1.0)
    placed = inst.placed
    theta_t = contact_theta_t(placed)
    theta_max = placed.exterior_angle(0)
    return float(round(math.degrees(0.5 * (theta_t + theta_max))))


def _make(name, description, vertices, *, edge=0, com=None, rotation_deg=None, expected=None):
    vertices = tuple((float(x), float(z)) for x, z in vertices)
    rotation = rotation_deg if rotation_deg is not None else _midway(vertices, edge, com)
    inst = Instance(
        vertices=vertices,
        initial_edge=edge,
        com=com,
        rotation_deg=rotation,
        name=name,
        description=description,
        units="mm",
    )
    placed = inst.placed
    theta_t = math.degrees(math.pi / 2 - math.atan2(placed.com[1], placed.com[0]))
    exp = {
        "stable_edges": [
            inst.part.input_edge(p.edge)[0]
            for p in stable_poses(inst.part, start=inst.support_edge)
        ],
        "theta_t_deg": round(theta_t, 6),
    }
    exp.update(expected or {})
    return inst.replace(expected=exp)


def hand_made() -> list[Instance]:
    s = 40.0
    return [
        _make(
            "triangle-isosceles",
            "Table 1 style: isosceles triangle, apex (0.5, 1.2) on a unit base",
            [(0, 0), (s, 0), (0.5 * s, 1.2 * s)],
        ),
        _make(
            "triangle-right",
            "Table 1 style: right triangle, apex above the right end (apex angle 45°)",
            [(0, 0), (s, 0), (s, s)],
        ),
        _make(
            "triangle-obtuse",
            "Table 1's last case: obtuse apex (0.5, 0.4), inside the Thales circle: "
            "no jaw design can start the toppling",
            [(0, 0), (s, 0), (0.5 * s, 0.4 * s)],
            expected={
                "design_exists": False,
                "notes": "apex inside the Thales circle (x-1/2)^2+z^2<1/4 (docs/model.md §8)",
            },
        ),
        _make(
            "triangle-scalene",
            "scalene triangle leaning left, apex (0.25, 1.25)",
            [(0, 0), (s, 0), (0.25 * s, 1.25 * s)],
        ),
        _make(
            "triangle-equilateral",
            "equilateral triangle (on the e_2 boundary of docs/model.md §8)",
            [(0, 0), (s, 0), (0.5 * s, s * math.sqrt(3) / 2)],
        ),
        _make(
            "square",
            "40 mm square (the unit square of tests/data/vectors.md, scaled)",
            [(0, 0), (s, 0), (s, s), (0, s)],
        ),
        _make(
            "rectangle-1x2",
            "20 × 40 mm upright rectangle (1 × 2)",
            [(0, 0), (20, 0), (20, 40), (0, 40)],
        ),
        _make(
            "rectangle-2x1",
            "40 × 20 mm flat rectangle (2 × 1): no design topples it to θ_t "
            "(tests/data/vectors.md)",
            [(0, 0), (40, 0), (40, 20), (0, 20)],
        ),
        _make(
            "rectangle-1x4",
            "10 × 40 mm slender rectangle (1 × 4)",
            [(0, 0), (10, 0), (10, 40), (0, 40)],
        ),
        _make(
            "rectangle-3x2", "30 × 20 mm rectangle (3 × 2)", [(0, 0), (30, 0), (30, 20), (0, 20)]
        ),
        _make(
            "pentagon-regular",
            "regular pentagon, 20 mm circumradius",
            regular_polygon(5, 20.0).round(9),
        ),
        _make(
            "hexagon-regular",
            "regular hexagon, 20 mm circumradius",
            regular_polygon(6, 20.0).round(9),
        ),
        _make(
            "pentagon-house",
            "Table 2 style: a house-shaped pentagon",
            [(0, 0), (30, 0), (30, 25), (15, 40), (0, 25)],
        ),
        _make(
            "hexagon-irregular",
            "Table 2 style: irregular hexagon",
            [(0, 0), (35, 0), (45, 15), (38, 35), (10, 40), (-5, 18)],
        ),
        _make(
            "heptagon-irregular",
            "Table 2 style: irregular heptagon with an offset COM",
            [(0, 0), (30, 0), (42, 12), (40, 30), (24, 42), (6, 38), (-6, 20)],
            com=(14.0, 15.0),
        ),
        _make(
            "octagon-chamfered",
            "Table 2 style: a chamfered rectangle (octagon)",
            [(5, 0), (35, 0), (40, 5), (40, 25), (35, 30), (5, 30), (0, 25), (0, 5)],
            edge=0,
        ),
        _make(
            "decagon-irregular",
            "Table 2 style: irregular decagon (the applet's 10-side limit)",
            [
                (0, 0),
                (20, 0),
                (32, 4),
                (40, 14),
                (42, 27),
                (35, 38),
                (22, 44),
                (8, 42),
                (-3, 32),
                (-6, 15),
            ],
        ),
    ]


def generated() -> list[Instance]:
    return [random_instance(n, seed) for n, seed in ((16, 16), (32, 32), (64, 64))]


def main() -> int:
    OUT.mkdir(exist_ok=True)
    for inst in hand_made() + generated():
        if inst.generator is not None:
            exp = {
                "stable_edges": [
                    inst.part.input_edge(p.edge)[0]
                    for p in stable_poses(inst.part, start=inst.support_edge)
                ]
            }
            inst = inst.replace(expected=exp)
        path = OUT / f"{inst.name}.json"
        save_instance(inst, path)
        print(f"{path.name}: n = {inst.part.n}, rotation {inst.rotation_value_deg:.1f}°")
    return 0


if __name__ == "__main__":
    sys.exit(main())
