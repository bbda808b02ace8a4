"""jawopt: design gripper jaws that topple a part to a desired orientation and fixture it.

The public API is the names below; everything else is an implementation detail.

>>> import jawopt
>>> inst = jawopt.load_instance("instances/square.json")  # doctest: +SKIP
>>> result = jawopt.design_jaws(inst, top=3)  # doctest: +SKIP
>>> result.designs[0].objective, result.designs[0].closure.status  # doctest: +SKIP

The design engine and form closure (``design_jaws``, ``DesignOptions``, ``Design``,
``DesignResult``, ``form_closure``, ``AnalysisMemo``) and the rotation map
(``feasible_rotations``, ``RotationMap``) and ``suggest_changes`` (what would give a part
without a design one) are imported on first use, so that
``import jawopt`` stays quick for the commands that never design.
"""

from jawopt._version import __version__
from jawopt.errors import (
    InstanceFormatError,
    InvalidArgumentError,
    InvalidFrictionError,
    InvalidInstanceError,
    InvalidPartError,
    InvalidRotationError,
    JawoptError,
    NonConvexPartError,
    SolverError,
    UnknownMethodError,
    UnstablePoseError,
)
from jawopt.instance import Friction, Instance
from jawopt.io import dump_instance, load_instance, load_instance_text, save_instance
from jawopt.part import Part
from jawopt.poses import StablePose, place_on_edge, pose_on_edge, stable_poses
from jawopt.tolerances import DEFAULT_TOLERANCES, Tolerances

# name -> module, imported on first use (see the module docstring)
_LAZY = {
    "AnalysisMemo": "jawopt.mechanics.memo",
    "Design": "jawopt.design.engine",
    "DesignOptions": "jawopt.design.options",
    "DesignResult": "jawopt.design.engine",
    "RotationMap": "jawopt.rotations",
    "design_jaws": "jawopt.design.engine",
    "feasible_rotations": "jawopt.rotations",
    "form_closure": "jawopt.closure",
    "suggest_changes": "jawopt.suggest",
}

__all__ = [
    "AnalysisMemo",
    "DEFAULT_TOLERANCES",
    "Design",
    "DesignOptions",
    "DesignResult",
    "Friction",
    "Instance",
    "InstanceFormatError",
    "InvalidArgumentError",
    "InvalidFrictionError",
    "InvalidInstanceError",
    "InvalidPartError",
    "InvalidRotationError",
    "JawoptError",
    "NonConvexPartError",
    "Part",
    "RotationMap",
    "SolverError",
    "StablePose",
    "Tolerances",
    "UnknownMethodError",
    "UnstablePoseError",
    "__version__",
    "design_jaws",
    "dump_instance",
    "feasible_rotations",
    "form_closure",
    "load_instance",
    "load_instance_text",
    "place_on_edge",
    "pose_on_edge",
    "save_instance",
    "stable_poses",
    "suggest_changes",
]


def __getattr__(name: str) -> object:
    if name in _LAZY:
        import importlib

        value = getattr(importlib.import_module(_LAZY[name]), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'jawopt' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__))
