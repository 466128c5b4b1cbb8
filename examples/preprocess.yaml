# Preprocessing parameters for `drake-lfd preprocess ... --config examples/preprocess.yaml`.
# Every field is optional; the values here are the defaults.

# 1. Time base: 0 = the pose stream's stamps (~100 Hz); > 0 = a fixed rate in Hz.
time_base_rate_hz: 0.0
# How the 1 kHz wrench goes onto the time base: "mean" (average per sample cell) or "linear".
wrench_resampling: mean
# A stream whose stamp intervals vary more than this (std / mean) is interpolated onto uniform
# stamps at its mean rate first (the wrench before the low-pass, the pose as the time base when
# time_base_rate_hz is 0); the dataset's header lists which ("resampled_to_uniform_rate").
max_stamp_jitter: 0.05
# 2. Subtract the tool's own weight (TOOL_MASS at p_SGcm_S, gravity -z of the base) per orientation.
tare_tool_weight: true
# Gravity magnitude, m/s^2.
gravity: 9.81
# Also subtract the tool's inertial load m a (its centre of mass's acceleration from the recorded
# poses, low-passed at tool_acceleration_cutoff_hz): the skill's switcher then compensates it
# online from the measured arm too (`--no-compensate-tool-inertia` turns it off).
compensate_tool_inertia: true
tool_acceleration_cutoff_hz: 10.0
# 3. Zero-phase Butterworth low-pass on the wrench, run at the sensor's own rate.
filter_cutoff_hz: 50.0
# Butterworth order (applied forwards and backwards).
filter_order: 4
# Wrench components by meaning: index into the T-frame [Fx Fy Fz Tx Ty Tz] and sign (+1/-1).
normal_force_index: 2
normal_force_sign: 1
pitch_torque_index: 4
pitch_torque_sign: 1
drag_force_index: 0
drag_force_sign: 1
# 4. Outliers: flagged when the composite score exceeds Q3 + outlier_fence * IQR of all scores.
outlier_fence: 1.5
# Demo names removed from the dataset (e.g. a demo too noisy to use). Flagged demos are kept.
drop: []
# Also drop every demo flagged as an outlier (the thesis did); by default they stay, flagged.
drop_outliers: false
# 5. Split: fraction of demos (and of outliers) in the test set, drawn with this seed.
test_fraction: 0.3
seed: 0
# Demo names forced into the train / test set (the rest are split as above).
train: []
test: []
# How the rest are split: "seeded" (above; the shipped demos' test set is then books and
# notebooks only), "stratified" (test_fraction of each object's demos, at least one of every
# object), or "leave-out-object" (the demos of test_object are the test set).
split: seeded
test_object: ""
# 6. Orientation coordinates: "rotvec" (rotation vector, wrap-safe) or "euler" (roll-pitch-yaw).
orientation_representation: rotvec
# 7. Contact (pose relativization) = first peak of this signal: pitch_torque or normal_force.
# normal_force by default: at the blade tip (T's origin) the stack's push has no pitch lever arm.
contact_signal: normal_force
# The contact pose the demos are relative to: "onset" (the impact's first sample, when the online
# switcher senses contact and the controller re-anchors) or "peak" (the thesis: contact_signal's peak).
contact_event: onset
# Sign of that peak: +1, -1, or 0 = the first large excursion of either sign.
contact_sign: 0
# End of approach = onset of the first large excursion of this signal, of this sign (0 = either).
impact_signal: normal_force
impact_sign: 0
# End of sliding = sustained zero crossing of this signal away from its sign at contact.
lift_signal: normal_force
# "Large" = this fraction of the demo's own largest deviation from its free-air baseline.
event_threshold: 0.3
# The impact onset is where the deviation first rose above this fraction of that scale.
onset_fraction: 0.1
# Free-air baseline: median over the first this many seconds.
baseline_duration_s: 0.3
# A lift must not come back above this fraction of the signal's scale...
lift_hysteresis: 0.05
# ...for this long (s) after the zero crossing.
lift_hold_s: 0.2
# Absolute evidence beside those relative thresholds: a signal gives events only if it leaves its
# free-air level by at least this much (N; N*m), and the contact lasts at least this long (s).
min_event_force_n: 1.0
min_event_torque_nm: 0.05
min_contact_duration_s: 0.1
# 8. Normalization: one max-abs scale for forces and one for torques (true), or one for all (false, thesis).
separate_force_torque_scales: false
# Round each scale up to a power of two so normalizing and undoing it is bit-exact.
power_of_two_scales: false
# 9. DTW reference demo by name; null = the training demo with the least total DTW cost.
reference: null
# Sakoe-Chiba band of the DTW, as a fraction of the longer series (e.g. 0.1); null = no band
# (exact; its back-trace takes one byte per sample pair: 140 MB for two 12,000-sample recordings).
dtw_window_fraction: null
