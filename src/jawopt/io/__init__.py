"""Reading and writing instances (and, later, designs)."""

from jawopt.io.instances import (
    dump_instance,
    instance_from_document,
    instance_to_document,
    load_instance,
    load_instance_text,
    save_instance,
)
from jawopt.io.schema import SCHEMA_VERSION, InstanceDocument, instance_json_schema

__all__ = [
    "InstanceDocument",
    "SCHEMA_VERSION",
    "dump_instance",
    "instance_from_document",
    "instance_json_schema",
    "instance_to_document",
    "load_instance",
    "load_instance_text",
    "save_instance",
]
