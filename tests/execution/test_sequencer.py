"""The primitive sequencer: the switcher's decisions start the slide and the lift, the lift
starts where the slide's phase is, a retry backs off; the first version's slide timer as an
option."""

import dataclasses as dc

import numpy as np
import pytest

from drake_lfd.errors import ConfigError
from drake_lfd.execution.sequencer import (SequencerRules, SequencerState, SupervisorMode, approach_run_out_s,
                                           executed_primitive, finger_closure, guard_descent, retry_push_s,
                                           sequence_step)

RULES = SequencerRules(guard_speed=0.02)
DURATIONS = [1.7, 1.8, 1.8]
DT = 0.01


def advance(state, sensed, mode=SupervisorMode.RUN, steps=1, rules=RULES, closing=False):
    for _ in range(steps):
        state = sequence_step(rules, DURATIONS, state, sensed, mode, DT, closing)
    return state


def test_the_decisions_start_the_slide_and_the_lift():
    state = advance(SequencerState(), sensed=1, steps=50)
    assert (state.primitive, state.elapsed) == (1, pytest.approx(0.5))
    state = advance(state, sensed=2)
    assert (state.primitive, state.elapsed) == (2, 0.0)
    state = advance(state, sensed=2, steps=300)        # no timer: the slide waits for the decision
    assert state.primitive == 2
    state = advance(state, sensed=3)
    assert (state.primitive, state.lead, state.closing) == (3, 0.0, True)


def test_an_early_lift_starts_where_the_slide_is():
    state = advance(SequencerState(2, 1.2), sensed=3)
    assert state.primitive == 3 and state.lead == pytest.approx(DURATIONS[1] - 1.21)


def test_an_early_lift_is_executed_once_the_slide_has_run_out():
    # The supervisor's lift checks and the run's lift timer read the executed primitive: it is
    # the slide's until the early lift's lead has run out.
    state = advance(SequencerState(2, 1.2), sensed=3)
    assert executed_primitive(state) == 2
    state = advance(state, sensed=3, steps=int(np.ceil(state.lead / DT)))
    assert state.primitive == 3 and executed_primitive(state) == 3
    assert executed_primitive(SequencerState(2, 0.3)) == 2 and executed_primitive(SequencerState(1, 0.3)) == 1


def test_the_lift_at_decision_variant_executes_the_lift_when_it_is_decided():
    rules = dc.replace(RULES, lift_at_decision=True)
    state = advance(SequencerState(2, 1.2), sensed=3, rules=rules)
    assert (state.primitive, state.lead, state.closing) == (3, 0.0, True) and executed_primitive(state) == 3


def test_the_fingers_close_when_the_switcher_says_and_stay_closed():
    state = advance(SequencerState(2, 0.2), sensed=2, steps=5)
    assert finger_closure(RULES, DURATIONS, state) == 0.0
    state = advance(state, sensed=2, closing=True)
    state = advance(state, sensed=2, steps=3)
    assert finger_closure(RULES, DURATIONS, state) == 1.0
    assert finger_closure(RULES, DURATIONS, SequencerState(3, 0.0)) == 1.0
    assert finger_closure(RULES, DURATIONS, SequencerState(1, 5.0, closing=True)) == 0.0


def test_a_retry_restarts_the_approach_opens_and_waits_for_contact_again():
    state = SequencerState(3, 0.6, closing=True)
    state = advance(state, sensed=3, mode=SupervisorMode.RETRY)
    # from the approach's start, after the push back (execution/push_back.py)
    assert (state.primitive, state.elapsed, state.closing) == (1, -retry_push_s(RULES), False)
    state = advance(state, sensed=1, mode=SupervisorMode.RETRY, steps=20)
    assert state.primitive == 1
    state = advance(state, sensed=2, mode=SupervisorMode.RETRY)
    assert state.primitive == 2                        # contact again: the slide restarts


def test_the_backoff_retry_restarts_the_approach_before_its_end():
    from drake_lfd.app.ablations import ablated_options
    from drake_lfd.app.controller import ControllerOptions

    rules = ablated_options("backoff-retry", ControllerOptions()).sequencer
    state = advance(SequencerState(3, 0.6, closing=True), sensed=3, mode=SupervisorMode.RETRY, rules=rules)
    assert (state.primitive, state.elapsed) == (1, pytest.approx(DURATIONS[0] - 1.5 - retry_push_s(rules)))


def test_hold_and_stop_freeze():
    state = SequencerState(2, 0.4)
    for mode in (SupervisorMode.HOLD, SupervisorMode.STOP):
        assert advance(state, sensed=3, mode=mode, steps=10).elapsed == 0.4


def test_guard_descent():
    assert guard_descent(RULES, DURATIONS, SequencerState(1, 1.0)) == 0.0
    assert guard_descent(RULES, DURATIONS, SequencerState(1, 2.2)) == pytest.approx(0.5 * RULES.guard_speed)
    assert guard_descent(RULES, DURATIONS, SequencerState(1, 100.0)) == RULES.guard_depth
    # A retry's descent is slower, and its approach runs out later.
    rules = dc.replace(RULES, guard_speed=0.05)
    assert guard_descent(rules, DURATIONS, SequencerState(1, 2.2)) == pytest.approx(0.5 * 0.05)
    assert guard_descent(rules, DURATIONS, SequencerState(1, 2.2), attempt=1) == pytest.approx(0.5 * 0.02)
    assert approach_run_out_s(rules, 1.7, attempt=1) - approach_run_out_s(rules, 1.7) == pytest.approx(
        rules.guard_depth / 0.02 - rules.guard_depth / 0.05)
    with pytest.raises(ConfigError, match="retry_guard_speed"):
        SequencerRules(retry_guard_speed=0.0)


def test_the_slide_timer_ablation_lifts_on_time_only():
    rules = SequencerRules(slide_timer=True)
    state = advance(SequencerState(2, 0.0), sensed=3, steps=100, rules=rules)   # a decided lift is ignored
    assert state.primitive == 2
    assert finger_closure(rules, DURATIONS, state) == 0.0
    state = advance(state, sensed=2, steps=35, rules=rules)
    assert finger_closure(rules, DURATIONS, state) == 1.0          # close_lead_s before the end
    state = advance(state, sensed=2, steps=46, rules=rules)
    assert state.primitive == 3


def test_ablations_join_with_a_plus_applied_in_order():
    from drake_lfd.app.ablations import ablated_options
    from drake_lfd.app.controller import ControllerOptions
    from drake_lfd.errors import ConfigError

    both = ablated_options("no-push-back+same-aim-retry", ControllerOptions()).sequencer
    assert both.retry_push is None and both.retry_edge_margin is None
    assert ablated_options("same-aim-retry", ControllerOptions()).sequencer.retry_push is not None
    with pytest.raises(ConfigError, match="or several joined by"):
        ablated_options("no-push-back+nope", ControllerOptions())


def test_the_keep_aim_ablation_takes_out_the_retrys_step_onto_the_stack_after_a_run_out():
    from drake_lfd.app.ablations import ablated_options
    from drake_lfd.app.controller import ControllerOptions

    assert ControllerOptions().sequencer.run_out_advance == 0.005   # as shipped: one retry_edge_margin
    assert ControllerOptions().sequencer.run_out_advance == ControllerOptions().sequencer.retry_edge_margin
    assert ablated_options("keep-aim-after-run-out", ControllerOptions()).sequencer.run_out_advance == 0.0
