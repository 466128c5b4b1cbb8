"""Retry and safety supervision from the wrench: the thesis's retry of a failed slide, a force
limit and a sensor watchdog. `supervise_step` is the pure rule set (`systems.supervisor.Supervisor` is its LeafSystem).

Rules, in priority order, at every step of `period` seconds:
1. STOP is final.
2. Force limit: |F| of the raw sensor force above `force_limit_N` -> STOP (the pose source
   retreats and holds); the force stop latched at the command rate (execution/force_stop.py:
   over the limit for 5 ms, the joints held) -> STOP.
2b. Tracking lost (off when `max_tracking_lag_m` is None): the diff IK's tool more than
   `max_tracking_lag_m` from the pose it was given (its target, after its solve: the gap it could
   not close) for `tracking_lag_s`, the arm not at speed meanwhile (the caller passes 0 while it
   is: systems/tracking_lag.TrackingLag) -> STOP with the joints held (`hold_joints`; the force
   stop holds them). A joint limit or the arm's reach stalls the IK while the skill's pose runs
   on; once it finds a way again it closes the whole gap at the joint speed limit (wider draws
   than the moved stack's: a 2.5 cm gap, 0.45 s in the making, closed so drove the blade into the
   stack at 0.4 m/s and 52 N). A gap the IK closes at its next solve passes (the anchor's jump at
   contact, up to 1.1 cm), and so does one it leaves moving at its velocity limit: the plan,
   slowed (a retry's fastest move trailed by 2.8 cm for 0.18 s).
2c. Command beyond the robot's limits (behind a driver that rate-limits the command; off when
   `max_command_lag_rad` is None or nothing is shaped): in the slide, the shaped command
   (execution/command_shaping.py) more than `max_command_lag_rad` from the controller's on some
   joint -> STOP with the joints held (the shaper brakes to rest within the limits). The shaping
   follows a command beyond the limits as closely as they allow, joint by joint: the tool leaves
   the learned path, and the time-optimal catch-up returns at speed. A 5-demo skill's slide asked
   joint 2 for 1.65 x its acceleration limit; the shaped command fell 35 mrad behind (the blade
   left the stack), caught up at 0.78 of the joint's speed limit and drove the blade into the
   stack at 114 N, over the force limit for 61 ms. The shipped skill's slides trail by at most
   4.5 mrad; a retry's re-approach in the air by 200 mrad, which this rule leaves alone.
3. Watchdog: the raw wrench bit-identical for longer than `watchdog_timeout_s` -> HOLD; a
   changed sample afterwards -> RUN. (A live sensor is never bit-identical; a noise-free
   simulation at rest can be, so pass None there to disable.)
4. RETRY ends when the switcher reports primitive 2 again, or once the retry's approach has
   run `retry_settle_s` (the switcher and the pose source have restarted; rules 4b and 4c
   then watch the retry's approach too) -> RUN.
4b. Blocked approach (the contact search; off when `blocked_force_N` is None): in primitive 1,
   |F| of the tared, filtered tool force at least `blocked_force_N` for `blocked_s` -> RETRY
   (a retry like the failed slide's, counted against `max_retries`; STOP after them). A
   stack higher than believed meets the blade on its side, which pushes the blade back and
   down without ever pushing it up: the switcher rightly never decides contact, and the
   approach would press on until the force limit or the run's end. The pose source raises its
   aim on such a retry (execution.pose_command).
4c. The approach ran out (off unless `approach_timeout_s` is set: the controller sets it from
   the skill): primitive 1 for `approach_timeout_s` since the start or the last retry, without
   contact -> RETRY, or STOP after `max_retries`. The learned approach and its guard descent
   have ended and the blade rests where nothing pushes it up (on the stack's edge, against its
   side): without this rule it waited there until the run's end.
5a. Empty slide (off when `slide_check_s` is None; the controller sets 0.2 s): `slide_check_s`
   into primitive 2 the normal force of the tared, filtered tool wrench, F_T[normal_force_index]
   (pressing into the stack positive), is judged by `slide_force_model` (a LiftLoadModel over
   that force: the demos' slide and the failed attempts' free air, learning/lift_check.
   slide_press_model): more likely free air than a slide (posterior >= 1/2) -> RETRY (retries +
   1; its approach after the push back, as rule 5's), or STOP after `max_retries`. A blade that
   came down on the object's top and shoves it along the stack presses on nothing (the object
   goes ahead of it), and rule 5 would judge it only once the slide has pushed the object out of
   every retry's reach. Judged once per entry into primitive 2.
5. Failed slide: `judge_delay_s` into primitive 3 the normal force of the tared, filtered tool
   wrench, load_sign * F_T[normal_force_index], is the lift's load (an object's weight on the
   blade, pressing along -z_T; without an object the tare leaves ~0). With the skill's failure
   model (`lift_load_model`, learned from recorded failed attempts: learning/lift_check.py) the
   lift is empty when that is the more likely class (posterior >= 1/2); without one, when the
   load is under the hand threshold `min_load_N`. Empty -> RETRY (retries + 1), or STOP after
   `max_retries` retries. Judged once per entry into primitive 3.
"""

