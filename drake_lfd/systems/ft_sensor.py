"""The wrench a 6-axis F/T sensor reports, read from the plant's weld-joint reaction."""

import numpy as np
from pydrake.systems.framework import LeafSystem


def sensor_wrench(reaction_coeffs):
    """The wrench a sensor reports, [Fx Fy Fz Tx Ty Tz] (6,), from the weld's reaction F_Jc
    as SpatialForce.get_coeffs() [Tx Ty Tz Fx Fy Fz] (the load the tool puts on the sensor is
    -F_Jc; force first, the sensor's order)."""
    return -np.concatenate([reaction_coeffs[3:], reaction_coeffs[:3]])


class ReactionWrenchSensor(LeafSystem):
    """F/T sensor between two welded bodies, reading the weld's reaction force.

    The weld's child frame Jc is the sensor's measuring frame S. The plant reports F_Jc,
    the spatial force the parent (sensor) exerts on the child (tool) at Jc, expressed in
    Jc. A real sensor reports the load the tool puts on it, i.e. -F_Jc: at rest, the
    tool's weight m*g (pointing down, expressed in S) and its moment about S.

    Input ports:
      reaction_forces: the plant's reaction forces (abstract, list indexed by JointIndex).
    Output ports:
      wrench (6): [Fx, Fy, Fz, Tx, Ty, Tz] in S, N and N*m (noise-free).
    """

    def __init__(self, joint_index):
        super().__init__()
        self._joint = int(joint_index)
        self._reaction = self.DeclareAbstractInputPort("reaction_forces", self._model_value())
        self.DeclareVectorOutputPort("wrench", 6, self._calc_wrench)

    @staticmethod
    def _model_value():
        from pydrake.common.value import AbstractValue
        from pydrake.multibody.math import SpatialForce
        return AbstractValue.Make([SpatialForce()])

    def _calc_wrench(self, context, output):
        output.SetFromVector(sensor_wrench(self._reaction.Eval(context)[self._joint].get_coeffs()))
