"""Your own diagram from the package's pieces: the sim station, its arm held by a fixed joint
command that presses the scoop on the stack, and the PrimitiveSwitcher alone on the station's
F/T wrench, its belief logged for 1.5 s. Then a FixValue/Eval unit test of GmrPoseSource.

    python examples/custom_diagram.py skill.npz      (make skill.npz with examples/train_from_bags.py)
"""

import argparse

import numpy as np
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource, LogVectorOutput

from drake_lfd.app.controller import connect_tool_acceleration, nominal_contact_pose
from drake_lfd.execution.switcher import hmm_step_period
from drake_lfd.io.skill_file import load_skill
from drake_lfd.robot.robot_model import make_controller_plant, solve_tool_pose
from drake_lfd.station.scenario import default_scenario_path, load_scenario
from drake_lfd.station.sim.station import X_WK_of, build_sim_station
from drake_lfd.systems.gmr_pose_source import GmrPoseSource
from drake_lfd.systems.primitive_switcher import PrimitiveSwitcher
from drake_lfd.systems.tool_pose import ToolPoseFromState

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("skill", help="skill file (.npz)")
skill = load_skill(parser.parse_args().skill)
scenario = load_scenario(default_scenario_path("book"))

# Simulate a diagram: the arm starts at the ready pose 8 cm above the stack and is commanded
# onto the stack top in front of the book (3 mm into it, blade pitched 4 deg tip-down).
builder = DiagramBuilder()
station = builder.AddNamedSystem("station", build_sim_station(scenario))
q_press = solve_tool_pose(np.array([0.508, 0.0, scenario.stack_position[2] - 0.003]), pitch_deg=4.0)
command = builder.AddSystem(ConstantVectorSource(q_press))
builder.Connect(command.get_output_port(), station.GetInputPort("panda.position"))
builder.Connect(builder.AddSystem(ConstantVectorSource([0.0])).get_output_port(),
                station.GetInputPort("gripper.command"))
tool_pose = builder.AddNamedSystem("tool_pose", ToolPoseFromState(make_controller_plant()))
# The switcher steps on the plant's grid (a recorded sample period is not exact).
switcher = builder.AddNamedSystem("switcher", PrimitiveSwitcher(skill, period=hmm_step_period(skill.sample_period, scenario.time_step)))
builder.Connect(station.GetOutputPort("panda.state_estimated"), tool_pose.get_input_port())
builder.Connect(tool_pose.GetOutputPort("X_WT_measured"), switcher.GetInputPort("X_WT_measured"))
builder.Connect(station.GetOutputPort("ft_sensor.wrench"), switcher.GetInputPort("ft_sensor.wrench"))
connect_tool_acceleration(builder, tool_pose, switcher)  # a skill free of the tool's inertia needs it
belief_log = LogVectorOutput(switcher.GetOutputPort("belief"), builder, switcher.period)
wrench_log = LogVectorOutput(switcher.GetOutputPort("wrench_T"), builder, switcher.period)
simulator = Simulator(builder.Build())
simulator.AdvanceTo(1.5)

context = simulator.get_context()
t, belief = belief_log.FindLog(context).sample_times(), belief_log.FindLog(context).data().T
normal_force = wrench_log.FindLog(context).data()[2]
print("   t (s)   belief approach / contact+slide / lift   normal force F_T z (N)")
for i in np.searchsorted(t, [0.0, 0.1, 0.2, 0.3, 0.4, 0.6, 0.8, 1.0, 1.49]):
    print(f"  {t[i]:6.2f}   {belief[i, 0]:.3f} / {belief[i, 1]:.3f} / {belief[i, 2]:.3f}   {normal_force[i]:7.2f}")
contact = np.flatnonzero(belief.argmax(axis=1) == 1)
print(f"switcher senses contact from {t[contact[0]]:.2f} s" if len(contact) else "switcher never senses contact")
print("(a steady hard press, with no slide, then reads as the lift's force to a 2-feature HMM)")

# Unit-test a system: a context of its own, inputs fixed, outputs evaluated (unconnected
# optional inputs: no measured pose, supervisor RUN). At t = 0 of the approach the desired
# pose is the skill's first pose, relative to the nominal contact pose it is anchored at.
X_WTc = nominal_contact_pose(skill, X_WK_of(scenario))
source = GmrPoseSource(skill, X_WTc)
source_context = source.CreateDefaultContext()
source.GetInputPort("primitive").FixValue(source_context, [1.0])
X_WT = source.GetOutputPort("X_WT_desired").Eval(source_context)
first = skill.pose_regressor.predict_mean(skill.time[:1])[0, :3] * skill.preprocessing.position_scale
offset = X_WT.translation() - X_WTc.translation()
print(f"GmrPoseSource at t = 0: {np.round(offset * 100, 1)} cm from the contact pose; "
      f"GMR mean there: {np.round(first * 100, 1)} cm")
assert np.allclose(offset, first, atol=0.002), "the approach must start at the skill's first pose"
assert source.GetOutputPort("primitive_executed").Eval(source_context)[0] == 1
print("GmrPoseSource unit test passed")
