"""ForceStop in a Simulator at 1 kHz: the command passes bit for bit until the raw force has
stayed over the limit for 5 ms, then ramps to the measured positions and holds; `tripped` says so."""

import numpy as np
from pydrake.systems.analysis import Simulator

from drake_lfd.execution.force_stop import ForceStopRules
from drake_lfd.systems.force_stop import ForceStop

Q_MEASURED = np.array([0.1, -0.4, 0.2, -2.3, 0.0, 1.9, 0.7])
Q_COMMAND = Q_MEASURED + 0.003


def _run(force_N, seconds, rules=ForceStopRules(40.0, 5, 5)):
    system = ForceStop(rules, 0.001)
    simulator = Simulator(system)
    context = simulator.get_mutable_context()
    system.GetInputPort("panda.state_estimated").FixValue(context, np.r_[Q_MEASURED, np.zeros(7)])
    system.GetInputPort("command").FixValue(context, Q_COMMAND)
    system.GetInputPort("ft_sensor.wrench").FixValue(context, [0.0, 0.0, -force_N, 0.0, 0.0, 0.0])
    commands = []
    for k in range(int(round(seconds / 0.001))):
        simulator.AdvanceTo(k * 0.001 + 0.0005)
        commands.append((system.GetOutputPort("panda.position").Eval(context).copy(),
                         system.GetOutputPort("tripped").Eval(context)[0]))
    return commands


def test_under_the_limit_the_command_passes_bit_for_bit():
    for command, tripped in _run(39.9, 0.02):
        np.testing.assert_array_equal(command, Q_COMMAND)
        assert tripped == 0.0


def test_over_the_limit_it_latches_after_5_ms_and_ramps_to_the_measured_positions():
    commands = _run(45.0, 0.015)
    tripped = [t for _, t in commands]
    assert tripped[:4] == [0.0] * 4 and all(t == 1.0 for t in tripped[4:])   # the 5th step over latches
    np.testing.assert_array_equal(commands[4][0], Q_COMMAND)                  # continuous at the latch
    steps = [np.abs(b[0] - a[0]).max() for a, b in zip(commands, commands[1:])]
    assert max(steps) <= 1.5 * 0.003 / 5 + 1e-12                              # a smoothstep's steepest step
    np.testing.assert_allclose(commands[-1][0], Q_MEASURED, rtol=0, atol=1e-15)
