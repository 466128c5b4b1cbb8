"""`PreprocessConfig`: every parameter of the preprocessing pipeline, as a plain dataclass.

The CLI loads it from YAML (drake_lfd/commands/preprocess.py); this module stays Drake-free.
`examples/preprocess.yaml` documents each field.
"""

from dataclasses import asdict, dataclass, field
from typing import List, Optional

from drake_lfd.errors import ConfigError
from drake_lfd.preprocess.split import SPLITS

ORIENTATION_REPRESENTATIONS = ("euler", "rotvec")
WRENCH_RESAMPLING = ("mean", "linear")
EVENT_SIGNALS = ("normal_force", "pitch_torque")
CONTACT_EVENTS = ("onset", "peak")


@dataclass
class PreprocessConfig:
    # 1. Synchronization: 0 = the pose stream's stamps; > 0 = a fixed rate (Hz).
    time_base_rate_hz: float = 0.0
    wrench_resampling: str = "mean"
    # A stream whose stamp intervals vary more than this (std / mean) is first interpolated onto
    # uniform stamps at its mean rate: the wrench before the low-pass, the pose as the time base
    # (when time_base_rate_hz is 0). The dataset's header lists what was resampled.
    max_stamp_jitter: float = 0.05
    # 2. Frames and tare.
    tare_tool_weight: bool = True
    gravity: float = 9.81
    # Also remove the tool's inertial load, m a_Gcm (its centre of mass's acceleration from the
    # recorded poses, low-passed at tool_acceleration_cutoff_hz, Hz): the approach's
    # accelerations then no longer put a pitch torque on the sensor that looks like contact.
    # The skill records it; the switcher then compensates the same way from the measured arm.
    # On by default: without it the learned lift's acceleration reads as a load (an empty lift
    # looks loaded to the failure model) and the approach's looks like contact.
    compensate_tool_inertia: bool = True
    tool_acceleration_cutoff_hz: float = 10.0
    # The lift's load (what the retry's failure model learns from) is read this long into each
    # recording's lift, s: the supervisor's judge_delay_s.
    lift_judge_delay_s: float = 0.5
    # 3. Low-pass (applied at the wrench's own rate, before resampling).
    filter_cutoff_hz: float = 50.0
    filter_order: int = 4
    # Wrench components by meaning: index into [Fx Fy Fz Tx Ty Tz] (T frame) and sign.
    normal_force_index: int = 2
    normal_force_sign: int = 1
    pitch_torque_index: int = 4
    pitch_torque_sign: int = 1
    drag_force_index: int = 0
    drag_force_sign: int = 1
    # 4. Outliers.
    outlier_fence: float = 1.5
    drop: List[str] = field(default_factory=list)
    # Also drop every demo flagged as an outlier (the thesis did); by default they stay, flagged.
    drop_outliers: bool = False
    # 5. Split.
    test_fraction: float = 0.3
    seed: int = 0
    train: List[str] = field(default_factory=list)
    test: List[str] = field(default_factory=list)
    # How the rest are split: "seeded" (test_fraction of the demos and of the outliers, drawn with
    # seed), "stratified" (test_fraction of each object's demos, at least one per object), or
    # "leave-out-object" (the demos of test_object are the test set). The last two need each
    # demo's object (its sidecar's "object").
    split: str = "seeded"
    test_object: str = ""
    # 6. Orientation representation.
    orientation_representation: str = "rotvec"
    # 7. Contact and segmentation events. The normal force by default: in our tool frame T
    # (origin at the blade tip, where the stack pushes) the pitch torque of the stack contact
    # has no lever arm and stays near zero; the thesis's frame had one.
    contact_signal: str = "normal_force"
    # The contact pose every demo is made relative to: "onset" (the impact's first sample:
    # the moment the online switcher senses contact and the controller re-anchors) or
    # "peak" (the thesis: the first peak of contact_signal, after the press has built up).
    contact_event: str = "onset"
    contact_sign: int = 0
    impact_signal: str = "normal_force"
    impact_sign: int = 0
    lift_signal: str = "normal_force"
    event_threshold: float = 0.3
    onset_fraction: float = 0.1
    baseline_duration_s: float = 0.3
    lift_hysteresis: float = 0.05
    lift_hold_s: float = 0.2
    # Absolute evidence, beside the thresholds relative to each demo's range: a signal is used for
    # events only if it leaves its free-air level by this much (N, N*m; a Gamma's noise is ~0.05 N),
    # and the contact must last this long from impact to lift (s). A recording without it is refused.
    min_event_force_n: float = 1.0
    min_event_torque_nm: float = 0.05
    min_contact_duration_s: float = 0.1
    # 8. Normalization.
    separate_force_torque_scales: bool = False
    power_of_two_scales: bool = False
    # 9. DTW alignment: reference demo name, empty = automatic (least total DTW cost).
    reference: Optional[str] = None
    # The Sakoe-Chiba band's half-width as a fraction of the longer series (None: no band; the
    # back-trace then takes n x m bytes, refused beyond preprocess/dtw.MAX_PATH_CELLS).
    dtw_window_fraction: Optional[float] = None

    def validate(self, where="preprocess config"):
        """Raises ConfigError naming the first bad field (and `where`: the file)."""
        def fail(name, expected):
            raise ConfigError(f"{where}: field '{name}' = {getattr(self, name)!r}: "
                              f"expected {expected}")
        if self.orientation_representation not in ORIENTATION_REPRESENTATIONS:
            fail("orientation_representation", f"one of {ORIENTATION_REPRESENTATIONS}")
        if self.wrench_resampling not in WRENCH_RESAMPLING:
            fail("wrench_resampling", f"one of {WRENCH_RESAMPLING}")
        if self.contact_event not in CONTACT_EVENTS:
            fail("contact_event", f"one of {CONTACT_EVENTS}")
        for name in ("contact_signal", "impact_signal", "lift_signal"):
            if getattr(self, name) not in EVENT_SIGNALS:
                fail(name, f"one of {EVENT_SIGNALS}")
        for name in ("normal_force_index", "pitch_torque_index", "drag_force_index"):
            if getattr(self, name) not in range(6):
                fail(name, "an index 0..5 into [Fx Fy Fz Tx Ty Tz]")
        for name in ("normal_force_sign", "pitch_torque_sign", "drag_force_sign"):
            if getattr(self, name) not in (-1, 1):
                fail(name, "+1 or -1")
        for name in ("contact_sign", "impact_sign"):
            if getattr(self, name) not in (-1, 0, 1):
                fail(name, "+1, -1 or 0 (either sign)")
        if self.filter_order < 1:
            fail("filter_order", "an integer >= 1")
        if self.filter_cutoff_hz <= 0:
            fail("filter_cutoff_hz", "a positive frequency")
        if not self.max_stamp_jitter >= 0:
            fail("max_stamp_jitter", "a ratio std / mean of the stamp intervals >= 0")
        if self.time_base_rate_hz < 0:
            fail("time_base_rate_hz", "0 (pose stamps) or a positive rate")
        if not 0.0 <= self.test_fraction < 1.0:
            fail("test_fraction", "a fraction in [0, 1)")
        for name in ("event_threshold", "onset_fraction", "lift_hysteresis"):
            if not 0.0 < getattr(self, name) < 1.0:
                fail(name, "a fraction of the demo's signal scale in (0, 1)")
        for name in ("min_event_force_n", "min_event_torque_nm", "min_contact_duration_s"):
            if not getattr(self, name) >= 0:
                fail(name, "a minimum >= 0")
        if self.split not in SPLITS:
            fail("split", f"one of {SPLITS}")
        if (self.split == "leave-out-object") != bool(self.test_object):
            fail("test_object", "an object name with split 'leave-out-object', and only then")
        if set(self.train) & set(self.test):
            fail("test", "no demo listed in both 'train' and 'test'")
        if self.dtw_window_fraction is not None and not 0.0 < self.dtw_window_fraction <= 1.0:
            fail("dtw_window_fraction", "null (no band) or a fraction in (0, 1]")
        return self

    def to_dict(self):
        return asdict(self)
