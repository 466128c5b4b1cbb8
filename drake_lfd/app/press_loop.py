"""The press gain of the controller on a robot (execution/press_gain.py's derivation, fed).

The loop's parts: the arm linearized at the skill's contact pose (the controller's robot
model's mass matrix and the tool point's Jacobian at the IK solution there) with the robot's
servo gains; the contact's stiffness the demos showed (the skill's); the dead time of the
wrench's low-pass (the skill's Butterworth at the sensor's rate) and of the controller's
command path: the switcher samples the filtered wrench once a step (half a step's age on
average), the pose source's press moves the desired pose that the pose sample holds, and the
diff IK's solution for it is due `_pose_lookahead` after that sample.
"""

import numpy as np
from pydrake.multibody.tree import JacobianWrtVariable

from drake_lfd.errors import ConfigError
from drake_lfd.execution.press_gain import ContactLoop, low_pass_delay, press_gain
from drake_lfd.robot.robot_model import TOOL_FRAME, solve_tool_transform


def contact_loop_at(robot_model, X_WTc, servo, contact_stiffness, q_guess):
    """The ContactLoop of the arm with the tool at X_WTc (the IK solution nearest q_guess), the
    blade's normal z_T, a servo of ServoGains `servo`."""
    q = solve_tool_transform(X_WTc, q_guess)
    context = robot_model.CreateDefaultContext()
    robot_model.SetPositions(context, q)
    W, T = robot_model.world_frame(), robot_model.GetFrameByName(TOOL_FRAME)
    J6 = robot_model.CalcJacobianSpatialVelocity(context, JacobianWrtVariable.kV, T, [0.0, 0.0, 0.0], W, W)
    return ContactLoop(robot_model.CalcMassMatrix(context), J6, X_WTc.rotation().matrix()[:, 2], servo,
                       contact_stiffness)


def controller_press_gain(skill, robot_model, X_WTc, q_initial, servo, command_delay, step_period):
    """The PressGain of the controller's press (module doc) on a servo of ServoGains `servo`;
    command_delay (s): from the switcher's wrench sample to the diff IK's solution for it being
    due; step_period (s): the switcher's step."""
    if servo is None:
        raise ConfigError("the press gain is derived from the robot's servo: set ControllerOptions.servo "
                          "(the drivers give theirs)")
    pre = skill.preprocessing
    loop = contact_loop_at(robot_model, X_WTc, servo, pre.contact_stiffness, q_initial)
    return press_gain(loop, low_pass_delay(pre.cutoff_hz, pre.order, pre.sample_rate_hz),
                      command_delay + 0.5 * step_period)
