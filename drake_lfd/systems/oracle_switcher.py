"""The oracle switcher: the LeafSystem of `execution.oracle` (the primitives switched on the
simulator's true phase; the oracle ablation's upper bound, sim only)."""

import numpy as np
from pydrake.systems.framework import LeafSystem

from drake_lfd.execution.oracle import OracleRules, OracleState, oracle_step
from drake_lfd.execution.sequencer import SupervisorMode


class OracleSwitcher(LeafSystem):
    """`execution.oracle.oracle_step` every `period` s (first at `offset`).

    Input ports:
      truth.phase (2): the sim station's [scoop-stack contact force N, object on the blade 0/1].
      supervisor_mode (1, optional): SupervisorMode; unconnected = RUN.
    Output ports:
      primitive (1): the decided primitive 1, 2 or 3.
      closing (1): 1 once the fingers should close, else 0.
    Discrete state: OracleState as a vector.
    """

    def __init__(self, period, offset=0.0, rules=OracleRules()):
        super().__init__()
        self.rules = rules
        self._truth = self.DeclareVectorInputPort("truth.phase", 2)
        self._mode = self.DeclareVectorInputPort("supervisor_mode", 1)
        self._state = self.DeclareDiscreteState(np.array(OracleState(), dtype=float))
        self.DeclarePeriodicDiscreteUpdateEvent(float(period), float(offset), self._update)
        state = {self.all_state_ticket()}
        self.DeclareVectorOutputPort("primitive", 1, lambda c, o: o.SetAtIndex(0, self._read(c).decided),
                                     prerequisites_of_calc=state)
        self.DeclareVectorOutputPort("closing", 1, lambda c, o: o.SetAtIndex(0, float(self._read(c).closing)),
                                     prerequisites_of_calc=state)

    def _read(self, context):
        decided, closing, since, last_mode, hold_until = context.get_discrete_state(self._state).value()
        return OracleState(int(decided), bool(closing), float(since), int(last_mode), float(hold_until))

    def _update(self, context, discrete_state):
        force, on_blade = self._truth.Eval(context)
        mode = int(self._mode.Eval(context)[0]) if self._mode.HasValue(context) else SupervisorMode.RUN
        state = oracle_step(self.rules, self._read(context), context.get_time(), float(force), bool(on_blade), mode)
        discrete_state.set_value(self._state, np.array(state, dtype=float))
