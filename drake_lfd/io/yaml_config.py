"""Typed YAML configs: Drake's loader into a dataclass, with one clear error naming the file."""

from pathlib import Path


def load_typed_yaml(path, schema, error_type, what="config"):
    """Loads `path` into the dataclass `schema` and runs its `validate(where=...)`.

    Unknown or mistyped fields, a missing file and failed validation all raise `error_type`
    with the file's path in the message.
    """
    from pydrake.common.yaml import yaml_load_typed

    path = Path(path)
    if not path.is_file():
        raise error_type(f"{path}: no such {what} file")
    try:
        loaded = yaml_load_typed(schema=schema, filename=str(path))
    except (RuntimeError, ValueError) as error:  # ValueError: a string where a number belongs
        raise error_type(f"{path}: {error}") from None
    return loaded.validate(where=str(path))


def load_preprocess_config(path):
    """PreprocessConfig from YAML with Drake's typed loader (unknown or mistyped fields fail);
    the defaults when path is None."""
    from drake_lfd.errors import ConfigError
    from drake_lfd.preprocess.config import PreprocessConfig

    if path is None:
        return PreprocessConfig()
    return load_typed_yaml(path, PreprocessConfig, ConfigError, what="preprocess config")


def load_rig_description(path):
    """RigDescription from YAML (robot/rig_description.py; fields not given keep our rig's
    values); our rig, DEFAULT_RIG, when path is None."""
    from drake_lfd.errors import ConfigError
    from drake_lfd.robot.rig_description import DEFAULT_RIG, RigDescription

    if path is None:
        return DEFAULT_RIG
    return load_typed_yaml(path, RigDescription, ConfigError, what="rig description")
