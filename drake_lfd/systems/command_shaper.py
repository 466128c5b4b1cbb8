"""The joint command within a real Panda's limits (execution/command_shaping.py), every 1 ms."""

import numpy as np
from pydrake.systems.framework import BasicVector, LeafSystem

from drake_lfd.execution.command_shaping import PERIOD, ShapedCommand, at_rest, brake_step, shape_step


class CommandShaper(LeafSystem):
    """Inputs: command (7); brake (1, optional): > 0.5 brakes to rest within the limits instead
    (the force stop latched: its held command may lie ahead of a shaped command that trails).
    Outputs: shaped (7): this period's shaped command (direct feedthrough: no period of delay);
    lag (1): how far it is from the command, the most of any joint, rad.

    State (28): the last period's ShapedCommand, at rest at the command when the simulator
    initializes; every PERIOD s it takes shape_step (or brake_step) of the command input."""

    def __init__(self):
        super().__init__()
        self._command = self.DeclareVectorInputPort("command", 7)
        self._brake = self.DeclareVectorInputPort("brake", 1)
        self.DeclareDiscreteState(28)
        self._shaped = self.DeclareVectorOutputPort("shaped_state", BasicVector(28), self._calc_shaped,
                                                    prerequisites_of_calc={self.xd_ticket(), self._command.ticket(),
                                                                           self._brake.ticket()})
        self.DeclareVectorOutputPort("shaped", BasicVector(7), self._calc_position,
                                     prerequisites_of_calc={self._shaped.cache_entry().ticket()})
        self.DeclareVectorOutputPort("lag", BasicVector(1), self._calc_lag,
                                     prerequisites_of_calc={self._shaped.cache_entry().ticket()})
        self.DeclarePeriodicDiscreteUpdateEvent(PERIOD, 0.0, self._update)
        self.DeclareInitializationDiscreteUpdateEvent(self._initialize)

    def _initialize(self, context, discrete_state):
        discrete_state.set_value(np.concatenate(at_rest(self._command.Eval(context))))

    def _calc_shaped(self, context, output):
        x = context.get_discrete_state_vector().value()
        last = ShapedCommand(x[:7], x[7:14], x[14:21], x[21:])
        braking = self._brake.HasValue(context) and self._brake.Eval(context)[0] > 0.5
        output.SetFromVector(np.concatenate((brake_step if braking else shape_step)(last, self._command.Eval(context))))

    def _calc_position(self, context, output):
        output.SetFromVector(self._shaped.Eval(context)[:7])

    def _calc_lag(self, context, output):
        x = self._shaped.Eval(context)
        output.SetAtIndex(0, float(np.abs(x[:7] - x[21:]).max()))

    def _update(self, context, discrete_state):
        discrete_state.set_value(self._shaped.Eval(context))
