"""When a campaign's executed switches came against the simulator's true phase, from its
episodes' run summaries (true_touch_s, executed_slide_s, true_on_blade_s, executed_lift_s,
events; campaigns made before these fields were logged have none).

The contact decision is compared with the blade's first touch of the stack in every episode
whose first decision belongs to its first attempt (it precedes the first RETRY; a blocked
approach retried before any decision is left out): a decision before the touch is decided in the
air, whatever the later attempts did; of those, the ones made once the blade had touched the
object (`true_object_touch_s`: it came down on the object's top, not in the air; campaigns made
before it was logged show "-") are counted apart. The lift is compared with the object coming to rest on
the blade on first attempts that never retried (a retry's lift belongs to a later slide). The switcher's
belief is scored against the true phase on every logged frame of every episode that logged it
(`true_phase_confusion`, app/run_loop.true_phase_summary), and so is its decided primitive (the
learned thresholds on that belief: `decision_phase_confusion`; campaigns made before it was logged
show "-").
"""

from typing import NamedTuple, Optional

import numpy as np

CONTACT_WITHIN_S = 0.030  # issue #12's target: the contact decided within 30 ms of the touch


class SwitchTiming(NamedTuple):
    """contact_delay_s: decision - first touch, per compared episode (negative: in the air;
    -inf: the blade never touched); on_object: of the decisions before the touch, those made once
    the blade had touched the object (None: no episode logged it) and on_object_delay_s their
    decision - the object's first touch; lift_delay_s: lift - object on
    the blade, per first attempt without a retry; guarded: episodes the contact force guard held; frame_accuracy: the
    belief's per episode, and confusion the frames pooled by [true phase - 1][decoded - 1]
    (empty and None: no episode logged it); decision_accuracy and decision_confusion the same of
    the decided primitive."""
    contact_delay_s: np.ndarray
    lift_delay_s: np.ndarray
    guarded: int
    frame_accuracy: np.ndarray = np.zeros(0)
    confusion: Optional[np.ndarray] = None
    on_object: Optional[int] = None
    on_object_delay_s: np.ndarray = np.zeros(0)
    decision_accuracy: np.ndarray = np.zeros(0)
    decision_confusion: Optional[np.ndarray] = None


def _first_retry_s(episode):
    return min((float(t) for t, decision, _ in episode.get("events", []) if decision == "RETRY"), default=np.inf)


def _logged(episodes):
    return [e for e in episodes if "true_touch_s" in e and e.get("executed_slide_s") is not None]


def _compared(episodes):
    """The episodes whose first contact decision belongs to their first attempt."""
    return [e for e in _logged(episodes) if e["executed_slide_s"] < _first_retry_s(e)]


def _contact_delay_s(episode):
    touch = episode["true_touch_s"]
    return episode["executed_slide_s"] - touch if touch is not None else -np.inf


def decided_before_the_touch(episodes):
    """The compared episodes (module doc) whose contact was decided before the blade touched the stack."""
    return [e for e in _compared(episodes) if _contact_delay_s(e) < 0]


def switch_timing(episodes) -> Optional[SwitchTiming]:
    """The campaign's SwitchTiming; None when no episode carries the true phase."""
    logged, compared = _logged(episodes), _compared(episodes)
    if not compared:
        return None
    contact = np.array([_contact_delay_s(e) for e in compared])
    lifts = np.array([e["executed_lift_s"] - e["true_on_blade_s"] for e in logged
                      if e["attempts"] == 1 and e.get("executed_lift_s") is not None
                      and e.get("true_on_blade_s") is not None])
    on_object_delays = [e["executed_slide_s"] - e["true_object_touch_s"] for e in decided_before_the_touch(episodes)
                        if e.get("true_object_touch_s") is not None and e["true_object_touch_s"] <= e["executed_slide_s"]]
    on_object = len(on_object_delays) if any("true_object_touch_s" in e for e in compared) else None
    guarded = sum(e.get("contact_guard_s", 0.0) > 0 for e in episodes)
    scored = [c for _, c in _scored(episodes)]
    decided = [c for _, c in _scored(episodes, "decision_phase_confusion")]
    return SwitchTiming(contact, lifts, guarded, _accuracies(scored), sum(scored) if scored else None, on_object,
                        np.array(on_object_delays), _accuracies(decided), sum(decided) if decided else None)


def _accuracies(confusions):
    return np.array([np.trace(c) / c.sum() for c in confusions])


class FrameErrors(NamedTuple):
    """Where the belief's most probable primitive and the true phase disagree, by kind of
    episode: the ones picked at the first attempt (`first_attempt`) and the ones that retried
    (`retried`), each a dict of episodes, frames, pooled accuracy and the per-episode accuracy's
    median and minimum; and of the first attempts' wrong frames, the lift believed before it
    was executed (true 2, decoded 3) and the contact believed after the touch (true 2, decoded
    1), each with its per-episode range (frames)."""
    first_attempt: dict
    retried: dict
    lift_early: tuple
    contact_late: tuple


