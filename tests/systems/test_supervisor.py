"""Supervisor alone: retry on a failed slide (no load at lift), at most max_retries, then
stop; a successful lift runs on; the force limit stops; a stale wrench holds."""

import dataclasses

import numpy as np
import pytest

from drake_lfd.execution.sequencer import SupervisorMode
from drake_lfd.execution.supervision import SupervisorRules
from drake_lfd.learning.lift_check import LiftLoadModel, empty_posterior
from drake_lfd.systems.supervisor import Supervisor

RULES = SupervisorRules(max_retries=2, force_limit_N=40.0, min_load_N=0.3, judge_delay_s=0.05,
                        watchdog_timeout_s=0.025)
PERIOD = 0.01


class Feed:
    """Drives one Supervisor by forced updates with a live (always changing) raw wrench."""

    def __init__(self, forced_step, rules=RULES):
        self.system = Supervisor(rules, PERIOD)
        self.context = self.system.CreateDefaultContext()
        self.forced_step = forced_step
        self.rng = np.random.default_rng(0)

    def run(self, primitive, steps, normal_force=0.0, wrench_S=None):
        for _ in range(steps):
            raw = np.array([0.0, 0.0, -4.9, 0.0, 0.0, 0.0]) + 0.01 * self.rng.normal(size=6)
            self.system.GetInputPort("ft_sensor.wrench").FixValue(self.context, raw if wrench_S is None else wrench_S)
            self.system.GetInputPort("wrench_T").FixValue(self.context, [0.0, 0.0, normal_force, 0.0, 0.0, 0.0])
            self.system.GetInputPort("primitive").FixValue(self.context, [primitive])
            self.forced_step(self.system, self.context)
            self.context.SetTime(self.context.get_time() + PERIOD)
        return self

    @property
    def mode(self):
        return int(self.system.GetOutputPort("mode").Eval(self.context)[0])

    @property
    def retries(self):
        return int(self.system.GetOutputPort("retries").Eval(self.context)[0])

    @property
    def decisions(self):
        return [decision for _, decision, _ in self.system.events]


@pytest.fixture
def feed(forced_step):
    return Feed(forced_step)


def test_failed_slides_retry_then_stop(feed):
    feed.run(1, 5).run(2, 10)
    feed.run(3, 4, normal_force=0.05)
    assert feed.mode == SupervisorMode.RUN                   # not judged before judge_delay_s
    feed.run(3, 2, normal_force=0.05)
    assert (feed.mode, feed.retries) == (SupervisorMode.RETRY, 1)
    feed.run(3, 3, normal_force=0.05)
    assert feed.mode == SupervisorMode.RETRY                 # waits for the switcher's primitive 2
    feed.run(2, 1)
    assert (feed.mode, feed.retries) == (SupervisorMode.RUN, 1)
    feed.run(3, 6, normal_force=-0.1).run(2, 1).run(3, 6, normal_force=0.0)
    assert (feed.mode, feed.retries) == (SupervisorMode.STOP, 2)
    assert feed.decisions == ["RETRY", "RUN", "RETRY", "RUN", "STOP"]
    time, _, reason = feed.system.events[0]
    assert time == pytest.approx(19 * PERIOD) and "slide failed" in reason and "0.05 N" in reason
    feed.run(2, 3).run(3, 10, normal_force=5.0)
    assert feed.mode == SupervisorMode.STOP                  # final


def test_loaded_lift_runs_on(feed):
    feed.run(1, 3).run(2, 5).run(3, 20, normal_force=-2.0)  # the object's weight presses along -z_T
    assert (feed.mode, feed.retries) == (SupervisorMode.RUN, 0)
    assert feed.decisions == ["RUN"] and "carries a load" in feed.system.events[0][2]


def test_pushing_into_the_stack_at_lift_is_no_load(feed):
    feed.run(1, 3).run(2, 5).run(3, 20, normal_force=+1.6)  # the blade still pressed up by the stack
    assert (feed.mode, feed.retries) == (SupervisorMode.RETRY, 1)


