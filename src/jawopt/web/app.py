"""The web CAD tool's server: one static page and a JSON API over the engine.

A thin layer: every request is validated by the instance schema (pydantic), solved by
:func:`jawopt.design.design_jaws` in a worker process (off the event loop, with a time
limit), and answered as JSON.  Nothing is written to disk; only the package's own static
files and the bundled example instances are served.
"""

from __future__ import annotations

import asyncio
import contextlib
import dataclasses
import json
import math
import pickle
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from fastapi import FastAPI, Request
from fastapi.exceptions import RequestValidationError
from fastapi.responses import FileResponse, JSONResponse, Response
from fastapi.staticfiles import StaticFiles
from pydantic import BaseModel, Field, StrictBool
from starlette.exceptions import HTTPException as StarletteHTTPException

from jawopt.errors import InstanceFormatError, JawoptError
from jawopt.io import load_instance_text
from jawopt.web.cache import CachedResult, ResultCache, instance_key, request_key
from jawopt.web.solver import (
    ClientGone,
    SolverBusy,
    SolverDied,
    SolverFailed,
    SolverPool,
    SolverTimeout,
)

__all__ = ["ServerConfig", "create_app"]

STATIC = Path(__file__).resolve().parent / "static"
EXAMPLES = Path(__file__).resolve().parents[3] / "instances"


@dataclass(frozen=True)
class ServerConfig:
    """Limits of the web API (each reported to the user in words when hit).

    Attributes
    ----------
    max_body_bytes : int, largest request body accepted
    max_vertices : int, most outline vertices per part
    max_top : int, most designs per request
    solve_timeout : float, seconds a design may take before the request gets a 504 (its
        process is killed)
    workers : int, solves running at once, each in its own process
    recycle : int, solves a solver process runs before it is replaced by a fresh one
    max_queue : int, solves waiting beyond those; more get a 503 at once
    cache_bytes : int, memory for recent design results (repeated designs and exports of
        a cached design are not solved again; 0 disables)
    examples : Path, folder of bundled instances served by /api/examples
    """

    max_body_bytes: int = 64 * 1024
    max_vertices: int = 64
    max_top: int = 20
    solve_timeout: float = 20.0
    workers: int = 2
    recycle: int = 200
    max_queue: int = 16
    cache_bytes: int = 16 * 2**20
    examples: Path = EXAMPLES


class DesignRequest(BaseModel):
    """POST /api/design: an instance document and how many designs to return."""

    instance: dict[str, Any] = Field(..., description="a jawopt-instance document")
    top: int = Field(5, ge=1, description="designs to return")
    closure: str = Field("lp", pattern="^(lp|hull)$", description="form-closure backend")
    options: dict[str, StrictBool | float | int] = Field(
        default_factory=dict,
        description="manufacturing options: min_module_height, min_gap, max_modules, "
        "tip_margin (lengths), table_fixture (true: the table counts as contacts of the "
        "grasp of a part landed on its next face), landing (experimental, default false: a "
        "target on the next face may be reached by lowering the part onto it, "
        "docs/model.md §3.5)",
    )


class ApiError(Exception):
    """A rejection in words: ``field`` is the top-level request or instance field it is
    about, ``path`` (optional) the full dotted field ("options.min_gap")."""

    def __init__(self, status: int, field: str, message: str, path: str | None = None):
        super().__init__(message)
        self.status, self.field, self.message, self.path = status, field, message, path


def _page_field(field: str | None, default: str) -> str:
    """Where the page shows an error: the top-level name of the error's dotted field
    (``exc.field``: "friction.jaw_max_deg" -> "friction", "vertices.1.1" -> "vertices"),
    or ``default`` for an error that names no field."""
    return field.split(".", 1)[0] if field else default


