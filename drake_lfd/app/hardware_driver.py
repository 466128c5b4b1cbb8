"""The run loop's hardware driver: the hardware station on LCM (drake-franka-driver, or
`drake-lfd emulate-robot`), in real time or paced on the robot's status.

`run_on_hardware(config, skill, X_WTc_nominal)` builds the hardware station on the config's
LCM URL, waits for the first PANDA_STATUS (HardwareLinkError on timeout), builds the
controller from that status's joint positions (never from a constant), and runs it as
`app/run_loop.py` says, at `realtime_rate` or, with `pace_on_status`, on the robot's clock
(`StatusPacer`); "stale" when watchdog.stale holds for longer than config.stale_abort_after
(the command limiter held the arm all the while).
"""

import time

import numpy as np
from drake import lcmt_panda_status
from pydrake.systems.primitives import LogVectorOutput

from drake_lfd.app.controller import ControllerOptions
from drake_lfd.app.run_loop import run_skill
from drake_lfd.execution.press_gain import ServoGains
from drake_lfd.station.hardware.station import build_hardware_station, make_lcm, wait_for_first_status

LOG_PERIOD = 0.01
# Diagram time between two checks of the stop conditions, s.
CHECK_PERIOD = 0.05
# Paced run: wall time without a status before the diagram time runs on by the wall clock, s.
# Longer than a scheduler stall of a loaded machine (tens of ms), which must not make the
# run outpace the robot; short enough that a dead robot still ends the run as "stale".
PACED_SILENCE = 0.5
# Paced run: wall time without a new status before the run steps one tick unpaced, s: the one
# command that restarts a lockstep robot whose last command or status was lost on the way.
PACED_RESEND = 0.1


class StatusPacer:
    """Paces the run on PANDA_STATUS, as a Franka control loop is driven by the robot's state.

    The diagram time follows the status stamps: `next_target(now)` pumps `lcm` until a status
    newer than the last one arrives and returns the diagram time it stands for plus half a
    control period `tick` (the first call puts the anchored status at `now`: `anchor`; the run
    advances to each target, so every tick is computed from the state of its own time, and
    exactly once: a target between two ticks does not depend on how the stamps round), and
    at least one tick past `now`: a robot whose clock fell behind the run's (the run ran on
    through a silence) still gets one command per status, and the two go on in step. For a
    robot (or emulator) slower than real time: both ends then share the robot's clock. When no
    new status comes for `resend_after` s of wall time, the run steps one tick (one command: a
    robot in lockstep waits for a command whose status, or which, was lost); when none has
    come for `silence_after` s, the diagram time runs on with the wall clock instead, so the
    watchdog still sees a silent robot (and the run aborts as "stale").
    """

    def __init__(self, lcm, channel, first_utime, silence_after, tick, resend_after=PACED_RESEND,
                 clock=time.monotonic):
        self._lcm, self._clock, self._silence_after, self._tick = lcm, clock, silence_after, tick
        self._resend_after = min(resend_after, silence_after)
        self._latest = self._consumed = first_utime
        self._last_status_wall = clock()
        self._offset = None  # diagram time - status time, s
        lcm.Subscribe(channel, self._on_status)

    def _on_status(self, data):
        self._latest = lcmt_panda_status.decode(data).utime
        self._last_status_wall = self._clock()

    def anchor(self):
        """Takes the newest status as the run's start (call just before the run's first step,
        which sends its first command). The statuses that came while the run was being built
        (its diagram, a slow start of the process) are the robot's time passing at rest, not
        time the controller owes it: anchored at the first, the run's second target jumped by
        that much, and the arm, held still, was commanded a pose of its approach that far in.
        (Not in the first `next_target`: in lockstep the status answering the first command
        may already be in, and anchored there the run would wait for one that never comes.)"""
        while self._lcm.HandleSubscriptions(0) > 0:
            pass
        self._consumed = self._latest

    def next_target(self, now):
        if self._offset is None:
            self._offset = now - self._consumed * 1e-6
            return now
        deadline = self._clock() + self._resend_after
        while self._latest == self._consumed and self._clock() < deadline:
            self._lcm.HandleSubscriptions(1)
        if self._latest == self._consumed:
            silent = self._clock() - self._last_status_wall >= self._silence_after
            return now + (self._resend_after if silent else self._tick)
        self._consumed = self._latest
        return max(self._latest * 1e-6 + self._offset + self._tick / 2, now + self._tick)


class HardwareDriver:
    """Drives the hardware station of `config` on `lcm`: by the wall clock at `realtime_rate`,
    or on the status stamps (`pace_on_status`)."""

    check_period = CHECK_PERIOD
    log_periods = (LOG_PERIOD, LOG_PERIOD)

    def __init__(self, config, lcm, realtime_rate=1.0, pace_on_status=False):
        self.config, self.lcm = config, lcm
        self.realtime_rate, self.pace_on_status = realtime_rate, pace_on_status
        self.stale_abort_after = config.stale_abort_after
        self.command_interface = config.driver_interface()
        self.servo = ServoGains(tuple(config.joint_stiffness), tuple(config.joint_damping),
                                self.command_interface.low_pass_time_constant())
        self._pacer = None

    def build_station(self):
        return build_hardware_station(self.config, self.lcm)

    def initial_positions(self):
        first_status = wait_for_first_status(self.lcm, self.config)
        if self.pace_on_status:
            self._pacer = StatusPacer(self.lcm, self.config.panda_status_channel, first_status.utime,
                                      PACED_SILENCE, self.config.control_period)
        return np.array(first_status.joint_position)

    def add_loggers(self, builder, station):
        return {"stale": LogVectorOutput(station.GetOutputPort("watchdog.stale"), builder, LOG_PERIOD)}

    def configure(self, simulator):
        simulator.set_target_realtime_rate(0.0 if self.pace_on_status else self.realtime_rate)
        if self._pacer:
            self._pacer.anchor()

    def next_target(self, now):
        return self._pacer.next_target(now) if self._pacer else now + CHECK_PERIOD

    def stale_ages(self, diagram, context):
        watchdog = diagram.GetSubsystemByName("station").GetSubsystemByName("watchdog")
        return watchdog.stale_ages(watchdog.GetMyContextFromRoot(context))

    def judge(self, diagram, context):
        return None  # the robot has no ground truth


def run_on_hardware(config, skill, X_WTc_nominal, duration=None, realtime_rate=1.0, lcm=None,
                    options=ControllerOptions(), on_start=None, pace_on_status=False):
    """Runs the skill on the robot behind `config` (module doc) -> Run.
    `on_start(q_initial)` is called once the first status arrived, just before moving."""
    driver = HardwareDriver(config, lcm if lcm is not None else make_lcm(config), realtime_rate, pace_on_status)
    return run_skill(driver, skill, X_WTc_nominal, options, duration=duration, on_start=on_start)
