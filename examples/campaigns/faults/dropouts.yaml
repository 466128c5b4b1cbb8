# Fault campaign (issue #15 item 5): 20-50 ms dropouts of the wrench, one a second on average.
# Every other field is the standard campaign's (../standard.yaml has them all, with comments).
#   drake-lfd campaign --config examples/campaigns/faults/dropouts.yaml -o runs/faults/dropouts

# The skill file, relative to the current folder.
skill: report/skill.npz
# Number of episodes.
episodes: 100
# Seed of the draws (the same scenes in every fault campaign).
seed: 0
sensor_faults:
  # Dropouts per second (Poisson); the reader holds the last value over each.
  dropout_rate: 1.0
  # Each dropout's duration, uniform in [lo, hi], s.
  dropout_duration: [0.02, 0.05]
