import pytest

from synthetic_scoop_dataset import make_dataset


@pytest.fixture(scope="session")
def synthetic_dataset():
    return make_dataset(n_demos=8, n_test=2, seed=0)


@pytest.fixture(scope="session")
def skill(synthetic_dataset):
    from drake_lfd.learning.skill import build_skill
    from drake_lfd.learning.training import TrainingConfig

    return build_skill(synthetic_dataset, TrainingConfig(candidates=(3, 4, 5)))