def _scored(episodes, key="true_phase_confusion"):
    return [(e, np.asarray(e[key])) for e in episodes if key in e]


def _accuracy_summary(confusions):
    if not confusions:
        return {"episodes": 0, "frames": 0}
    each = [np.trace(c) / c.sum() for c in confusions]
    pooled = sum(confusions)
    return {"episodes": len(confusions), "frames": int(pooled.sum()), "wrong": int(pooled.sum() - np.trace(pooled)),
            "accuracy": float(np.trace(pooled) / pooled.sum()), "median": float(np.median(each)),
            "worst": float(min(each))}


def frame_errors(episodes) -> Optional[FrameErrors]:
    """The campaign's FrameErrors; None when no episode logged its belief against the truth."""
    scored = _scored(episodes)
    if not scored:
        return None
    first = [c for e, c in scored if e["attempts"] == 1]
    retried = [c for e, c in scored if e["attempts"] > 1]
    cell = lambda row, column: tuple(int(v) for v in (sum(c[row, column] for c in first),
                                                      min((c[row, column] for c in first), default=0),
                                                      max((c[row, column] for c in first), default=0)))
    return FrameErrors(_accuracy_summary(first), _accuracy_summary(retried), cell(1, 2), cell(1, 0))


def frame_error_lines(errors):
    """FrameErrors as text lines (benchmarks/decision_timing.py prints them)."""
    lines = []
    for name, part in (("picked at the first attempt", errors.first_attempt), ("retried", errors.retried)):
        if part["episodes"]:
            lines.append(f"{name}: {part['episodes']} episodes, {part['frames']} frames, {part['wrong']} wrong: "
                         f"accuracy {part['accuracy']:.3f} (median episode {part['median']:.3f}, worst {part['worst']:.3f})")
    for name, (total, low, high) in (("lift believed before its executed onset (true 2, decoded 3)", errors.lift_early),
                                     ("contact believed after the touch (true 2, decoded 1)", errors.contact_late)):
        lines.append(f"  of the first attempts' wrong frames, {name}: {total} ({low}-{high} per episode)")
    return lines


def on_object_line(name, timing):
    """How long after the blade touched the object its decisions on the object came, as a line
    ("" without any)."""
    delays = timing.on_object_delay_s * 1000.0
    if not len(delays):
        return ""
    return (f"{name}: {len(delays)} decided on the object, {delays.min():.0f}-{delays.max():.0f} ms "
            f"(median {np.median(delays):.0f}) after the blade first touched it")


def timing_row(name, timing):
    """One markdown row of `TIMING_HEADER`."""
    touched = timing.contact_delay_s[timing.contact_delay_s >= 0] * 1000.0
    in_air = int(np.sum(timing.contact_delay_s < 0))
    n = len(timing.contact_delay_s)
    within = int(np.sum(touched <= CONTACT_WITHIN_S * 1000.0 + 1e-6))
    delays = (f"{np.median(touched):.0f} ({touched.min():.0f} … {touched.max():.0f}) | {np.percentile(touched, 95):.0f}"
              if len(touched) else "- | -")
    lifts = timing.lift_delay_s
    lift = f"{np.median(lifts):.2f} ({lifts.min():.2f} … {lifts.max():.2f})" if len(lifts) else "-"
    frames, decided = (_pooled(confusion, accuracy) for confusion, accuracy in (
        (timing.confusion, timing.frame_accuracy), (timing.decision_confusion, timing.decision_accuracy)))
    on_object = "-" if timing.on_object is None else str(timing.on_object)
    return (f"| {name} | {n} | {delays} | {within} ({100.0 * within / n:.0f} %) | {in_air} ({100.0 * in_air / n:.0f} %) | "
            f"{on_object} | {lift} | {int(np.sum(lifts < 0))} | {timing.guarded} | {frames} | {decided} |")


def _pooled(confusion, accuracy):
    """'pooled (worst episode)' frame accuracy, '-' without any."""
    return "-" if confusion is None else f"{np.trace(confusion) / confusion.sum():.3f} ({accuracy.min():.3f})"


TIMING_HEADER = ("| campaign | episodes compared | contact decided after the touch, ms: median (min … max) | p95 (ms) | "
                 "within 30 ms | decided before the touch | of them, on the object (touched first) | "
                 "lift after the object rests on the blade, s: median (min … max) | lifted before it rests | "
                 "episodes the contact force guard held | belief's frame accuracy vs the true phase: pooled (worst episode) | "
                 "decided primitive's frame accuracy: pooled (worst episode) |"
                 "\n|---|---|---|---|---|---|---|---|---|---|---|---|")
