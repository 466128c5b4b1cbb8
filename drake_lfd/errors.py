"""The project's exception types. The CLI turns any of them into one readable line."""


class DrakeLfdError(Exception):
    """Base class: a user-facing error whose message names what and where."""


class DemoFormatError(DrakeLfdError):
    """A demonstration file (bag) cannot be used: names the file, topic and field."""


class SkillFileError(DrakeLfdError):
    """A skill file is missing, corrupt, of another format version, or inconsistent."""


class DatasetFileError(DrakeLfdError):
    """A preprocessed dataset file is missing, corrupt or inconsistent."""


class ScenarioError(DrakeLfdError):
    """A scenario YAML is missing a field, has a wrong value, or names an unknown object."""


class ConfigError(DrakeLfdError):
    """A configuration file or value is invalid."""


class CampaignError(DrakeLfdError):
    """A campaign stopped before every episode ran (a lost worker): names what to do next."""
