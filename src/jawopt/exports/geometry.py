"""Each jaw of a design as solid outlines, in the user's frame at the final grasp.

Built from :func:`jawopt.design.scene.design_scene` (the one geometry module behind every
picture): the plate is a rectangle behind the modules, from the table (z = 0) up to the
scene's top; each module is its right trapezoid; the jaw's profile is their union.  x is
in the user's frame (the canonical frame is mirrored back for a clockwise rotation), with
the pivot P at the origin and the jaws at their final-grasp positions.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import shapely
from shapely.geometry import Polygon

from jawopt.design.engine import DesignResult
from jawopt.design.scene import ModuleShape, design_scene
from jawopt.design.scene import plate_thickness as scene_plate_thickness

__all__ = ["JawSolid", "PlacedModule", "jaw_solids"]


@dataclass(frozen=True)
class PlacedModule:
    """A module of a jaw at the final grasp.

    Attributes
    ----------
    shape : ModuleShape, its scene record (kind, edge, z, contact_length; jaw frame)
    face : ((x, z), (x, z)), the contact face's two ends in the user's frame
    """

    shape: ModuleShape
    face: tuple[tuple[float, float], tuple[float, float]]


@dataclass(frozen=True)
class JawSolid:
    """One jaw: its plate, its modules and their union (shapely polygons, user frame).

    Attributes
    ----------
    side : "L" or "R"
    plate : Polygon
    modules : tuple of (Polygon, PlacedModule), each module's outline and its record (the
        scene's ModuleShape and the contact face's two ends)
    profile : Polygon, plate ∪ modules
    """

    side: str
    plate: Polygon
    modules: tuple[tuple[Polygon, PlacedModule], ...]
    profile: Polygon


def jaw_solids(
    result: DesignResult, k: int = 0, *, plate_thickness: float | None = None
) -> tuple[JawSolid, JawSolid]:
    """The left and right jaws of design ``k`` at the final grasp.

    ``plate_thickness`` defaults to the scene's, 12 % of the part's size
    (:func:`jawopt.design.scene.plate_thickness`).
    """
    scene = design_scene(result, k)
    part = result.report.part
    mirrored = result.report.mirrored
    length = float(part.vertices[1][0])
    thick = plate_thickness if plate_thickness is not None else scene_plate_thickness(part.scale)
    if not (math.isfinite(thick) and thick > 0):
        raise ValueError(f"plate_thickness: expected a length > 0, got {plate_thickness!r}")

    def user(x: float) -> float:
        return length - x if mirrored else x

    out = []
    for side in ("L", "R"):
        jaw = scene.left if side == "L" else scene.right
        at = jaw.final
        plate = _poly(jaw.plate_outline(scene.top, thick, at=at), user)
        mods = tuple(
            (
                _poly([(x + at, z) for x, z in m.polygon], user),
                PlacedModule(
                    m,
                    (
                        (user(m.polygon[1][0] + at), m.polygon[1][1]),
                        (user(m.polygon[2][0] + at), m.polygon[2][1]),
                    ),
                ),
            )
            for m in jaw.modules
        )
        profile = shapely.union_all([plate, *(p for p, _ in mods)])
        if profile.geom_type != "Polygon":  # every module stands on its plate
            raise ValueError(f"jaw {side}: the modules and the plate do not form one solid")
        profile = shapely.orient_polygons(shapely.normalize(profile))  # exterior CCW
        # the actual side in the user's frame swaps with mirroring
        user_side = side if not mirrored else ("R" if side == "L" else "L")
        out.append(JawSolid(user_side, plate, mods, profile))
    left, right = sorted(out, key=lambda j: j.side)
    return left, right


def _poly(points, user) -> Polygon:
    return shapely.orient_polygons(Polygon([(user(x), z) for x, z in points]))
