"""Imported by the solver's fork server: load every module a solve needs and fill the
engine's caches (index plans of the cone tests, the LP set-up) once, so that each
per-request solver process, forked from it, starts warm.

It also draws and exports the warm-up design in memory: matplotlib and ezdxf build their
font caches on first use (and save them under ``~/.cache`` when there is none yet), so
that happens here, once, when the server starts — never in a request."""

from __future__ import annotations

import warnings

__all__: list[str] = []


def _warm() -> None:
    import clarabel  # noqa: F401
    import networkx  # noqa: F401
    import scipy.sparse
    import scipy.spatial  # noqa: F401

    from jawopt.design import design_jaws
    from jawopt.design.scene import design_scene
    from jawopt.instance import Instance

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        inst = Instance(
            vertices=((0.0, 0.0), (20.0, 0.0), (20.0, 40.0), (0.0, 40.0)),
            initial_edge=0,
            rotation_deg=58.0,
        )
        result = design_jaws(inst, top=1)
        if result.designs:
            design_scene(result, 0)
            _warm_exports(result)


def _warm_exports(result) -> None:
    import io

    from jawopt.exports import drawing, write_dxf, write_stl

    write_dxf(result, io.StringIO(), design=0, instance_name="warm-up", units="mm")
    write_stl(result, io.BytesIO(), design=0)
    for fmt in ("png", "svg"):
        drawing.render(result, io.BytesIO(), design=0, fmt=fmt)


_warm()
