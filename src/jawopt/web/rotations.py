"""POST /api/rotations: which θ_d of an instance have a design (the rotation map).

The map (:mod:`jawopt.rotations`) is computed in the app's solver processes, off the event
loop: its θ_d are evaluated in small batches (a few θ_d each, well within the solve time
limit), as many batches at once as the server has solver processes, each batch going to
the process that last solved the same instance (its ``AnalysisMemo`` keeps the analysis's
answers for the part).  The sampling's refinement rounds run here, between the batches.
The answer is cached with the instance (and closure and options) in the app's result
cache; a client that goes away (the page aborts its request when the part changes)
cancels the batch running in each solver process (``solve`` polls the connection and kills
the process) and starts no further batch or refinement round.

Included in the app by :func:`jawopt.web.app.create_app` (one line: ``router(config,
solve)``).
"""

from __future__ import annotations

import asyncio
import json
import math
from typing import Any

from fastapi import APIRouter, Request
from fastapi.responses import Response
from pydantic import BaseModel, Field

from jawopt.web.solver import ClientGone

__all__ = ["RotationsRequest", "router"]

BATCH = 3  # θ_d per solver call


class RotationsRequest(BaseModel):
    """POST /api/rotations: an instance document, and the engine's and the sampling's
    settings (its own rotation is only marked on the map)."""

    instance: dict[str, Any] = Field(..., description="a jawopt-instance document")
    closure: str = Field("lp", pattern="^(lp|hull)$", description="form-closure backend")
    options: dict[str, float | int] = Field(
        default_factory=dict,
        description="manufacturing options: min_module_height, min_gap, max_modules, tip_margin",
    )
    step_deg: float = Field(2.0, ge=0.5, le=15.0, description="degrees between first samples")
    resolution_deg: float = Field(
        0.1, ge=0.05, le=1.0, description="interval ends are bisected to this (degrees)"
    )


def _samples(doc: dict[str, Any], thetas: list[float], closure: str, options: dict[str, Any]):
    """Runs in a solver process: the engine's answer at each θ_d (radians), with the
    process's analysis memo (the one its designs use)."""
    from jawopt.io import load_instance_text
    from jawopt.rotations import sample_rotation
    from jawopt.web.app import _design_options, _process_memo

    inst = load_instance_text(json.dumps(doc), source="instance")
    opts = _design_options(options)
    memo = _process_memo()
    return [
        sample_rotation(inst, t, top=1, closure=closure, options=opts, memo=memo) for t in thetas
    ]


def router(config, solve) -> APIRouter:
    """The rotation map's routes for an app with ``config`` (a ServerConfig) whose
    ``solve(request, what, fn, *args, instance=doc)`` runs ``fn`` in a solver process and
    turns the pool's limits into answers in words."""
    from jawopt.web.app import _check_sizes, _design_options, _instance, _json_bytes
    from jawopt.web.cache import CachedResult, request_key

    routes = APIRouter()

    @routes.post("/api/rotations", response_model=dict[str, Any])
    async def rotations(req: RotationsRequest, request: Request) -> Response:
        """The θ_d in (0, θ_max] with a design, as intervals with their best contact
        length, closure margin and certified table friction, and why each gap has none
        (format jawopt-rotation-map, version 1; docs/rotations.md)."""
        from jawopt.rotations import first_angles, next_angles, rotation_map, rotation_map_to_dict

        inst = _instance(req.instance, config)
        _design_options(req.options)
        _check_sizes(inst, req.options)
        sampling = {"step": req.step_deg, "resolution": req.resolution_deg}
        key = "rotations:" + request_key(req.instance, 0, req.closure, {**req.options, **sampling})
        cache = request.app.state.cache
        item = cache.get(key)
        if item is not None:
            return Response(content=item.response, media_type="application/json")
        from jawopt.mechanics.contacts import theta_t

        part = inst.canonical
        step, resolution = math.radians(req.step_deg), math.radians(req.resolution_deg)
        fine = max(math.radians(0.25), resolution)
        samples: list[Any] = []
        todo = first = first_angles(theta_t(part), part.exterior_angle(0), step, resolution)
        while todo:
            if await request.is_disconnected():  # the page moved on: start no more rounds
                raise ClientGone("the client went away")
            samples += await _evaluate(request, solve, req, list(todo))
            todo = next_angles(samples, resolution, fine, first)
        m = rotation_map(
            inst, samples, step=step, resolution=resolution, fine=fine, top=1, closure=req.closure
        )
        body = _json_bytes(rotation_map_to_dict(m))
        cache.put(key, CachedResult(body, b""))
        return Response(content=body, media_type="application/json")

    return routes


async def _evaluate(request: Request, solve, req: RotationsRequest, thetas: list[float]):
    """The samples at ``thetas``, in batches of ``BATCH``, as many at once as the pool has
    solver processes; the first failure cancels the rest."""
    batches = [thetas[k : k + BATCH] for k in range(0, len(thetas), BATCH)]
    results: list[Any] = [None] * len(batches)
    queue = list(enumerate(batches))

    async def drain() -> None:
        while queue:
            # a batch in a process is cancelled by ``solve`` when the client goes away;
            # this stops the lanes from starting the next one (and killing its process)
            if await request.is_disconnected():
                raise ClientGone("the client went away")
            if not queue:  # another lane took the last batch while this one looked
                return
            n, batch = queue.pop(0)
            results[n] = await solve(
                request,
                "rotations",
                _samples,
                req.instance,
                batch,
                req.closure,
                req.options,
                instance=req.instance,
            )

    lanes = max(1, min(request.app.state.solver.concurrent, len(batches)))
    tasks = [asyncio.ensure_future(drain()) for _ in range(lanes)]
    try:
        await asyncio.gather(*tasks)
    except BaseException:
        for t in tasks:
            t.cancel()
        await asyncio.gather(*tasks, return_exceptions=True)
        raise
    return [s for r in results for s in r]
