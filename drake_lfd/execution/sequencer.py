"""Which part of the skill runs now: the primitive sequencer, pure Python (no Drake).

The executed primitive follows the switcher's decisions (execution/switcher.py: the skill's
model and its learned thresholds):
- 1 -> 2 when the switcher has decided contact (the skill re-anchors there);
- 2 -> 3 when it has decided the lift (the slide's duration model, with the contact it sensed);
  the lift's trajectory then starts where the slide's phase is (`lead`: the slide's remaining
  time, when it ends early), so the command does not jump; with `lift_at_decision` (the variant
  lift-at-decision) the lift's own motion starts at the decision, from where the slide is
  (execution/pose_command.py re-anchors it), and the slide's remaining trajectory is not played;
- the fingers close when the switcher says (`closing`, latched), and for the lift;
- a supervisor RETRY restarts the approach (from its start, or a little before the learned
  contact); after a slide (the executed primitive >= 2: a push back follows) `retry_push_s`
  later: the approach's elapsed time runs from minus that.
Past the end of the learned approach without contact (a stack lower than believed), the
pose keeps descending (`guard_speed`; a retry's slower, `retry_guard_speed`), at most `guard_depth`.

The first version's slide timer stays as an option, for the ablation (`slide_timer`, off: the
lift starts when the slide has run its learned duration, the fingers close `close_lead_s`
before, and the switcher's lift decision is ignored). `contact_force_fraction` is the
switcher's contact force guard (execution/switcher.py), kept with the other rules of a run.
"""

import dataclasses as dc
import enum
from typing import NamedTuple, Optional

import numpy as np

from drake_lfd.errors import ConfigError
from drake_lfd.execution.profiles import minimum_jerk
from drake_lfd.execution.push_back import PushBackRules


class SupervisorMode(enum.IntEnum):
    RUN = 0
    RETRY = 1
    HOLD = 2
    STOP = 3