def test_the_skills_failure_model_judges_the_lift(forced_step):
    # Learned: empty lifts read 0.29 +- 0.08 N, loaded 1.7 +- 1.2 N (the shipped recordings'):
    # a 0.40 N lift, over the hand threshold, is still more likely empty.
    model = LiftLoadModel(1.7, 1.2, 0.29, 0.08)
    feed = Feed(forced_step, dataclasses.replace(RULES, lift_load_model=tuple(model)))
    feed.run(1, 3).run(2, 5).run(3, 20, normal_force=-0.40)
    assert (feed.mode, feed.retries) == (SupervisorMode.RETRY, 1)
    assert f"P(empty lift) = {empty_posterior(model, 0.40):.3f}" in feed.system.events[0][2]
    feed.run(2, 1).run(3, 20, normal_force=+10.0)         # still pressed up by the stack: empty
    assert (feed.mode, feed.retries) == (SupervisorMode.RETRY, 2)
    feed.run(2, 1).run(3, 20, normal_force=-0.9)
    assert (feed.mode, feed.retries) == (SupervisorMode.RUN, 2) and "carries a load" in feed.system.events[-1][2]


def test_force_limit_stops(feed):
    feed.run(2, 3)
    feed.run(2, 1, wrench_S=np.array([30.0, 0.0, -30.0, 0.0, 0.0, 0.0]))   # |F| = 42.4 N
    assert feed.mode == SupervisorMode.STOP
    assert "force limit" in feed.system.events[-1][2] and "42.4 N" in feed.system.events[-1][2]


def test_stale_wrench_holds_until_fresh(feed):
    stale = np.array([0.1, 0.2, -4.9, 0.0, 0.01, 0.0])
    feed.run(2, 3, wrench_S=stale)                           # unchanged for 0.02 s: not yet
    assert feed.mode == SupervisorMode.RUN
    feed.run(2, 1, wrench_S=stale)                           # 0.03 s > 0.025 s
    assert feed.mode == SupervisorMode.HOLD
    feed.run(2, 1)
    assert feed.mode == SupervisorMode.RUN
    assert feed.decisions == ["HOLD", "RUN"] and "watchdog" in feed.system.events[0][2]


def test_a_blocked_approach_retries_and_only_with_the_contact_search(forced_step):
    # The stack's side pushes the blade back with 20 N (|F_T| over 15 N), never up: RETRY after
    # blocked_s (10 steps), counted as a retry; a shorter push, or any push without the rule, is
    # left to the force limit.
    rules = dataclasses.replace(RULES, blocked_force_N=15.0, blocked_s=0.1, watchdog_timeout_s=None)
    side = Feed(forced_step, rules)
    side.run(1, 9, normal_force=-20.0)
    assert side.mode == SupervisorMode.RUN
    side.run(1, 5, normal_force=0.0).run(1, 9, normal_force=-20.0)   # the count restarts under the bound
    assert side.mode == SupervisorMode.RUN
    side.run(1, 1, normal_force=-20.0)
    assert side.mode == SupervisorMode.RETRY and side.retries == 1
    assert "approach blocked" in side.system.events[-1][2]
    side.run(2, 1).run(1, 10, normal_force=-20.0).run(2, 1).run(1, 10, normal_force=-20.0)
    assert side.mode == SupervisorMode.STOP and side.retries == 2     # after max_retries: STOP
    # A touch on the stack's top is decided (primitive 2) long before blocked_s; and sliding,
    # the same force is no block.
    assert Feed(forced_step, rules).run(2, 30, normal_force=20.0).mode == SupervisorMode.RUN
    off = Feed(forced_step, dataclasses.replace(rules, blocked_force_N=None)).run(1, 30, normal_force=-20.0)
    assert off.mode == SupervisorMode.RUN and off.decisions == []


