"""Which primitive is running: the skill's HMM forward-filtered online on the sensed wrench."""

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.systems.framework import BasicVector, LeafSystem

from drake_lfd.errors import ConfigError
from drake_lfd.execution.sequencer import SupervisorMode
from drake_lfd.execution.wrench_features import OnlineWrenchFeatures


class PrimitiveSwitcher(LeafSystem):
    """HMM belief over the skill's primitives from the F/T sensor (core: OnlineWrenchFeatures
    and GmmHmm.filter_step).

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
    `settle_s` seconds nothing is read: before its first sample a sensor driver (and the
    simulated plant, before its first step) reports zeros.

    Input ports:
      ft_sensor.wrench (6): F_S_S [Fx Fy Fz Tx Ty Tz] in S, N and N*m.
      X_WT_measured (abstract RigidTransform): the measured tool pose (for the tare).
      supervisor_mode (1, optional): SupervisorMode; unconnected = RUN.
    Output ports:
      primitive (1): active primitive 1, 2 or 3 (argmax of the belief).
      belief (K): p(primitive | wrench so far).
      wrench_T (6): the tared, filtered wrench about T in T, N and N*m.
    Discrete state: filter state, filtered wrench, belief, [tick count, last mode]. Forced discrete
    updates run one tick (for tests and stepping by hand).
    """

    def __init__(self, skill, period=None, filter_rate_hz=None, tare_tool_weight=True, settle_s=0.02,
                 prefiltered=False, offset=0.0):
        super().__init__()
        self.settle_s = float(settle_s)
        self.prefiltered = bool(prefiltered)
        self._hmm = skill.hmm
        self.period = float(skill.sample_period if period is None else period)
        rate = float(skill.preprocessing.sample_rate_hz if filter_rate_hz is None else filter_rate_hz)
        ticks = round(self.period * rate)
        # Recorded stamps (epoch seconds) carry ~0.2 us of jitter: 1 % of a tick is "whole".
        if ticks < 1 or abs(ticks - self.period * rate) > 0.01:
            raise ConfigError(f"PrimitiveSwitcher: period {self.period} s must be a whole number of filter "
                              f"ticks at {rate} Hz")
        self.ticks_per_step = int(ticks)
        self.filter_period = self.period / self.ticks_per_step
        self._core = OnlineWrenchFeatures(skill, 1.0 / self.filter_period, tare_tool_weight)
        self._R_TS = np.asarray(skill.X_ST, dtype=float)[:3, :3].T

        self._wrench = self.DeclareVectorInputPort("ft_sensor.wrench", 6)
        self._X_WT = self.DeclareAbstractInputPort("X_WT_measured", AbstractValue.Make(RigidTransform()))
        self._mode = self.DeclareVectorInputPort("supervisor_mode", 1)
        self._filter = self.DeclareDiscreteState(self._core.initial_filter_state())
        self._filtered = self.DeclareDiscreteState(6)
        self._belief = self.DeclareDiscreteState(self._hmm.startprob)
        self._tick = self.DeclareDiscreteState(2)
        self.DeclarePeriodicDiscreteUpdateEvent(self.period if prefiltered else self.filter_period,
                                                float(offset), self._update)
        self.DeclareForcedDiscreteUpdateEvent(self._update)
        self.DeclareVectorOutputPort("primitive", 1, self._calc_primitive,
                                     prerequisites_of_calc={self.discrete_state_ticket(self._belief)})
        self.DeclareStateOutputPort("belief", self._belief)
        self.DeclareStateOutputPort("wrench_T", self._filtered)

    def _update(self, context, discrete_state):
        if context.get_time() < self.settle_s:
            return  # no valid wrench yet: the sensor (or its driver) is still starting up
        tick, last_mode = context.get_discrete_state(self._tick).value()
        tick = int(tick)
        R_WS = self._X_WT.Eval(context).rotation().matrix() @ self._R_TS
        wrench_T = self._core.tool_wrench(self._wrench.Eval(context), R_WS)
        if self.prefiltered:
            filtered = wrench_T  # low-passed upstream (make_wrench_filter); tared at the current pose
        else:
            filtered, state = self._core.filter_step(wrench_T, context.get_discrete_state(self._filter).value())
            discrete_state.set_value(self._filter, state)
        discrete_state.set_value(self._filtered, filtered)
        if not self.prefiltered and tick % self.ticks_per_step:
            discrete_state.set_value(self._tick, [tick + 1, last_mode])
            return
        mode = int(self._mode.Eval(context)[0]) if self._mode.HasValue(context) else SupervisorMode.RUN
        discrete_state.set_value(self._tick, [tick + 1, mode])
        belief = None if tick == 0 else context.get_discrete_state(self._belief).value().copy()
        if mode == SupervisorMode.RETRY and last_mode != SupervisorMode.RETRY:
            belief = np.eye(self._hmm.n_states)[0]
        discrete_state.set_value(self._belief, self._hmm.filter_step(belief, self._core(filtered)))

    def _calc_primitive(self, context, output: BasicVector):
        output.SetAtIndex(0, float(context.get_discrete_state(self._belief).value().argmax() + 1))
