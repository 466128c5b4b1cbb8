"""Which primitive is running: the LeafSystem of `execution.switcher` (the skill's HMM
forward-filtered online on the sensed wrench)."""

from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.systems.framework import BasicVector, LeafSystem

from drake_lfd.execution.sequencer import SupervisorMode
from drake_lfd.execution.switcher import (SwitcherInputs, SwitcherRules, SwitcherState, active_primitive,
                                          filter_ticks, initial_state, switcher_model, switcher_step)


class PrimitiveSwitcher(LeafSystem):
    """HMM belief over the skill's primitives from the F/T sensor: ports and state around
    `execution.switcher.switcher_step` (its module doc has the rules).

    Every filter tick (1 / filter_rate_hz, the first at `offset`) the sensor wrench is tared at
    the orientation of X_WT_measured (W's z up), shifted to T and low-passed causally; every
    `period` (an integer number of ticks) the filtered wrench's features advance the belief by
    one forward step. `period` defaults to the skill's sample period (its transition matrix
    is per sample of that rate); filter_rate_hz to the wrench rate the skill's low-pass was
    designed at. With `prefiltered`, the input is the sensor wrench already low-passed by
    `make_wrench_filter` (Drake's C++ LinearSystem at the sensor's rate) and every update is a
    forward step at `period`; the tare then follows the filter (the tool's weight changes with
    the orientation, far slower than the 50 Hz filter, so the order does not matter). When
    `supervisor_mode` turns to RETRY, the belief is reset to primitive 1
    (the scoop backs off and must find contact again) before the next step. For the first
    `settle_s` seconds the inputs are ignored and the state kept: before its first sample a
    sensor driver (and the simulated plant, before its first step) reports zeros.

    Input ports:
      ft_sensor.wrench (6): F_S_S [Fx Fy Fz Tx Ty Tz] in S, N and N*m.
      X_WT_measured (abstract RigidTransform): the measured tool pose (for the tare).
      supervisor_mode (1, optional): SupervisorMode; unconnected = RUN.
    Output ports:
      primitive (1): active primitive 1, 2 or 3 (argmax of the belief).
      belief (K): p(primitive | wrench so far).
      wrench_T (6): the tared, filtered wrench about T in T, N and N*m.
    Discrete state: SwitcherState.as_groups() (filter state, filtered wrench, belief, [tick
    count, last mode]). Forced discrete updates run one tick (for tests and stepping by hand).
    """

    def __init__(self, skill, period=None, filter_rate_hz=None, tare_tool_weight=True, settle_s=0.02,
                 prefiltered=False, offset=0.0):
        super().__init__()
        self.settle_s = float(settle_s)
        self.prefiltered = bool(prefiltered)
        self.period = float(skill.sample_period if period is None else period)
        rate = float(skill.preprocessing.sample_rate_hz if filter_rate_hz is None else filter_rate_hz)
        self.ticks_per_step = filter_ticks(self.period, rate)
        self.filter_period = self.period / self.ticks_per_step
        self.rules = SwitcherRules(self.ticks_per_step, self.prefiltered, self.settle_s)
        self.model = switcher_model(skill, 1.0 / self.filter_period, tare_tool_weight)
        self._core = self.model.wrench

        self._wrench = self.DeclareVectorInputPort("ft_sensor.wrench", 6)
        self._X_WT = self.DeclareAbstractInputPort("X_WT_measured", AbstractValue.Make(RigidTransform()))
        self._mode = self.DeclareVectorInputPort("supervisor_mode", 1)
        self._groups = [self.DeclareDiscreteState(value) for value in initial_state(self.model).as_groups()]
        _, self._filtered, self._belief, _ = self._groups
        self.DeclarePeriodicDiscreteUpdateEvent(self.period if prefiltered else self.filter_period,
                                                float(offset), self._update)
        self.DeclareForcedDiscreteUpdateEvent(self._update)
        self.DeclareVectorOutputPort("primitive", 1, self._calc_primitive,
                                     prerequisites_of_calc={self.discrete_state_ticket(self._belief)})
        self.DeclareStateOutputPort("belief", self._belief)
        self.DeclareStateOutputPort("wrench_T", self._filtered)

    def _read(self, context):
        groups = context.get_discrete_state()
        return SwitcherState.from_groups(*(groups.value(g) for g in self._groups))

    def _update(self, context, discrete_state):
        inputs = SwitcherInputs(
            time=context.get_time(), F_S_S=self._wrench.Eval(context),
            R_WT=self._X_WT.Eval(context).rotation().matrix(),
            mode=int(self._mode.Eval(context)[0]) if self._mode.HasValue(context) else SupervisorMode.RUN)
        state, _ = switcher_step(self.rules, self.model, self._read(context), inputs)
        for group, value in zip(self._groups, state.as_groups()):
            discrete_state.set_value(group, value)

    def _calc_primitive(self, context, output: BasicVector):
        output.SetAtIndex(0, float(active_primitive(context.get_discrete_state(self._belief).value())))
