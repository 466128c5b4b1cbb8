"""Opening any bag rosbags can read (ROS1 .bag, ROS2 folder, single .db3/.mcap) and streaming its messages.

Every failure of the underlying readers (corrupt chunks, bad CDR, unknown types, ...) comes
out as one DemoFormatError naming the file.
"""

import contextlib
from dataclasses import dataclass, field
from functools import partial
from pathlib import Path

import numpy as np
from rosbags.highlevel import AnyReader
from rosbags.typesys import Stores, get_typestore

from drake_lfd.errors import DemoFormatError, DrakeLfdError
from drake_lfd.io.rosbag.messages import ROWS

STORAGE_SUFFIXES = {".db3": "sqlite3", ".mcap": "mcap"}
# Types for ROS2 storage files that carry no message definitions (old sqlite3 schemas).
_FALLBACK_TYPESTORE = get_typestore(Stores.ROS2_HUMBLE)
_MAX_REASON = 300


@contextlib.contextmanager
def reading(path, what="cannot read the bag"):
    """Turns any exception of the bag libraries into one DemoFormatError naming `path`.

    rosbags and its decoders (bz2, lz4, zstd, sqlite, CDR) raise many exception types on
    corrupt input; a caller should see one.
    """
    try:
        yield
    except DrakeLfdError:
        raise
    except Exception as err:
        raise format_error(path, what, err) from err


def format_error(path, what, err):
    """A DemoFormatError "<path>: <what>: <ErrorType>: <message>", on one line."""
    reason = " ".join(f"{type(err).__name__}: {err}".split())
    if len(reason) > _MAX_REASON:
        reason = reason[:_MAX_REASON] + "..."
    return DemoFormatError(f"{path}: {what}: {reason}")


@dataclass
class Stream:
    """The messages of one topic that feed one demonstration field, in arrival order."""

    topic: str
    msgtype: str
    stamps_ns: list = field(default_factory=list)   # header stamps, or receive times without a header
    receive_ns: list = field(default_factory=list)
    rows: list = field(default_factory=list)
    frame_id: str = ""
    # {(frame_id, child_frame_id): index of the first message carrying it}; the child is "" but
    # for transforms.
    frames: dict = field(default_factory=dict)
    has_header: bool = True


class Bag:
    """An open bag: its topics, message types, counts, and a message iterator."""

    def __init__(self, path, reader, storage, notes=()):
        self.path = path
        self.reader = reader
        self.storage = storage
        self.notes = list(notes)
        with reading(path):
            topics = reader.topics
            self.topic_types = {t: info.msgtype or "(mixed types)" for t, info in topics.items()}
            self.counts = {t: info.msgcount for t, info in topics.items()}
            self._connections = {t: info.connections for t, info in topics.items()}

    @property
    def message_count(self):
        return sum(self.counts.values())

    def raw_messages(self, topics=None):
        """Yields (topic, receive_ns, rawdata) in receive order, for all or some topics."""
        wanted = self._connections if topics is None else {t: self._connections[t] for t in topics}
        connections = [c for conns in wanted.values() for c in conns]
        if not connections:
            return
        with reading(self.path):
            for connection, receive_ns, raw in self.reader.messages(connections=connections):
                yield connection.topic, receive_ns, raw

    def messages(self, topics):
        """Yields (topic, receive_ns, deserialized message) in receive order."""
        types = {t: self.topic_types[t] for t in topics}
        deserialize = self.reader.deserialize
        for topic, receive_ns, raw in self.raw_messages(topics):
            try:
                msg = deserialize(raw, types[topic])
            except Exception as err:  # any decoder error on corrupt data, see `reading`
                raise format_error(self.path, f"cannot decode a {types[topic]} message on {topic}",
                                   err) from err
            yield topic, receive_ns, msg


def storage_paths(path):
    """The paths to hand to AnyReader for `path`, and a storage label; rejects what cannot be a bag."""
    if not path.exists():
        raise DemoFormatError(f"{path}: no such file or folder")
    if path.is_dir():
        if (path / "metadata.yaml").exists():
            return [path], "ros2"
        parts = sorted(p.name for p in path.iterdir() if p.suffix in STORAGE_SUFFIXES)
        if parts:
            raise DemoFormatError(
                f"{path}: a split ROS2 bag without metadata.yaml ({len(parts)} storage files: "
                f"{', '.join(parts)}); recreate it with `ros2 bag reindex` or load one file")
        raise DemoFormatError(f"{path}: a folder without metadata.yaml is not a ROS2 bag")
    if path.stat().st_size == 0:
        raise DemoFormatError(f"{path}: empty file (0 bytes)")
    if path.suffix == ".bag":
        return [path], "ros1"
    if path.suffix in STORAGE_SUFFIXES:
        return [path], f"ros2 {STORAGE_SUFFIXES[path.suffix]} file"
    raise DemoFormatError(f"{path}: not a bag (expected a ROS1 .bag, a ROS2 bag folder, "
                          f"or a .db3/.mcap storage file)")


SQLITE_MAGIC = b"SQLite format 3\x00"


