"""The module clearance (docs/model.md §5): every flush module keeps a distance from the
part over the motion, apart from the contacts the design intends."""

from __future__ import annotations

import itertools

import pytest
import shapely

from jawopt import load_instance
from jawopt.design import design_jaws
from jawopt.design.segments import JawCandidates
from jawopt.geometry.transforms import rotate_many

from ..conftest import ROOT


@pytest.fixture(scope="module")
def hexagon():
    inst = load_instance(ROOT / "instances" / "hexagon-regular.json")
    result = design_jaws(inst, top=1)
    return inst, result


def _segments(result, side, clearance):
    d, report = result.designs[0], result.report
    part, motion = report.part, d.motion
    x_final = d.x_final[0] if side < 0 else d.x_final[1]
    jaw = JawCandidates(
        part, motion, report.theta_d, result.vertex_clearance, side, x_final, 0.0, None, clearance
    )
    return jaw.refined(), x_final


@pytest.mark.parametrize("side", [-1, 1])
def test_a_larger_clearance_only_removes_heights(hexagon, side):
    _, result = hexagon
    scale = result.report.part.scale
    sets = [_segments(result, side, c * scale)[0] for c in (0.0, 0.005, 0.01, 0.02)]
    for wide, narrow in itertools.pairwise(sets):
        for s in narrow:
            assert any(
                w.edge == s.edge and w.z_lo - 1e-9 <= s.z_lo and s.z_hi <= w.z_hi + 1e-9
                for w in wide
            )
    if side > 0:  # the right jaw's modules are cut back (the left one's lie far enough)
        assert sum(s.length for s in sets[-1]) < sum(s.length for s in sets[0])


@pytest.mark.parametrize("side", [-1, 1])
def test_the_modules_keep_the_clearance_from_every_edge_but_their_own_and_its_neighbours(
    hexagon, side
):
    """The face (and its horizontal sides, a part's size toward the plate) at every motion
    sample stays at least the clearance from every part edge not exempt (shapely)."""
    _, result = hexagon
    report, d = result.report, result.designs[0]
    part, motion, n = report.part, d.motion, report.part.n
    c = 0.01 * part.scale
    segments, x_final = _segments(result, side, c)
    assert segments
    from jawopt.mechanics.contacts import edges_at

    final_edges = edges_at(part, report.theta_d)
    jaw_x = motion.x_left if side < 0 else motion.x_right
    verts = rotate_many(part.vertices, motion.thetas)
    checked = 0
    for s in segments:
        e = final_edges[s.edge]
        a, b = e.point_at_height(s.z_lo), e.point_at_height(s.z_hi)
        exempt = {s.edge, (s.edge + 1) % n, (s.edge - 1) % n}
        back = side * part.scale  # toward the plate
        for x_jaw, v in zip(jaw_x, verts, strict=True):
            shift = x_jaw - x_final
            lo, hi = (a[0] + shift, a[1]), (b[0] + shift, b[1])
            module = shapely.Polygon([lo, hi, (hi[0] + back, hi[1]), (lo[0] + back, lo[1])])
            for k in set(range(n)) - exempt:
                edge = shapely.LineString([v[k], v[(k + 1) % n]])
                assert module.distance(edge) >= c * (1 - 1e-6), (s, k)
                checked += 1
    assert checked > 100
