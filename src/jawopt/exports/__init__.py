"""Exports of a design: drawings (SVG/PNG/GIF), DXF profiles and STL solids."""

from jawopt.exports.cad import write_dxf, write_stl
from jawopt.exports.geometry import JawSolid, jaw_solids

__all__ = ["JawSolid", "jaw_solids", "write_dxf", "write_stl"]
