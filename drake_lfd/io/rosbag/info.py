"""What a bag holds, for `drake-lfd demos info`: topics, types, counts, rates, and the demo fields found."""

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from drake_lfd.io.rosbag.messages import seconds_from_ns
from drake_lfd.io.rosbag.reader import open_bag
from drake_lfd.io.rosbag.sidecar import sidecar_path
from drake_lfd.io.rosbag.topics import FIELD_TYPES, find_topic


@dataclass
class TopicSummary:
    topic: str
    msgtype: str
    count: int            # messages the bag's index or metadata lists
    read: int             # messages actually readable
    rate_hz: float        # from receive times; nan with fewer than two messages


@dataclass
class BagSummary:
    path: Path
    storage: str
    duration: float       # first to last receive time, s
    start: float          # first receive time, s since the epoch (nan without messages)
    topics: list
    fields: dict          # {field: (topic or None, why not or None)}
    sidecar: Path = None
    notes: list = field(default_factory=list)


def inspect_bag(path, topics=None):
    """Reads every message's receive time (no decoding) and summarizes the bag."""
    path = Path(path)
    with open_bag(path) as bag:
        receive = {t: [] for t in bag.topic_types}
        for topic, receive_ns, _ in bag.raw_messages():
            receive[topic].append(receive_ns)
        summaries = [TopicSummary(t, bag.topic_types[t], bag.counts[t], len(receive[t]),
                                  _rate(receive[t])) for t in sorted(bag.topic_types)]
        fields = {f: find_topic(f, bag.topic_types, topics) for f in FIELD_TYPES}
        storage, notes = bag.storage, bag.notes
    stamps = np.sort(np.concatenate([np.asarray(r, dtype=np.int64) for r in receive.values()] or [[]]))
    t = seconds_from_ns(stamps)
    side = sidecar_path(path)
    return BagSummary(path, storage, float(t[-1] - t[0]) if len(t) else 0.0,
                      float(t[0]) if len(t) else float("nan"), summaries, fields,
                      side if side.is_file() else None, notes)


def _rate(receive_ns):
    if len(receive_ns) < 2:
        return float("nan")
    span = (receive_ns[-1] - receive_ns[0]) * 1e-9
    return (len(receive_ns) - 1) / span if span > 0 else float("inf")


def format_summary(summary):
    """The `demos info` text for one bag, like `rosbag info`."""
    lines = [f"path:      {summary.path}",
             f"storage:   {summary.storage}",
             f"duration:  {summary.duration:.3f} s",
             f"start:     {summary.start:.6f} s",
             f"messages:  {sum(t.read for t in summary.topics)}",
             "topics:"]
    width = max([len(t.topic) for t in summary.topics] + [5])
    type_width = max([len(t.msgtype) for t in summary.topics] + [4])
    for t in summary.topics:
        count = f"{t.read:>7d} msgs"
        if t.read != t.count:
            count += f" (index/metadata says {t.count})"
        rate = "" if np.isnan(t.rate_hz) else f"  {t.rate_hz:9.2f} Hz"
        lines.append(f"  {t.topic:<{width}}  {t.msgtype:<{type_width}}  {count}{rate}")
    if not summary.topics:
        lines.append("  (none)")
    lines.append("demo fields:")
    types = {t.topic: t.msgtype for t in summary.topics}
    for name, (topic, problem) in summary.fields.items():
        found = f"{topic} ({types[topic]})" if topic else problem or "not read"
        lines.append(f"  {name:<7} {found}")
    lines.append(f"sidecar:   {summary.sidecar or 'none'}")
    lines.extend(f"note:      {note}" for note in summary.notes)
    return "\n".join(lines)
