# Hardware station / robot emulator LCM settings (drake_lfd/station/hardware_config.py).
# Loopback multicast: stays on this machine. For a real Panda use ttl=1 on the robot network.
lcm_url: "udpm://239.255.76.67:7667?ttl=0"
# lcmt_panda_command, position mode, to drake-franka-driver.
panda_command_channel: PANDA_COMMAND
# lcmt_panda_status from drake-franka-driver (1 kHz).
panda_status_channel: PANDA_STATUS
# lcmt_force_torque: wrench in the sensor frame, N and N*m.
ft_channel: FT_SENSOR_WRENCH
# lcmt_robot_state with one joint "scoop_gripper_closure" (0 open ... 1 closed).
gripper_command_channel: SCOOP_GRIPPER_COMMAND
# Arm command period (publish, rate limit, watchdog), s.
control_period: 0.001
# Gripper command period, s.
gripper_command_period: 0.01
# Watchdog: brake the command to rest when no new PANDA_STATUS for this long, s.
status_timeout: 0.05
# Watchdog: the same for the wrench messages, s.
wrench_timeout: 0.05
# Initialization fails if no PANDA_STATUS arrives within this time, s.
first_status_timeout: 5.0
# drake-lfd run --hardware: give up (exit non-zero) after watchdog.stale this long, s.
stale_abort_after: 1.0
# The joint stiffness the Panda's position interface runs at, N*m/rad (libfranka's
# setJointImpedance; these are libfranka's examples' setDefaultBehavior), and its damping,
# N*m*s/rad (Franka does not publish it: these are critical for each joint's own inertia at the
# ready pose, 2 sqrt(K M_ii)): the servo the controller's press gain is derived for. Set them
# to what your driver runs.
joint_stiffness: [3000.0, 3000.0, 3000.0, 2500.0, 2500.0, 2000.0, 2000.0]
joint_damping: [80.0, 120.0, 90.0, 100.0, 22.0, 24.0, 8.5]
# Believed stack pose [x, y, z, yaw_deg] in the robot base frame (m, deg); the nominal
# contact pose moves with it. Measure it on the rig; `drake-lfd run --stack` overrides it.
stack_pose: [0.5, 0.0, 0.4, 0.0]
# Emulator only: drop commands whose utime is further than this from the wall clock, s
# (drake-franka-driver's --expire_sec).
command_expire_sec: 0.1
# What drake-franka-driver and libfranka do to each position command before the servo: the
# driver's low-pass, Hz (its --low_pass_freq; >= 1000: none; the press gain's derivation counts
# its lag, the emulator runs it: set it to what your driver runs) ...
driver_low_pass_hz: 30.0
# ... and libfranka's rate limiter (velocity, acceleration, jerk; the driver always turns it
# on; the emulator runs it).
driver_limit_rate: true
# Emulator only: period of its PANDA_STATUS messages, s.
status_publish_period: 0.001
# Emulator only: period of its wrench messages, s.
wrench_publish_period: 0.001