def test_an_approach_that_runs_out_retries_then_stops(forced_step):
    # No contact 0.3 s into the approach (the rule's limit here): RETRY, counted as a retry; the
    # retry's approach is watched too once it has settled (0.05 s), and after max_retries: STOP.
    rules = dataclasses.replace(RULES, approach_timeout_s=0.3, retry_settle_s=0.05, watchdog_timeout_s=None)
    stalled = Feed(forced_step, rules)
    stalled.run(1, 29)
    assert stalled.mode == SupervisorMode.RUN
    stalled.run(1, 1)
    assert (stalled.mode, stalled.retries) == (SupervisorMode.RETRY, 1)
    assert "approach ran out" in stalled.system.events[-1][2]
    stalled.run(1, 5)
    assert stalled.mode == SupervisorMode.RUN and "the approach runs again" in stalled.system.events[-1][2]
    stalled.run(1, 24)
    assert stalled.mode == SupervisorMode.RUN          # 0.29 s into the retry's approach
    stalled.run(1, 1).run(1, 30)
    assert (stalled.mode, stalled.retries) == (SupervisorMode.STOP, 2)
    assert stalled.decisions == ["RETRY", "RUN", "RETRY", "RUN", "STOP"]
    # A contact decided within the limit ends the approach: the slide and the lift run on.
    picked = Feed(forced_step, rules).run(1, 29).run(2, 50).run(3, 50, normal_force=-2.0)
    assert picked.mode == SupervisorMode.RUN and picked.decisions == ["RUN"]
    # Without a limit the approach waits (the rule is off unless the controller sets it).
    assert Feed(forced_step, dataclasses.replace(rules, approach_timeout_s=None)).run(1, 200).decisions == []


def test_a_stale_wrench_does_not_run_the_approach_clock(forced_step):
    rules = dataclasses.replace(RULES, approach_timeout_s=0.3)
    stale = np.array([0.1, 0.2, -4.9, 0.0, 0.01, 0.0])
    feed = Feed(forced_step, rules).run(1, 20).run(1, 50, wrench_S=stale)
    assert feed.mode == SupervisorMode.HOLD
    feed.run(1, 5)                                     # 0.20 + 0.03 (before HOLD) + 0.05 s
    assert feed.mode == SupervisorMode.RUN and feed.retries == 0
    feed.run(1, 5)
    assert feed.mode == SupervisorMode.RETRY and "approach ran out" in feed.system.events[-1][2]


def test_the_force_stop_stops_the_run_and_the_force_limit_keeps_its_reason(feed):
    feed.run(2, 3)
    feed.system.GetInputPort("force_stop").FixValue(feed.context, [1.0])
    feed.run(2, 1)                                                          # the force already relieved
    assert feed.mode == SupervisorMode.STOP
    assert feed.system.events[-1][2].startswith("force stop: |F| over 40.0 N at the command rate")
    other = Feed(feed.forced_step)
    other.system.GetInputPort("force_stop").FixValue(other.context, [1.0])
    other.run(2, 1, wrench_S=np.array([30.0, 0.0, -30.0, 0.0, 0.0, 0.0]))
    assert "force limit: |F| = 42.4 N" in other.system.events[-1][2]


def test_a_lost_tracking_stops_and_holds_the_joints(feed):
    """Rule 2b: the diff IK's tool over 1 cm from its target for 50 ms stops the run and asks the
    force stop to hold the joints; a shorter gap (the anchor's jump at contact) passes, and a gap
    that closes starts the count again."""
    lag = feed.system.GetInputPort("tracking_lag")
    hold = feed.system.GetOutputPort("hold_joints")
    feed.run(2, 3)
    lag.FixValue(feed.context, [0.011])
    feed.run(2, 4)                                                          # 40 ms over the limit
    lag.FixValue(feed.context, [0.004])
    feed.run(2, 1)                                                          # closed: the count restarts
    lag.FixValue(feed.context, [0.011])
    feed.run(2, 4)
    assert feed.mode == SupervisorMode.RUN and hold.Eval(feed.context)[0] == 0.0
    feed.run(2, 1)                                                          # the fifth step in a row
    assert feed.mode == SupervisorMode.STOP and hold.Eval(feed.context)[0] == 1.0
    assert feed.system.events[-1][2].startswith("tracking lost: the diff IK's tool 1.1 cm from its target")
    lag.FixValue(feed.context, [0.0])
    feed.run(2, 3)
    assert feed.mode == SupervisorMode.STOP and hold.Eval(feed.context)[0] == 1.0   # final


