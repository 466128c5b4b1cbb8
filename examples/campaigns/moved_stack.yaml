# The moved and turned stack of issue #15: the stack +-5 cm in x/y, +-4 cm in height, turned
# +-5 deg; the object +-1.5 cm / +-20 deg. Every other field is the standard campaign's
# (standard.yaml has them all, with comments).
#   drake-lfd campaign --config examples/campaigns/moved_stack.yaml -o runs/moved_stack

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
