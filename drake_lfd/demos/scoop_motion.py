"""The scoop-and-lift motion as keyframes of the tool frame T, relative to the stack frame K.

`ScoopMotion` holds the knobs a teacher varies; `scoop_keyframes` turns it into timed
poses and the true phase boundaries: approach (until the blade touches the stack top),
contact and sliding (pressing while sliding under the object, then closing the fingers),
lifting. The recipe is the prototype's (DRAKE_NOTES.md): blade pitched tip-down, touch,
press, slide past the object's far side with a smooth profile, close, lift a little, then
tilt back while lifting.
"""

import dataclasses as dc

import numpy as np
from pydrake.math import RigidTransform, RotationMatrix

from drake_lfd.demos.keyframes import KeyframeTrajectory
from drake_lfd.execution.profiles import minimum_jerk
from drake_lfd.station.objects import OBJECT_SPECS


@dc.dataclass
class ScoopMotion:
    # Blade pitch, tip down, during approach and slide, degrees.
    pitch_deg: float = 4.0
    # Where the tip touches the stack top, behind its near edge, m.
    touch_offset: float = 0.006
    # Commanded depth of the tip below the stack top while sliding (the press), m.
    press_depth: float = 0.004
    # How far past the object's far edge (where it lay before the push) the tip slides, m:
    # objects ride 2-4 cm forward before they climb onto the blade.
    overshoot: float = 0.05
    # Height above the stack top from which the blade descends to touch, m.
    descend_height: float = 0.03
    # Lateral offset of the slide line from the object's centre, m.
    lateral_offset: float = 0.0
    # Durations, s.
    approach_duration: float = 1.5
    descend_duration: float = 0.6
    settle_duration: float = 0.2
    slide_duration: float = 0.8
    close_duration: float = 0.5
    first_lift_duration: float = 0.3
    lift_duration: float = 1.0
    hold_duration: float = 0.5
    # First lift straight up, then the full lift while tilting the blade back, m and deg.
    first_lift: float = 0.015
    lift_height: float = 0.12
    tilt_back_deg: float = 8.0
    # Finger closure commanded before the lift, 0 open ... 1 closed.
    finger_closure: float = 1.0


@dc.dataclass
class ScoopPlan:
    times: list          # keyframe times, s
    X_WT: list           # keyframe poses of T in W
    phases: dict         # true phase boundaries: approach_end, sliding_end, end
    close_start: float   # finger closing starts, s
    close_end: float
    warps: list = None   # per segment, a hand's warp of its stroke (None: minimum jerk as it is)
    offsets: object = None   # t -> (dp_W, drot_W): a hand's tremor and press wander (None: none)
    hand: dict = None    # what the hand did (demos/human_hand.HandMotion.summary), for the sidecar

    def trajectory(self):
        """The KeyframeTrajectory the scripted scoop follows."""
        return KeyframeTrajectory(self.times, self.X_WT, self.warps, self.offsets)

    def with_hand(self, hand_motion, press_depth):
        """This plan as a human hand moves it (demos/human_hand.HandMotion.applied_to)."""
        times, poses, warps, phases, close_start, close_end, offsets = hand_motion.applied_to(
            self, self.trajectory(), press_depth)
        return ScoopPlan(times, poses, phases, close_start, close_end, warps, offsets, hand_motion.summary())


def _inverse_minimum_jerk(s):
    lo, hi = 0.0, 1.0
    for _ in range(50):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if minimum_jerk(mid) < s else (lo, mid)
    return 0.5 * (lo + hi)


def tool_frame_in_stack(x, y, z, pitch_deg):
    """X_KT: the tool frame T at (x, y, z) in the stack frame K, the blade heading +x_K pitched
    `pitch_deg` tip-down."""
    return RigidTransform(RotationMatrix.MakeYRotation(np.radians(pitch_deg)), [x, y, z])


def scoop_keyframes(scenario, X_WT_start, motion=ScoopMotion(), X_WK=None, t0=0.0):
    """The timed keyframes of one scoop, starting from the tool pose X_WT_start at t0.

    X_WK: where the motion believes the stack is (default: the scenario's nominal pose).
    """
    from drake_lfd.station.sim.station import X_WK_of

    X_WK = X_WK if X_WK is not None else X_WK_of(scenario)
    spec = OBJECT_SPECS[scenario.object] if scenario.object else OBJECT_SPECS["book"]
    m = motion
    y = scenario.object_lateral_offset + m.lateral_offset
    slide_end_x = scenario.object_edge_gap + spec.depth + m.overshoot
    low = -m.press_depth
    tilted = m.pitch_deg - m.tilt_back_deg
    steps = [
        (m.approach_duration, tool_frame_in_stack(m.touch_offset, y, m.descend_height, m.pitch_deg)),
        (m.descend_duration, tool_frame_in_stack(m.touch_offset, y, low, m.pitch_deg)),
        (m.settle_duration, tool_frame_in_stack(m.touch_offset, y, low, m.pitch_deg)),
        (m.slide_duration, tool_frame_in_stack(slide_end_x, y, low, m.pitch_deg)),
        (m.close_duration, tool_frame_in_stack(slide_end_x, y, low, m.pitch_deg)),
        (m.first_lift_duration, tool_frame_in_stack(slide_end_x, y, low + m.first_lift, m.pitch_deg)),
        (m.lift_duration, tool_frame_in_stack(slide_end_x - 0.01, y, m.lift_height, tilted)),
        (m.hold_duration, tool_frame_in_stack(slide_end_x - 0.01, y, m.lift_height, tilted)),
    ]
    times, poses = [t0], [X_WT_start]
    for duration, X_KT in steps:
        times.append(times[-1] + duration)
        poses.append(X_WK @ X_KT)
    # The tip reaches the stack top during the descent, where the blend has covered this
    # fraction of the way down:
    touch = _inverse_minimum_jerk(m.descend_height / (m.descend_height + m.press_depth))
    phases = {"approach_end": times[1] + touch * m.descend_duration,
              "sliding_end": times[5], "end": times[-1]}
    return ScoopPlan(times, poses, phases, close_start=times[4], close_end=times[5])
