import dataclasses as dc

import pytest

from drake_lfd.station.scenario import SensorModel, default_scenario_path, load_scenario


def quiet_scenario(object_name="book", **changes):
    """A default scenario with a noise-free, unbiased sensor (exact force checks)."""
    scenario = load_scenario(default_scenario_path(object_name or "book"))
    scenario.sensor = SensorModel(force_noise_std=0.0, torque_noise_std=0.0)
    scenario.object = object_name
    return dc.replace(scenario, **changes)


@pytest.fixture
def quiet():
    return quiet_scenario
