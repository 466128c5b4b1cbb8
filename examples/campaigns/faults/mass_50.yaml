# Fault campaign (issue #15 item 5): the object's mass +-50 %. Every other field is the
# standard campaign's (../standard.yaml has them all, with comments).
#   drake-lfd campaign --config examples/campaigns/faults/mass_50.yaml -o runs/faults/mass_50

# The skill file, relative to the current folder.
skill: report/skill.npz
# Number of episodes.
episodes: 100
# Seed of the draws (the same scenes in every fault campaign).
seed: 0
perturbations:
  # The object's mass (and inertia) x a factor uniform in [lo, hi].
  object_mass_scale: [0.5, 1.5]