def _instance(doc: dict[str, Any], config: ServerConfig, *, rotation: bool = True):
    """Validate an instance document; ApiError (422, field, message) when it is bad
    (``rotation=False``: all but the desired rotation, which is checked lazily)."""
    vertices = doc.get("vertices")
    if isinstance(vertices, list) and len(vertices) > config.max_vertices:
        raise ApiError(
            422,
            "vertices",
            f"vertices: at most {config.max_vertices} vertices per part on this server, got "
            f"{len(vertices)}; simplify the outline or run jawopt locally",
        )
    try:
        text = json.dumps(doc, allow_nan=False)
    except ValueError:  # a NaN or infinity from the client
        raise ApiError(
            422, "instance", "instance: every number must be finite (no NaN or infinity)"
        ) from None
    try:
        inst = load_instance_text(text, source="instance")
    except InstanceFormatError as exc:
        field = _page_field(exc.field, "instance")
        raise ApiError(422, field, "; ".join(exc.problems) or str(exc), exc.field) from None
    except JawoptError as exc:
        field = _page_field(exc.field, "instance")
        raise ApiError(422, field, str(exc).removeprefix("instance: "), exc.field) from None
    if rotation:
        try:
            _ = inst.rotation  # validated lazily: ask now
        except JawoptError as exc:
            raise ApiError(
                422, _page_field(exc.field, "rotation_deg"), str(exc), exc.field
            ) from None
    return inst


def _part_extent(inst) -> tuple[float, float]:
    """(largest extent, longest edge) of an instance's outline, in its units."""
    import numpy as np

    v = np.asarray(inst.part.vertices, dtype=float)
    edges = np.hypot(*(np.roll(v, -1, axis=0) - v).T)
    return float(np.ptp(v, axis=0).max()), float(edges.max())


def _check_sizes(inst, options: dict[str, Any]) -> None:
    """Lengths the user sets against the part's size: a clearance or margin that no point
    of an edge can keep, or a module taller than the part, is refused in words."""
    size, longest = _part_extent(inst)
    units = getattr(inst, "units", "") or ""
    half = longest / 2

    def refuse(field: str, path: str, label: str, bound: float, why: str, got: float, todo: str):
        raise ApiError(
            422,
            field,
            f"{label}: expected at most {bound:.4g} {units} ({why}), got {got:g}; {todo}",
            path,
        )

    eps = float(getattr(inst, "epsilon", 0.0) or 0.0)
    if eps >= half:
        refuse(
            "epsilon",
            "epsilon",
            "epsilon (clearance ε)",
            half,
            f"half the part's longest edge, {longest:.4g} {units}: no point of an edge is "
            "farther than that from both its corners",
            eps,
            "enter a smaller clearance",
        )
    margin = options.get("tip_margin")
    if margin is not None and float(margin) >= half:
        refuse(
            "options",
            "options.tip_margin",
            "options.tip_margin",
            half,
            f"half the part's longest edge, {longest:.4g} {units}: the toppling tip must keep "
            "that far from both ends of its edge",
            float(margin),
            "enter a smaller tip margin or leave it empty (1 % of the part)",
        )
    for key, label in (("min_module_height", "min module height"), ("min_gap", "min gap")):
        value = options.get(key)
        if value is not None and float(value) > size:
            refuse(
                "options",
                f"options.{key}",
                f"options.{key} ({label})",
                size,
                f"the part's size: it is {size:.4g} {units} across",
                float(value),
                f"enter a smaller {label}",
            )


class InstanceRequest(BaseModel):
    """POST /api/instance: an instance document to check."""

    instance: dict[str, Any] = Field(..., description="a jawopt-instance document")


class PartRequest(BaseModel):
    """POST /api/part: an outline and (optionally) its centre of mass."""

    vertices: list[list[float]] = Field(..., description="outline corners (x, z), in order")
    com: list[float] | None = Field(None, description="centre of mass; default the centroid")


