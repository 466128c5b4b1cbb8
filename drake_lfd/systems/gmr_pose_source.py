"""The desired scoop pose: the skill's merged-GMM regression at the active primitive's phase."""

import numpy as np
from pydrake.common.eigen_geometry import Quaternion
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.systems.framework import BasicVector, LeafSystem

from drake_lfd.preprocess.normalize import denormalize
from drake_lfd.preprocess.relativize import absolute_pose
from drake_lfd.systems.supervisor import SupervisorMode


def _pose_vector(X):
    """[p (3), quat wxyz (4)] of a RigidTransform."""
    return np.concatenate([X.translation(), X.rotation().ToQuaternion().wxyz()])


class GmrPoseSource(LeafSystem):
    """X_WT_desired from Skill.pose_regressor at Skill.merged_time(primitive, elapsed).

    Phase: every `period` (first at t = 0) the elapsed time in the active primitive grows by
    `period`; it restarts at 0 at the update where `primitive` changes (also on a retry's
    return to 2) and is held at the primitive's last reference sample once it has run its
    duration. Anchor: the skill's poses are relative to the contact tool frame Tc (position
    offsets along W's axes, orientation of R_TcT, with W = the base frame B the demos were
    recorded in); until contact the anchor is X_WTc_nominal, and at the first update where
    `primitive` is 2 it becomes X_WT_measured, once (retries keep it: the object has not
    moved). supervisor_mode HOLD or STOP freezes the phase; STOP is final and adds
    `retreat_W` (m, in W) to the held pose.

    Input ports:
      primitive (1): the switcher's active primitive 1, 2, 3.
      X_WT_measured (abstract RigidTransform, optional): the measured tool pose; unconnected
        = keep the nominal anchor.
      supervisor_mode (1, optional): SupervisorMode; unconnected = RUN.
    Output ports:
      X_WT_desired (abstract RigidTransform): desired tool pose in W.
      pose_covariance (36): row-major 6x6 GMR covariance of [position (m), orientation
        coordinates of R_TcT in the skill's representation (rad)], de-normalized.
    Discrete state: [primitive (0 before the first update), elapsed, anchored, stopped] and
    the anchor [p_WTc, quat_WTc wxyz]. Forced discrete updates run one step.
    """

    def __init__(self, skill, X_WTc_nominal, period=None, retreat_W=(0.0, 0.0, 0.05)):
        super().__init__()
        self._skill = skill
        self.period = float(skill.sample_period if period is None else period)
        pre = skill.preprocessing
        self._scales = np.repeat([float(pre["position_scale"]), float(pre["orientation_scale"])], 3)
        self._representation = pre["orientation_representation"]
        self._retreat_W = np.asarray(retreat_W, dtype=float)
        self._primitive = self.DeclareVectorInputPort("primitive", 1)
        self._X_WT = self.DeclareAbstractInputPort("X_WT_measured", AbstractValue.Make(RigidTransform()))
        self._mode = self.DeclareVectorInputPort("supervisor_mode", 1)
        self._phase = self.DeclareDiscreteState(4)
        self._anchor = self.DeclareDiscreteState(_pose_vector(X_WTc_nominal))
        self.DeclarePeriodicDiscreteUpdateEvent(self.period, 0.0, self._update)
        self.DeclareForcedDiscreteUpdateEvent(self._update)
        state = {self.discrete_state_ticket(self._phase), self.discrete_state_ticket(self._anchor)}
        self.DeclareAbstractOutputPort("X_WT_desired", lambda: AbstractValue.Make(RigidTransform()),
                                       self._calc_pose, prerequisites_of_calc=state)
        self.DeclareVectorOutputPort("pose_covariance", 36, self._calc_covariance,
                                     prerequisites_of_calc=state)

    def _update(self, context, discrete_state):
        primitive, elapsed, anchored, stopped = context.get_discrete_state(self._phase).value()
        mode = int(self._mode.Eval(context)[0]) if self._mode.HasValue(context) else SupervisorMode.RUN
        if stopped or mode in (SupervisorMode.HOLD, SupervisorMode.STOP):
            stopped = stopped or mode == SupervisorMode.STOP
            discrete_state.set_value(self._phase, [primitive, elapsed, anchored, float(stopped)])
            return
        active = int(round(self._primitive.Eval(context)[0]))
        if active == primitive:
            elapsed += self.period
        else:
            elapsed = 0.0
        if active == 2 and not anchored and self._X_WT.HasValue(context):
            discrete_state.set_value(self._anchor, _pose_vector(self._X_WT.Eval(context)))
            anchored = 1.0
        discrete_state.set_value(self._phase, [active, elapsed, anchored, 0.0])

    def _regression(self, context):
        primitive, elapsed, _, stopped = context.get_discrete_state(self._phase).value()
        t = self._skill.merged_time(max(int(primitive), 1) - 1, elapsed)
        mean, cov = self._skill.pose_regressor.predict(t)
        return denormalize(mean, self._scales), cov * np.outer(self._scales, self._scales), bool(stopped)

    def _calc_pose(self, context, output):
        pose, _, stopped = self._regression(context)
        p_WT, quat_WT = absolute_pose(pose, context.get_discrete_state(self._anchor).value(), self._representation)
        p = p_WT[0] + (self._retreat_W if stopped else 0.0)
        output.set_value(RigidTransform(Quaternion(quat_WT[0]), p))

    def _calc_covariance(self, context, output: BasicVector):
        output.SetFromVector(self._regression(context)[1].reshape(-1))