from dataclasses import dataclass
from typing import NamedTuple, Optional

import numpy as np

from drake_lfd.execution.sequencer import SupervisorMode
from drake_lfd.learning.lift_check import LiftLoadModel, empty_posterior


@dataclass(frozen=True)
class SupervisorRules:
    max_retries: int = 2
    force_limit_N: float = 40.0
    min_load_N: float = 0.3
    judge_delay_s: float = 0.5
    watchdog_timeout_s: Optional[float] = 0.25
    normal_force_index: int = 2
    # An object on the blade presses on its top face: a force along -z_T on the tool. The
    # load is load_sign * F_T[normal]; pushing into the stack (the slide failed and the
    # blade is still under the object's edge or on the stack) reads the other sign.
    load_sign: float = -1.0
    # The skill's failure model (a LiftLoadModel), replacing min_load_N; None: the hand threshold.
    lift_load_model: Optional[tuple] = None
    # The blocked approach (rule 4b, the contact search), N: twice the demos' median sliding force
    # (~7 N) and well under the force limit; None = off (ablation no-contact-search).
    blocked_force_N: Optional[float] = 15.0
    # ... held this long, s (contact is decided within ~30 ms of a touch on the stack's top).
    blocked_s: float = 0.1
    # The approach's time limit (rule 4c), s; None = none (the controller sets it from the skill:
    # `approach_time_limit`).
    approach_timeout_s: Optional[float] = None
    # A RETRY ends this long into the retry's approach, s, if primitive 2 has not ended it first
    # (None: only primitive 2 does; the controller sets the sequencer's retry lockout).
    retry_settle_s: Optional[float] = None
    # A retry after a slide that lifted nothing starts its approach this long after its onset
    # (the sequencer's push back, s; 0 = at once): its time in primitive 1 counts from then
    # (rules 4, 4c); the controller sets it.
    retry_push_s: float = 0.0
    # Rule 2b, m: the most the diff IK's tool may trail the pose it was given for longer than
    # `tracking_lag_s`; None = off.
    max_tracking_lag_m: Optional[float] = 0.01
    tracking_lag_s: float = 0.05
    # Rule 2c, rad: the most the shaped command may trail the controller's in the slide; None = off.
    max_command_lag_rad: Optional[float] = 0.01
    # Rule 5a, s into the slide; None = off (the controller's options set 0.2 s) ...
    slide_check_s: Optional[float] = None
    # ... and its model (a LiftLoadModel's fields; the controller fills it in from the skill).
    slide_force_model: Optional[tuple] = None