def _part_info(req: PartRequest, config: ServerConfig) -> dict[str, Any]:
    import warnings

    import numpy as np

    from jawopt.mechanics.contacts import theta_t
    from jawopt.part import Part
    from jawopt.poses import place_on_edge, stable_poses

    v = req.vertices
    if len(v) > config.max_vertices:
        raise ApiError(
            422,
            "vertices",
            f"vertices: at most {config.max_vertices} vertices per part on this server, got "
            f"{len(v)}; simplify the outline or run jawopt locally",
        )
    if any(len(q) != 2 or not all(math.isfinite(c) for c in q) for q in v):
        raise ApiError(422, "vertices", "vertices: expected finite (x, z) pairs")
    com = req.com
    if com is not None and (len(com) != 2 or not all(math.isfinite(c) for c in com)):
        raise ApiError(422, "com", f"com: expected a finite point (x, z), got {com}")
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # dropped collinear vertices: reported below
            part = Part.from_vertices(np.array(v, dtype=float), com)
    except JawoptError as exc:
        raise ApiError(422, _page_field(exc.field, "vertices"), str(exc)) from None
    poses = []
    for pose in stable_poses(part):
        placed = place_on_edge(part, pose.edge)
        length = float(placed.vertices[1][0])
        poses.append(
            {
                "edge": part.input_edge(pose.edge)[0],
                "placed": [[round(float(x), 9), round(float(z), 9)] for x, z in placed.vertices],
                "com": [round(float(c), 9) for c in placed.com],
                "support_length": round(length, 9),
                "theta_t_deg": round(math.degrees(theta_t(placed)), 6),
                "ccw_limit_deg": round(math.degrees(placed.exterior_angle(0)), 6),
                "cw_limit_deg": round(math.degrees(placed.exterior_angle(1)), 6),
                "com_fraction": round(pose.com_fraction, 6),
            }
        )
    return {"n": part.n, "n_input": len(v), "poses": poses}


class ExportRequest(DesignRequest):
    """POST /api/export: the design request and which design to export in which format."""

    design: int = Field(1, ge=1, description="design rank")
    format: str = Field(..., pattern="^(dxf|stl|svg|png)$", description="dxf, stl, svg or png")


_MEDIA = {
    "dxf": "application/dxf",
    "stl": "model/stl",
    "svg": "image/svg+xml",
    "png": "image/png",
}


def _export(doc, top, closure, options, rank: int, fmt: str) -> tuple[bytes | str, bytes]:
    """Runs in a worker: the design's file, in memory (or why there is none), and the
    pickled result (for the cache)."""
    inst, result = _design_result(doc, top, closure, options)
    saved = pickle.dumps((inst.name, inst.units, result))
    return _export_file(inst.name, inst.units, result, rank, fmt), saved


def _export_cached(saved: bytes, rank: int, fmt: str) -> bytes | str:
    """Runs in a worker: the file of a design from the cache (nothing is solved)."""
    name, units, result = pickle.loads(saved)
    return _export_file(name, units, result, rank, fmt)


def _export_file(name, units, result, rank: int, fmt: str) -> bytes | str:
    import io

    from jawopt.exports import drawing, write_dxf, write_stl

    if not result.designs:
        return "no design: " + result.diagnosis()
    if rank > len(result.designs):
        return f"design: expected a rank from 1 to {len(result.designs)}, got {rank}"
    if fmt == "dxf":
        text = io.StringIO()
        write_dxf(result, text, design=rank - 1, instance_name=name, units=units)
        return text.getvalue().encode("utf-8")
    buf = io.BytesIO()
    if fmt == "stl":
        write_stl(result, buf, design=rank - 1)
    else:
        drawing.render(result, buf, design=rank - 1, fmt=fmt)
    return buf.getvalue()


_ROTATION_FIELDS = ("rotation_deg", "target_edge", "target_direction")
_OPTIONS = (
    "min_module_height",
    "min_gap",
    "max_modules",
    "tip_margin",
    "table_fixture",
    "landing",
)
_FLAGS = ("table_fixture", "landing")  # true or false; the others are numbers


def _design_options(raw: dict[str, Any]):
    from jawopt.design import DesignOptions

    unknown = sorted(set(raw) - set(_OPTIONS))
    if unknown:
        raise ApiError(
            422, "options", f"options: unknown {unknown}; expected some of {list(_OPTIONS)}"
        )
    if "max_modules" in raw and float(raw["max_modules"]) != int(raw["max_modules"]):
        raise ApiError(
            422,
            "options",
            f"options.max_modules: expected a whole number, got {raw['max_modules']}",
        )
    flags = [k for k, v in raw.items() if isinstance(v, bool) and k not in _FLAGS]
    if flags:
        raise ApiError(
            422,
            "options",
            f"options.{flags[0]}: expected a number, got {raw[flags[0]]!r}",
            f"options.{flags[0]}",
        )
    for k in _FLAGS:
        if k in raw and not isinstance(raw[k], bool):
            raise ApiError(
                422,
                "options",
                f"options.{k}: expected true or false, got {raw[k]!r}",
                f"options.{k}",
            )
    values = {
        k: (v if k in _FLAGS else int(v) if k == "max_modules" else float(v))
        for k, v in raw.items()
        if k != "landing"
    }
    try:
        if "landing" in raw:
            from jawopt.mechanics.feasible import DEFAULT_OPTIONS

            values["feasibility"] = dataclasses.replace(DEFAULT_OPTIONS, landing=raw["landing"])
        return DesignOptions(**values)
    except ValueError as exc:
        name = getattr(exc, "field", None)
        raise ApiError(
            422, "options", f"options: {exc}", f"options.{name}" if name else None
        ) from None


