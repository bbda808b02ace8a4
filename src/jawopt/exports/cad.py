"""DXF profiles (ezdxf) and STL solids (numpy-stl) of a design's jaws, for making them.

Both use :func:`jawopt.exports.geometry.jaw_solids`: the user's frame at the final grasp
(pivot P at the origin, z up), in the instance's units.
"""

from __future__ import annotations

import contextlib
import itertools
import os
from pathlib import Path

import numpy as np
import shapely

from jawopt.design.engine import DesignResult
from jawopt.exports.geometry import JawSolid, jaw_solids

__all__ = ["jaw_mesh", "write_dxf", "write_stl"]

_INSUNITS = {"in": 1, "ft": 2, "mm": 4, "cm": 5, "m": 6, "um": 13, "µm": 13}


def write_dxf(
    result: DesignResult,
    path: str | os.PathLike[str],
    *,
    design: int = 0,
    instance_name: str = "",
    units: str = "mm",
    made: str | None = None,
    plate_thickness: float | None = None,
) -> int:
    """Write design ``design`` (0 = best) as a DXF drawing; returns the entity count.

    Layers: ``JAW_L`` / ``JAW_R`` (each jaw's profile, plate and modules united, one closed
    polyline), ``PLATE_L`` / ``PLATE_R``, ``MODULES_L`` / ``MODULES_R`` (each module's
    trapezoid, closed), ``TITLE`` (a text: instance, design rank, units and — only when the
    caller passes ``made`` — the date of making).  The same design gives the same bytes
    (no time stamps or random GUIDs in the header).
    """

    if not result.designs:
        raise ValueError("no design to export: " + result.diagnosis())
    left, right = jaw_solids(result, design, plate_thickness=plate_thickness)
    with _fixed_metadata():
        return _write_dxf(result, path, design, instance_name, units, made, left, right)


@contextlib.contextmanager
def _fixed_metadata():
    """Reproducible files: ezdxf stamps the time of creating and writing ($TDCREATE,
    $TDUPDATE, its own markers) and random GUIDs into the header, so the same design would
    never give the same bytes; its fixed metadata (2000-01-01, constant GUIDs) is written
    instead — the date of making, when given, is in the title."""
    import ezdxf

    before = ezdxf.options.write_fixed_meta_data_for_testing
    ezdxf.options.write_fixed_meta_data_for_testing = True
    try:
        yield
    finally:
        ezdxf.options.write_fixed_meta_data_for_testing = before


def _write_dxf(result, path, design, instance_name, units, made, left, right) -> int:
    import ezdxf

    doc = ezdxf.new("R2010")
    doc.header["$INSUNITS"] = _INSUNITS.get(units, 0)
    msp = doc.modelspace()
    for name, colour in (
        ("JAW_L", 5),
        ("JAW_R", 1),
        ("PLATE_L", 8),
        ("PLATE_R", 8),
        ("MODULES_L", 4),
        ("MODULES_R", 6),
        ("TITLE", 7),
    ):
        doc.layers.add(name, color=colour)
    for jaw in (left, right):
        s = jaw.side
        msp.add_lwpolyline(_ring(jaw.profile), close=True, dxfattribs={"layer": f"JAW_{s}"})
        msp.add_lwpolyline(_ring(jaw.plate), close=True, dxfattribs={"layer": f"PLATE_{s}"})
        for poly, _ in jaw.modules:
            msp.add_lwpolyline(_ring(poly), close=True, dxfattribs={"layer": f"MODULES_{s}"})
    lo_x = min(left.profile.bounds[0], right.profile.bounds[0])
    height = max(left.profile.bounds[3], right.profile.bounds[3])
    title = f"jawopt design {design + 1} of {instance_name or 'instance'} ({units})"
    if made:
        title += f", made {made}"
    msp.add_text(
        title, height=0.04 * height, dxfattribs={"layer": "TITLE", "insert": (lo_x, -0.1 * height)}
    )
    if hasattr(path, "write"):  # a text stream (the web API writes nothing to disk)
        doc.write(path)
    else:
        doc.saveas(os.fspath(path))
    return len(msp)


