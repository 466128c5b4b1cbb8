# Fault campaign (issue #15 item 5): every contact's friction +-30 %. Every other field is the
# standard campaign's (../standard.yaml has them all, with comments).
#   drake-lfd campaign --config examples/campaigns/faults/friction_30.yaml -o runs/faults/friction_30

# The skill file, relative to the current folder.
skill: report/skill.npz
# Number of episodes.
episodes: 100
# Seed of the draws (the same scenes in every fault campaign).
seed: 0
perturbations:
  # Every contact's friction coefficient x a factor uniform in [lo, hi].
  friction_scale: [0.7, 1.3]
