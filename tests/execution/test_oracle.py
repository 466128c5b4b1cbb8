"""The oracle switcher's rule: the primitives on the true phase, the retry's restart."""

import math

from drake_lfd.execution.oracle import OracleRules, OracleState, oracle_step
from drake_lfd.execution.sequencer import SupervisorMode

RULES = OracleRules(touch_force=0.5, close_lead_s=0.5, lockout_s=1.2)
DT = 0.01


def run(state, t0, seconds, force, on_blade, mode=SupervisorMode.RUN):
    """Steps from t0 for `seconds` on constant evidence -> (state, the time after)."""
    t = t0
    for _ in range(int(round(seconds / DT))):
        state = oracle_step(RULES, state, t, force, on_blade, mode)
        t = round(t + DT, 9)
    return state, t


def test_the_touch_starts_the_slide_and_a_graze_does_not():
    state, t = run(OracleState(), 0.0, 1.0, force=0.4, on_blade=False)
    assert state.decided == 1
    state = oracle_step(RULES, state, t, 0.5, False)
    assert state.decided == 2 and not state.closing
    # Lifted off the stack while sliding, the slide stays decided.
    assert oracle_step(RULES, state, t + DT, 0.0, False).decided == 2


def test_the_fingers_close_on_the_blade_and_the_lift_follows_by_the_lead():
    state, t = run(OracleState(decided=2), 1.0, 0.3, force=5.0, on_blade=False)
    state = oracle_step(RULES, state, t, 5.0, True)
    assert state.closing and state.decided == 2 and state.closing_since == t
    state, after = run(state, round(t + DT, 9), 0.48, force=5.0, on_blade=True)
    assert state.decided == 2
    state, _ = run(state, after, 0.02, force=5.0, on_blade=True)
    assert state.decided == 3
    # The object sliding off the blade does not undo the decision.
    assert oracle_step(RULES, state, 3.0, 5.0, False).decided == 3


def test_a_retry_restarts_the_approach_and_holds_it_through_the_lockout():
    state = OracleState(decided=3, closing=True, closing_since=2.0)
    state = oracle_step(RULES, state, 4.0, 5.0, False, SupervisorMode.RETRY)
    assert (state.decided, state.closing, math.isnan(state.closing_since)) == (1, False, True)
    # The scoop touches the stack while backing off: not the contact.
    state, t = run(state, 4.01, 1.18, force=5.0, on_blade=False, mode=SupervisorMode.RETRY)
    assert state.decided == 1
    state, _ = run(state, t, 0.03, force=5.0, on_blade=False, mode=SupervisorMode.RUN)
    assert state.decided == 2
