"""The force stop's rule: a sustained force over the limit latches at the command rate, the
command ramps continuously to the positions measured at the latch and holds them; spikes pass."""

import numpy as np

from drake_lfd.execution.force_stop import ForceStopRules, ForceStopState, force_stop_command, force_stop_update

RULES = ForceStopRules(limit_N=40.0, trip_ticks=5, ramp_ticks=4)
QUIET = np.array([0.0, 0.0, -20.0, 0.5, 0.0, 0.0])
OVER = np.array([30.0, 0.0, -30.0, 0.0, 0.0, 0.0])     # |F| = 42.4 N
Q_MEASURED, Q_COMMAND = np.linspace(-1.0, 1.0, 7), np.linspace(-1.0, 1.0, 7) + 0.004


def steps(wrenches, state=ForceStopState(), q_command=Q_COMMAND):
    for wrench in wrenches:
        state = force_stop_update(RULES, state, wrench, np.r_[Q_MEASURED, np.zeros(7)][:7], q_command)
    return state


def test_a_spike_shorter_than_the_trip_passes_and_the_count_restarts():
    state = steps([OVER] * 4)
    assert not state.tripped and state.over == 4
    state = steps([QUIET], state)
    assert not state.tripped and state.over == 0
    state = steps([OVER] * 4 + [QUIET] + [OVER] * 4)
    assert not state.tripped                              # 4 and 4 are not 5 in a row
    q = np.array([0.1, 0.2, 0.3, -1.0, 0.0, 1.5, 0.7])
    assert force_stop_command(RULES, state, q) is q        # the command passes as it is, bit for bit


def test_a_sustained_force_latches_and_the_command_ramps_to_the_measured_positions():
    state = steps([OVER] * 5)
    assert state.tripped and state.since == 0
    np.testing.assert_array_equal(state.q_from, Q_COMMAND)
    np.testing.assert_array_equal(state.q_hold, Q_MEASURED)
    # Continuous: the first held command is the command at the latch, then a smoothstep to the hold.
    commands = [force_stop_command(RULES, state, Q_COMMAND + 1.0)]
    for _ in range(6):
        state = steps([QUIET], state)                       # the force gone: the stop is final
        commands.append(force_stop_command(RULES, state, Q_COMMAND + 1.0))
    fractions = [(c - Q_COMMAND)[0] / (Q_MEASURED - Q_COMMAND)[0] for c in commands]
    np.testing.assert_allclose(fractions, [0.0, 0.15625, 0.5, 0.84375, 1.0, 1.0, 1.0], atol=1e-9)
    np.testing.assert_array_equal(commands[-1], Q_MEASURED)
    assert state.tripped and state.since == RULES.ramp_ticks


def test_the_state_round_trips_through_its_vector():
    state = steps([OVER] * 5)
    assert len(state.as_vector()) == 17
    again = ForceStopState.from_vector(state.as_vector())
    assert (again.over, again.tripped, again.since) == (state.over, state.tripped, state.since)
    np.testing.assert_array_equal(again.q_from, state.q_from)
    np.testing.assert_array_equal(again.q_hold, state.q_hold)
