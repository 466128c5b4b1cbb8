"""The run loop's sim driver: the simulated station, judged by ground truth.

`run_episode(scenario, skill)` is one closed-loop episode: the learned controller picks the
scenario's object, the run ends as `app/run_loop.py` says, and `Run.result` is the ground
truth (`station/sim/ground_truth.judge_lift`).
"""

from pydrake.systems.primitives import LogVectorOutput

from drake_lfd.app.controller import ControllerOptions, nominal_contact_pose
from drake_lfd.app.run_loop import build_run_diagram, default_duration, run_skill
from drake_lfd.execution.press_gain import ServoGains
from drake_lfd.robot.robot_model import Q_SCOOP_READY, TOOL_FRAME
from drake_lfd.station.sim.ground_truth import judge_lift
from drake_lfd.station.sim.station import ARM_KD, ARM_KP, X_WK_of, build_sim_station, seed_sensor_noise

LOG_PERIOD_WRENCH = 0.001
LOG_PERIOD_STATE = 0.01


class SimDriver:
    """Drives the sim station of `scenario` as fast as it simulates, checking every 0.1 s."""

    check_period = 0.1
    stale_abort_after = float("inf")  # the sim station has no watchdog
    log_periods = (LOG_PERIOD_WRENCH, LOG_PERIOD_STATE)
    servo = ServoGains(tuple(ARM_KP), tuple(ARM_KD))  # the station's joint PD gains

    def __init__(self, scenario, meshcat=None, log_period=None):
        """log_period: every log at this period, s (default: the wrench's and the state's own)."""
        self.scenario, self.meshcat = scenario, meshcat
        if log_period is not None:
            self.log_periods = (log_period, log_period)
        # ... behind the scenario's command interface, whose low-pass lags the command.
        self.command_interface = scenario.command_interface
        self.servo = self.servo._replace(command_lag=scenario.command_interface.low_pass_time_constant())

    def build_station(self):
        return build_sim_station(self.scenario, meshcat=self.meshcat)

    def initial_positions(self):
        return self.scenario.q_initial or Q_SCOOP_READY

    def add_loggers(self, builder, station):
        loggers = {name.replace(".", "_"): LogVectorOutput(station.GetOutputPort(name), builder, LOG_PERIOD_STATE)
                   for name in ("truth.phase", "truth.object_contact")}
        if self.scenario.object:
            loggers["object"] = LogVectorOutput(station.GetOutputPort("truth.object_state"), builder, LOG_PERIOD_STATE)
        return loggers

    def configure(self, simulator):
        station = simulator.get_system().GetSubsystemByName("station")
        seed_sensor_noise(station, station.GetMyMutableContextFromRoot(simulator.get_mutable_context()),
                          self.scenario.sensor.seed)

    def next_target(self, now):
        return now + self.check_period

    def stale_ages(self, diagram, context):
        return {}

    def judge(self, diagram, context):
        if not self.scenario.object:
            return None
        station = diagram.GetSubsystemByName("station")
        plant = station.GetSubsystemByName("plant")
        plant_context = plant.GetMyContextFromRoot(context)
        X_WT = plant.CalcRelativeTransform(plant_context, plant.world_frame(), plant.GetFrameByName(TOOL_FRAME))
        object_state = station.GetOutputPort("truth.object_state").Eval(station.GetMyContextFromRoot(context))
        return judge_lift(self.scenario, object_state, X_WT)


def build_episode_diagram(scenario, skill, X_WK_believed=None, options=ControllerOptions(), meshcat=None):
    """Sim station + controller, wired through the contract only, with loggers:
    (diagram, controller, loggers, q_initial)."""
    X_WK = X_WK_believed if X_WK_believed is not None else X_WK_of(scenario)
    return build_run_diagram(SimDriver(scenario, meshcat), skill, nominal_contact_pose(skill, X_WK), options)


def run_episode(scenario, skill, X_WK_believed=None, options=ControllerOptions(), meshcat=None,
                max_time=None, log_period=None):
    """One closed-loop episode in the sim station -> Run (result: the ground truth).
    X_WK_believed: where the controller believes the stack is (default: where it is); log_period:
    every log at this period (SimDriver)."""
    X_WK = X_WK_believed if X_WK_believed is not None else X_WK_of(scenario)
    return run_skill(SimDriver(scenario, meshcat, log_period), skill, nominal_contact_pose(skill, X_WK), options,
                     duration=max_time or default_duration(skill, options))
