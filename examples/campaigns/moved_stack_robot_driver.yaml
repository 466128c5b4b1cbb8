# The moved and turned stack (moved_stack.yaml) with the joint command processed as a real
# Panda's driver does before the servo (robot_driver.yaml): drake-franka-driver's 30 Hz low-pass
# and libfranka 0.9's rate limiter. Every other field is the standard campaign's (standard.yaml
# has them all, with comments).
#   drake-lfd campaign --config examples/campaigns/moved_stack_robot_driver.yaml -o runs/moved_stack_robot_driver

# The skill file, relative to the current folder.
skill: report/skill.npz
# Number of episodes (20 per object).
episodes: 100
# Seed of the draws.
seed: 0
perturbations:
  # Stack moved within +- this in x and y, m.
  stack_xy: 0.05
  # ... in height, m.
  stack_height: 0.04
  # ... turned within +- this, degrees.
  stack_yaw_deg: 5.0
  # Object moved within +- this (edge gap and lateral), m.
  object_xy: 0.015
  # Object turned within +- this, degrees.
  object_yaw_deg: 20.0
  # The controller is told the stack's x/y within +- this, m (as in the standard campaign).
  believed_stack_xy: 0.005
  # ... and its yaw within +- this, degrees (measured with the x/y).
  believed_stack_yaw_deg: 1.0
command_interface:
  # The driver's low-pass of the joint command, Hz (its --low_pass_freq, default 30).
  low_pass_hz: 30.0
  # libfranka's rate limiter of the command's velocity, acceleration and jerk.
  limit_rate: true
