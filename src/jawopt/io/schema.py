"""The instance file format, version 2 (JSON), as pydantic models.

Version 2 adds the table friction's lower bound (``friction.table_min`` /
``table_min_deg``); a version-1 file still loads and means table_min = 0, the paper's
problem.

Lengths are in ``units`` (any consistent unit, millimetres by default); angles are in
degrees and named ``*_deg``.  Edge k joins vertex k and vertex k + 1 (mod n) of
``vertices`` exactly as listed.  See ``docs/instance-format.md``.
"""

from __future__ import annotations

from typing import Annotated, Any, Literal

from pydantic import BaseModel, ConfigDict, Field, model_validator

from jawopt.instance import MAX_FRICTION_COEFFICIENT

__all__ = [
    "ExpectedModel",
    "FORMAT_NAME",
    "FrictionModel",
    "InstanceDocument",
    "SCHEMA_VERSION",
    "instance_json_schema",
]

FORMAT_NAME = "jawopt-instance"
SCHEMA_VERSION = 2
MAX_VERTICES = 1000

Finite = Annotated[float, Field(strict=True, allow_inf_nan=False)]
NonNegative = Annotated[float, Field(strict=True, allow_inf_nan=False, ge=0)]
Index = Annotated[int, Field(strict=True, ge=0)]
Point = tuple[Finite, Finite]


# the same limit as for angles: tan 89°
Coefficient = Annotated[NonNegative, Field(le=MAX_FRICTION_COEFFICIENT)]


class FieldCheckError(ValueError):
    """A check across fields of a model that blames one of them, as data.

    pydantic reports a model-level check at the model (``loc`` ``()`` or ``("friction",)``);
    this error says which field inside it is at fault, so that the loader builds the
    problem's field from ``loc`` + :attr:`field` rather than from the text.

    Attributes
    ----------
    field : str, the field of the model (``"jaw_max_deg"``, ``"initial_edge"``)
    message : str, what is wrong with it, without the field
    named : bool
        True when the text starts with the field (``"jaw_max_deg: must be ≥ …"``); False
        when the text reads as a whole (``"give exactly one of rotation_deg or …"``).
    """

    def __init__(self, field: str, message: str, *, named: bool = True) -> None:
        super().__init__(f"{field}: {message}" if named else message)
        self.field, self.message, self.named = field, message, named


class _Model(BaseModel):
    # cache_strings="keys": pydantic keeps JSON strings in a process-wide cache (16 384
    # entries); the values here (names, descriptions) come from users and rarely repeat,
    # so only the field names — a fixed set — are cached (a server keeps no user strings)
    model_config = ConfigDict(extra="forbid", frozen=True, cache_strings="keys")


_BOUNDS = ("table_min", "table_max", "jaw_min", "jaw_max", "jaw")


class FrictionModel(_Model):
    """Friction ranges, each bound as a coefficient (``table_max``) or a cone half-angle in
    degrees (``table_max_deg``); one unit for all of them.  Default: the table from 0 to
    10°, the jaws 10° (the applet's defaults).  ``jaw`` / ``jaw_deg`` sets both jaw bounds
    to one value."""

    table_min: Coefficient | None = None
    table_min_deg: Annotated[NonNegative, Field(le=89)] | None = None
    table_max: Coefficient | None = None
    table_max_deg: Annotated[NonNegative, Field(le=89)] | None = None
    jaw_min: Coefficient | None = None
    jaw_min_deg: Annotated[NonNegative, Field(le=89)] | None = None
    jaw_max: Coefficient | None = None
    jaw_max_deg: Annotated[NonNegative, Field(le=89)] | None = None
    jaw: Coefficient | None = None
    jaw_deg: Annotated[NonNegative, Field(le=89)] | None = None

    @model_validator(mode="after")
    def _one_unit(self) -> FrictionModel:
        coef = [k for k in _BOUNDS if getattr(self, k) is not None]
        deg = [k + "_deg" for k in _BOUNDS if getattr(self, k + "_deg") is not None]
        if coef and deg:
            raise ValueError(
                f"give every friction bound in one unit: got coefficients {coef} and "
                f"half-angles {deg}; use either the plain names or the *_deg names"
            )
        suffix = "_deg" if deg else ""
        jaw = getattr(self, "jaw" + suffix)
        jmin, jmax = getattr(self, "jaw_min" + suffix), getattr(self, "jaw_max" + suffix)
        if jaw is not None and (jmin is not None or jmax is not None):
            raise ValueError(
                f"give jaw{suffix} (both bounds) or jaw_min{suffix}/jaw_max{suffix}, not both"
            )
        if jmin is not None and jmax is not None and jmax < jmin:
            raise FieldCheckError(
                f"jaw_max{suffix}", f"must be ≥ jaw_min{suffix}, got {jmax} < {jmin}"
            )
        tmin, tmax = getattr(self, "table_min" + suffix), getattr(self, "table_max" + suffix)
        if tmin is not None and tmax is not None and tmax < tmin:
            raise FieldCheckError(
                f"table_max{suffix}",
                f"must be ≥ table_min{suffix}, got {tmax} < {tmin}; the table friction "
                "range is empty",
            )
        return self

    def resolved(self) -> tuple[float, float, float, str, float]:
        """(table_max, jaw_min, jaw_max, unit, table_min) with the defaults filled in."""
        deg = any(getattr(self, k + "_deg") is not None for k in _BOUNDS)
        coef = any(getattr(self, k) is not None for k in _BOUNDS)
        if not coef:
            deg = True
        suffix = "_deg" if deg else ""
        default = 10.0 if deg else 0.17632698070846498  # tan 10°
        jaw = getattr(self, "jaw" + suffix)
        table = getattr(self, "table_max" + suffix)
        jmin = getattr(self, "jaw_min" + suffix)
        jmax = getattr(self, "jaw_max" + suffix)
        if jaw is not None:
            jmin = jmax = jaw
        jmin = default if jmin is None else jmin
        jmax = max(default, jmin) if jmax is None else jmax
        tmin = getattr(self, "table_min" + suffix)
        return (
            default if table is None else table,
            jmin,
            jmax,
            "degrees" if deg else "coefficient",
            0.0 if tmin is None else tmin,
        )


