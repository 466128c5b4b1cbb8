"""The force stop as the controller wires it (ForceStop and its C++ PortSwitch) in a Simulator at
1 kHz: the command passes bit for bit until the raw force has stayed over the limit for 5 ms, then
ramps to the measured positions and holds; `tripped` says so."""

import numpy as np
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import PassThrough

from drake_lfd.execution.force_stop import ForceStopRules
from drake_lfd.systems.force_stop import add_force_stop

Q_MEASURED = np.array([0.1, -0.4, 0.2, -2.3, 0.0, 1.9, 0.7])
Q_COMMAND = Q_MEASURED + 0.003


def _run(force_N, seconds, rules=ForceStopRules(40.0, 5, 5), hold=None):
    builder = DiagramBuilder()
    command = builder.AddSystem(PassThrough(7))
    builder.ExportInput(command.get_input_port(), "command")
    force_stop, output = add_force_stop(builder, command.get_output_port(), rules, 0.001)
    for name in ("ft_sensor.wrench", "panda.state_estimated") + (() if hold is None else ("hold",)):
        builder.ExportInput(force_stop.GetInputPort(name), name)
    builder.ExportOutput(output, "panda.position")
    builder.ExportOutput(force_stop.GetOutputPort("tripped"), "tripped")
    diagram = builder.Build()
    simulator = Simulator(diagram)
    context = simulator.get_mutable_context()
    diagram.GetInputPort("panda.state_estimated").FixValue(context, np.r_[Q_MEASURED, np.zeros(7)])
    diagram.GetInputPort("command").FixValue(context, Q_COMMAND)
    diagram.GetInputPort("ft_sensor.wrench").FixValue(context, [0.0, 0.0, -force_N, 0.0, 0.0, 0.0])
    if hold is not None:
        diagram.GetInputPort("hold").FixValue(context, [hold])
    commands = []
    for k in range(int(round(seconds / 0.001))):
        simulator.AdvanceTo(k * 0.001 + 0.0005)
        commands.append((diagram.GetOutputPort("panda.position").Eval(context).copy(),
                         diagram.GetOutputPort("tripped").Eval(context)[0]))
    return commands


def test_under_the_limit_the_command_passes_bit_for_bit():
    for command, tripped in _run(39.9, 0.02):
        np.testing.assert_array_equal(command, Q_COMMAND)
        assert tripped == 0.0


def test_over_the_limit_it_latches_after_5_ms_and_ramps_to_the_measured_positions():
    commands = _run(45.0, 0.015)
    tripped = [t for _, t in commands]
    assert tripped[:4] == [0.0] * 4 and all(t == 1.0 for t in tripped[4:])   # the 5th step over latches
    for command, _ in commands[:5]:
        np.testing.assert_array_equal(command, Q_COMMAND)                     # continuous at the latch
    steps = [np.abs(b[0] - a[0]).max() for a, b in zip(commands, commands[1:])]
    assert max(steps) <= 1.5 * 0.003 / 5 + 1e-12                              # a smoothstep's steepest step
    np.testing.assert_allclose(commands[-1][0], Q_MEASURED, rtol=0, atol=1e-15)


def test_the_supervisor_s_hold_latches_at_the_first_step_and_ramps_the_same_way():
    for command, tripped in _run(10.0, 0.01, hold=0.0):
        np.testing.assert_array_equal(command, Q_COMMAND)                     # a hold of 0 is no hold
        assert tripped == 0.0
    commands = _run(10.0, 0.01, hold=1.0)
    assert all(t == 1.0 for _, t in commands)
    steps = [np.abs(b[0] - a[0]).max() for a, b in zip(commands, commands[1:])]
    assert max(steps) <= 1.5 * 0.003 / 5 + 1e-12
    np.testing.assert_allclose(commands[-1][0], Q_MEASURED, rtol=0, atol=1e-15)