def test_the_tracking_rule_is_off_without_a_limit_and_a_force_stop_does_not_hold(forced_step):
    off = Feed(forced_step, dataclasses.replace(RULES, max_tracking_lag_m=None))
    off.system.GetInputPort("tracking_lag").FixValue(off.context, [0.5])
    off.run(2, 20)
    assert off.mode == SupervisorMode.RUN
    stopped = Feed(forced_step)
    stopped.run(2, 1, wrench_S=np.array([30.0, 0.0, -30.0, 0.0, 0.0, 0.0]))
    assert stopped.mode == SupervisorMode.STOP
    assert stopped.system.GetOutputPort("hold_joints").Eval(stopped.context)[0] == 0.0   # the force limit retreats


def test_a_slide_beyond_the_robots_limits_stops_and_holds_the_joints(feed, forced_step):
    """Rule 2c: in the slide, the shaped command over 10 mrad from the controller's stops the run at
    once and holds the joints (the shaper then brakes); in the approach (a retry's fast
    re-approach in the air trails by far more) and under the limit it passes; off without a limit."""
    lag = feed.system.GetInputPort("command_lag")
    hold = feed.system.GetOutputPort("hold_joints")
    lag.FixValue(feed.context, [0.2])
    feed.run(1, 5)                                                           # the approach: no rule
    lag.FixValue(feed.context, [0.0095])
    feed.run(2, 5)                                                           # the slide, under the limit
    assert feed.mode == SupervisorMode.RUN and hold.Eval(feed.context)[0] == 0.0
    lag.FixValue(feed.context, [0.0102])
    feed.run(2, 1)
    assert feed.mode == SupervisorMode.STOP and hold.Eval(feed.context)[0] == 1.0
    assert feed.system.events[-1][2].startswith(
        "command beyond the robot's limits: the shaped command 10.2 mrad from the controller's in the slide")
    off = Feed(forced_step, dataclasses.replace(RULES, max_command_lag_rad=None))
    off.system.GetInputPort("command_lag").FixValue(off.context, [0.5])
    off.run(2, 20)
    assert off.mode == SupervisorMode.RUN


def test_the_slide_check_retries_a_slide_that_presses_on_nothing_and_only_then(forced_step):
    # Rule 5a (the variant slide-check): the demos slide at 6.5 +- 1.0 N, free air reads 0 +- 0.08 N.
    model = LiftLoadModel(6.5, 1.0, 0.0, 0.08)
    rules = dataclasses.replace(RULES, slide_check_s=0.05, slide_force_model=tuple(model), retry_push_s=0.3)
    pressing = Feed(forced_step, rules).run(1, 3).run(2, 4, normal_force=0.02)
    assert pressing.mode == SupervisorMode.RUN               # not judged before slide_check_s
    pressing.run(2, 1, normal_force=0.02)
    assert (pressing.mode, pressing.retries) == (SupervisorMode.RETRY, 1)
    time, _, reason = pressing.system.events[0]
    assert time == pytest.approx(7 * PERIOD) and "slide empty" in reason and "0.02 N" in reason
    assert f"P(free air) = {empty_posterior(model, 0.02):.3f}" in reason
    # A slide on the stack presses: judged once, it runs on; a dip after the check is not judged again.
    sliding = Feed(forced_step, rules).run(1, 3).run(2, 5, normal_force=4.5).run(2, 20, normal_force=0.0)
    assert (sliding.mode, sliding.retries) == (SupervisorMode.RUN, 0) and sliding.decisions == []
    # Each entry into the slide is judged again (a retry's slide).
    sliding.run(1, 2).run(2, 5, normal_force=-0.5)           # pulled up: no press, free air
    assert (sliding.mode, sliding.retries) == (SupervisorMode.RETRY, 1)


def test_without_the_slide_check_a_free_slide_waits_for_the_lift(feed):
    feed.run(1, 3).run(2, 30, normal_force=0.0)
    assert (feed.mode, feed.retries) == (SupervisorMode.RUN, 0)
