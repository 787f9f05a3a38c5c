"""Model data: bodies, joints, points; TOML tables; preset models (docs/design.md)."""

from .core import JOINT_TYPES, Base, Body, Joint, Model, ModelError, Point, field_error
from .io import check_keys, model_description, model_from_dict, model_to_dict
from .presets import uam

__all__ = [
    "JOINT_TYPES",
    "Base",
    "Body",
    "Joint",
    "Model",
    "ModelError",
    "Point",
    "field_error",
    "check_keys",
    "model_description",
    "model_from_dict",
    "model_to_dict",
    "uam",
]
