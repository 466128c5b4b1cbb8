# Fault campaign (issue #15 item 5): the wrench arrives 5 ms late. Every other field is the
# standard campaign's (../standard.yaml has them all, with comments).
#   drake-lfd campaign --config examples/campaigns/faults/delay_5ms.yaml -o runs/faults/delay_5ms

# The skill file, relative to the current folder.
skill: report/skill.npz
# Number of episodes.
episodes: 100
# Seed of the draws (the same scenes in every fault campaign).
seed: 0
sensor_faults:
  # Transport delay of the wrench, s (whole 1 ms steps).
  delay: 0.005
