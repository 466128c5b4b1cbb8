import pytest

from synthetic_scoop_dataset import make_dataset


@pytest.fixture(scope="session")
def synthetic_dataset():
    return make_dataset(n_demos=8, n_test=2, seed=0)
