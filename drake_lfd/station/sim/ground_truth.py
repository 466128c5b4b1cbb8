"""Ground-truth judgement of a pick, from the simulator's state (never used by a controller)."""

import dataclasses as dc

import numpy as np

from drake_lfd.robot.rig import BLADE_HALF_WIDTH, BLADE_LENGTH

# A pick succeeds when the object ends at least this far above the stack top, on the scoop.
LIFT_SUCCESS_HEIGHT = 0.05


@dc.dataclass
class LiftResult:
    success: bool
    lift_height: float        # object's centre rise above its resting height, m
    on_scoop: bool            # object's centre within the blade's footprint, above it
    p_TO: list                # object's centre in the tool frame, m
    reason: str


def judge_lift(scenario, object_state, X_WT):
    """object_state: the object's 13-vector [quat wxyz, p_WO, w, v] at the end of the run."""
    from drake_lfd.station.objects import OBJECT_SPECS
    from drake_lfd.station.sim.station import X_WO_initial

    p_WO = np.asarray(object_state[4:7])
    rest_height = X_WO_initial(scenario).translation()[2] - 0.001
    lift = float(p_WO[2] - rest_height)
    p_TO = X_WT.inverse().multiply(p_WO)
    spec = OBJECT_SPECS[scenario.object]
    # The blade runs from the tip (x_T = 0) back BLADE_LENGTH; the object rests on its top (z_T > 0).
    on_scoop = bool(-BLADE_LENGTH - spec.depth / 2 < p_TO[0] < 0.02 + spec.depth / 2
                    and abs(p_TO[1]) < BLADE_HALF_WIDTH + spec.width / 2 and 0.0 < p_TO[2] < 0.08)
    success = lift >= LIFT_SUCCESS_HEIGHT and on_scoop
    if success:
        reason = "lifted on the scoop"
    elif not on_scoop:
        reason = "object not on the scoop"
    else:
        reason = f"lifted only {lift * 100:.1f} cm"
    return LiftResult(success, lift, on_scoop, [float(v) for v in p_TO], reason)


def carried_rise(object_t, object_state, start):
    """How high the object rose (m, >= 0) after `start` (s, on object_t's clock) above where it
    lay then: object_state (N, 13) [quat wxyz, p_WO, w, v] at object_t (N,). A failed attempt
    whose object rose was carried and then lost (dropped), not an empty lift."""
    z = np.asarray(object_state)[:, 6]
    after = np.asarray(object_t) >= start
    if not after.any():
        return 0.0
    return float(max(z[after].max() - z[after][0], 0.0))
