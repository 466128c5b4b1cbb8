"""Which primitive is running: the LeafSystem of `execution.switcher` (the skill's HMM
forward-filtered online on the sensed wrench)."""

from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.systems.framework import LeafSystem

from drake_lfd.errors import ConfigError
from drake_lfd.execution.sequencer import SequencerRules, SupervisorMode, retry_push_s
from drake_lfd.execution.switcher import (COUNTERS, COUNTERS_GROUP, MODEL_STATE_GROUP, SwitcherInputs, SwitcherRules,
                                          SwitcherState, filter_ticks, initial_state, settled, switcher_belief,
                                          switcher_decide, switcher_model, switcher_sense, switcher_update)


class PrimitiveSwitcher(LeafSystem):
    """The skill's switcher and its decisions from the F/T sensor: ports and state around
    `execution.switcher.switcher_update` (its module doc has the rules).

    Every filter tick (1 / filter_rate_hz, the first at `offset`) the sensor wrench is tared at
    the orientation of X_WT_measured (W's z up), shifted to T and low-passed causally; every
    `period` (an integer number of ticks) the filtered wrench's features advance the model by
    one forward step and the decision rule runs. `period` defaults to the skill's sample period
    (its transitions and durations are per sample of that rate); filter_rate_hz to the wrench
    rate the skill's low-pass was designed at. With `prefiltered`, the input is the sensor
    wrench already low-passed by `make_wrench_filter` (Drake's C++ LinearSystem at the sensor's
    rate) and every update is a step at `period`; the tare then follows the filter (the tool's
    weight changes with the orientation, far slower than the 50 Hz filter, so the order does
    not matter). `rules` (SequencerRules): where a retry restarts the approach
    (retry_backoff_s before its learned end), its lockout, the fingers' close_lead_s and the
    contact force guard's contact_force_fraction. For
    the first `settle_s` seconds the inputs are ignored and the state kept: before its first
    sample a sensor driver (and the simulated plant, before its first step) reports zeros.
    `start_tare` (seconds, least force N, least torque N*m): the start tare's window after the
    settle, with the tool at rest, and the offsets it leaves alone (seconds 0: no tare).
    `decide_delay` (s, prefiltered only; 0: none): each step's decision (`switcher_decide`: the
    model's forward step and the rules) runs this long after its wrench is sensed
    (`switcher_sense`), in an event of its own: no single tick of the caller's carries both. Read
    the outputs no earlier than that.

    Input ports:
      ft_sensor.wrench (6): F_S_S [Fx Fy Fz Tx Ty Tz] in S, N and N*m.
      X_WT_measured (abstract RigidTransform): the measured tool pose (for the tare).
      supervisor_mode (1, optional): SupervisorMode; unconnected = RUN.
      A_WGcm_measured (6, required when the skill's wrench is free of the tool's inertial load):
        the tool's spatial acceleration at its centre of mass in W, [alpha rad/s^2, a m/s^2].
    Output ports:
      primitive (1): the decided primitive 1, 2 or 3.
      belief (K): p(primitive | wrench so far).
      closing (1): 1 once the fingers should close (the lift is expected), else 0.
      contact_guard (1): 1 while the contact force guard holds the contact decision back.
      wrench_T (6): the filtered wrench about T in T, free of the tool's load and the start
        tare's offset, N and N*m.
    Discrete state: SwitcherState.as_groups() (filter state, filtered wrench, the model's
    filter state, the start tare's sum, [decided, closing, tick count, last mode, steps since a
    retry, guarding, ticks tared]). Forced
    discrete updates run one tick (for tests and stepping by hand).
    """

    def __init__(self, skill, period=None, filter_rate_hz=None, tare_tool_weight=True, settle_s=0.02,
                 prefiltered=False, offset=0.0, rules=SequencerRules(), start_tare=(0.0, 0.0, 0.0),
                 decide_delay=0.0):
        super().__init__()
        self.settle_s = float(settle_s)
        self.prefiltered = bool(prefiltered)
        self.period = float(skill.sample_period if period is None else period)
        rate = float(skill.preprocessing.sample_rate_hz if filter_rate_hz is None else filter_rate_hz)
        self.ticks_per_step = filter_ticks(self.period, rate)
        self.filter_period = self.period / self.ticks_per_step
        restart_s = max(float(skill.primitive_durations[0]) - rules.retry_backoff_s, 0.0)
        tare_s, tare_least_force, tare_least_torque = start_tare
        tick_period = self.period if prefiltered else self.filter_period
        self.rules = SwitcherRules(self.ticks_per_step, self.prefiltered, self.settle_s,
                                   restart_elapsed_steps=max(int(round(restart_s / self.period)), 1),
                                   lockout_steps=int(round((rules.retry_lockout_s + retry_push_s(rules)) / self.period)),
                                   close_lead_steps=int(round(rules.close_lead_s / self.period)),
                                   tare_ticks=int(round(tare_s / tick_period)), tare_least_force=tare_least_force,
                                   tare_least_torque=tare_least_torque,
                                   push_steps=int(round(retry_push_s(rules) / self.period)))
        self.model = switcher_model(skill, 1.0 / self.filter_period, tare_tool_weight, rules.contact_force_fraction)
        self._core = self.model.wrench

        self._wrench = self.DeclareVectorInputPort("ft_sensor.wrench", 6)
        self._X_WT = self.DeclareAbstractInputPort("X_WT_measured", AbstractValue.Make(RigidTransform()))
        self._mode = self.DeclareVectorInputPort("supervisor_mode", 1)
        self._A_WGcm = self.DeclareVectorInputPort("A_WGcm_measured", 6)
        self._groups = [self.DeclareDiscreteState(value) for value in initial_state(self.model).as_groups()]
        self._counters = self._groups[COUNTERS_GROUP]
        self.decide_delay, self.offset = float(decide_delay), float(offset)
        if self.decide_delay and not (self.prefiltered and 0 < self.decide_delay < self.period):
            raise ConfigError(f"PrimitiveSwitcher: decide_delay {decide_delay} s needs prefiltered and must "
                              f"lie within the period {self.period} s")
        if self.decide_delay:
            self.DeclarePeriodicDiscreteUpdateEvent(self.period, float(offset), self._sense)
            self.DeclarePeriodicDiscreteUpdateEvent(self.period, float(offset) + self.decide_delay, self._decide)
        else:
            self.DeclarePeriodicDiscreteUpdateEvent(tick_period, float(offset), self._update)
        self.DeclareForcedDiscreteUpdateEvent(self._update)
        # Each port reads only its own part of the state (the belief alone needs the model's).
        for port, field in (("primitive", "decided"), ("closing", "closing"), ("contact_guard", "guarding")):
            self.DeclareVectorOutputPort(port, 1, self._counter_output(COUNTERS.index(field)),
                                         prerequisites_of_calc={self.discrete_state_ticket(self._counters)})
        self.DeclareVectorOutputPort("belief", self.model.hmm.n_states, self._belief_output, prerequisites_of_calc={
            self.discrete_state_ticket(self._groups[MODEL_STATE_GROUP]), self.discrete_state_ticket(self._counters)})
        self.DeclareStateOutputPort("wrench_T", self._groups[1])

    def _counter_output(self, index):
        return lambda context, output: output.SetAtIndex(0, context.get_discrete_state(self._counters).GetAtIndex(index))

    def _belief_output(self, context, output):
        tick = int(context.get_discrete_state(self._counters).GetAtIndex(COUNTERS.index("tick")))
        model_state = context.get_discrete_state(self._groups[MODEL_STATE_GROUP]).value()
        output.SetFromVector(switcher_belief(self.model, model_state, tick))

    def _acceleration(self, context):
        if not self.model.wrench.compensates_inertia:
            return None
        if not self._A_WGcm.HasValue(context):
            raise ConfigError("PrimitiveSwitcher: the skill's wrench is free of the tool's inertial load; "
                              "connect A_WGcm_measured (the tool's spatial acceleration)")
        return self._A_WGcm.Eval(context)

    def _inputs(self, context, mode=SupervisorMode.RUN):
        return SwitcherInputs(time=context.get_time(), F_S_S=self._wrench.Eval(context),
                              R_WT=self._X_WT.Eval(context).rotation().matrix(), mode=mode,
                              A_WGcm_W=self._acceleration(context))

    def _mode_now(self, context):
        return int(self._mode.Eval(context)[0]) if self._mode.HasValue(context) else SupervisorMode.RUN

    def _step(self, context, discrete_state, step):
        """Stores step(the state) (read-only views of the context's groups) in discrete_state."""
        groups = context.get_discrete_state()
        views = [groups.value(g) for g in self._groups]   # read-only
        state = step(SwitcherState.from_groups(*views, copy=False))
        for group, value, view in zip(self._groups, state.as_groups(), views):
            if value is not view:  # discrete_state comes holding the current values
                discrete_state.set_value(group, value)

    def _update(self, context, discrete_state):
        inputs = self._inputs(context, self._mode_now(context))
        self._step(context, discrete_state, lambda state: switcher_update(self.rules, self.model, state, inputs))

    def _sense(self, context, discrete_state):
        if settled(self.rules, context.get_time()):
            inputs = self._inputs(context)
            self._step(context, discrete_state, lambda state: switcher_sense(self.rules, self.model, state, inputs))

    def _decide(self, context, discrete_state):
        # The step's sense event time, as the grid puts it: the decision runs iff its sense did.
        sensed_at = self.offset + round((context.get_time() - self.decide_delay - self.offset) / self.period) * self.period
        if settled(self.rules, sensed_at):
            mode = self._mode_now(context)
            self._step(context, discrete_state, lambda state: switcher_decide(self.rules, self.model, state, mode))
