# Our rig, for `--rig models/rigs/scoop_rig.yaml` (the default when no --rig is given; the
# same numbers as drake_lfd/robot/rig.py and the SDFs, checked by tests/preprocess/test_rig_description.py).
# Copy it to describe another rig. Frames: F flange, S the sensor's measuring frame, T the
# tool frame the skill is learned in (origin where the tool touches, x along the slide, z the
# normal of the face objects rest on). A pose is a translation (m) and rpy_deg (roll, pitch,
# yaw in degrees; R = Rz(yaw) Ry(pitch) Rx(roll), as an SDF <pose>) or rotation (3 rows).

name: "drake-lfd scoop rig: Panda flange, 60 deg wedge, Schunk Gamma, scoop gripper"
# The recorded pose is of the flange (panda_link8); "tool" when it is already of T.
pose_of: flange
# Sensor frame S in the flange: the 60 deg wedge (20 mm at its centre) and the 33.3 mm sensor.
X_FS:
  translation: [0.02883864594602181, 0.0, 0.03665]
  rpy_deg: [0.0, 60.0, 0.0]
# Tool frame T in S: the blade tip, 190 mm out along z_S and 58 mm below the flange axis;
# x_T = z_S (towards the tip), y_T = -y_S, z_T = x_S (the blade's top face normal).
X_ST:
  translation: [-0.058, 0.0, 0.190]
  rotation: [[0.0, 0.0, 1.0], [0.0, -1.0, 0.0], [1.0, 0.0, 0.0]]
# +1: the sensor reports the load on its tool side.
wrench_sign: 1
# The Schunk Gamma reports the raw wrench: the scoop's weight is tared from its mass below.
wrench_load_compensated: false
# The scoop gripper outboard of the sensor: kg, its centre of mass in S (m), its inertia about
# that centre in S (kg m^2), fingers open.
tool_mass_kg: 0.5
p_SGcm_S: [-0.0120538, 0.0, 0.0493448]
I_SGcm_S: [[2.108128e-03, 0.0, 2.442358e-04], [0.0, 2.218677e-03, 0.0], [2.442358e-04, 0.0, 1.739549e-03]]
# The Gamma's SI-130-10 measuring range: |Fx|, |Fy|, |Fz| in N; |Tx|, |Ty|, |Tz| in N*m (our demos'
# impacts reach 46 N and 9.2 N*m at the sensor: SI-65-5's 5 N*m would saturate).
force_range_N: [130.0, 130.0, 400.0]
torque_range_Nm: [10.0, 10.0, 10.0]
# Header frame ids the recorder writes ("" = not checked): the pose's parent and child (the
# child is only checked on TransformStamped / TF poses) and the wrench's.
pose_frame_id: panda_link0
pose_child_frame_id: panda_link8
wrench_frame_id: ft_sensor
# Plausibility: the fastest the recorded frame moves (a Panda's Cartesian limits are 1.7 m/s and
# 2.5 rad/s) and the longest stamp gap, in median intervals, before a recording is refused.
max_speed_m_s: 3.0
max_angular_speed_rad_s: 6.0
max_stamp_gap_periods: 25.0
