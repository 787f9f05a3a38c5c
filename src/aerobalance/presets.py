"""The study's configurations as named presets (DESIGN §5): ``preset(name, duration=19)``."""

from __future__ import annotations

from typing import Callable

from .balancing import (CounterweightArm, DynamicSlider, ReactionWheel, StaticPendulum, StaticSlider,
                        ZeroReactionTorque)
from .model import uam
from .model.core import field_error
from .scenario import BodySets, Scenario, Solver, Start, Stops
from .trajectories import FigureEight

GUESS_2R = (("q1", 0.3), ("q2", 1.0))
GUESS_3R = (("q1", 0.3), ("q2", 0.8), ("q3", 0.5))
ARM_2R = ("link1", "link2")
ARM_3R = ("link1", "link2", "link3")
# the 3R zero-torque presets stop at condition 1e4, not 1e6: their healthy runs stay below 1e3, and a
# run crossing a singularity can spin the joints at 1000 rad/s while its estimate stays below 1e6
# (docs/redundant.md); the workspace scans keep the default, which lets them reach the joint limits
STOPS_3R = Stops(condition_limit=1e4)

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


@_preset("initial-3r", "4.1", "3R arm, battery fixed, zero reaction torque without its gravity term (the UAV "
         "carries the arm's weight)")
def _initial_3r():
    # DESIGN §9 D9, docs/redundant.md: with the gravity term no exact run survives the figure-eight (the
    # zero-torque arm must keep its CoG under the UAV, out of reach beyond 181 mm); without it the free
    # start joint q1 = 0.75 rad (q3 > 0) survives 19 s at 1.5 rad/s peak (10 s: ee-error at 8.8 s)
    return dict(model=uam("3r", "fixed-battery"), laws=(ZeroReactionTorque(gravity=False),),
                start=Start(guess=(("q2", -1.17), ("q3", 2.29)), fixed=(("q1", 0.75),)), stops=STOPS_3R)


@_preset("initial-3r-dls", "4.1", "3R arm, battery fixed, zero reaction torque, damped least squares")
def _initial_3r_dls():
    # the full row (gravity term on) from the square start; λ = 2e-3 is the smallest damping of the
    # study's grid that keeps both figure-eights under the study's ≈ 3 rad/s (docs/redundant.md)
    return dict(model=uam("3r", "fixed-battery"), laws=(ZeroReactionTorque(),), start=Start(guess=GUESS_3R),
                solver=Solver("damped-least-squares", damping=2e-3), stops=STOPS_3R)


@_preset("initial-3r-nullspace", "4.1", "3R arm, battery fixed, end-effector rows only; the null space "
         "minimises the arm CoG's horizontal offset from the UAV CoG (thesis ref. [26])")
def _initial_3r_nullspace():
    # starts at the objective's minimum (q3 of the balanced initial-3r branch puts the arm CoG under r_B);
    # k0 = 300: the largest cut of the max UAV displacement on the gain sweep that keeps both
    # figure-eights under the study's ≈ 3 rad/s (docs/redundant.md)
    return dict(model=uam("3r", "fixed-battery"), start=Start(guess=GUESS_3R[:2], fixed=(("q3", 1.161156453096562),)),
                solver=Solver("weighted-min-norm", nullspace_gain=300.0))


@_preset("sliding-battery-3r", "4.2", "3R arm, zero reaction torque and the static sliding battery")
def _sliding_battery_3r():
    # the slider and zero-torque start equations coincide, so q1 is free: 0.85 rad (q3 > 0) lies inside
    # the window 0.75–1.10 rad that survives both figure-eights (docs/redundant.md)
    return dict(model=uam("3r", "slider"), laws=(ZeroReactionTorque(), StaticSlider("qc")),
                start=Start(guess=(("q2", -1.37), ("q3", 2.15)), fixed=(("q1", 0.85),)),
                bodies=BodySets(cog=ARM_3R, torque=ARM_3R, zrt=ARM_3R + ("battery",)), stops=STOPS_3R)


@_preset("arm-on-slider-3r", "4.3", "3R arm on the sliding battery, zero reaction torque, weighted minimum norm")
def _arm_on_slider_3r():
    return dict(model=uam("3r", "arm-on-slider"), laws=(ZeroReactionTorque(),), start=Start(guess=GUESS_3R),
                solver=Solver("weighted-min-norm"), stops=STOPS_3R,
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