@dc.dataclass(frozen=True)
class SequencerRules:
    # A retry restarts the approach this long before its learned end, s; inf (the default):
    # from its start, clear of the stack and the object for any skill. A fixed back-off
    # depends on the skill's approach: 1.5 s back was ~10 cm behind and 8 cm above the contact
    # on the steady teacher's, only 7 cm behind and 6.3 cm above on the human teacher's, where
    # the blend back came down on the 5 cm wooden block (ablation backoff-retry).
    retry_backoff_s: float = float("inf")
    # After a retry, the switcher stays restarted for this long (the scoop is still backing
    # off and blending back onto the approach; the learned contact is 0.3 s after it), s.
    retry_lockout_s: float = 1.2
    # A retry's motion joins the learned approach within this long, s (before contact is
    # sensed again: joining later would bring the blade down on the object's edge).
    retry_blend_s: float = 0.6
    # ... lifting over whatever lies between (the object, pushed aside) by up to this much, m
    # (the wooden block stands 5 cm: 5 cm of hop from a low lift met it at 40 N).
    retry_hop: float = 0.08
    # Past the learned approach without contact: descend at this speed, m/s. The first versions'
    # 0.02 m/s (ablation slow-guard-descent) met a stack up to 1 cm below the believed so gently
    # (3 N) that the switcher took 70-80 ms to decide the contact (25 of the standard campaign's
    # 100 contacts); 0.0387 (the learned approach's mean descent) up to 60 ms, 0.05 and faster
    # 10-20 ms. The learned approach's fastest descent, 0.121 (its last drop onto the stack),
    # overshot: on a moved stack the blade went past the stack's edge (6 of 200 picks lost) ...
    guard_speed: float = 0.05
    # ... and a retry's, m/s: its aim lies nearer the stack's edge (5 mm behind the believed edge
    # after a slide), where a descent at 0.05 or faster caught the blade under the top's edge (a
    # force-limit stop) or on the stack's side in 5 of 6 moved-stack retries that 0.02 picks.
    retry_guard_speed: float = 0.02
    # ... at most this far, m (the contact search: a stack 4 cm lower than believed needed 4.1 cm;
    # ablation no-contact-search: 4 cm).
    guard_depth: float = 0.06
    # A retry from the approach before it ran out (the supervisor's blocked approach: a stack
    # higher than believed) aims this much higher for that attempt and every later one, m (0 =
    # never; ablation no-contact-search). The learned approach meets a stack up to ~3.3 cm above
    # the believed on its top (the moved-stack campaign), so one raise of 3 cm doubles that.
    blocked_raise: float = 0.03
    # A retry from an approach that ran out (the guard descent complete without contact) aims this
    # much further onto the stack along the slide, m, for that attempt and every later one (0: it
    # keeps its aim, ablation keep-aim-after-run-out, the controller up to commit 0965c5e). A run-out
    # is the blade coming down in front of the stack: the believed edge lies in front of the true
    # one. A retry after a slide aims `retry_edge_margin` behind the believed edge, so with the
    # believed pose 5 mm off, its blade came down at the true edge and slid down the front face;
    # the retry after that, at the same aim, did so again (teacher sessions 7 and 9, injected
    # misses: 7 of 120 episodes lost so). One more margin puts it on the stack's top.
    run_out_advance: float = 0.005
    # A retry after an attempt that touched the stack aims at the height of that touch instead of
    # the believed stack's (the lateral aim stays the nominal one): the touch measured the
    # stack's top, and aiming at a believed height 2 cm off landed retries on the object.
    retry_keeps_height: bool = True
    # A retry after a slide that lifted nothing aims this far behind the believed stack's near
    # edge, m, along the slide (None: at the demos' contact again, ablation same-aim-retry). The
    # shipped demos touch down 9.1 mm behind the edge; an object whose near edge, or a turned
    # object's corner, comes nearer than that is landed on, and every retry at the same aim
    # landed on it again. The margin is the believed pose's error (5 mm in the campaigns): at
    # 3 mm a retry came down in front of the edge, against the stack's side, and never met its top.
    retry_edge_margin: Optional[float] = 0.005
    # The first attempt aims this far behind the believed stack's near edge, m, as a retry after a
    # slide does (None: at the demos' contact, as shipped; the variant `edge-aim`).
    first_attempt_edge_margin: Optional[float] = None
    # The fingers close this long before the expected end of the slide, s (the switcher's
    # look-ahead; with `slide_timer`, before its learned end).
    close_lead_s: float = 0.5
    # The switcher's contact force guard (None = off): contact is decided only while the blade
    # is pushed up by at least this fraction of the demonstrated sliding normal force (the
    # median of the skill's profile): the approach's inertial wrench can fool the model, but it
    # does not push the blade up with newtons.
    contact_force_fraction: Optional[float] = 0.25
    # The first version's slide timer (an ablation): the lift starts when the slide has run its
    # learned duration, whatever the switcher decides.
    slide_timer: bool = False
    # The lift's own motion starts at the switcher's decision (the variant lift-at-decision): the
    # executed primitive is the decided one, and the slide's trajectory left when the decision
    # comes (the duration model's slide ends before the reference demo's: 0.11 s in the shipped
    # skill) is not played. Off: a lift decided early plays the slide's end first (`lead`).
    lift_at_decision: bool = False
    # The slide's anchor at the contact decision (the variant anchor-at-command): the pose the
    # command had there, not the measured tool pose, so that the desired pose goes on without a
    # step. Anchored at the measured pose, the book's pick's desired pose rose 2.1 mm and pitched
    # 0.33 deg in one 10 ms step (the guard descent had commanded the blade below where the stack
    # held it): joint 2 at 2.07 x its acceleration limit (benchmarks/command_smoothness.py).
    anchor_at_command: bool = False
    # While sliding, the desired pose moves along -z_T (into the stack) by an offset that
    # integrates the normal-force error against the demonstrated profile, m/(N*s). The
    # controller replaces this hand value (a ~0.1 s time constant on the arm's ~2 N/mm; 0.02
    # overshot to 47 N) by the gain derived from the loop (app/press_loop.py,
    # ControllerOptions.derive_press_gain); it stays for the ablation hand-press-gain.
    press_gain: float = 0.005
    # The press offset stays within [0, press_max], m.
    press_max: float = 0.012
    # Before a retry's approach, push the object back (execution/push_back.py; None = never:
    # ablation no-push-back): after a slide that lifted nothing, the tip pushes it behind the
    # believed edge (an object lying on the stack's edge, where every retry aimed at the stack's
    # top lands on it again); every retry's approach then starts `retry_push_s` later.
    retry_push: Optional[PushBackRules] = PushBackRules()

    def __post_init__(self):
        if not (self.guard_speed > 0.0 and self.retry_guard_speed > 0.0):
            raise ConfigError(f"SequencerRules: guard_speed and retry_guard_speed must be positive, m/s, got "
                              f"{self.guard_speed}, {self.retry_guard_speed}")
        if self.retry_push is not None and np.isfinite(self.retry_backoff_s):
            # The push plays while the approach's elapsed time runs up to 0: a restart later in
            # the approach would skip the push's start (a jump in the command).
            raise ConfigError(f"SequencerRules: the push back (retry_push) restarts the approach from its start; "
                              f"retry_backoff_s must be inf, got {self.retry_backoff_s}")


def retry_push_s(rules):
    """How long a retry waits for the push back before its approach, s (0 without one)."""
    return 0.0 if rules.retry_push is None else rules.retry_push.total_s


