# A rig description for Panda recordings of franka_msgs/FrankaState (franka_ros), for
# `drake-lfd preprocess BAGS --rig examples/rig_franka_state.yaml --topic pose=/franka_state_controller/franka_states
#  --topic wrench=/franka_state_controller/franka_states -o dataset.npz`.
# Every field not given keeps the default of models/rigs/scoop_rig.yaml (our rig).
name: "Panda with FrankaState: O_T_EE pose, K_F_ext_hat_K external wrench"
# O_T_EE is the end effector's pose (the EE frame libfranka was told): use it as the tool frame T.
pose_of: tool
# K_F_ext_hat_K is expressed in the stiffness frame K, here set equal to EE (franka_ros's default
# K = EE): the sensor frame is the tool frame.
X_ST:
  translation: [0.0, 0.0, 0.0]
  rpy_deg: [0.0, 0.0, 0.0]
# "Estimated external wrench acting on the stiffness frame": the load on the tool, our sign.
wrench_sign: 1
# libfranka removes the configured end-effector load (mass, centre of mass, inertia) from its
# estimate: nothing to tare.
wrench_load_compensated: true
# An estimate from joint torques, not a sensor: bounds of what the arm can exert.
force_range_N: [150.0, 150.0, 150.0]
torque_range_Nm: [40.0, 40.0, 40.0]
# FrankaState headers carry no frame ids: nothing to check.
pose_frame_id: ""
pose_child_frame_id: ""
wrench_frame_id: ""
