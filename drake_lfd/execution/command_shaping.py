"""The joint command shaped within a real Panda's limits before it leaves.

A real Panda's driver hands every command to libfranka's rate limiter, which tracks a position
through its velocity: on a command that is not already within the velocity, acceleration and
jerk limits it rings (station/sim/driver_command_path.py; in the campaigns through that path,
force spikes over the limit and joint speeds over theirs). The shaper keeps the command within
`MARGIN` x those limits, so that the limiter has nothing to change.

`shape_step(last, u)`: the next ShapedCommand one PERIOD after `last` for the command u (7),
taken as the line through u with the velocity it moved at since the last command (the command
interpolator's ramp): Ruckig's time-optimal, jerk-limited motion (per joint, in the frame moving
with that line) from the last shaped state onto the line, one period along. A command already
within the limits comes out as it went in once its corners are caught (each 10 ms corner of the
interpolator's ramp takes a few ms); one beyond them is followed as closely as the limits allow.
`brake_step(last, u)`: the same motion braking to rest within the limits (time-optimal, where it
comes to rest is where it stays), for a command that must stop: a frozen command is a step that
the driver's limiter rings on.
"""

from typing import NamedTuple

import numpy as np
from ruckig import ControlInterface, InputParameter, OutputParameter, Result, Ruckig, Synchronization

from drake_lfd.robot import libfranka

# Of libfranka's limits: clear of them after the driver's low-pass (which cannot raise a
# derivative's peak) and rounding, and of its velocity-dependent acceleration bound.
MARGIN = 0.9
PERIOD = libfranka.PERIOD
# The line's velocity is followed up to this share of the shaper's velocity limit (Ruckig needs
# room either side of it).
_LINE_SPEED = 0.95


class ShapedCommand(NamedTuple):
    """The shaped command q, its velocity v and acceleration a (7 each), and the command u (7)
    it was shaped toward."""
    q: np.ndarray
    v: np.ndarray
    a: np.ndarray
    u: np.ndarray


def at_rest(q):
    q = np.asarray(q, dtype=float)
    return ShapedCommand(q.copy(), np.zeros_like(q), np.zeros_like(q), q.copy())


def _ruckig(dofs, period, a_max, j_max):
    """A fresh Ruckig, its input (per joint, to rest at 0, within a_max and j_max) and output:
    made per step (~4 us), so no generator outlives its caller (nanobind reports those still
    alive at exit as leaks)."""
    parameters = InputParameter(dofs)
    parameters.synchronization = Synchronization.No
    parameters.target_position = parameters.target_velocity = parameters.target_acceleration = [0.0] * dofs
    parameters.max_acceleration, parameters.max_jerk = a_max, j_max
    return Ruckig(dofs, period), parameters, OutputParameter(dofs)


def shape_step(last, u, v_max=MARGIN * libfranka.V_LIMIT, a_max=MARGIN * libfranka.A_LIMIT,
               j_max=MARGIN * libfranka.J_LIMIT, period=PERIOD):
    """The ShapedCommand one period after `last` for the command u (module doc)."""
    u = np.asarray(u, dtype=float)
    if not np.isfinite(u).all():
        raise ValueError(f"joint position command is not finite: {u}")
    line_v = np.minimum(np.maximum((u - last.u) / period, -_LINE_SPEED * v_max), _LINE_SPEED * v_max)
    otg, parameters, output = _ruckig(len(u), period, a_max.tolist(), j_max.tolist())
    parameters.max_velocity, parameters.min_velocity = (v_max - line_v).tolist(), (-v_max - line_v).tolist()
    parameters.current_position = (last.q - (u - line_v * period)).tolist()
    parameters.current_velocity = (last.v - line_v).tolist()
    parameters.current_acceleration = np.asarray(last.a, dtype=float).tolist()
    result = otg.update(parameters, output)
    if result not in (Result.Working, Result.Finished):
        raise RuntimeError(f"command shaping failed ({result}) from q {last.q}, v {last.v}, a {last.a} toward {u}")
    return ShapedCommand(u + output.new_position, line_v + output.new_velocity, np.array(output.new_acceleration), u)


def brake_step(last, u, a_max=MARGIN * libfranka.A_LIMIT, j_max=MARGIN * libfranka.J_LIMIT, period=PERIOD):
    """The ShapedCommand one period after `last` braking to rest (module doc); u (7), the latest
    command, is kept as the command it was shaped toward (shaping resumes from its velocity)."""
    otg, parameters, output = _ruckig(len(last.q), period, a_max.tolist(), j_max.tolist())
    parameters.control_interface = ControlInterface.Velocity
    parameters.current_position = np.asarray(last.q, dtype=float).tolist()
    parameters.current_velocity = np.asarray(last.v, dtype=float).tolist()
    parameters.current_acceleration = np.asarray(last.a, dtype=float).tolist()
    result = otg.update(parameters, output)
    if result not in (Result.Working, Result.Finished):
        raise RuntimeError(f"braking failed ({result}) from q {last.q}, v {last.v}, a {last.a}")
    return ShapedCommand(np.array(output.new_position), np.array(output.new_velocity),
                         np.array(output.new_acceleration), np.asarray(u, dtype=float))


def shape_sequence(commands):
    """(n, 7) the shaped commands for a sequence of commands (n, 7), from rest at the first."""
    state, rows = at_rest(commands[0]), []
    for u in commands:
        state = shape_step(state, u)
        rows.append(state.q)
    return np.array(rows)