class SequencerState(NamedTuple):  # a tuple: updated every 10 ms, _replace is cheap
    primitive: int = 1       # executed primitive 1, 2, 3
    elapsed: float = 0.0     # s since it started
    last_mode: int = SupervisorMode.RUN
    lead: float = 0.0        # s the lift's phase starts early (the slide's remaining time)
    closing: bool = False    # the fingers close

    def as_vector(self):
        return [float(self.primitive), self.elapsed, float(self.last_mode), self.lead, float(self.closing)]

    @classmethod
    def from_vector(cls, v):
        x = v.tolist() if isinstance(v, np.ndarray) else [float(f) for f in v]
        return cls(int(round(x[0])), x[1], int(round(x[2])), x[3], bool(x[4]))


def sequence_step(rules, durations, state, sensed, mode, dt, closing=False):
    """Advances the sequencer by dt. durations: the skill's learned primitive durations on its
    time axis, s; sensed: the switcher's decided primitive; closing: the switcher's."""
    mode = SupervisorMode(int(mode))
    if mode in (SupervisorMode.HOLD, SupervisorMode.STOP):
        return state._replace(last_mode=mode)
    if mode == SupervisorMode.RETRY and state.last_mode != SupervisorMode.RETRY:
        push_s = retry_push_s(rules) if state.primitive >= 2 else 0.0   # a push back follows a slide
        return SequencerState(1, max(durations[0] - rules.retry_backoff_s, 0.0) - push_s, mode)
    elapsed = state.elapsed + dt
    if state.primitive == 1:
        return SequencerState(2, 0.0, mode) if sensed >= 2 else SequencerState(1, elapsed, mode)
    if state.primitive == 2:
        lift = elapsed >= durations[1] if rules.slide_timer else sensed >= 3
        if lift:
            lead = 0.0 if rules.lift_at_decision else max(durations[1] - elapsed, 0.0)
            return SequencerState(3, 0.0, mode, lead=lead, closing=True)
        return SequencerState(2, elapsed, mode, closing=state.closing or bool(closing))
    return state._replace(elapsed=elapsed, last_mode=mode)


def executed_primitive(state):
    """The primitive whose learned trajectory is running: 2 while a lift decided early still
    plays the slide's remaining `lead` (the supervisor's lift checks, and the run's lift
    timer, count from the lift's own motion), else the sequencer's primitive."""
    if state.primitive == 3 and state.elapsed < state.lead:
        return 2
    return state.primitive


def start_blend_weight(state, blend_from, durations, blend_span=None):
    """Weight (1 -> 0, minimum jerk) of the offset between the measured pose at the approach's
    (re)start and the skill's pose there: the motion starts where the robot is and meets the
    learned approach by its end (or within blend_span s). blend_from: the approach's elapsed
    time at the (re)start."""
    if state.primitive != 1:
        return 0.0
    span = durations[0] - blend_from
    if blend_span is not None:
        span = min(span, blend_span)
    if span <= 0.0:
        return 0.0
    return 1.0 - minimum_jerk((state.elapsed - blend_from) / span)


def guard_speed(rules, attempt):
    """The guard descent's speed in attempt `attempt` (0: the first; a retry's is slower), m/s."""
    return rules.guard_speed if attempt == 0 else rules.retry_guard_speed


def approach_run_out_s(rules, approach_s, attempt=0):
    """How far into an approach of attempt `attempt` (s from its start; approach_s: its learned
    duration) the learned approach and its guard descent have both ended."""
    return approach_s + (rules.guard_depth / guard_speed(rules, attempt) if rules.guard_depth > 0.0 else 0.0)


def guard_descent(rules, durations, state, attempt=0):
    """Extra descent (m, >= 0) once the approach of attempt `attempt` has run out without contact."""
    if state.primitive != 1:
        return 0.0
    return min(max(state.elapsed - durations[0], 0.0) * guard_speed(rules, attempt), rules.guard_depth)


def finger_closure(rules, durations, state):
    """0 open ... 1 closed: closed once the sequencer says closing (the switcher's, latched)
    and for the lift; with `slide_timer`, from `close_lead_s` before the slide's learned end."""
    if state.primitive == 3:
        return 1.0
    if state.primitive == 2 and rules.slide_timer:
        return 1.0 if state.elapsed >= durations[1] - rules.close_lead_s else 0.0
    return 1.0 if state.primitive == 2 and state.closing else 0.0


def press_step(rules, offset, primitive, force_desired, force_measured, dt):
    """The press offset (m, along -z_T) after one step: integrates the normal-force error
    while sliding; zero on the approach; held while lifting (the lift moves away anyway)."""
    if primitive == 1:
        return 0.0
    if primitive == 2:
        offset += rules.press_gain * (force_desired - force_measured) * dt
    return min(max(offset, 0.0), rules.press_max)
