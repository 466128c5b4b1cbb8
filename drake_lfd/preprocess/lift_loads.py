"""The load the blade carries early in the lift, per recording: what the retry's failure model
(learning/lift_check.py) learns from, loaded lifts from the demos and empty ones from recorded
failed attempts.

The load is what the supervisor judges (execution/supervision.py): `lift_judge_delay_s` after
the lift begins, the tared, filtered normal force of the tool wrench with the sign of an object
pressing on the blade (-normal_force_sign). The lift begins at the sidecar's true
`sliding_end` where the recording has one, else at the segmentation's lift event.
"""

import numpy as np

from drake_lfd.errors import DemoFormatError


def lift_start(conditioned, lift_event_time=None):
    """When the lift began, s on the recording's clock: the sidecar's sliding_end, else
    lift_event_time; DemoFormatError naming the recording when neither is known."""
    phases = (conditioned.sidecar or {}).get("phases") or {}
    if "sliding_end" in phases:
        return float(phases["sliding_end"])
    if lift_event_time is None:
        raise DemoFormatError(f"{conditioned.name}: sidecar: expected phases.sliding_end (when its lift began)")
    return float(lift_event_time)


def lift_load(conditioned, start, config):
    """The blade's load (N, > 0 when an object presses on it) `config.lift_judge_delay_s` after
    the lift's `start`, from a ConditionedDemo's tared, filtered T-frame wrench."""
    at = start + config.lift_judge_delay_s
    if not conditioned.t[0] <= at <= conditioned.t[-1]:
        raise DemoFormatError(f"{conditioned.name}: the recording ends at {conditioned.t[-1]:.3f} s, before "
                              f"{config.lift_judge_delay_s} s into its lift ({at:.3f} s)")
    normal = conditioned.wrench[:, config.normal_force_index] * config.normal_force_sign
    return float(-np.interp(at, conditioned.t, normal))


def empty_lift_loads(conditioned_failures, config):
    """((M,) the loads of the recorded failed attempts that were empty lifts, [names of those that
    were not]). Each sidecar must say success false; one whose `failure` is "dropped" (the object
    rode the blade, then was lost: the teacher's ground truth, or a user's label) is not an empty
    lift when the supervisor judges, and is left out. Without a `failure` field a failed attempt
    counts as an empty lift."""
    loads, dropped = [], []
    for c in conditioned_failures:
        sidecar = c.sidecar or {}
        if sidecar.get("success") is not False:
            raise DemoFormatError(f"{c.name}: sidecar: expected 'success': false (an empty-lift recording is a "
                                  f"failed attempt)")
        if sidecar.get("failure") not in (None, "empty lift", "dropped"):
            raise DemoFormatError(f"{c.name}: sidecar: field 'failure': expected 'empty lift' or 'dropped', "
                                  f"got {sidecar['failure']!r}")
        if sidecar.get("failure") == "dropped":
            dropped.append(c.name)
            continue
        loads.append(lift_load(c, lift_start(c), config))
    return np.array(loads, dtype=float), dropped
