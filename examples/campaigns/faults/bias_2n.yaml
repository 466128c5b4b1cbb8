# Fault campaign (issue #15 item 5): an untared force bias up to 2 N. Every other field is the
# standard campaign's (../standard.yaml has them all, with comments).
#   drake-lfd campaign --config examples/campaigns/faults/bias_2n.yaml -o runs/faults/bias_2n

# The skill file, relative to the current folder.
skill: report/skill.npz
# Number of episodes.
episodes: 100
# Seed of the draws (the same scenes in every fault campaign).
seed: 0
sensor_faults:
  # Force bias: a random direction, magnitude uniform in [0, this], N.
  force_bias_max: 2.0
