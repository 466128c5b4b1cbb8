"""The force stop's rule: a force over the limit for trip_ticks command steps in a row latches, the
command ramps continuously to the positions measured at the latch and holds them; spikes pass, and
a step under the limit changes no state."""

import numpy as np

from drake_lfd.execution.force_stop import (ForceStopRules, ForceStopState, force_stop_command, force_stop_update,
                                            over_limit)

RULES = ForceStopRules(limit_N=40.0, trip_ticks=5, ramp_ticks=4)
QUIET = np.array([0.0, 0.0, -20.0, 0.5, 0.0, 0.0])
OVER = np.array([30.0, 0.0, -30.0, 0.0, 0.0, 0.0])     # |F| = 42.4 N
Q_MEASURED, Q_COMMAND = np.linspace(-1.0, 1.0, 7), np.linspace(-1.0, 1.0, 7) + 0.004


def steps(wrenches, state=ForceStopState(), first=0):
    for step, wrench in enumerate(wrenches, start=first):
        state = force_stop_update(RULES, state, step, wrench, Q_MEASURED, Q_COMMAND)
    return state


def test_the_limit_is_the_supervisor_s():
    assert over_limit(RULES, OVER) and not over_limit(RULES, QUIET)
    assert not over_limit(RULES, [40.0, 0.0, 0.0, 9.0, 9.0, 9.0])          # at the limit is not over it


def test_a_spike_shorter_than_the_trip_passes_and_a_quiet_step_changes_nothing():
    state = steps([OVER] * 4)
    assert not state.tripped and state.over == 4 and state.last_over == 3
    assert force_stop_update(RULES, state, 4, QUIET, Q_MEASURED, Q_COMMAND) is state
    state = steps([OVER] * 4 + [QUIET] + [OVER] * 4)
    assert not state.tripped and state.over == 4                            # 4 and 4 are not 5 in a row
    q = np.array([0.1, 0.2, 0.3, -1.0, 0.0, 1.5, 0.7])
    assert force_stop_command(RULES, state, 9, q) is q                       # the command as it is


def test_a_sustained_force_latches_and_the_command_ramps_to_the_measured_positions():
    state = steps([QUIET] * 3 + [OVER] * 5)
    assert state.tripped and state.tripped_at == 7
    np.testing.assert_array_equal(state.q_from, Q_COMMAND)
    np.testing.assert_array_equal(state.q_hold, Q_MEASURED)
    assert steps([QUIET, OVER], state, first=8) is state                     # final: nothing moves it
    commands = [force_stop_command(RULES, state, step, Q_COMMAND + 1.0) for step in range(7, 14)]
    fractions = [(c - Q_COMMAND)[0] / (Q_MEASURED - Q_COMMAND)[0] for c in commands]
    np.testing.assert_allclose(fractions, [0.0, 0.15625, 0.5, 0.84375, 1.0, 1.0, 1.0], atol=1e-9)
    np.testing.assert_array_equal(commands[0], Q_COMMAND)                   # continuous at the latch
    np.testing.assert_array_equal(commands[-1], Q_MEASURED)


def test_the_state_round_trips_through_its_vector():
    state = steps([OVER] * 5)
    assert len(state.as_vector()) == 18
    again = ForceStopState.from_vector(state.as_vector())
    assert again[:4] == state[:4]
    np.testing.assert_array_equal(again.q_from, state.q_from)
    np.testing.assert_array_equal(again.q_hold, state.q_hold)


def test_the_supervisor_s_hold_latches_at_once_under_the_limit():
    state = steps([QUIET] * 3)
    held = force_stop_update(RULES, state, 3, QUIET, Q_MEASURED, Q_COMMAND, hold=True)
    assert held.tripped and held.tripped_at == 3
    np.testing.assert_array_equal(held.q_from, Q_COMMAND)
    np.testing.assert_array_equal(held.q_hold, Q_MEASURED)
    midway = steps([OVER] * 2)
    assert force_stop_update(RULES, midway, 2, OVER, Q_MEASURED, Q_COMMAND, hold=True).tripped   # under trip_ticks
    assert force_stop_update(RULES, held, 4, QUIET, Q_MEASURED + 1.0, Q_COMMAND, hold=True) is held   # final
