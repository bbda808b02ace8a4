"""POST /api/suggest: what would give a part without a design one (``jawopt.suggest``).

The page asks when a design request found nothing: which tip pair got furthest through
the closing, and which single change of the friction gives a design — more table friction
(up to 15°, 20°, 30°) or the jaw friction halved or doubled, each by asking the engine
again (:func:`jawopt.suggest_changes` without its rotation map: the page has the map
already and offers the nearest θ_d itself).  Computed in a solver process, off the event
loop, like a design (a few engine calls, 0.5–2 s for a bundled part).

Included in the app by :func:`jawopt.web.app.create_app` (one line: ``router(config,
solve)``).
"""

from __future__ import annotations

import json
from typing import Any

from fastapi import APIRouter, Request
from pydantic import BaseModel, Field

__all__ = ["SuggestRequest", "router"]

FORMAT, VERSION = "jawopt-suggestions", 1


class SuggestRequest(BaseModel):
    """POST /api/suggest: an instance document and the engine's settings."""

    instance: dict[str, Any] = Field(..., description="a jawopt-instance document")
    closure: str = Field("lp", pattern="^(lp|hull)$", description="form-closure backend")
    options: dict[str, float | int] = Field(
        default_factory=dict,
        description="manufacturing options: min_module_height, min_gap, max_modules, tip_margin",
    )


def _suggest(doc: dict[str, Any], closure: str, options: dict[str, Any]) -> dict[str, Any]:
    """Runs in a solver process: the asked instance's answer, the pair that got furthest
    and the friction changes that give a design."""
    from jawopt.design import design_jaws
    from jawopt.io import load_instance_text
    from jawopt.mechanics.analysis import inside_thales
    from jawopt.suggest import _friction_deg, furthest, suggest_changes
    from jawopt.web.app import _design_options, _process_memo

    inst = load_instance_text(json.dumps(doc), source="instance")
    opts = _design_options(options)
    result = design_jaws(inst, top=1, closure=closure, options=opts, memo=_process_memo())
    part = inst.canonical
    out: dict[str, Any] = {
        "format": FORMAT,
        "version": VERSION,
        "found": result.found,
        "inside_thales": bool(part.n == 3 and inside_thales(part)),
        "closest": None,
        "suggestions": [],
    }
    if result.found:
        return out
    closest = furthest(result)
    if closest is not None:
        out["closest"] = {
            "pushing_edge": closest.pair[0],
            "toppling_edge": closest.pair[1],
            "phase": closest.phase.value,
            "words": closest.words,
        }
    for s in suggest_changes(inst, closure=closure, options=opts, rotations=False):
        table_max, jaw_min, jaw_max, table_min = _friction_deg(s.instance.friction)
        out["suggestions"].append(
            {
                "what": s.what,
                "words": s.words,
                "objective": s.objective,
                "certified": s.certified,
                "friction_deg": {
                    "table_min": table_min,
                    "table_max": table_max,
                    "jaw_min": jaw_min,
                    "jaw_max": jaw_max,
                },
            }
        )
    return out


def router(config: Any, solve: Any) -> APIRouter:
    """The suggestions' route for an app with ``config`` (a ServerConfig) whose
    ``solve(request, what, fn, *args, instance=doc)`` runs ``fn`` in a solver process."""
    from jawopt.web.app import _check_sizes, _design_options, _instance

    routes = APIRouter()

    @routes.post("/api/suggest", response_model=dict[str, Any])
    async def suggest(req: SuggestRequest, request: Request) -> dict[str, Any]:
        """For an instance without a design: the tip pair that got furthest through the
        closing (its phase and the engine's words) and the friction changes that give a
        design, each with its best contact length, whether that design is certified for
        the changed ranges, and the changed friction in degrees (format
        jawopt-suggestions, version 1).  ``found`` true: the instance has a design as it
        is (nothing to suggest).  A triangle whose apex lies inside the Thales circle gets
        none, at once (``inside_thales``)."""
        inst = _instance(req.instance, config)
        _design_options(req.options)
        _check_sizes(inst, req.options)
        answer: dict[str, Any] = await solve(
            request,
            "suggest",
            _suggest,
            req.instance,
            req.closure,
            req.options,
            instance=req.instance,
        )
        return answer

    return routes
