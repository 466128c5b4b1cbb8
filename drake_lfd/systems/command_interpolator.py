"""Joint commands at the robot's rate from a slower diff IK: linear interpolation in C++."""

import numpy as np
from pydrake.systems.primitives import LinearSystem

from drake_lfd.errors import ConfigError


def make_command_interpolator(size, input_period, output_period):
    """A discrete LinearSystem (every `output_period`) that ramps linearly between successive
    values of a signal held for `input_period` (a whole number N of output periods): the mean
    of its last N samples, which for a zero-order-held staircase is exactly the straight line
    from the previous value to the current one, reached N - 1 samples after the step. Fed a
    diff IK that solves for the pose one `input_period` ahead, the ramp arrives on time; each
    command lies between two solutions within the joint limits, so it is within them too.

    Input port u0 (size): the held signal (the diff IK's joint positions).
    Output port y0 (size): the interpolated signal (to panda.position).
    State: the last N - 1 input samples; set all of them to the start value (`hold_at`).
    """
    ratio = input_period / output_period
    n = int(round(ratio))
    if n < 1 or abs(n - ratio) > 1e-6:
        raise ConfigError(f"command interpolator: input period {input_period} s must be a whole number "
                          f"of output periods {output_period} s")
    taps = n - 1
    eye = np.eye(size)
    A = np.kron(np.eye(taps, k=-1), eye)  # shift the delay line by one sample
    B = np.kron(np.eye(taps, 1), eye)  # the newest sample enters at the front
    C = np.kron(np.ones((1, taps)), eye) / n
    system = LinearSystem(A, B, C, eye / n, output_period)
    system.set_name("command_interpolator")
    return system


def hold_at(context, q):
    """Sets the interpolator's `context` as if its input had been at `q` for a while."""
    q = np.asarray(q, dtype=float)
    context.SetDiscreteState(np.tile(q, context.get_discrete_state_vector().size() // q.size))
