# The standard campaign (the defaults of drake_lfd.app.campaign_spec.CampaignSpec):
#   drake-lfd campaign --config examples/campaigns/standard.yaml -o runs/standard
# Flags given with --config override its fields (--skill, --episodes, --objects, --seed,
# --inject-miss, --ablation). Lengths in m, angles in degrees, time in s.

# The skill file (drake-lfd train; the quickstart writes report/skill.npz), relative to the
# current folder.
skill: report/skill.npz
# The objects, in turn: episode i is objects[i % len(objects)].
objects: [book, notebook, clamp, plate, wooden_block]
# Number of episodes.
episodes: 100
# Seed of the draws (>= 0): the same spec and seed give the same episodes on any backend.
seed: 0
# Simulated time per episode, s; 0 = the skill's motion plus every allowed retry.
max_time: 0.0
# true: every first slide is shifted beside the object (measures the retry).
inject_miss: false
# The controller: full, or one of app/ablations.py's names (drake-lfd campaign --help lists them),
# or several joined by "+" (applied in that order, e.g. no-push-back+same-aim-retry).
ablation: full
perturbations:
  # Stack moved uniformly within +- this in x and y, m.
  stack_xy: 0.03
  # Stack moved within +- this in height, m (the controller finds the height by contact).
  stack_height: 0.02
  # Stack turned about the vertical within +- this, degrees.
  stack_yaw_deg: 0.0
  # Object moved within +- this (gap to the stack's near edge, and lateral), m.
  object_xy: 0.01
  # Object turned within +- this, degrees.
  object_yaw_deg: 10.0
  # The controller is told the stack's x/y with an error within +- this, m.
  believed_stack_xy: 0.005
  # ... and its yaw with an error within +- this, degrees.
  believed_stack_yaw_deg: 0.0
  # The object's near edge stays at least this far behind the stack's near edge, m.
  min_edge_gap: 0.005
  # The object's mass (and inertia) x a factor drawn uniformly in [lo, hi].
  object_mass_scale: [1.0, 1.0]
  # Every contact's friction coefficient x a factor drawn uniformly in [lo, hi].
  friction_scale: [1.0, 1.0]
  # The stack's hydroelastic modulus (1e7 Pa) x a factor drawn log-uniformly in [lo, hi].
  stack_stiffness_scale: [1.0, 1.0]
sensor_faults:
  # The scenario's sensor noise (0.025 N, 0.00125 N*m std) x this.
  noise_scale: 1.0
  # Untared force bias: a random direction, magnitude uniform in [0, this], N.
  force_bias_max: 0.0
  # Wrench dropouts per second (Poisson); the reader holds the last value over each.
  dropout_rate: 0.0
  # Each dropout lasts a duration drawn uniformly in [lo, hi], s.
  dropout_duration: [0.02, 0.05]
  # Transport delay of the wrench, s (whole 1 ms steps).
  delay: 0.0
  # The sensor's low-pass time constant, s; leave it out for the scenario's (none).
  # lowpass_time_constant: 0.002
command_interface:
  # The robot driver's low-pass of the joint command, Hz (drake-franka-driver's --low_pass_freq:
  # 30 on a real Panda); 1000 or more: none.
  low_pass_hz: 1000.0
  # libfranka's rate limiter of the command's velocity, acceleration and jerk (a real Panda's
  # driver always runs it).
  limit_rate: false
