"""The smallest script that builds the simulated station and runs it: hold the ready pose.

    python examples/station_hold.py
"""

import numpy as np

from drake_lfd.robot.robot_model import Q_SCOOP_READY
from drake_lfd.station.scenario import default_scenario_path, load_scenario
from drake_lfd.station.sim.station import build_sim_station, holding_simulator

scenario = load_scenario(default_scenario_path("book"))
station = build_sim_station(scenario)
simulator = holding_simulator(station, Q_SCOOP_READY, closure=0.0)
simulator.AdvanceTo(1.0)

wrench = station.GetOutputPort("ft_sensor.wrench").Eval(simulator.get_context())
print("F/T sensor (sensor frame):", np.round(wrench, 3), "N, N*m")
print("|F| =", round(float(np.linalg.norm(wrench[:3])), 3), "N: the scoop gripper's weight")