# The toppling analysis's answers a solver process keeps across its solves and rotation
# maps: a solve goes to the idle process that last solved the same instance
# (jawopt.web.solver), so a part designed again with other options, or at the θ_d of its
# map, finds them. Bounded (large enough for a map's samples not to push out the pushing
# phase's answers), and the process is recycled.
_ANALYSIS_MEMO = None


def _process_memo():
    """This solver process's :class:`~jawopt.mechanics.memo.AnalysisMemo`."""
    global _ANALYSIS_MEMO
    from jawopt.mechanics.memo import AnalysisMemo

    if _ANALYSIS_MEMO is None:
        _ANALYSIS_MEMO = AnalysisMemo(size=1 << 15)
    return _ANALYSIS_MEMO


def _design_result(doc, top: int, closure: str, options):
    from jawopt.design import design_jaws

    inst = load_instance_text(json.dumps(doc), source="instance")
    return inst, design_jaws(
        inst, top=top, closure=closure, options=_design_options(options), memo=_process_memo()
    )


def _solve(doc: dict[str, Any], top: int, closure: str, options: dict[str, Any]) -> CachedResult:
    """Runs in a worker: design jaws and the drawing of every design; the response body
    and the pickled result (for the cache)."""
    from jawopt.design import result_to_dict
    from jawopt.design.scene import design_scene, part_scene

    inst, result = _design_result(doc, top, closure, options)
    body = {
        "result": result_to_dict(result, instance_name=inst.name),
        "part": part_scene(result).to_dict(),
        "scenes": [design_scene(result, k).to_dict() for k in range(len(result.designs))],
        "summary": _summary(result),
    }
    return CachedResult(_json_bytes(body), pickle.dumps((inst.name, inst.units, result)))


# what fails in each phase, in plain words, for the headline of a diagnosis
_PHASE_WORDS = {
    "set-up": "the tip edges do not face their jaws when the gripper starts to close",
    "pushing": "pushing at θ = 0 makes the part jam, roll early or slide off the tips",
    "toppling": "no jaw can keep the part rolling about its pivot until its centre of mass "
    "passes over the pivot",
    "fall": "the part stops falling before it reaches the desired pose",
    "jaws": "no modules that can be made within the manufacturing limits fit the part",
    "final push": "the final push does not bring the part down onto the table",
    "grasp": "no module arrangement holds the part in form closure at the desired pose",
}


def _summary(result) -> dict[str, Any]:
    """A diagnosis's headline and the count of tip pairs failing in each phase (the page
    leads with the headline and folds the per-pair details away)."""
    if result.designs:
        return {"headline": "", "phases": []}
    counts: dict[str, int] = {}
    for reason in result.reasons.values():
        phase = getattr(getattr(reason, "phase", None), "value", "other")
        counts[phase] = counts.get(phase, 0) + 1
    phases = [
        {"phase": p, "pairs": c, "words": _PHASE_WORDS.get(p, p)}
        for p, c in sorted(counts.items(), key=lambda kv: -kv[1])
    ]
    report = result.report
    told = report.diagnosis()
    if told.startswith("the apex lies inside the Thales circle"):
        headline = (
            "No design: the triangle's apex angle exceeds 90° (its apex lies inside the Thales "
            "circle over the support edge), so no push at the tips can start it toppling, "
            "for any friction."
        )
    elif told.startswith("θ_t"):
        headline = "No design: " + told.split(":", 1)[1].strip() + f" ({told.split(':')[0]})."
    elif not phases:
        headline = "No design: " + (told or "no tip pair was found") + "."
    else:
        top, total = phases[0], sum(counts.values())
        if total == 1:
            tail = "the one tip pair tried"
        elif top["pairs"] == total:
            tail = f"all {total} tip pairs tried"
        else:
            tail = f"{top['pairs']} of the {total} tip pairs tried; the others fail elsewhere"
        headline = f"No design: {top['words']} ({tail})."
    if any("table_fixture" in str(r) for r in result.reasons.values()):
        headline += (
            " Landed on its next face the part stands on the table: options.table_fixture "
            "counts the table as contacts (a fixture that holds the part there, not a grasp "
            "that lifts it)."
        )
    return {"headline": headline, "phases": phases}


