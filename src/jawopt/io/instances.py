"""Load and save instance files (JSON, format ``jawopt-instance``; version 2 is written,
versions 1 and 2 are read)."""

from __future__ import annotations

import json
import os
import re
from pathlib import Path

from pydantic import ValidationError
from pydantic_core import ErrorDetails

from jawopt.errors import InstanceFormatError, JawoptError, Problem
from jawopt.instance import Friction, Instance
from jawopt.io.schema import ExpectedModel, FieldCheckError, FrictionModel, InstanceDocument

__all__ = [
    "dump_instance",
    "instance_from_document",
    "instance_to_document",
    "load_instance",
    "load_instance_text",
    "save_instance",
]


def _describe(errors: list[ErrorDetails]) -> tuple[tuple[str, ...], tuple[Problem, ...]]:
    """pydantic's errors as the problem lines and as (field, message) data; the field is
    pydantic's ``loc``, plus the field a model-level check blames (:class:`FieldCheckError`)."""
    lines: list[str] = []
    issues: list[Problem] = []
    for e in errors:
        path = [str(p) for p in e["loc"] if p != "__root__"]
        loc = ".".join(path)
        msg = e["msg"].removeprefix("Value error, ")
        got = e.get("input")
        got_text = "" if e["type"] in ("missing", "value_error") else f", got {got!r}"
        if len(got_text) > 120:
            got_text = got_text[:117] + "..."
        cause = (e.get("ctx") or {}).get("error")
        if isinstance(cause, FieldCheckError):  # a model-level check blaming one field
            field = ".".join([*path, cause.field])
            if cause.named:  # friction.jaw_max_deg: ...; (document): initial_edge: ...
                head = f"{loc}.{cause.field}" if loc else f"(document): {cause.field}"
                lines.append(f"{head}: {cause.message}{got_text}")
                issues.append(Problem(field, cause.message + got_text))
            else:
                lines.append(f"{loc or '(document)'}: {msg}{got_text}")
                issues.append(Problem(field, msg + got_text))
        else:
            lines.append(f"{loc or '(document)'}: {msg}{got_text}")
            issues.append(Problem(loc or None, msg + got_text))
    return tuple(lines), tuple(issues)


def instance_from_document(doc: InstanceDocument) -> Instance:
    """Build and validate the core :class:`Instance` from a parsed document."""
    table, jmin, jmax, unit, tmin = doc.friction.resolved()
    return Instance(
        vertices=tuple(doc.vertices),
        com=doc.com,
        initial_edge=doc.initial_edge,
        rotation_deg=doc.rotation_deg,
        target_edge=doc.target_edge,
        target_direction=doc.target_direction,
        epsilon=doc.epsilon,
        friction=Friction(table, jmin, jmax, unit, tmin),  # type: ignore[arg-type]
        name=doc.name,
        description=doc.description,
        units=doc.units,
        expected=None if doc.expected is None else doc.expected.model_dump(exclude_none=True),
        generator=doc.generator,
    )


def instance_to_document(instance: Instance) -> InstanceDocument:
    """The document that reproduces ``instance`` (values as they were given)."""
    f = instance.friction
    if f.unit == "degrees":
        friction = FrictionModel(
            table_min_deg=f.table_min or None,
            table_max_deg=f.table_max,
            jaw_min_deg=f.jaw_min,
            jaw_max_deg=f.jaw_max,
        )
    else:
        friction = FrictionModel(
            table_min=f.table_min or None,
            table_max=f.table_max,
            jaw_min=f.jaw_min,
            jaw_max=f.jaw_max,
        )
    return InstanceDocument(
        name=instance.name,
        description=instance.description,
        units=instance.units,
        vertices=list(instance.vertices),
        com=instance.com,
        initial_edge=instance.initial_edge,
        rotation_deg=instance.rotation_deg,
        target_edge=instance.target_edge,
        target_direction=instance.target_direction,
        epsilon=instance.epsilon,
        friction=friction,
        generator=None if instance.generator is None else dict(instance.generator),
        expected=None if instance.expected is None else ExpectedModel(**instance.expected),
    )


def load_instance_text(text: str | bytes, *, source: str = "<text>") -> Instance:
    """Parse and validate an instance from JSON text.

    Raises
    ------
    InstanceFormatError
        The text is not JSON or does not match the schema; the message names each field.
    InvalidPartError, UnstablePoseError, InvalidRotationError, InvalidFrictionError
        The document is well-formed but describes an unusable problem.
    """
    if isinstance(text, (bytes, bytearray)):
        try:
            text = bytes(text).decode("utf-8")
        except UnicodeDecodeError as exc:
            what = f"not UTF-8 text ({exc.reason} at byte {exc.start})"
            problem = f"(document): {what}"
            raise InstanceFormatError(
                f"{source}: not a valid jawopt instance:\n  {problem}; save the file as UTF-8 JSON",
                (problem,),
                issues=(Problem(None, what),),
            ) from None
    try:
        doc = InstanceDocument.model_validate_json(text)
    except ValidationError as exc:
        problems, issues = _describe(exc.errors())
        if any(e["type"] == "json_invalid" for e in exc.errors()):
            try:
                json.loads(text)
            except json.JSONDecodeError as jexc:
                problems = (f"(document): not valid JSON: {jexc}",)
                issues = (Problem(None, f"not valid JSON: {jexc}"),)
        raise InstanceFormatError(
            f"{source}: not a valid jawopt instance:\n  " + "\n  ".join(problems),
            problems,
            issues=issues,
        ) from None
    try:
        return instance_from_document(doc)
    except JawoptError as exc:
        exc.args = (f"{source}: {exc}", *exc.args[1:])
        raise


def load_instance(path: str | os.PathLike[str]) -> Instance:
    """Load an instance file.  See :func:`load_instance_text` for the errors."""
    p = Path(path)
    try:
        text = p.read_bytes()
    except OSError as exc:
        raise InstanceFormatError(
            f"{p}: cannot read the instance file ({exc.strerror or exc})",
            (f"(file): {exc.strerror or exc}",),
            issues=(Problem(None, f"{exc.strerror or exc}"),),
        ) from None
    return load_instance_text(text, source=str(p))


def dump_instance(instance: Instance) -> str:
    """The instance as JSON text (format version 2), ending with a newline."""
    doc = instance_to_document(instance)
    data = doc.model_dump(mode="json", exclude_none=True)
    data = {"format": data.pop("format"), "version": data.pop("version"), **data}
    return _compact_points(json.dumps(data, indent=2, ensure_ascii=False)) + "\n"


_PAIR = re.compile(r"\[\s*(-?[\d.eE+-]+),\s*(-?[\d.eE+-]+)\s*\]")


def _compact_points(text: str) -> str:
    """Write each (x, z) pair on one line: ``[1.0, 2.0]``."""
    return _PAIR.sub(r"[\1, \2]", text)


def save_instance(instance: Instance, path: str | os.PathLike[str]) -> None:
    """Write the instance to ``path`` as JSON."""
    Path(path).write_text(dump_instance(instance), encoding="utf-8")
