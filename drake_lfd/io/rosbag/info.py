"""What a bag holds, for `drake-lfd demos info`: topics, types, counts, rates, the demo fields
found, their stamps (order, gaps, jitter), and whether the recording loads against a rig."""

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from drake_lfd.errors import DrakeLfdError
from drake_lfd.io.rosbag.messages import seconds_from_ns
from drake_lfd.io.rosbag.reader import open_bag, read_streams
from drake_lfd.io.rosbag.sidecar import sidecar_path
from drake_lfd.io.rosbag.topics import FIELD_TYPES, TF_MESSAGES, find_topic
from drake_lfd.preprocess.sync import interval_stats


@dataclass
class TopicSummary:
    topic: str
    msgtype: str
    count: int            # messages the bag's index or metadata lists
    read: int             # messages actually readable
    rate_hz: float        # from receive times; nan with fewer than two messages


@dataclass
class StampSummary:
    """A demo field's header stamps (receive times without a header), in bag order."""
    field: str
    topic: str
    count: int
    backwards: int        # stamps earlier than the one before
    duplicates: int       # stamps equal to another
    gaps: int             # intervals longer than gap_periods median intervals (after sorting)
    gap_periods: float
    mean_rate_hz: float
    median_rate_hz: float
    jitter: float         # std / mean of the intervals
    max_interval_s: float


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
    stamps: list = field(default_factory=list)   # StampSummary of each demo field found
    check: str = ""                              # how loading against the rig went


def inspect_bag(path, topics=None, rig=None):
    """Reads every message's receive time, decodes the demo fields' messages for their stamps,
    tries `load_demonstration` against `rig` (a RigDescription; ours when None) and summarizes."""
    from drake_lfd.robot.rig_description import DEFAULT_RIG

    path = Path(path)
    rig = rig or DEFAULT_RIG
    with open_bag(path) as bag:
        receive = {t: [] for t in bag.topic_types}
        for topic, receive_ns, _ in bag.raw_messages():
            receive[topic].append(receive_ns)
        summaries = [TopicSummary(t, bag.topic_types[t], bag.counts[t], len(receive[t]),
                                  _rate(receive[t])) for t in sorted(bag.topic_types)]
        fields = {f: find_topic(f, bag.topic_types, topics) for f in FIELD_TYPES}
        storage, notes = bag.storage, bag.notes
        readable = {f: topic for f, (topic, _) in fields.items()
                    if topic and bag.topic_types[topic] not in TF_MESSAGES}
        streams = read_streams(bag, readable)
    stamps = np.sort(np.concatenate([np.asarray(r, dtype=np.int64) for r in receive.values()] or [[]]))
    t = seconds_from_ns(stamps)
    side = sidecar_path(path)
    return BagSummary(path, storage, float(t[-1] - t[0]) if len(t) else 0.0,
                      float(t[0]) if len(t) else float("nan"), summaries, fields,
                      side if side.is_file() else None, notes,
                      [stamp_summary(f, s, rig.max_stamp_gap_periods) for f, s in streams.items() if len(s.stamps_ns) > 2],
                      _load_check(path, topics, rig))


def stamp_summary(field_name, stream, gap_periods):
    """StampSummary of one stream read from a bag."""
    ns = stream.stamps_ns
    arrival = np.diff(ns)
    ordered = np.sort(ns)
    distinct = np.unique(ordered)
    t = seconds_from_ns(distinct)
    stats = interval_stats(t)
    dt = np.diff(t)
    return StampSummary(field_name, stream.topic, len(ns), int((arrival < 0).sum()), len(ns) - len(distinct),
                        int((dt > gap_periods * np.median(dt)).sum()), gap_periods, stats.mean_rate_hz,
                        stats.median_rate_hz, stats.jitter, stats.max_interval_s)


def _load_check(path, topics, rig):
    from drake_lfd.io.rosbag.demo_bags import load_demonstration

    try:
        demo = load_demonstration(path, topics=topics, sort_stamps=True, rig=rig)
    except DrakeLfdError as error:
        return f"refused: {str(error).removeprefix(f'{path}: ')}"
    verified = demo.source["verified_topics"]
    return "loads" + (f"; digest verified for {len(verified)} topic(s)" if verified else
                      "; no digest (a damaged copy can only be told by its format and the rig's checks)")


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
    if summary.stamps:
        lines.append("stamps:")
    for st in summary.stamps:
        lines.append(f"  {st.field:<7} {st.count} stamps, {st.mean_rate_hz:.2f} Hz mean / {st.median_rate_hz:.2f} Hz "
                     f"median, jitter {st.jitter:.3f}, longest interval {1e3 * st.max_interval_s:.1f} ms; "
                     f"{st.backwards} backwards, {st.duplicates} duplicate(s), {st.gaps} gap(s) > "
                     f"{st.gap_periods:g} intervals")
    lines.append(f"sidecar:   {summary.sidecar or 'none'}")
    if summary.check:
        lines.append(f"check:     {summary.check}")
    lines.extend(f"note:      {note}" for note in summary.notes)
    return "\n".join(lines)
