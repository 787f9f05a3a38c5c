"""Balancing laws and constraint rows (the plug-in family) and their registry."""

from .base import REGISTRY, BalancingLaw, law_from_dict, register
from .laws import (CounterweightArm, DynamicSlider, ReactionWheel, StaticPendulum, StaticSlider,
                   ZeroReactionTorque)

__all__ = ["REGISTRY", "BalancingLaw", "law_from_dict", "register", "CounterweightArm", "DynamicSlider",
           "ReactionWheel", "StaticPendulum", "StaticSlider", "ZeroReactionTorque"]
