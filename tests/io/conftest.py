"""Fixtures for bag tests (helpers live in bag_fixtures.py)."""

import pytest

from bag_fixtures import Messages, make_demo, third_party_root


@pytest.fixture
def demo():
    return make_demo()


@pytest.fixture
def messages():
    return Messages()


@pytest.fixture
def third_party():
    root = third_party_root()
    # Committed in the repository: a missing folder is a broken checkout, never a skip.
    if not (root / "MANIFEST.tsv").is_file():
        pytest.fail(f"third-party recordings not found at {root} (tests/data/third_party is part of the repo)")
    return root
