"""The sensor chain's transport faults: a delay of whole steps and dropouts that hold the last
value. Checked against the same sensor (same noise seed) without the fault, sample by sample."""

import dataclasses as dc

import numpy as np
import pytest

from drake_lfd.errors import ScenarioError
from drake_lfd.robot.robot_model import Q_SCOOP_READY
from drake_lfd.station.sim.sensor_dropout import in_dropout
from drake_lfd.station.sim.station import build_sim_station, holding_simulator

from .conftest import quiet_scenario

STEPS = 60


def _wrench(**sensor):
    """The wrench after each of the first STEPS steps, free air, noisy sensor (seed 3)."""
    scenario = quiet_scenario("")
    scenario.sensor = dc.replace(scenario.sensor, **{"force_noise_std": 0.05, "torque_noise_std": 0.002, "seed": 3, **sensor})
    station = build_sim_station(scenario.validate())
    simulator = holding_simulator(station, Q_SCOOP_READY, noise_seed=3)
    simulator.Initialize()
    samples = []
    for k in range(1, STEPS + 1):
        simulator.AdvanceTo((k + 0.5) * scenario.time_step)
        samples.append(np.array(station.GetOutputPort("ft_sensor.wrench").Eval(simulator.get_context())))
    return np.array(samples)


def test_delay_shifts_the_wrench_by_whole_steps():
    # Noise-free: the noise is drawn where it is measured, and white noise delayed is white noise.
    quiet = dict(force_noise_std=0.0, torque_noise_std=0.0, force_bias=[0.5, 0.0, -0.25])
    clean, delayed = _wrench(**quiet), _wrench(delay=0.005, **quiet)
    np.testing.assert_array_equal(delayed[5:], clean[:-5])
    assert np.max(np.abs(np.diff(clean[:, 0]))) > 1e-3  # the arm settling: the signal moves


def test_dropouts_hold_the_last_value_and_nothing_else():
    # Noise-free: Drake's RandomSource and the sampler change at the same step times, and a
    # discrete reader at a step sees one's new value and the other's old one.
    quiet = dict(force_noise_std=0.0, torque_noise_std=0.0)
    clean, dropped = _wrench(**quiet), _wrench(dropouts=[[0.0205, 0.015], [0.0452, 0.004]], **quiet)
    t = (np.arange(1, STEPS + 1) + 0.5) * 0.001
    inside = np.array([in_dropout(x, [(0.0205, 0.015), (0.0452, 0.004)]) for x in t])
    np.testing.assert_array_equal(dropped[~inside], clean[~inside])
    # Inside a window: the last value delivered before it, held (the arm settling makes every
    # clean sample differ, so a hold is visible).
    for first, last in ((np.argmax(t >= 0.0205), np.argmax(t >= 0.0355)), (np.argmax(t >= 0.0452), np.argmax(t >= 0.0492))):
        np.testing.assert_array_equal(dropped[first:last], np.repeat(dropped[first - 1:first], last - first, axis=0))
        assert np.all(np.abs(np.diff(clean[first - 1:last, :3], axis=0)).max(axis=1) > 0)


def test_in_dropout_includes_the_start_and_excludes_the_end():
    assert in_dropout(0.02, [(0.02, 0.01)]) and not in_dropout(0.03, [(0.02, 0.01)])
    assert not in_dropout(0.01, [(0.02, 0.01)]) and not in_dropout(0.5, [])


@pytest.mark.parametrize("sensor, message", [
    (dict(delay=0.0015), "sensor.delay must be a whole number of time steps"),
    (dict(delay=-0.001), "sensor.delay must be a whole number of time steps"),
    (dict(dropouts=[[0.1]]), r"sensor.dropouts: expected \[start >= 0, duration > 0\] pairs, got \[0.1\]"),
    (dict(dropouts=[[0.1, 0.0]]), "sensor.dropouts"),
    (dict(force_noise_std=-1.0), "sensor.force_noise_std must be >= 0"),
])
def test_bad_sensor_fields_are_named_errors(sensor, message):
    scenario = quiet_scenario("")
    scenario.sensor = dc.replace(scenario.sensor, **sensor)
    with pytest.raises(ScenarioError, match=message):
        scenario.validate(where="s.yaml")