class ExpectedModel(_Model):
    """Known results of a benchmark instance, each checked by hand or by an independent method."""

    stable_edges: list[Index] | None = Field(
        None, description="input edge indices of the stable poses, in 'Next stable pose' order"
    )
    theta_t_deg: Finite | None = Field(None, description="rotation at which the COM is above P")
    design_exists: bool | None = None
    best_objective: NonNegative | None = None
    no_design_reason: str | None = None
    notes: str | None = None


def _one_rotation_schema(schema: dict[str, Any]) -> None:
    """What ``_one_rotation`` enforces, in the JSON Schema: exactly one of rotation_deg
    and target_edge given (not null), the other absent or null."""
    schema["oneOf"] = [
        {"required": ["rotation_deg"], "properties": {"rotation_deg": {"type": "number"}}},
        {"required": ["target_edge"], "properties": {"target_edge": {"type": "integer"}}},
    ]


class InstanceDocument(_Model):
    """One design problem (docs/model.md §1)."""

    model_config = ConfigDict(json_schema_extra=_one_rotation_schema)

    format: Literal["jawopt-instance"] = FORMAT_NAME
    version: Literal[1, 2] = SCHEMA_VERSION
    name: str = Field("", max_length=200)
    description: str = Field("", max_length=5000)
    units: str = Field("mm", max_length=20)
    vertices: list[Point] = Field(
        ...,
        min_length=3,
        max_length=MAX_VERTICES,
        description="outline corners (x, z) in order, either orientation",
    )
    com: Point | None = Field(None, description="centre of mass; default the area centroid")
    initial_edge: Index = Field(..., description="edge the part rests on at the start")
    rotation_deg: Finite | None = Field(
        None, description="signed rotation to the desired orientation, counter-clockwise positive"
    )
    target_edge: Index | None = Field(None, description="alternatively: the edge to rest on")
    target_direction: Literal["ccw", "cw"] = "ccw"
    epsilon: NonNegative = Field(0.0, description="vertex clearance radius")
    friction: FrictionModel = Field(default_factory=FrictionModel)
    generator: dict[str, Any] | None = Field(
        None, description="how a generated instance was made (kind, n, seed)"
    )
    expected: ExpectedModel | None = None

    @model_validator(mode="after")
    def _one_rotation(self) -> InstanceDocument:
        if (self.rotation_deg is None) == (self.target_edge is None):
            raise FieldCheckError(
                "rotation_deg",
                "give exactly one of rotation_deg (signed degrees, counter-clockwise positive) "
                "or target_edge (the edge to rest on)",
                named=False,
            )
        n = len(self.vertices)
        for name in ("initial_edge", "target_edge"):
            k = getattr(self, name)
            if k is not None and k >= n:
                raise FieldCheckError(name, f"must be < the number of vertices ({n}), got {k}")
        return self


def instance_json_schema() -> dict[str, Any]:
    """The JSON Schema of the instance format."""
    schema = InstanceDocument.model_json_schema()
    schema["$id"] = f"https://jawopt.dev/schema/{FORMAT_NAME}-{SCHEMA_VERSION}.json"
    return schema