def _json_bytes(body) -> bytes:
    """The response body as FastAPI's JSONResponse writes it."""
    return json.dumps(
        body, ensure_ascii=False, allow_nan=False, indent=None, separators=(",", ":")
    ).encode("utf-8")


def create_app(config: ServerConfig = ServerConfig()) -> FastAPI:
    """The FastAPI app (OpenAPI schema at /openapi.json, its reference page at /docs)."""
    solver = SolverPool(
        concurrent=max(config.workers, 1),
        queue=config.max_queue,
        timeout=config.solve_timeout,
        recycle=max(config.recycle, 1),
    )

    @contextlib.asynccontextmanager
    async def lifespan(_app):
        # the fork server (and its warm-up) starts before the first request is accepted
        await asyncio.get_running_loop().run_in_executor(None, solver.start)
        yield
        solver.close()  # the solver processes end with the server

    app = FastAPI(
        docs_url=None,  # FastAPI's own pages load assets from a CDN: /docs is ours
        redoc_url=None,
        title="jawopt",
        description="Design gripper jaws that topple a part into a desired orientation and "
        "hold it in form closure.",
        version=_version(),
        lifespan=lifespan,
    )
    app.state.solver = solver
    cache = ResultCache(config.cache_bytes)
    app.state.cache = cache

    async def solve(request: Request, what: str, fn, *args, instance=None):
        """Run a solve in a solver process — of ``instance`` (a document), the one that
        last solved it when that one is idle; the limits become 503/504 answers in words."""
        affinity = None if instance is None else instance_key(instance)
        try:
            return await solver.run(
                fn, *args, disconnected=request.is_disconnected, affinity=affinity
            )
        except SolverBusy as exc:
            raise ApiError(503, what, f"{what}: the server is busy: {exc}") from None
        except SolverTimeout:
            raise ApiError(
                504,
                what,
                f"{what}: no answer within the server's limit of {config.solve_timeout:g} s; "
                "try a part with fewer vertices, or run jawopt locally",
            ) from None
        except SolverDied as exc:
            raise ApiError(503, what, f"{what}: {exc}; please try again") from None
        except SolverFailed as exc:  # a bug in jawopt: said in words, never a bare 500
            raise ApiError(
                500, what, f"{what}: the solver failed ({exc}); please report it"
            ) from None

    # a plain ASGI middleware (not BaseHTTPMiddleware, which hides a client's disconnect
    # from the endpoint, so an abandoned solve would run on to its time limit)
    app.add_middleware(_LimitsAndHeaders, max_body=config.max_body_bytes)

    @app.exception_handler(ApiError)
    async def _api_error(request: Request, exc: ApiError):
        return _error(exc.status, exc.field, exc.message, exc.path)

    @app.exception_handler(ClientGone)
    async def _client_gone(request: Request, exc: ClientGone):
        # the page moved on (a new pose aborts its rotation map): the work is stopped and
        # nobody reads an answer; no traceback in the server's log for it
        return Response(status_code=499)

    @app.exception_handler(RequestValidationError)
    async def _invalid_request(request: Request, exc: RequestValidationError):
        problems, fields = [], []
        for e in exc.errors():
            loc = [str(p) for p in e.get("loc", ()) if p != "body"]
            problems.append((".".join(loc) or "body", e.get("msg", "invalid")))
            fields.append(loc[0] if loc else "body")  # the request's field, from pydantic's loc
        field = fields[0] if fields else "body"
        message = "; ".join(f"{where}: {msg}" for where, msg in problems) or "invalid request"
        return _error(422, field, message)

    @app.exception_handler(StarletteHTTPException)
    async def _http_error(request: Request, exc: StarletteHTTPException):
        return _error(exc.status_code, "path", f"{request.method} {request.url.path}: {exc.detail}")

    @app.get("/", include_in_schema=False)
    async def index() -> FileResponse:
        return FileResponse(STATIC / "index.html", media_type="text/html")

    @app.get("/docs", include_in_schema=False)
    async def api_docs() -> FileResponse:
        # the API's reference, drawn by the page's own script from /openapi.json (no CDN)
        return FileResponse(STATIC / "docs.html", media_type="text/html")

    app.mount("/static", StaticFiles(directory=STATIC), name="static")

    @app.get("/api/health")
    async def health() -> dict[str, Any]:
        """Liveness, and the limits this server applies."""
        return {
            "status": "ok",
            "version": _version(),
            "limits": {
                "max_body_bytes": config.max_body_bytes,
                "max_vertices": config.max_vertices,
                "max_top": config.max_top,
                "solve_timeout_s": config.solve_timeout,
                "workers": config.workers,
                "recycle": config.recycle,
                "max_queue": config.max_queue,
                "cache_bytes": config.cache_bytes,
            },
            "cache": cache.stats(),
        }

    @app.get("/api/examples")
    async def examples() -> list[dict[str, Any]]:
        """The bundled example instances (name, vertex count, description)."""
        out = []
        for name, path in _example_files(config).items():
            doc = json.loads(path.read_text(encoding="utf-8"))
            out.append(
                {"name": name, "n": len(doc["vertices"]), "description": doc.get("description", "")}
            )
        return out

    @app.get("/api/examples/{name}")
    async def example(name: str) -> dict[str, Any]:
        """One bundled instance document, by name (as listed by /api/examples)."""
        files = _example_files(config)
        if name not in files:
            raise ApiError(404, "example", f"example: no bundled instance named {name!r}")
        return json.loads(files[name].read_text(encoding="utf-8"))

    @app.post("/api/part")
    async def part(req: PartRequest) -> dict[str, Any]:
        """Validate an outline and COM and list the stable poses in 'Next stable pose'
        order, each with the part placed on it (support edge renumbered 0, pivot at the
        origin), its θ_t and the rotation limits each way."""
        return _part_info(req, config)

    @app.post("/api/instance")
    async def instance(req: InstanceRequest) -> dict[str, Any]:
        """Check an instance document (an upload, a permalink) before the page shows it: a
        422 naming the field when it cannot be loaded; the desired rotation's problem, if
        any, is returned (not refused): the page lets the user set it."""
        problem = None
        try:
            inst = _instance(req.instance, config)
        except ApiError as exc:
            if exc.field not in _ROTATION_FIELDS:
                raise
            problem = {"field": exc.field, "path": exc.path or exc.field, "message": exc.message}
            # the rest of the document, with a rotation the page will ask the user for
            rest = {k: v for k, v in req.instance.items() if k not in _ROTATION_FIELDS}
            inst = _instance({**rest, "rotation_deg": 1e-6}, config, rotation=False)
        return {"name": inst.name, "n": len(req.instance["vertices"]), "rotation_error": problem}

    @app.post("/api/design", response_model=dict[str, Any])
    async def design(req: DesignRequest, request: Request) -> Response:
        """Design jaws: the ranked designs with their drawings, or the diagnosis."""
        if req.top > config.max_top:
            raise ApiError(
                422, "top", f"top: at most {config.max_top} designs per request, got {req.top}"
            )
        inst = _instance(req.instance, config)
        _design_options(req.options)
        _check_sizes(inst, req.options)
        key = request_key(req.instance, req.top, req.closure, req.options)
        item = cache.get(key)
        if item is None or not item.response:  # (an export keeps the result alone)
            item = await solve(
                request,
                "design",
                _solve,
                req.instance,
                req.top,
                req.closure,
                req.options,
                instance=req.instance,
            )
            cache.put(key, item)
        return Response(content=item.response, media_type="application/json")

    @app.post("/api/export")
    async def export(req: ExportRequest, request: Request) -> Response:
        """One design as a file: DXF profiles, STL solids, or the drawing (SVG, PNG)."""
        inst = _instance(req.instance, config)
        _design_options(req.options)
        _check_sizes(inst, req.options)
        top = max(req.top, req.design)
        key = request_key(req.instance, top, req.closure, req.options)
        item = cache.get(key)
        if item is not None:  # the design is known: only the file is made
            data = await solve(
                request, "export", _export_cached, item.result, req.design, req.format
            )
        else:
            data, saved = await solve(
                request,
                "export",
                _export,
                req.instance,
                top,
                req.closure,
                req.options,
                req.design,
                req.format,
                instance=req.instance,
            )
            cache.put(key, CachedResult(b"", saved))
        if isinstance(data, str):
            raise ApiError(422, "design", data)
        name = f"jawopt-design-{req.design}.{req.format}"
        return Response(
            content=data,
            media_type=_MEDIA[req.format],
            headers={"Content-Disposition": f'attachment; filename="{name}"'},
        )

    from jawopt.web import rotations, suggest  # here: they import this module's helpers

    app.include_router(rotations.router(config, solve))
    app.include_router(suggest.router(config, solve))
    return app


