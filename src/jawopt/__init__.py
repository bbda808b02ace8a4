"""jawopt: design gripper jaws that topple a part to a desired orientation and fixture it.

The public API is the names below; everything else is an implementation detail.
"""

from jawopt._version import __version__
from jawopt.errors import (
    InstanceFormatError,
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

__all__ = [
    "DEFAULT_TOLERANCES",
    "Friction",
    "Instance",
    "InstanceFormatError",
    "InvalidFrictionError",
    "InvalidInstanceError",
    "InvalidPartError",
    "InvalidRotationError",
    "JawoptError",
    "NonConvexPartError",
    "Part",
    "SolverError",
    "StablePose",
    "Tolerances",
    "UnknownMethodError",
    "UnstablePoseError",
    "__version__",
    "dump_instance",
    "load_instance",
    "load_instance_text",
    "place_on_edge",
    "pose_on_edge",
    "save_instance",
    "stable_poses",
]
