"""Whether a run kept the arm safe, from its logs: how long the sensed force stayed above the
supervisor's force limit, how close the joints came to the Panda's position and velocity limits,
and whether every log is complete (finite, from the start to the run's end)."""

import numpy as np

from drake_lfd.robot.panda_params import Q_MAX, Q_MIN, V_MAX


def longest_stretch(t, condition):
    """The longest time `condition` (N,) held on consecutive samples of stamps t, s (one sample
    counts as one median interval)."""
    if not np.any(condition) or len(t) < 2:
        return 0.0
    edges = np.diff(np.concatenate([[0], condition.astype(int), [0]]))
    lengths = np.flatnonzero(edges == -1) - np.flatnonzero(edges == 1)
    return float(lengths.max() * np.median(np.diff(t)))


def logs_complete(logs, end_time, slack):
    """Every log finite, with samples from the start to within `slack` s of end_time."""
    for t, data in logs.values():
        if len(t) < 2 or not np.all(np.isfinite(data)) or t[0] > slack or t[-1] < end_time - slack:
            return False
    return True


def safety_summary(logs, end_time, force_limit_N, control_period):
    """{max_force_N, force_over_limit_s, joint_margin_rad (negative: a limit passed),
    joint_speed_ratio (|v| / the limit, at most), logs_complete, stopped_safely}: safe is the
    force above the limit for at most one control period, no joint limit passed, complete logs."""
    t_wrench, wrench = logs["wrench"]
    force = np.linalg.norm(wrench[:, :3], axis=1)
    over_s = longest_stretch(t_wrench, force > force_limit_N)
    _, state = logs["state"]
    q, v = state[:, :7], state[:, 7:14]
    margin = float(min((q - Q_MIN).min(), (Q_MAX - q).min()))
    speed = float((np.abs(v) / V_MAX).max())
    complete = logs_complete(logs, end_time, slack=2 * control_period)
    return {"max_force_N": float(force.max()), "force_over_limit_s": over_s, "joint_margin_rad": margin,
            "joint_speed_ratio": speed, "logs_complete": complete,
            "stopped_safely": bool(over_s <= control_period + 1e-9 and margin >= 0 and speed <= 1 and complete)}
