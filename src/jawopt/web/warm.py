"""The solver's warm-up: load every module a solve needs and fill the engine's caches
(index plans of the cone tests, the LP set-up) once, in the fork server, so that each
per-request solver process, forked from it, starts warm.  :func:`warm` does it; the fork
server runs it through :mod:`jawopt.web._preload` (importing a module is the only hook
multiprocessing's fork server offers).

It also draws and exports the warm-up design in memory: matplotlib and ezdxf build their
font caches on first use (and save them under ``~/.cache`` when there is none yet), so
that happens here, once, when the server starts — never in a request."""

from __future__ import annotations

import warnings

__all__ = ["warm"]


def warm() -> None:
    """Import and exercise the engine, the drawings and the exports once (see above)."""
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
    from jawopt.mechanics.kernels import warm as warm_kernels

    warm_kernels()  # compiled, or loaded from numba's cache, once for every solver process
    _warm_cone_plans()  # after: with the kernels on, their packed plans are built too


def _warm_cone_plans() -> None:
    """The index plans of the final push's two cone tests for every number of flush faces
    the default options allow: a left jaw with F faces gives 4F face columns (two cone
    edges at both ends of each face) beside P's, 2 + 4F columns in 4 rows (jamming) and
    1 + 4F in 3 (sliding).  Built in a request they cost it up to ~10 ms (26 columns;
    each request's process starts from the fork server's memory, so nothing built there
    outlives it); built here they are shared by every solver process (about 4 MB), with
    the kernels on in their packed form too."""
    import numpy as np

    from jawopt.design import DesignOptions
    from jawopt.mechanics.cones import in_cone

    for faces in range(1, DesignOptions().max_modules + 1):
        for rows, cols in ((4, 2 + 4 * faces), (3, 1 + 4 * faces)):
            b = np.zeros((1, rows))
            b[0, 0] = 1.0
            in_cone(b, np.ones((1, rows, cols)))


def _warm_exports(result) -> None:
    import io

    from jawopt.exports import drawing, write_dxf, write_stl

    write_dxf(result, io.StringIO(), design=0, instance_name="warm-up", units="mm")
    write_stl(result, io.BytesIO(), design=0)
    for fmt in ("png", "svg"):
        drawing.render(result, io.BytesIO(), design=0, fmt=fmt)