class SupervisorState(NamedTuple):  # a tuple: updated every 10 ms, _replace is cheap
    mode: int = SupervisorMode.RUN
    retries: int = 0
    judged: bool = False
    lift_elapsed: float = 0.0
    stale_for: float = 0.0
    blocked_for: float = 0.0
    approach_for: float = 0.0   # s in primitive 1 since the start or the last retry (RUN or RETRY)
    lagging_for: float = 0.0    # s the diff IK's tool has trailed its target by more than rule 2b's limit
    hold_joints: bool = False   # stopped by rule 2b: the joints are held where they are
    slide_elapsed: float = 0.0  # s in primitive 2 (rule 5a; kept at 0 while it is off)
    slide_judged: bool = False

    def as_vector(self):
        return np.array([self.mode, self.retries, self.judged, self.lift_elapsed, self.stale_for, self.blocked_for,
                         self.approach_for, self.lagging_for, self.hold_joints, self.slide_elapsed,
                         self.slide_judged], dtype=float)

    @classmethod
    def from_vector(cls, v):
        x = np.asarray(v, dtype=float).tolist()  # Python floats, the same values
        return cls(int(x[0]), int(x[1]), bool(x[2]), x[3], x[4], x[5], x[6], x[7], bool(x[8]), x[9], bool(x[10]))


def supervise_step(rules, state, primitive, wrench_S, wrench_T, wrench_changed, dt, force_stopped=False,
                   tracking_lag_m=0.0, command_lag_rad=0.0):
    """One step of the rules: (new SupervisorState, [(decision name, reason)] decisions taken);
    force_stopped: the force stop has latched; tracking_lag_m: how far the diff IK's tool is from
    the pose it was given while the arm is not at speed (0 while it is), m; command_lag_rad: how
    far the shaped command is from the controller's, the most of any joint (0: not shaped), rad."""
    if state.mode == SupervisorMode.STOP:
        return state, []
    force = float(np.linalg.norm(np.asarray(wrench_S)[:3]))
    if force > rules.force_limit_N:
        return state._replace(mode=SupervisorMode.STOP), [
            ("STOP", f"force limit: |F| = {force:.1f} N > {rules.force_limit_N} N, retreat and stop")]
    if force_stopped:
        return state._replace(mode=SupervisorMode.STOP), [
            ("STOP", f"force stop: |F| over {rules.force_limit_N} N at the command rate, the joints held")]
    if rules.max_tracking_lag_m is not None:
        lagging_for = state.lagging_for + dt if tracking_lag_m > rules.max_tracking_lag_m else 0.0
        state = state._replace(lagging_for=lagging_for)
        if lagging_for >= rules.tracking_lag_s - 1e-9:
            return state._replace(mode=SupervisorMode.STOP, hold_joints=True), [
                ("STOP", f"tracking lost: the diff IK's tool {100 * tracking_lag_m:.1f} cm from its target, over "
                         f"{100 * rules.max_tracking_lag_m:.1f} cm for {rules.tracking_lag_s} s (a joint limit or "
                         f"the reach), the joints held")]
    if rules.max_command_lag_rad is not None and primitive == 2 and command_lag_rad > rules.max_command_lag_rad:
        return state._replace(mode=SupervisorMode.STOP, hold_joints=True), [
            ("STOP", f"command beyond the robot's limits: the shaped command {1e3 * command_lag_rad:.1f} mrad from "
                     f"the controller's in the slide, over {1e3 * rules.max_command_lag_rad:.0f} mrad, the joints "
                     f"braked to rest")]
    stale_for = 0.0 if wrench_changed else state.stale_for + dt
    state = state._replace(stale_for=stale_for)
    if rules.watchdog_timeout_s is not None and stale_for > rules.watchdog_timeout_s:
        if state.mode == SupervisorMode.HOLD:
            return state, []
        return state._replace(mode=SupervisorMode.HOLD), [
            ("HOLD", f"watchdog: wrench unchanged for {stale_for:.3f} s > {rules.watchdog_timeout_s} s")]
    decisions = []
    if state.mode == SupervisorMode.HOLD:
        state = state._replace(mode=SupervisorMode.RUN)
        decisions.append(("RUN", "watchdog: fresh wrench samples again"))
    approach_for = state.approach_for + dt if primitive == 1 else 0.0
    state = state._replace(approach_for=approach_for)
    if state.mode == SupervisorMode.RETRY and primitive == 2:
        state = state._replace(mode=SupervisorMode.RUN)
        decisions.append(("RUN", f"retry {state.retries}: primitive 2 re-entered"))
    if state.mode == SupervisorMode.RETRY and rules.retry_settle_s is not None and \
            approach_for >= rules.retry_settle_s - 1e-9:
        state = state._replace(mode=SupervisorMode.RUN)
        decisions.append(("RUN", f"retry {state.retries}: the approach runs again ({rules.retry_settle_s} s)"))
    if primitive == 1 and rules.approach_timeout_s is not None and state.mode == SupervisorMode.RUN and \
            approach_for >= rules.approach_timeout_s - 1e-9:
        return _retry_or_stop(rules, state, decisions,
                              f"approach ran out: no contact {approach_for:.2f} s into the approach")
    if primitive == 1 and rules.blocked_force_N is not None and state.mode == SupervisorMode.RUN:
        tool_force = float(np.linalg.norm(np.asarray(wrench_T)[:3]))
        blocked_for = state.blocked_for + dt if tool_force >= rules.blocked_force_N else 0.0
        state = state._replace(blocked_for=blocked_for)
        if blocked_for >= rules.blocked_s - 1e-9:
            return _retry_or_stop(rules, state._replace(blocked_for=0.0), decisions,
                                  f"approach blocked: |F_T| = {tool_force:.1f} N >= {rules.blocked_force_N} N "
                                  f"for {rules.blocked_s} s")
    if rules.slide_check_s is not None:
        state, failure = _slide_check(rules, state, primitive, wrench_T, dt)
        if failure:
            return _retry_or_stop(rules, state, decisions, failure, wait_s=rules.retry_push_s)
    if primitive != 3:
        return state._replace(judged=False, lift_elapsed=0.0), decisions
    state = state._replace(lift_elapsed=state.lift_elapsed + dt)
    if state.judged or state.lift_elapsed < rules.judge_delay_s or state.mode != SupervisorMode.RUN:
        return state, decisions
    state = state._replace(judged=True)
    load = rules.load_sign * float(wrench_T[rules.normal_force_index])
    empty, judgement = _lift_judgement(rules, load)
    if not empty:
        return state, decisions + [("RUN", f"lift carries a load: {judgement}")]
    return _retry_or_stop(rules, state, decisions, f"slide failed: load {judgement} at lift",
                          wait_s=rules.retry_push_s)