def sqlite_size_problem(file):
    """Why an SQLite file's size disagrees with its header (page size x page count), or None.

    A .db3 cut short still opens, and rows on its lost pages read as garbage; the header's
    page count (valid when its version-valid-for number equals the change counter) tells.
    Skipped while a write-ahead log (-wal) sits beside the file.
    """
    if Path(f"{file}-wal").exists():
        return None
    with open(file, "rb") as stream:
        header = stream.read(100)
    if len(header) < 100 or not header.startswith(SQLITE_MAGIC):
        return "not an SQLite 3 database (its 100-byte header is missing or wrong)"
    page_size = int.from_bytes(header[16:18], "big")
    page_size = 65536 if page_size == 1 else page_size
    pages = int.from_bytes(header[28:32], "big")
    size = Path(file).stat().st_size
    if header[24:28] == header[92:96] and pages and size != page_size * pages:
        return (f"{size} bytes, but its header says {pages} pages of {page_size} bytes ({page_size * pages}): "
                f"truncated or damaged")
    return None


def _check_sqlite_files(path, paths):
    files = [p for root in paths for p in ([root] if root.is_file() else sorted(root.iterdir()))
             if p.suffix == ".db3"]
    for file in files:
        problem = sqlite_size_problem(file)
        if problem:
            raise DemoFormatError(f"{path}: sqlite3 storage {file.name}: {problem}")


def _open_reader(path, paths):
    _check_sqlite_files(path, paths)
    with reading(path):
        reader = AnyReader(paths, default_typestore=_FALLBACK_TYPESTORE)
        reader.open()
    return reader


def _folder_label(path, reader):
    kinds = sorted({STORAGE_SUFFIXES.get(Path(p.stem).suffix or p.suffix, "") for p in path.iterdir()} - {""})
    label = f"ros2 {'+'.join(kinds) or 'folder'}"
    compression = reader.readers[0].compression_mode
    if compression:
        label += f" ({reader.readers[0].compression_format} {compression} compression)"
    return label


def _silent_topics(bag):
    """Topics the metadata counts messages for but the folder reader yields none of.

    rosbags matches metadata.yaml's connections to the storage's by QoS too; when they
    differ it silently yields nothing for those topics.
    """
    silent = []
    for topic, count in bag.counts.items():
        if count and next(bag.raw_messages([topic]), None) is None:
            silent.append(topic)
    return silent


@contextlib.contextmanager
def open_bag(path):
    """Opens a bag for reading; yields a `Bag`. Works around QoS-mismatched ROS2 folders."""
    path = Path(path)
    paths, storage = storage_paths(path)
    reader = _open_reader(path, paths)
    try:
        if storage == "ros2":
            storage = _folder_label(path, reader)
            silent = _silent_topics(Bag(path, reader, storage))
            if silent:
                reader = _reopen_storage_files(path, reader, silent)
                storage += ", storage files read directly"
                notes = [f"metadata.yaml QoS does not match the stored QoS of {', '.join(silent)}: "
                         f"read the storage files directly"]
                yield Bag(path, reader, storage, notes)
                return
        yield Bag(path, reader, storage)
    finally:
        with contextlib.suppress(Exception):
            reader.close()


def _reopen_storage_files(path, reader, silent):
    if reader.readers[0].compression_mode:
        raise DemoFormatError(
            f"{path}: metadata.yaml lists messages on {', '.join(silent)} but none can be read "
            f"(its QoS profiles do not match the storage's) and the bag is compressed")
    files = sorted(p for p in path.iterdir() if p.suffix in STORAGE_SUFFIXES)
    reader.close()
    return _open_reader(path, files)


def read_streams(bag, chosen, pose_frame=None):
    """Reads the chosen topics ({field: topic or None}) into {field: Stream}."""
    rows_of = dict(ROWS, pose=partial(ROWS["pose"], pose_frame=pose_frame))
    fields_of = {}
    for name, topic in chosen.items():
        if topic is not None:
            fields_of.setdefault(topic, []).append(name)
    streams = {name: Stream(topic, bag.topic_types[topic]) for name, topic in chosen.items() if topic}
    for topic, receive_ns, msg in bag.messages(fields_of):
        for name in fields_of[topic]:
            stream = streams[name]
            try:
                rows = rows_of[name](msg, stream.msgtype)
            except AttributeError as err:
                raise DemoFormatError(f"{bag.path}: topic {topic} ({stream.msgtype}) cannot give the "
                                      f"{name}: its messages lack field {err.name!r}") from err
            for stamp, frames, row in rows:
                stream.has_header = stamp is not None
                stream.frames.setdefault(frames, len(stream.rows))
                stream.frame_id = frames[0]
                stream.stamps_ns.append(receive_ns if stamp is None else stamp)
                stream.receive_ns.append(receive_ns)
                stream.rows.append(row)
    for stream in streams.values():
        stream.stamps_ns = np.asarray(stream.stamps_ns, dtype=np.int64)
        stream.receive_ns = np.asarray(stream.receive_ns, dtype=np.int64)
    return streams
