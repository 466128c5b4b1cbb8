"""The controller's joint command stage: diff IK -> 1 kHz interpolation -> joint limit clamp."""

from pydrake.systems.primitives import Saturation

from drake_lfd.robot import panda_params
from drake_lfd.systems.command_interpolator import make_command_interpolator
from drake_lfd.systems.diff_ik import make_diff_ik


def add_joint_command(builder, robot_model, q_nominal, ik_period, command_period):
    """Adds "diff_ik" (solving every ik_period), "command_interpolator" (to command_period) and
    "joint_limits" (a C++ Saturation at the Panda's position limits: the diff IK keeps them to
    its QP solver's tolerance, ~1e-6 rad; the command keeps them exactly). Returns (diff_ik, the
    joint command output port). Connect diff_ik's X_AE_desired and robot_state; initialize with
    diff_ik.SetPositions and command_interpolator.hold_at."""
    diff_ik = builder.AddNamedSystem("diff_ik", make_diff_ik(robot_model, ik_period, q_nominal))
    interpolator = builder.AddNamedSystem("command_interpolator",
                                          make_command_interpolator(7, ik_period, command_period))
    limits = builder.AddNamedSystem("joint_limits", Saturation(panda_params.Q_MIN, panda_params.Q_MAX))
    builder.Connect(diff_ik.GetOutputPort("joint_positions"), interpolator.get_input_port())
    builder.Connect(interpolator.get_output_port(), limits.get_input_port())
    return diff_ik, limits.get_output_port()
