# The thesis's own settings, for `drake-lfd thesis --preset examples/thesis_preset.yaml -o thesis/`:
# preprocess the shipped demos this way, train, evaluate, and print tables 5.1-5.4 and the
# integrated results beside the numbers the thesis publishes (data/thesis/published.yaml).
# Fields not given keep the defaults of examples/preprocess.yaml and `drake-lfd train`.
preprocess:
  # The thesis modelled orientation as Euler angles (roll-pitch-yaw).
  orientation_representation: euler
  # It dropped its flagged outliers (the shipped demos have none flagged; the steady teacher's:
  # demo_10, the clumsy plate, 14 demos remain) ...
  drop_outliers: true
  # ... split 80 / 20, seeded (the thesis: 11 / 3; the steady teacher's 14: 11 / 3; the shipped 15: 12 / 3).
  test_fraction: 0.2
  seed: 0
  # Contact at the first force peak, as the thesis (ours: the impact's onset).
  contact_event: peak
  # It subtracted the tool's weight only, not its inertial load.
  compensate_tool_inertia: false
# Its switcher: 2 force components, 2 Gaussians per state, and its HMM variant: Baum-Welch on each
# training demo alone, the one of highest likelihood kept ("best-single-demo").
n_features: 2
n_mixtures: 2
hmm_variant: best-single-demo
# Its pitch torque Tx was taken about the sensor, with the contact's lever arm.
wrench_point: sensor
# The pose GMM's components by BIC over 3..35, as the thesis's sweep.
components: auto
min_components: 3
max_components: 35
# Tables 5.3 / 5.4's component counts.
evaluate_components: [5, 10, 15, 20, 30]
