# Default scenario: the wooden_block on the stack. Fields not given keep their defaults
# (drake_lfd/station/scenario.py documents each one).
object: wooden_block
# Stack frame K (centre of the top face's near edge) in the robot base frame, m.
stack_position: [0.5, 0.0, 0.40]
stack_yaw_deg: 0.0
# The object's near edge 2 cm behind the stack's near edge, centred.
object_edge_gap: 0.02
object_lateral_offset: 0.0
object_yaw_deg: 0.0
time_step: 0.001
contact:
  contact_model: hydroelastic_with_fallback
  discrete_contact_approximation: similar
  contact_surface_representation: polygon
sensor:
  force_noise_std: 0.025
  torque_noise_std: 0.00125
  force_bias: [0.0, 0.0, 0.0]
  torque_bias: [0.0, 0.0, 0.0]
  lowpass_time_constant: 0.0
  seed: 0
