# Wider than issue #15's moved stack: the stack +-7 cm in x/y, +-5 cm in height, turned +-8 deg,
# told to the controller within +-8 mm and +-1.5 deg; the object +-2 cm / +-25 deg, its mass
# x0.7-1.4, friction x0.8-1.2. A probe of where the controller ends, not a target. Every other
# field is the standard campaign's (standard.yaml has them all, with comments).
#   drake-lfd campaign --config examples/campaigns/wider.yaml -o runs/wider

# The skill file, relative to the current folder.
skill: report/skill.npz
# Number of episodes (8 per object).
episodes: 40
# Seed of the draws.
seed: 5
perturbations:
  # Stack moved within +- this in x and y, m.
  stack_xy: 0.07
  # ... in height, m.
  stack_height: 0.05
  # ... turned within +- this, degrees.
  stack_yaw_deg: 8.0
  # Object moved within +- this (edge gap and lateral), m.
  object_xy: 0.02
  # Object turned within +- this, degrees.
  object_yaw_deg: 25.0
  # The controller is told the stack's x/y within +- this, m.
  believed_stack_xy: 0.008
  # ... and its yaw within +- this, degrees.
  believed_stack_yaw_deg: 1.5
  # The object's mass (and inertia) x a factor drawn uniformly in [lo, hi].
  object_mass_scale: [0.7, 1.4]
  # Every contact's friction coefficient x a factor drawn uniformly in [lo, hi].
  friction_scale: [0.8, 1.2]
