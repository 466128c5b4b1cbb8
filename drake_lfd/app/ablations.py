"""Ablations: the controller with one hand-made rule removed (or one of the first version's
put back), by name, for campaigns that measure what each rule contributes.

`ablated_options(name, options)` returns the ControllerOptions of the ablation; "full" is the
controller as it ships (the switcher's learned decisions with the contact force guard, the
trajectory's low-pass and monotone slide, the press, the empty-slide check, the informed retry
(from the approach's start, aimed at the height the failed attempt touched, and after a slide
nearer the stack's edge) with its hop and, after a slide that lifted nothing, the push back
before it, the guard descent, the contact search (a blocked approach retries higher), the
approach's time limit and the start tare, and behind a driver that rate-limits the command, as a
real Panda's does, the command shaping).
"oracle" switches on the simulator's true phase (execution/oracle.py), the upper bound of any
switcher. "hand-press-gain" puts the press law's hand gain back in place of its derivation
(app/press_loop.py; the default since commit 5b1afc7's variant became it). "slide-timer" is the
first version's decisions (the force guard was its gate, at 25 % of the demonstrated sliding
force; it also wanted the contact for 30 ms). "lift-at-decision" makes the executed lift the decided one (the slide's end is not
played first). "no-slide-check" judges a slide that presses on nothing only after the lift
(execution/supervision.py, rule 5a: the controller up to commit 734fd09); "slide-check", the
variant that made the check the default, is the check as it ships (a no-op on "full"). The
folders made with the variants `derived-press-gain` (5b1afc7), `push-retry` (be5f10a) and
`slide-check` are today's `full`.
"""

import dataclasses as dc

from drake_lfd.errors import ConfigError

ABLATIONS = {
    "full": ("the controller as it ships", {}, {}),
    "no-force-guard": ("- the contact force guard: contact decided by the model alone",
                       dict(contact_force_fraction=None), {}),
    "slide-timer": ("+ the first version's slide timer: the lift after the learned slide duration",
                    dict(slide_timer=True), {}),
    "no-low-pass": ("- the trajectory's low-pass (and monotone slide): the exact GMR", {},
                    dict(trajectory_cutoff_hz=None)),
    "no-monotone": ("- the monotone slide and lift (the low-pass kept)", {}, dict(monotone_slide=False)),
    "no-press": ("- the press: the pose alone while sliding", dict(press_gain=0.0), dict(derive_press_gain=False)),
    "no-retry-hop": ("- the retry's hop over the object", dict(retry_hop=0.0), {}),
    "same-aim-retry": ("- the retry's set-back: a retry after a slide aims at the demos' contact again, not "
                       "5 mm behind the believed stack's near edge", dict(retry_edge_margin=None), {}),
    "keep-aim-after-run-out": ("- the retry's step onto the stack after an approach that ran out: it keeps its aim (the "
                               "controller up to commit 0965c5e)", dict(run_out_advance=0.0), {}),
    "no-guard-descent": ("- the guard descent past the learned approach", dict(guard_depth=0.0), {}),
    "slow-guard-descent": ("+ the first versions' guard descent at 2 cm/s in the first attempt too, not 5 cm/s",
                           dict(guard_speed=0.02), {}),
    "hand-lift-check": ("- the learned failure model of the lift: the hand threshold (0.3 N)", {},
                        dict(learned_lift_check=False)),
    "no-contact-search": ("- the contact search, for a stack whose height is not known within 3 cm: no blocked "
                          "approach (|F| >= 15 N for 0.1 s retries 3 cm higher), and the guard descends 4 cm, not 6",
                          dict(blocked_raise=0.0, guard_depth=0.04),
                          dict(supervisor=dict(blocked_force_N=None))),
    "backoff-retry": ("- the informed retry: a retry restarts the approach 1.5 s before its learned end and "
                      "aims at the believed stack's height, not the touched one (the retry up to "
                      "commit f0acfe5, without the push back)",
                      dict(retry_backoff_s=1.5, retry_keeps_height=False, retry_push=None), {}),
    "no-start-tare": ("- the start tare: the sensor's offset is not measured at rest", {}, dict(start_tare_s=0.0)),
    "hand-press-gain": ("~ the press gain by hand, 0.005 m/(N*s), not derived from the loop (the arm's servo "
                        "and the demos' contact stiffness at the contact pose, the dead time; a gain margin of 2, "
                        "a phase margin of 60 deg)", {}, dict(derive_press_gain=False)),
    "oracle": ("the switcher's decisions replaced by the true phase (sim only): the upper bound", {},
               dict(oracle_switcher=True)),
    "edge-aim": ("+ the first attempt aimed as a retry after a slide is: 5 mm behind the believed stack's near "
                 "edge, not at the demos' contact (9.1 mm behind it)", dict(first_attempt_edge_margin=0.005), {}),
    "anchor-at-command": ("+ the slide anchored at the command at the contact decision, not at the measured tool "
                          "pose: the desired pose goes on without a step", dict(anchor_at_command=True), {}),
    "lift-at-decision": ("+ the lift's motion at the switcher's lift decision, from where the slide is: the slide's "
                         "remaining trajectory is not played first", dict(lift_at_decision=True), {}),
    "slide-check": ("= the empty-slide check as it ships (the variant that became the default): 0.2 s into the "
                    "slide, a blade that presses on nothing (more likely the failed attempts' free air than the "
                    "demos' slide) retries at once", {}, dict(supervisor=dict(slide_check_s=0.2))),
    "no-slide-check": ("- the empty-slide check: a slide that presses on nothing is judged after the lift (the "
                       "controller up to commit 734fd09)", {}, dict(supervisor=dict(slide_check_s=None))),
    "no-command-shaping": ("- the command shaping (execution/command_shaping.py) behind a driver that rate-limits the "
                           "command: the interpolated command as it is, for libfranka's limiter to make what it can of",
                           {}, dict(shape_command=False)),
    "no-command-lag-guard": ("- the supervisor's guard on a slide beyond the robot's limits (rule 2c: the shaped "
                             "command more than 10 mrad from the controller's), behind a driver that rate-limits the "
                             "command", {}, dict(supervisor=dict(max_command_lag_rad=None))),
    "no-push-back": ("- the push back before a retry after a slide that lifted nothing: the retry aims at the "
                     "stack's top again (the controller up to commit be5f10a)", dict(retry_push=None), {}),
}


def ablation_error(name):
    """None if `name` names an ablation, or several joined by "+" (applied in that order), else
    what is wrong, in words."""
    if all(part in ABLATIONS for part in name.split("+")):
        return None
    return f"expected one of {', '.join(ABLATIONS)} (or several joined by '+'), got {name!r}"


def _applied(name, options):
    _, sequencer, controller = ABLATIONS[name]
    supervisor = dc.replace(options.supervisor, **controller.get("supervisor", {}))
    controller = {key: value for key, value in controller.items() if key != "supervisor"}
    return dc.replace(options, sequencer=dc.replace(options.sequencer, **sequencer), supervisor=supervisor,
                      **controller)


def ablated_options(name, options):
    """The ControllerOptions of ablation `name` (or of several joined by "+", e.g.
    "no-push-back+same-aim-retry") applied to `options`; ConfigError if unknown."""
    error = ablation_error(name)
    if error:
        raise ConfigError(f"--ablation: {error}")
    for part in name.split("+"):
        options = _applied(part, options)
    return options
