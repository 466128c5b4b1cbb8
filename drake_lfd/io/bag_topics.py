"""Which bag topics feed which demonstration field: defaults, accepted message types, auto-detection."""

from drake_lfd.errors import DemoFormatError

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


def resolve_topics(path, topic_types, topics=None, required=("pose", "wrench")):
    """Choose the topic for each field: {field: topic or None}.

    topic_types: {topic: message type} of the bag. topics: the caller's {field: topic};
    a field missing from it is auto-detected (the default topic if present, else the one
    topic of a matching type); a field given as None is skipped. Raises DemoFormatError
    naming the file and the bag's topics when a required field has no topic, when several
    topics could serve it, or when a named topic is absent or of a type we cannot read.
    """
    topics = dict(topics or {})
    unknown = set(topics) - set(FIELD_TYPES)
    if unknown:
        raise DemoFormatError(f"{path}: unknown demonstration field(s) {sorted(unknown)} in topics; "
                              f"expected some of {sorted(FIELD_TYPES)}")
    chosen = {}
    for field in FIELD_TYPES:
        if field in topics:
            chosen[field] = _check_named(path, field, topics[field], topic_types)
        else:
            chosen[field] = _detect(path, field, topic_types, required=field in required)
    return chosen


def _check_named(path, field, topic, topic_types):
    if topic is None:
        return None
    if topic not in topic_types:
        raise DemoFormatError(f"{path}: {field} topic {topic!r} is not in the bag; "
                              f"it has {describe_topics(topic_types)}")
    msgtype = topic_types[topic]
    accepted = FIELD_TYPES[field] + EXPLICIT_ONLY_TYPES[field]
    if msgtype not in accepted:
        raise DemoFormatError(f"{path}: {field} topic {topic!r} has message type {msgtype}, "
                              f"which cannot give the {field}; expected one of {', '.join(accepted)}")
    return topic


def _detect(path, field, topic_types, required):
    default = DEFAULT_TOPICS[field]
    if topic_types.get(default) in FIELD_TYPES[field]:
        return default
    found = candidates(field, topic_types)
    if len(found) == 1:
        return found[0]
    if len(found) > 1:
        raise DemoFormatError(f"{path}: several topics could give the {field}: {', '.join(found)}; "
                              f"choose one with topics={{'{field}': ...}} (or --topic {field}=...)")
    if required:
        raise DemoFormatError(f"{path}: no {field} topic (expected a {' or '.join(FIELD_TYPES[field])} "
                              f"topic); the bag has {describe_topics(topic_types)}")
    return None