def _retry_or_stop(rules, state, decisions, failure, wait_s=0.0):
    """RETRY (one more retry) after `failure`, its approach `wait_s` later (the push back after a
    slide), or STOP once the retries are used up."""
    if state.retries < rules.max_retries:
        return state._replace(mode=SupervisorMode.RETRY, retries=state.retries + 1,
                              approach_for=-wait_s), decisions + [
            ("RETRY", f"{failure}, retry {state.retries + 1} of {rules.max_retries}")]
    return state._replace(mode=SupervisorMode.STOP), decisions + [
        ("STOP", f"{failure} after {state.retries} retries")]


def _slide_check(rules, state, primitive, wrench_T, dt):
    """Rule 5a: (the state, the failure's words or None)."""
    if primitive != 2:
        return state._replace(slide_elapsed=0.0, slide_judged=False), None
    state = state._replace(slide_elapsed=state.slide_elapsed + dt)
    if state.slide_judged or state.slide_elapsed < rules.slide_check_s - 1e-9 or state.mode != SupervisorMode.RUN:
        return state, None
    state = state._replace(slide_judged=True)
    force = float(wrench_T[rules.normal_force_index])
    p_free = empty_posterior(LiftLoadModel(*rules.slide_force_model), force)
    if p_free < 0.5:
        return state, None
    return state, f"slide empty: it presses {force:.2f} N, P(free air) = {p_free:.3f}, {rules.slide_check_s} s in"


def _lift_judgement(rules, load):
    """(the lift is empty, the reason's words on the load) for a lift's load, N."""
    if rules.lift_load_model is None:
        empty = load < rules.min_load_N
        return empty, f"{load:.2f} N {'<' if empty else '>='} {rules.min_load_N} N"
    p_empty = empty_posterior(LiftLoadModel(*rules.lift_load_model), load)
    return p_empty >= 0.5, f"{load:.2f} N, P(empty lift) = {p_empty:.3f}"