_CSP = (
    b"default-src 'self'; script-src 'self'; style-src 'self'; img-src 'self' data:; "
    b"connect-src 'self'; object-src 'none'; base-uri 'none'; frame-ancestors 'none'"
)


class _LimitsAndHeaders:
    """The request-body limit (declared or streamed) and the security headers."""

    def __init__(self, app, max_body: int):
        self.app, self.max_body = app, max_body

    async def __call__(self, scope, receive, send):
        if scope["type"] != "http":
            return await self.app(scope, receive, send)
        headers = dict(scope.get("headers") or [])
        length = headers.get(b"content-length")
        if length is not None and (not length.isdigit() or int(length) > self.max_body):
            return await self._too_large(scope, receive, send, length.decode("latin-1"))
        seen = 0
        started = rejected = False

        async def counted_receive():
            nonlocal seen, rejected
            message = await receive()
            if message["type"] == "http.request" and not rejected:
                seen += len(message.get("body", b""))
                if seen > self.max_body and not started:
                    # answer 413 now; the app sees the client gone and its answer is dropped
                    rejected = True
                    await self._too_large(scope, receive, send, f"more than {self.max_body}")
                    return {"type": "http.disconnect"}
            return message

        async def with_headers(message):
            nonlocal started
            if rejected:
                return
            if message["type"] == "http.response.start":
                started = True
                message = {
                    **message,
                    "headers": [
                        *message.get("headers", []),
                        (b"content-security-policy", _CSP),
                        (b"x-content-type-options", b"nosniff"),
                    ],
                }
            await send(message)

        await self.app(scope, counted_receive, with_headers)

    async def _too_large(self, scope, receive, send, got: str):
        response = _error(
            413,
            "body",
            f"request body: at most {self.max_body} bytes, got {got}; send one instance at a time",
        )
        await response(scope, receive, send)


