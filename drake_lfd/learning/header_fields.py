"""The skill file's header fields, checked: `SkillHeaderError` names a missing or wrong field by its
dotted name; the `as_*` checks return a field's value in its one type; `HeaderValue` is the base
of the header's frozen dataclasses (learning/skill.py), `read_header_fields` reads a header
object field by field."""

import dataclasses
import datetime
import json
import math
import numbers

import numpy as np


class SkillHeaderError(ValueError):
    """A field of a skill's header is missing or wrong. `field`: its dotted name in the header
    ("preprocessing.contact_pose_B"); `problem`: "missing", "expected ..., got ..."."""

    def __init__(self, field, problem):
        super().__init__(f"field '{field}': {problem}")
        self.field, self.problem = field, problem

    def within(self, prefix):
        """The same error with its field named inside `prefix`."""
        return SkillHeaderError(f"{prefix}.{self.field}" if self.field else prefix, self.problem)


# Field checks: each returns the value in its one type or raises SkillHeaderError.

def as_number(name, value, positive=False, minimum=None):
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise SkillHeaderError(name, f"expected a number, got {value!r:.60}")
    value = float(value)
    if not math.isfinite(value):
        raise SkillHeaderError(name, f"expected a finite number, got {value!r}")
    if positive and not value > 0:
        raise SkillHeaderError(name, f"expected a positive number, got {value!r}")
    if minimum is not None and value < minimum:
        raise SkillHeaderError(name, f"expected a number >= {minimum}, got {value!r}")
    return value


def as_integer(name, value, low=None, high=None):
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise SkillHeaderError(name, f"expected an integer, got {value!r:.60}")
    value = int(value)
    if (low is not None and value < low) or (high is not None and value > high):
        span = f"in {low}..{high}" if high is not None else f">= {low}"
        raise SkillHeaderError(name, f"expected an integer {span}, got {value}")
    return value


def as_boolean(name, value):
    if not isinstance(value, bool):
        raise SkillHeaderError(name, f"expected true or false, got {value!r:.60}")
    return value


def as_choice(name, value, choices):
    if not isinstance(value, str) or value not in choices:
        raise SkillHeaderError(name, f"expected one of {', '.join(map(repr, choices))}, got {value!r:.60}")
    return value


def as_text(name, value):
    if not isinstance(value, str) or not value:
        raise SkillHeaderError(name, f"expected a non-empty string, got {value!r:.60}")
    return value


def as_vector(name, value, length=None, min_length=1):
    """A read-only float (n,) array of finite values: n == length, or n >= min_length."""
    try:
        a = np.array(value)
    except (TypeError, ValueError):  # ragged nesting
        a = np.array(None)
    if a.ndim != 1 or (a.dtype.kind not in "iuf" and a.size):
        raise SkillHeaderError(name, f"expected a list of numbers, got {value!r:.60}")
    if length is not None and a.shape != (length,):
        raise SkillHeaderError(name, f"expected {length} numbers, got {len(a)}")
    if len(a) < min_length:
        raise SkillHeaderError(name, f"expected at least {min_length} numbers, got {len(a)}")
    a = a.astype(float)
    if not np.all(np.isfinite(a)):
        raise SkillHeaderError(name, "expected finite numbers")
    a.setflags(write=False)
    return a


def as_names(name, value):
    if not isinstance(value, (list, tuple)) or not value or \
            not all(isinstance(v, str) and v for v in value):
        raise SkillHeaderError(name, f"expected a non-empty list of names, got {value!r:.60}")
    return tuple(value)


def as_json_object(name, value):
    """A JSON-able dict (a copy through JSON, so it round-trips exactly)."""
    if not isinstance(value, dict):
        raise SkillHeaderError(name, f"expected a JSON object, got {value!r:.60}")
    try:
        return json.loads(json.dumps(value, default=str, allow_nan=False))
    except (TypeError, ValueError) as error:
        raise SkillHeaderError(name, f"expected JSON values ({error})") from None


def as_iso_date(name, value):
    try:
        stamp = datetime.datetime.fromisoformat(as_text(name, value))
    except ValueError:
        stamp = None
    if stamp is None or stamp.tzinfo is None:
        raise SkillHeaderError(name, f"expected an ISO 8601 date with time zone, got {value!r:.60}")
    return value


def _same(a, b):
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        return np.array_equal(a, b)
    return a == b


def _plain(value):
    """A field's JSON value: lists for arrays and tuples, a dict for a config with `as_dict`."""
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, tuple):
        return list(value)
    if hasattr(value, "as_dict"):  # a config dataclass (TrainingConfig)
        return value.as_dict()
    return value


class HeaderValue:
    """Shared by the header dataclasses: on construction `_checked()` ({field: value in its
    type}, or SkillHeaderError) replaces every field; arrays compare by value; from/to the
    header's JSON values by field name."""

    def __post_init__(self):
        for name, value in self._checked().items():
            object.__setattr__(self, name, value)

    def validate(self):
        """Runs the checks again (a value changed behind the frozen dataclass's back fails)."""
        self._checked()

    def __eq__(self, other):
        if type(other) is not type(self):
            return NotImplemented
        return all(_same(getattr(self, f.name), getattr(other, f.name)) for f in dataclasses.fields(self))

    __hash__ = None  # holds arrays

    def to_header(self):
        """{field: JSON value} of every field."""
        return {f.name: _plain(getattr(self, f.name)) for f in dataclasses.fields(self)}

    @classmethod
    def _header_fields(cls, values):
        """{field: value} of a header object: every field by name, nothing else."""
        return read_header_fields(values, [f.name for f in dataclasses.fields(cls)])


def read_header_fields(values, names, defaults=None):
    """{name: value} of a JSON object that holds exactly `names` (those in `defaults`, {name:
    value}, may be absent: files written before the field existed); SkillHeaderError names a
    missing or an unexpected field."""
    if not isinstance(values, dict):
        raise SkillHeaderError("", f"expected a JSON object, got {values!r:.60}")
    defaults = defaults or {}
    for name in names:
        if name not in values and name not in defaults:
            raise SkillHeaderError(name, "missing")
    for name in values:
        if name not in names:
            raise SkillHeaderError(name, "unexpected field")
    return {name: values[name] if name in values else defaults[name] for name in names}
