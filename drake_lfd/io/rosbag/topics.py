"""Which bag topics feed which demonstration field: defaults, accepted message types, auto-detection."""

from drake_lfd.errors import ConfigError, DemoFormatError

# The topics our recorder writes, and the frame ids of a real rig.
DEFAULT_TOPICS = {
    "pose": "/franka/flange_pose",
    "wrench": "/ft_sensor/wrench",
    "joints": "/joint_states",
}
DEFAULT_FRAME_IDS = {
    "pose": "panda_link0",
    "wrench": "ft_sensor",
    "joints": "",
}
JOINT_NAMES = tuple(f"panda_joint{i}" for i in range(1, 8))

POSE_STAMPED = "geometry_msgs/msg/PoseStamped"
POSE = "geometry_msgs/msg/Pose"
TRANSFORM_STAMPED = "geometry_msgs/msg/TransformStamped"
WRENCH_STAMPED = "geometry_msgs/msg/WrenchStamped"
JOINT_STATE = "sensor_msgs/msg/JointState"
FRANKA_STATE = "franka_msgs/msg/FrankaState"
TF_MESSAGES = ("tf2_msgs/msg/TFMessage", "tf/msg/tfMessage")

# Message types each demonstration field can be read from. TF topics are accepted for the
# pose only when named explicitly (with `pose_frame`), never auto-detected: nearly every
# bag has a /tf topic.
FIELD_TYPES = {
    "pose": (POSE_STAMPED, POSE, TRANSFORM_STAMPED, FRANKA_STATE),
    "wrench": (WRENCH_STAMPED, FRANKA_STATE),
    "joints": (JOINT_STATE, FRANKA_STATE),
}
EXPLICIT_ONLY_TYPES = {"pose": TF_MESSAGES, "wrench": (), "joints": ()}


def describe_topics(topic_types):
    """'/a (type), /b (type)' for error messages; '(none)' for a bag without topics."""
    if not topic_types:
        return "(none)"
    return ", ".join(f"{topic} ({msgtype})" for topic, msgtype in sorted(topic_types.items()))


def candidates(field, topic_types):
    """Topics whose message type can feed `field`, sorted."""
    return sorted(t for t, msgtype in topic_types.items() if msgtype in FIELD_TYPES[field])


def find_topic(field, topic_types, topics=None):
    """(topic, None) for `field`, or (None, why not); why-not starts with "no " when nothing fits.

    topics: the caller's {field: topic}; a field missing from it is auto-detected (the
    default topic if present, else the one topic of a fitting type); a field given as
    None is not read, which is (None, None).
    """
    topics = topics or {}
    if field in topics:
        return _check_named(field, topics[field], topic_types)
    default = DEFAULT_TOPICS[field]
    if topic_types.get(default) in FIELD_TYPES[field]:
        return default, None
    found = candidates(field, topic_types)
    if len(found) == 1:
        return found[0], None
    if found:
        return None, (f"several topics could give the {field}: {', '.join(found)}; choose one "
                      f"with topics={{'{field}': ...}} (or --topic {field}=...)")
    return None, f"no {field} topic (expected a {' or '.join(FIELD_TYPES[field])} topic)"


def topics_from_options(pairs):
    """["pose=/a", "joints="] (the CLI's --topic FIELD=TOPIC) -> {"pose": "/a", "joints": None}:
    an empty TOPIC skips the field. ConfigError on a malformed pair or an unknown field."""
    topics = {}
    for pair in pairs or ():
        name, sep, topic = pair.partition("=")
        if not sep or not name:
            raise ConfigError(f"--topic {pair!r}: expected FIELD=TOPIC, e.g. pose=/franka/flange_pose")
        if name not in FIELD_TYPES:
            raise ConfigError(f"--topic {pair!r}: unknown field {name!r}; expected one of {', '.join(FIELD_TYPES)}")
        topics[name] = topic or None
    return topics


def resolve_topics(path, topic_types, topics=None, required=("pose", "wrench")):
    """{field: topic or None} for every field; raises DemoFormatError naming `path` when a
    required field has no topic or is skipped, several topics could serve a field, or a named
    topic is absent or of a type we cannot read (see `find_topic`).
    """
    unknown = set(topics or {}) - set(FIELD_TYPES)
    if unknown:
        raise DemoFormatError(f"{path}: unknown demonstration field(s) {sorted(unknown)} in topics; "
                              f"expected some of {sorted(FIELD_TYPES)}")
    skipped = [field for field in required if field in (topics or {}) and (topics or {})[field] is None]
    if skipped:
        raise DemoFormatError(f"{path}: topics: {', '.join(skipped)} cannot be skipped (None): a demonstration "
                              f"needs {' and '.join(required)}")
    chosen = {}
    for field in FIELD_TYPES:
        chosen[field], problem = find_topic(field, topic_types, topics)
        if problem and problem.startswith("no "):
            if field in required:
                raise DemoFormatError(f"{path}: {problem}; the bag has {describe_topics(topic_types)}")
        elif problem:
            raise DemoFormatError(f"{path}: {problem}")
    return chosen


def _check_named(field, topic, topic_types):
    if topic is None:
        return None, None
    if topic not in topic_types:
        return None, (f"{field} topic {topic!r} is not in the bag; "
                      f"it has {describe_topics(topic_types)}")
    msgtype = topic_types[topic]
    accepted = FIELD_TYPES[field] + EXPLICIT_ONLY_TYPES[field]
    if msgtype not in accepted:
        return None, (f"{field} topic {topic!r} has message type {msgtype}, which cannot give "
                      f"the {field}; expected one of {', '.join(accepted)}")
    return topic, None
