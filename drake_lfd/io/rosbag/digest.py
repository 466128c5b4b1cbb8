"""A digest of each topic's data as the reader sees it (stamps, values, frame ids), written in the
sidecar by our writer and checked by the loader: a copy damaged anywhere either fails to read or
is caught here, never read as different data. ROS1 and sqlite3 bags carry no checksums of their own."""

import hashlib

import numpy as np

from drake_lfd.errors import DemoFormatError

SIDECAR_KEY = "data_sha256"


def stream_digest(stamps_ns, frames, rows):
    """sha256 hex of one topic's messages in bag order: stamps (ns), frame ids, values.

    rows: the reader's rows (io/rosbag/messages.py ROWS): tuples of floats, or (names,
    positions) for joints. frames: the reader's {(frame_id, child): first message index}.
    """
    digest = hashlib.sha256(np.asarray(stamps_ns, dtype=np.int64).tobytes())
    digest.update(repr(sorted(frames.items())).encode())
    if rows and isinstance(rows[0][0], tuple):  # joints: (names, positions)
        digest.update(repr([names for names, _ in rows]).encode())
        rows = [positions for _, positions in rows]
    digest.update(np.asarray(rows, dtype=np.float64).tobytes())
    return digest.hexdigest()


def verify_streams(path, topics_in_bag, streams, expected):
    """Raises DemoFormatError when a topic written (expected: {topic: hex}, the sidecar's) is
    missing from the bag or a stream read from it differs from its digest. Returns the topics
    verified."""
    missing = sorted(set(expected) - set(topics_in_bag))
    if missing:
        raise DemoFormatError(f"{path}: topic(s) {', '.join(missing)} were written (the sidecar's {SIDECAR_KEY}) "
                              f"but are not in the bag: the recording is damaged")
    verified = []
    for stream in streams.values():
        if stream.topic not in expected or stream.topic in verified:
            continue
        if stream_digest(stream.stamps_ns, stream.frames, stream.rows) != expected[stream.topic]:
            raise DemoFormatError(
                f"{path}: topic {stream.topic}: the data read ({len(stream.rows)} messages) differs from what was "
                f"written (its sidecar's {SIDECAR_KEY}): the recording is damaged")
        verified.append(stream.topic)
    return verified