def _example_files(config: ServerConfig) -> dict[str, Path]:
    folder = config.examples
    if not folder.is_dir():
        return {}
    return {p.stem: p for p in sorted(folder.glob("*.json")) if p.is_file()}


def _error(status: int, field: str, message: str, path: str | None = None) -> Response:
    body: dict[str, Any] = {"field": field, "message": message}
    if path and path != field:
        body["path"] = path  # the full dotted field, when it says more than ``field``
    return JSONResponse(status_code=status, content={"error": body})


def _version() -> str:
    from jawopt import __version__

    return __version__


def listen_message(host: str, port: int) -> str:
    """What ``jawopt serve`` says when it starts: the URL, and a warning when the address
    is reachable from other machines."""
    line = f"jawopt serve: http://{host}:{port}/"
    if host not in ("127.0.0.1", "localhost", "::1"):
        line += (
            f"\njawopt serve: listening on {host}, reachable from other machines (the default "
            "is 127.0.0.1); there is no authentication"
        )
    return line


def serve(
    host: str = "127.0.0.1",
    port: int = 8000,
    open_browser: bool = False,
    cache_bytes: int = ServerConfig.cache_bytes,
) -> None:
    """Run the app under uvicorn (blocking)."""
    import uvicorn

    url = f"http://{host}:{port}/"
    print(listen_message(host, port), flush=True)
    if open_browser:
        import threading
        import webbrowser

        threading.Timer(1.0, lambda: webbrowser.open(url)).start()
    app = create_app(ServerConfig(cache_bytes=cache_bytes))
    uvicorn.run(app, host=host, port=port, log_level="warning")
