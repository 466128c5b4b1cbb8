# The standard campaign with the joint command processed as a real Panda's driver does before
# the servo: drake-franka-driver's 30 Hz low-pass and libfranka 0.9's rate limiter
# (station/sim/driver_command_path.py). Every other field is the standard campaign's
# (standard.yaml has them all, with comments).
#   drake-lfd campaign --config examples/campaigns/robot_driver.yaml -o runs/robot_driver

# The skill file, relative to the current folder.
skill: report/skill.npz
# Number of episodes (20 per object).
episodes: 100
# Seed of the draws.
seed: 0
command_interface:
  # The driver's low-pass of the joint command, Hz (its --low_pass_freq, default 30).
  low_pass_hz: 30.0
  # libfranka's rate limiter of the command's velocity, acceleration and jerk.
  limit_rate: true