def _ring(poly) -> list[tuple[float, float]]:
    pts = list(poly.exterior.coords)[:-1]
    return [(float(x), float(z)) for x, z in pts]


def jaw_mesh(jaw: JawSolid, thickness: float) -> np.ndarray:
    """The jaw's profile extruded along y from 0 to ``thickness``: (F, 3, 3) triangles,
    counter-clockwise seen from outside (outward normals)."""
    if not (np.isfinite(thickness) and thickness > 0):
        raise ValueError(f"thickness: expected a length > 0, got {thickness!r}")
    poly = shapely.orient_polygons(jaw.profile)  # exterior CCW, holes CW
    tris = [
        np.asarray(t.exterior.coords)[:3]
        for t in shapely.constrained_delaunay_triangles(poly).geoms
        if t.area > 0
    ]
    faces = []
    for t in tris:
        a, b, c = t
        if (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]) < 0:
            b, c = c, b  # counter-clockwise in (x, z)
        # in (x, y, z) a counter-clockwise (x, z) triangle faces −y: the cap at y = 0
        faces.append([(a[0], 0.0, a[1]), (b[0], 0.0, b[1]), (c[0], 0.0, c[1])])
        faces.append([(a[0], thickness, a[1]), (c[0], thickness, c[1]), (b[0], thickness, b[1])])
    for ring in (poly.exterior, *poly.interiors):
        pts = np.asarray(ring.coords)
        for p, q in itertools.pairwise(pts):
            p0, q0 = (p[0], 0.0, p[1]), (q[0], 0.0, q[1])
            p1, q1 = (p[0], thickness, p[1]), (q[0], thickness, q[1])
            faces.append([p0, q1, q0])
            faces.append([p0, p1, q1])
    return np.asarray(faces, dtype=float)


def write_stl(
    result: DesignResult,
    path: str | os.PathLike[str],
    *,
    design: int = 0,
    thickness: float | None = None,
    separate: bool = False,
    plate_thickness: float | None = None,
) -> list[Path]:
    """Write the jaws of design ``design`` as binary STL, extruded to ``thickness``
    (default 20 % of the part's size): one file with both jaws, or with ``separate`` one
    per jaw (``name-L.stl``, ``name-R.stl``).  Returns the files written."""
    from stl import mesh as stl_mesh

    if not result.designs:
        raise ValueError("no design to export: " + result.diagnosis())
    t = thickness if thickness is not None else 0.2 * result.report.part.scale
    jaws = jaw_solids(result, design, plate_thickness=plate_thickness)
    if hasattr(path, "write"):  # a binary stream: both jaws in one solid
        _stl(stl_mesh, np.concatenate([jaw_mesh(j, t) for j in jaws])).save(
            "jaws.stl", fh=path, mode=stl_mesh.stl.Mode.BINARY
        )
        return []
    path = Path(path)
    groups = [(path.with_name(f"{path.stem}-{j.side}{path.suffix}"), [j]) for j in jaws]
    if not separate:
        groups = [(path, list(jaws))]
    written = []
    for target, members in groups:
        m = _stl(stl_mesh, np.concatenate([jaw_mesh(j, t) for j in members]))
        m.save(os.fspath(target), mode=stl_mesh.stl.Mode.BINARY)
        written.append(target)
    return written


def _stl(stl_mesh, tri: np.ndarray):
    m = stl_mesh.Mesh(np.zeros(len(tri), dtype=stl_mesh.Mesh.dtype))
    m.vectors[:] = tri
    m.update_normals()
    # numpy-stl's header carries the time of writing; the same design gives the same bytes
    m.get_header = lambda name: f"jawopt jaws: {Path(str(name)).name}"[:80].ljust(80)
    return m
