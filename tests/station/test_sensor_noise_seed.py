"""The F/T sensor's noise is drawn from the scenario's seed: the same seed gives the same noise
in one process and across processes, whatever ran before; another seed gives other noise."""

import dataclasses as dc

import numpy as np

from drake_lfd.robot.robot_model import Q_SCOOP_READY
from drake_lfd.station.scenario import default_scenario_path, load_scenario
from drake_lfd.station.sim.station import build_sim_station, holding_simulator

STEPS = 20


def _wrench_samples(scenario):
    """The wrench after each of the first STEPS plant steps, holding the ready pose in free air."""
    station = build_sim_station(scenario)
    simulator = holding_simulator(station, Q_SCOOP_READY, noise_seed=scenario.sensor.seed)
    context = simulator.get_context()
    simulator.Initialize()
    samples = []
    for k in range(1, STEPS + 1):
        simulator.AdvanceTo((k + 0.5) * scenario.time_step)
        samples.append(np.array(station.GetOutputPort("ft_sensor.wrench").Eval(context)))
    return np.array(samples)


def _scenario(seed):
    scenario = load_scenario(default_scenario_path("book"))
    return dc.replace(scenario, object="", sensor=dc.replace(scenario.sensor, seed=seed, lowpass_time_constant=0.0))


def test_same_seed_same_noise_different_seed_other_noise():
    first = _wrench_samples(_scenario(7))
    _wrench_samples(_scenario(8))               # another station built in between
    again = _wrench_samples(_scenario(7))
    other = _wrench_samples(_scenario(8))
    np.testing.assert_array_equal(first, again)
    # The noise is visible: 0.025 N std on each force axis, sample to sample.
    force_std = np.std(np.diff(first[:, :3], axis=0)) / np.sqrt(2)
    assert 0.01 < force_std < 0.05, force_std
    assert np.max(np.abs(first - other)) > 0.02
