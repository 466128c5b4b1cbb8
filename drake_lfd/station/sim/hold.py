"""Holding the ready pose in a scenario's station: a quick look at the plant, its sensor and
its contacts (`drake-lfd station`)."""

import time
from typing import NamedTuple, Optional

import numpy as np

from drake_lfd.robot.robot_model import Q_SCOOP_READY
from drake_lfd.station.sim.station import X_WO_initial, build_sim_station, holding_simulator


class HoldReport(NamedTuple):
    seconds: float                 # simulated, s
    wall_time: float               # s
    max_tracking_error: float      # max |q - q_ready| at the end, rad
    wrench: np.ndarray             # (6,) ft_sensor.wrench at the end, sensor frame, N and N*m
    hydroelastic_contacts: int
    point_contacts: int
    p_WO: Optional[np.ndarray]     # (3,) the object's position at the end, m (None without one)
    object_drift: Optional[float]  # how far the object moved from its initial pose, m

    @property
    def real_time_factor(self) -> float:
        return self.seconds / self.wall_time


def hold_ready_pose(scenario, seconds, meshcat=None, realtime=False):
    """Simulates the station holding the scenario's initial arm pose and fingers for
    `seconds` -> HoldReport. `realtime`: pace to the wall clock (for a live view)."""
    station = build_sim_station(scenario, meshcat=meshcat)
    q0 = np.array(scenario.q_initial or Q_SCOOP_READY)
    simulator = holding_simulator(station, q0, scenario.gripper_initial, scenario.sensor.seed)
    context = simulator.get_mutable_context()
    if realtime:
        simulator.set_target_realtime_rate(1.0)
    simulator.Initialize()
    start = time.perf_counter()
    simulator.AdvanceTo(seconds)
    wall = time.perf_counter() - start
    state = station.GetOutputPort("panda.state_estimated").Eval(context)
    contacts = station.GetOutputPort("truth.contact_results").Eval(context)
    p_WO = drift = None
    if scenario.object:
        p_WO = np.array(station.GetOutputPort("truth.object_state").Eval(context)[4:7])
        drift = float(np.linalg.norm(p_WO - X_WO_initial(scenario).translation()))
    return HoldReport(seconds, wall, float(np.max(np.abs(state[:7] - q0))),
                      np.array(station.GetOutputPort("ft_sensor.wrench").Eval(context)),
                      contacts.num_hydroelastic_contacts(), contacts.num_point_pair_contacts(), p_WO, drift)
