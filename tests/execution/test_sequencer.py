"""The primitive sequencer: contact starts the slide, time ends it, a retry backs off."""

import pytest

from drake_lfd.execution.sequencer import (SequencerRules, SequencerState, SupervisorMode,
                                       finger_closure, guard_descent, sequence_step)

RULES = SequencerRules(contact_confirm_s=0.0)
DURATIONS = [1.7, 1.8, 1.8]
DT = 0.01


def advance(state, sensed, mode=SupervisorMode.RUN, steps=1):
    for _ in range(steps):
        state = sequence_step(RULES, DURATIONS, state, sensed, mode, DT)
    return state


def test_contact_starts_the_slide_and_its_duration_ends_it():
    state = advance(SequencerState(), sensed=1, steps=50)
    assert (state.primitive, state.elapsed) == (1, pytest.approx(0.5))
    state = advance(state, sensed=2)
    assert (state.primitive, state.elapsed) == (2, 0.0)
    state = advance(state, sensed=3, steps=100)       # a sensed lift does not end the slide early
    assert state.primitive == 2
    state = advance(state, sensed=2, steps=81)
    assert state.primitive == 3


def test_a_retry_backs_off_and_ignores_contact_for_a_while():
    state = SequencerState(3, 0.6)
    state = advance(state, sensed=3, mode=SupervisorMode.RETRY)
    assert state.primitive == 1
    assert state.elapsed == pytest.approx(DURATIONS[0] - RULES.retry_backoff_s)
    lockout_steps = int(RULES.retry_lockout_s / DT)
    state = advance(state, sensed=2, mode=SupervisorMode.RETRY, steps=lockout_steps - 1)
    assert state.primitive == 1                        # still backing off
    state = advance(state, sensed=2, mode=SupervisorMode.RETRY, steps=2)
    assert state.primitive == 2                        # contact again: the slide restarts


def test_hold_and_stop_freeze():
    state = SequencerState(2, 0.4)
    for mode in (SupervisorMode.HOLD, SupervisorMode.STOP):
        assert advance(state, sensed=3, mode=mode, steps=10).elapsed == 0.4


def test_guard_descent_and_finger_closure():
    assert guard_descent(RULES, DURATIONS, SequencerState(1, 1.0)) == 0.0
    assert guard_descent(RULES, DURATIONS, SequencerState(1, 2.2)) == pytest.approx(0.5 * RULES.guard_speed)
    assert guard_descent(RULES, DURATIONS, SequencerState(1, 100.0)) == RULES.guard_depth
    assert finger_closure(RULES, DURATIONS, SequencerState(2, 1.0)) == 0.0
    assert finger_closure(RULES, DURATIONS, SequencerState(2, 1.35)) == 1.0
    assert finger_closure(RULES, DURATIONS, SequencerState(3, 0.0)) == 1.0
    assert finger_closure(RULES, DURATIONS, SequencerState(1, 5.0)) == 0.0


def test_one_spurious_contact_step_does_not_start_the_slide():
    rules = SequencerRules(contact_confirm_s=0.03)
    state = SequencerState()
    for sensed in (2, 1, 2, 2, 1):
        state = sequence_step(rules, DURATIONS, state, sensed, SupervisorMode.RUN, DT)
    assert state.primitive == 1
    for _ in range(3):
        state = sequence_step(rules, DURATIONS, state, 2, SupervisorMode.RUN, DT)
    assert state.primitive == 2
