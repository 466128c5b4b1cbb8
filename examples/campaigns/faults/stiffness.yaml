# Fault campaign (issue #15 item 5): the stack's stiffness x0.3 ... x3. Every other field is the
# standard campaign's (../standard.yaml has them all, with comments).
#   drake-lfd campaign --config examples/campaigns/faults/stiffness.yaml -o runs/faults/stiffness

# The skill file, relative to the current folder.
skill: report/skill.npz
# Number of episodes.
episodes: 100
# Seed of the draws (the same scenes in every fault campaign).
seed: 0
perturbations:
  # The stack's hydroelastic modulus (1e7 Pa) x a factor log-uniform in [lo, hi].
  stack_stiffness_scale: [0.3, 3.0]
