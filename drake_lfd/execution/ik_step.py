"""One step of the diff IK's integrator: the QP's joint velocity over the step, or, when the QP has
no solution, the arm's last commanded velocity braked within the Panda's acceleration limits.
Pure numpy; `systems.diff_ik.DiffIkIntegrator` is its LeafSystem.

Drake's DifferentialInverseKinematicsIntegrator holds its positions for a step without a solution:
the command's velocity falls from the arm's speed to zero within one 10 ms step. At 0.73 of joint
6's speed limit (plate 13 of teacher session 7's injected misses, before the OSQP cap was raised)
that braked the arm at ~190 rad/s², 9.5 x the joint's 20 rad/s² limit: the sensor read a 50-60 N
inertial wrench with nothing touched, and the restart at the next step took joint 6 to 1.14 x its
speed limit. The real arm refuses such a command (libfranka's acceleration limits). Here the arm
goes on at its velocity, braked by BRAKE_FRACTION of each joint's acceleration limit, until a step
has a solution again: from the Panda's top speed it stops within 0.32 s.
"""

import numpy as np

from drake_lfd.robot import panda_params

# Braking on steps without a solution: this fraction of each joint's acceleration limit.
BRAKE_FRACTION = 0.9


def ik_step(q, v_previous, v_solution, time_step, q_limits, a_max=BRAKE_FRACTION * panda_params.A_MAX):
    """(q_next, v_next) (7,) each: from joint positions q and the previous step's velocity
    v_previous, rad and rad/s. With a solution v_solution: q + time_step * v_solution (Drake's
    integrator's arithmetic, bit for bit). Without one (v_solution None): v_previous braked by at
    most a_max * time_step in each joint, the step kept within q_limits (q_min, q_max)."""
    if v_solution is not None:
        v = np.asarray(v_solution, dtype=float)
        return q + time_step * v, v
    speed = np.maximum(np.abs(v_previous) - a_max * time_step, 0.0)
    q_next = np.clip(q + time_step * np.sign(v_previous) * speed, *q_limits)
    return q_next, (q_next - q) / time_step
