import dataclasses
import importlib.util
from pathlib import Path

import numpy as np
import pytest

from drake_lfd.robot import rig

_SYNTHETIC = Path(__file__).parents[1] / "learning" / "synthetic_scoop_dataset.py"


def _synthetic_module():
    spec = importlib.util.spec_from_file_location("systems_synthetic_scoop_dataset", _SYNTHETIC)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="session")
def synthetic_dataset():
    return _synthetic_module().make_dataset(n_demos=6, n_test=1, seed=1)


@pytest.fixture(scope="session")
def skill(synthetic_dataset):
    """A small skill trained on the synthetic demos (50 Hz), with the rig's lever arm X_ST and a
    200 Hz, 5 Hz-cutoff wrench filter (the rate and cutoff these tests' sensor streams assume)."""
    from drake_lfd.learning.skill import build_skill
    from drake_lfd.learning.training import TrainingConfig

    skill = build_skill(synthetic_dataset, TrainingConfig(components=3))
    preprocessing = dataclasses.replace(skill.preprocessing, cutoff_hz=5.0, sample_rate_hz=200.0)
    return dataclasses.replace(skill, preprocessing=preprocessing, X_ST=np.array(rig.X_ST))


def _forced_step(system, context):
    values = system.AllocateDiscreteVariables()
    system.CalcForcedDiscreteVariableUpdate(context, values)
    context.SetDiscreteState(values)


@pytest.fixture
def forced_step():
    """forced_step(system, context): one forced discrete update, stored in the context."""
    return _forced_step
