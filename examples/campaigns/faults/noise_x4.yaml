# Fault campaign (issue #15 item 5): the sensor's noise x4. Every other field is the standard
# campaign's (../standard.yaml has them all, with comments).
#   drake-lfd campaign --config examples/campaigns/faults/noise_x4.yaml -o runs/faults/noise_x4

# The skill file, relative to the current folder.
skill: report/skill.npz
# Number of episodes.
episodes: 100
# Seed of the draws (the same scenes in every fault campaign).
seed: 0
sensor_faults:
  # The scenario's sensor noise std x this.
  noise_scale: 4.0
