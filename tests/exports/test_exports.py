"""Every exported file read back and checked against the design's geometry."""

from __future__ import annotations

import json
import math
import subprocess
import sys
import xml.etree.ElementTree as ET

import ezdxf
import numpy as np
import pytest
import shapely
import trimesh
from PIL import Image
from shapely.geometry import Polygon

from jawopt import load_instance
from jawopt.design import design_jaws
from jawopt.exports import jaw_solids, write_dxf, write_stl
from jawopt.exports.cad import jaw_mesh
from jawopt.exports.drawing import render, render_gif, render_strip

from ..conftest import ROOT


@pytest.fixture(scope="module", params=["pentagon-regular", "hexagon-regular"])
def solved(request):
    inst = load_instance(ROOT / "instances" / f"{request.param}.json")
    return inst, design_jaws(inst, top=2)


def _part_at_final(result):
    """The part at θ_d in the user's frame (what the jaws hold)."""
    part, th = result.report.part, result.report.theta_d
    c, s = math.cos(th), math.sin(th)
    v = part.vertices @ np.array([[c, s], [-s, c]])
    if result.report.mirrored:
        v[:, 0] = part.vertices[1][0] - v[:, 0]
    return Polygon(v)


def test_flush_faces_lie_on_the_part_and_modules_stay_outside(solved):
    _, result = solved
    held = _part_at_final(result)
    for jaw in jaw_solids(result):
        for poly, m in jaw.modules:
            # never inside the part (beyond round-off of the 1e-9 scene coordinates)
            assert poly.intersection(held).area <= 1e-8 * held.area
            if m.shape.kind == "flush":
                for p in m.face:
                    assert (
                        held.exterior.distance(shapely.Point(p)) < 1e-6 * result.report.part.scale
                    )
        assert jaw.profile.geom_type == "Polygon" and jaw.profile.is_valid


def test_dxf_round_trip(solved, tmp_path):
    inst, result = solved
    path = tmp_path / "d.dxf"
    count = write_dxf(result, path, instance_name=inst.name, units=inst.units, made="2026-12-13")
    doc = ezdxf.readfile(path)
    msp = doc.modelspace()
    assert len(msp) == count
    assert doc.header["$INSUNITS"] == 4  # millimetres
    left, right = jaw_solids(result)
    expected = 2 + 2 + len(left.modules) + len(right.modules) + 1
    assert count == expected
    layers = {e.dxf.layer for e in msp}
    assert layers == {"JAW_L", "JAW_R", "PLATE_L", "PLATE_R", "MODULES_L", "MODULES_R", "TITLE"}
    for jaw in (left, right):
        (poly,) = [e for e in msp if e.dxf.layer == f"JAW_{jaw.side}"]
        assert poly.closed
        pts = np.array([(x, y) for x, y, *_ in poly.get_points()])
        ref = np.asarray(jaw.profile.exterior.coords)[:-1]
        assert pts == pytest.approx(ref, abs=1e-9)
        assert Polygon(pts).bounds == pytest.approx(jaw.profile.bounds, abs=1e-9)
        mods = [e for e in msp if e.dxf.layer == f"MODULES_{jaw.side}"]
        assert len(mods) == len(jaw.modules) and all(m.closed for m in mods)
    (title,) = [e for e in msp if e.dxf.layer == "TITLE"]
    assert inst.name in title.dxf.text and "2026-12-13" in title.dxf.text


def test_stl_is_watertight_outward_and_matches_the_profile(solved, tmp_path):
    _, result = solved
    t = 7.5
    files = write_stl(result, tmp_path / "j.stl", thickness=t, separate=True)
    assert [f.name for f in files] == ["j-L.stl", "j-R.stl"]
    for jaw, f in zip(jaw_solids(result), files, strict=True):
        mesh = trimesh.load(f)
        assert mesh.is_watertight and mesh.is_winding_consistent
        # STL stores float32: compare to its precision
        assert mesh.volume == pytest.approx(jaw.profile.area * t, rel=1e-5)  # > 0: outward
        (x0, y0, z0), (x1, y1, z1) = mesh.bounds
        bx0, bz0, bx1, bz1 = jaw.profile.bounds
        assert (x0, z0, x1, z1) == pytest.approx((bx0, bz0, bx1, bz1), abs=1e-5)
        assert (y0, y1) == pytest.approx((0.0, t), abs=1e-6)
    both = write_stl(result, tmp_path / "both.stl", thickness=t)
    assert trimesh.load(both[0]).body_count == 2


