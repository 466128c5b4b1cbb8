from pathlib import Path

import pytest

from drake_lfd.io.yaml_config import load_preprocess_config as load_config
from drake_lfd.errors import ConfigError
from drake_lfd.preprocess.config import PreprocessConfig

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "preprocess.yaml"


def test_example_yaml_holds_the_defaults():
    assert load_config(EXAMPLE) == PreprocessConfig()


def test_bad_yaml_values_name_file_and_field(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("orientation_representation: quaternion\n")
    with pytest.raises(ConfigError, match="bad.yaml.*orientation_representation"):
        load_config(bad)
    bad.write_text("filter_cutoff: 50\n")    # unknown field
    with pytest.raises(ConfigError, match="bad.yaml"):
        load_config(bad)
    with pytest.raises(ConfigError, match="nothere.yaml"):
        load_config(tmp_path / "nothere.yaml")
