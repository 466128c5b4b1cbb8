"""The controller's joint command stage: diff IK -> 1 kHz interpolation -> joint limit clamp."""

import numpy as np
from pydrake.systems.primitives import Saturation

from drake_lfd.systems.command_interpolator import hold_at, make_command_interpolator
from drake_lfd.systems.diff_ik import commanded_joint_limits, make_diff_ik


def add_joint_command(builder, robot_model, q_nominal, ik_period, command_period):
    """Adds "diff_ik" (solving every ik_period), "command_interpolator" (to command_period) and
    "joint_limits" (a C++ Saturation at the diff IK's limits, the Panda's position limits a margin
    inside: the diff IK keeps them to its QP solver's tolerance, ~1e-6 rad; the command keeps
    them exactly). Returns (diff_ik, the joint command output port). Connect diff_ik's
    X_AE_desired and initialize with start_joint_command."""
    diff_ik = builder.AddNamedSystem("diff_ik", make_diff_ik(robot_model, ik_period, q_nominal))
    interpolator = builder.AddNamedSystem("command_interpolator",
                                          make_command_interpolator(7, ik_period, command_period))
    limits = builder.AddNamedSystem("joint_limits", Saturation(*commanded_joint_limits()))
    builder.Connect(diff_ik.GetOutputPort("joint_positions"), interpolator.get_input_port())
    builder.Connect(interpolator.get_output_port(), limits.get_input_port())
    return diff_ik, limits.get_output_port()


def start_joint_command(diagram, root_context, q_measured):
    """Starts the stage of `diagram` (built by add_joint_command) from the measured joint
    positions, brought inside the diff IK's limits: an arm that starts within the margin of a
    limit is commanded back inside it (the diff IK's QP has no solution from outside its limits)."""
    q_start = np.clip(np.asarray(q_measured, dtype=float), *commanded_joint_limits())
    diff_ik = diagram.GetSubsystemByName("diff_ik")
    diff_ik.SetPositions(diff_ik.GetMyMutableContextFromRoot(root_context), q_start)
    interpolator = diagram.GetSubsystemByName("command_interpolator")
    hold_at(interpolator.GetMyMutableContextFromRoot(root_context), q_start)
