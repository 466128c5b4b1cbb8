import pytest

from drake_lfd.preprocess.pipeline import run_pipeline
from drake_lfd.preprocess.synthetic import synthetic_demonstrations


@pytest.fixture(scope="package")
def pipeline_result():
    """Eight synthetic demos (one of them very noisy) through the whole pipeline, once."""
    return run_pipeline(synthetic_demonstrations(8, seed=1, noisy=(6,), noisy_std=3.0))