def test_jaw_mesh_rejects_a_bad_thickness(solved):
    _, result = solved
    with pytest.raises(ValueError, match="thickness"):
        jaw_mesh(jaw_solids(result)[0], 0.0)


@pytest.mark.slow
def test_pictures_are_written_and_readable(solved, tmp_path):
    _, result = solved
    render(result, tmp_path / "a.svg")
    root = ET.parse(tmp_path / "a.svg").getroot()
    assert root.tag.endswith("svg") and len(list(root.iter())) > 50
    render(result, tmp_path / "a.png", theta_deg=0.0)
    render_strip(result, tmp_path / "s.png", frames=5)
    render_gif(result, tmp_path / "m.gif", frames=8)
    with Image.open(tmp_path / "a.png") as a, Image.open(tmp_path / "s.png") as b:
        assert a.size[0] > 600 and b.size[0] > 1000
    with Image.open(tmp_path / "m.gif") as g:
        assert g.n_frames >= 5


def test_mirrored_instance_exports_the_mirror_image():
    inst = load_instance(ROOT / "instances" / "pentagon-regular.json")
    base = design_jaws(inst, top=1)
    v = np.array(inst.vertices) * (-1.0, 1.0)
    mirrored = design_jaws(
        inst.replace(vertices=tuple(map(tuple, v)), rotation_deg=-inst.rotation_deg), top=1
    )
    assert mirrored.report.mirrored
    (bl, br), (ml, mr) = jaw_solids(base), jaw_solids(mirrored)
    length = float(base.report.part.vertices[1][0])
    # the mirror image about the support edge's midpoint: x -> L - x, and L and R swap
    flip = lambda g: shapely.transform(g, lambda p: np.column_stack([length - p[:, 0], p[:, 1]]))  # noqa: E731
    assert shapely.symmetric_difference(flip(bl.profile), mr.profile).area < 1e-6
    assert shapely.symmetric_difference(flip(br.profile), ml.profile).area < 1e-6


@pytest.mark.slow
def test_cli_export_writes_every_format(tmp_path):
    inst = ROOT / "instances" / "hexagon-regular.json"
    out = subprocess.run(
        [
            sys.executable,
            "-m",
            "jawopt",
            "export",
            str(inst),
            "--dxf",
            str(tmp_path / "s.dxf"),
            "--stl",
            str(tmp_path / "s.stl"),
            "--svg",
            str(tmp_path / "s.svg"),
            "--json",
            str(tmp_path / "s.json"),
        ],
        capture_output=True,
        text=True,
        check=True,
    )
    assert out.stdout.count("wrote") == 4
    assert json.loads((tmp_path / "s.json").read_text())["format"] == "jawopt-design-result"
    assert ezdxf.readfile(tmp_path / "s.dxf").modelspace()
    bad = subprocess.run(
        [sys.executable, "-m", "jawopt", "export", str(inst), "--dxf", str(tmp_path / "s.txt")],
        capture_output=True,
        text=True,
    )
    assert bad.returncode == 2 and "expected a .dxf file name" in bad.stderr
    assert "Traceback" not in bad.stderr


def test_regression_dxf_carried_the_time_of_writing_and_random_guids(solved):
    """ezdxf stamps $TDCREATE/$TDUPDATE and random GUIDs into every file, so the same
    design never gave the same bytes (found by the web cache test)."""
    import io

    _, result = solved
    texts = []
    for _ in range(2):
        buf = io.StringIO()
        write_dxf(result, buf, instance_name="x")
        texts.append(buf.getvalue())
    assert texts[0] == texts[1]
    assert not ezdxf.options.write_fixed_meta_data_for_testing  # the option is restored
    assert "$TDCREATE\n 40\n2451545.0\n" in texts[0]  # ezdxf's fixed date, 2000-01-01
    assert "{00000000-0000-0000-0000-000000000000}" in texts[0]  # constant GUIDs


def test_regression_stl_header_carried_the_time_of_writing(solved):
    import io

    _, result = solved
    files = []
    for _ in range(2):
        buf = io.BytesIO()
        write_stl(result, buf)
        files.append(buf.getvalue())
    assert files[0] == files[1]
    assert files[0][:80] == b"jawopt jaws: jaws.stl".ljust(80)


@pytest.mark.parametrize("fmt", ["svg", "pdf", "png"])
def test_regression_drawings_carried_the_time_of_writing(solved, fmt):
    """matplotlib writes the date into SVG/PDF metadata and salts SVG ids at random."""
    import io

    _, result = solved
    files = []
    for _ in range(2):
        buf = io.BytesIO()
        render(result, buf, fmt=fmt)
        files.append(buf.getvalue())
    assert files[0] == files[1]
