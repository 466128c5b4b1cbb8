"""Fixtures: shipped demos and fake runs made from them (helpers in run_fixtures.py)."""

import pytest

from drake_lfd.io.rosbag.demo_bags import load_demonstration
from run_fixtures import BLOCK, NOTEBOOK, slowed, write_fake_run


@pytest.fixture(scope="package")
def notebook_demo():
    return load_demonstration(NOTEBOOK)


@pytest.fixture(scope="package")
def notebook_run(tmp_path_factory, notebook_demo):
    """A run that is demo_05_notebook itself."""
    return write_fake_run(tmp_path_factory.mktemp("self_run"), notebook_demo)


@pytest.fixture(scope="package")
def slow_notebook_run(tmp_path_factory, notebook_demo):
    """A run that is demo_05_notebook slowed by 20 %."""
    return write_fake_run(tmp_path_factory.mktemp("slow_run"), slowed(notebook_demo, 1.2))


@pytest.fixture(scope="package")
def demo_recordings():
    from drake_lfd.analysis.recording import load_demo_recordings
    from drake_lfd.preprocess.config import PreprocessConfig

    return load_demo_recordings([NOTEBOOK, BLOCK], PreprocessConfig())

