"""The study's configurations as named presets (DESIGN §5): ``preset(name, duration=19)``."""

from __future__ import annotations

from typing import Callable

from .balancing import (CounterweightArm, DynamicSlider, ReactionWheel, StaticPendulum, StaticSlider,
                        ZeroReactionTorque)
from .model import uam
from .model.core import field_error
from .scenario import BodySets, Scenario, Solver, Start
from .trajectories import FigureEight

GUESS_2R = (("q1", 0.3), ("q2", 1.0))
GUESS_3R = (("q1", 0.3), ("q2", 0.8), ("q3", 0.5))
ARM_2R = ("link1", "link2")
ARM_3R = ("link1", "link2", "link3")

# name -> (study section, description, builder of the scenario without its trajectory)
PRESETS: dict[str, tuple[str, str, Callable[[], dict]]] = {}


def _preset(name, section, description):
    def deco(fn):
        PRESETS[name] = (section, description, fn)
        return fn
    return deco


@_preset("initial-2r", "2.1", "2R arm under the UAV, battery fixed: no balancing")
def _initial_2r():
    return dict(model=uam("2r", "fixed-battery"), start=Start(guess=GUESS_2R))


@_preset("sliding-battery", "2.2", "2R arm; the battery slides along the UAV x axis to cancel the arm's gravity moment")
def _sliding_battery():
    return dict(model=uam("2r", "slider"), laws=(StaticSlider("qc"),), start=Start(guess=GUESS_2R))


@_preset("pendulum", "2.3", "2R arm; the battery on a pendulum cancels the arm's gravity moment")
def _pendulum():
    return dict(model=uam("2r", "pendulum"), laws=(StaticPendulum("qp"),), start=Start(guess=GUESS_2R))


def _dual(variant):
    return dict(model=uam("2r", "dual-arm"), laws=(CounterweightArm(("cw1", "cw2"), variant),),
                start=Start(guess=GUESS_2R + (("q3", -0.3), ("q4", -1.5))))


@_preset("dual-arm-x", "2.4", "2R arm and a 2R counterweight arm whose CoG moves against the arm's in x")
def _dual_x():
    return _dual("x")


@_preset("dual-arm-xy", "2.4", "as dual-arm-x, and cancelling the arm's vertical momentum too")
def _dual_xy():
    return _dual("xy")


@_preset("reaction-wheel", "3.1", "2R arm; a reaction wheel at the UAV CoG cancels the arm's moment")
def _reaction_wheel():
    return dict(model=uam("2r", "wheel"), laws=(ReactionWheel("qw"),), start=Start(guess=GUESS_2R))


@_preset("arm-on-slider", "3.2", "2R arm on the sliding battery, zero reaction torque (extended generalized Jacobian)")
def _arm_on_slider():
    return dict(model=uam("2r", "arm-on-slider"), laws=(ZeroReactionTorque(),), start=Start(guess=GUESS_2R),
                bodies=BodySets(cog=ARM_2R, torque=ARM_2R, zrt=("battery",) + ARM_2R))


@_preset("dynamic-sliding-battery", "3.3", "2R arm; the battery's weight and inertial force cancel the arm's moment")
def _dynamic_sliding_battery():
    return dict(model=uam("2r", "slider"), laws=(DynamicSlider("qc"),), start=Start(guess=GUESS_2R))


@_preset("initial-3r", "4.1", "3R arm, battery fixed, zero reaction torque")
def _initial_3r():
    return dict(model=uam("3r", "fixed-battery"), laws=(ZeroReactionTorque(),), start=Start(guess=GUESS_3R))


@_preset("initial-3r-dls", "4.1", "as initial-3r, solved by damped least squares")
def _initial_3r_dls():
    return dict(_initial_3r(), solver=Solver("damped-least-squares", damping=0.01))


@_preset("sliding-battery-3r", "4.2", "3R arm, zero reaction torque and the static sliding battery")
def _sliding_battery_3r():
    return dict(model=uam("3r", "slider"), laws=(ZeroReactionTorque(), StaticSlider("qc")),
                start=Start(guess=GUESS_3R),
                bodies=BodySets(cog=ARM_3R, torque=ARM_3R, zrt=ARM_3R + ("battery",)))


@_preset("arm-on-slider-3r", "4.3", "3R arm on the sliding battery, zero reaction torque, weighted minimum norm")
def _arm_on_slider_3r():
    return dict(model=uam("3r", "arm-on-slider"), laws=(ZeroReactionTorque(),), start=Start(guess=GUESS_3R),
                solver=Solver("weighted-min-norm"),
                bodies=BodySets(cog=ARM_3R, torque=ARM_3R, zrt=("battery",) + ARM_3R))


def preset_names() -> list[str]:
    return list(PRESETS)


def preset(name: str, duration: float = 19.0, **changes) -> Scenario:
    """The named preset with the figure-eight of period ``duration`` (s; the study's 19 or 10).

    Keyword arguments replace scenario fields (``trajectory=…``, ``solver=…``).
    """
    if name not in PRESETS:
        raise field_error("preset", f"one of {', '.join(PRESETS)}", name)
    section, description, build = PRESETS[name]
    fields = dict(name=name, description=f"study §{section}: {description}",
                  trajectory=FigureEight(period=float(duration)))
    fields.update(build())
    fields.update(changes)
    return Scenario(**fields)


# the load-picking presets (study §5) register themselves into PRESETS
from . import payload  # noqa: E402,F401
