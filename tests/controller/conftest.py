import pytest


@pytest.fixture(scope="session")
def shipped_skill(shipped_skill_file):
    """A skill learned from the shipped demos (11 train), as the quickstart makes it."""
    from drake_lfd.io.skill_file import load_skill

    return load_skill(shipped_skill_file)
