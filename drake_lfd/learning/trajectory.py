"""The skill's pose trajectory: the merged GMR evaluated once on a fine time grid, smoothed.

GMR's conditional mean switches between its components' local regressions as fast as the
components are narrow in time: with the 15-35 components BIC picks, the mean wiggles with
accelerations of several m/s^2 (the demonstrations' own: below 1 m/s^2), which a stiff arm
turns into inertial forces the wrench-driven switcher then mistakes for contact. So the
controller follows the GMR mean low-passed at `cutoff_hz` (zero-phase: no lag), evaluated
by a cubic spline; the covariance is interpolated linearly. One query costs a spline lookup
instead of a mixture regression.
"""

from dataclasses import dataclass

import numpy as np
from scipy.interpolate import CubicSpline
from scipy.signal import butter, sosfiltfilt

# Demonstrated motions are minimum-jerk segments of 0.3 s or longer: below ~3 Hz.
DEFAULT_CUTOFF_HZ = 4.0
DEFAULT_GRID_PERIOD = 0.002


@dataclass(frozen=True)
class SmoothedTrajectory:
    time: np.ndarray          # (G,) grid
    mean: CubicSpline         # t -> (D,)
    covariance: np.ndarray    # (G, D, D)

    def __call__(self, t):
        """(mean (D,), covariance (D, D)) at time t (clamped to the grid)."""
        t = float(min(max(t, self.time[0]), self.time[-1]))
        i = min(int(np.searchsorted(self.time, t, side="right")) - 1, len(self.time) - 2)
        w = (t - self.time[i]) / (self.time[i + 1] - self.time[i])
        return self.mean(t), (1 - w) * self.covariance[i] + w * self.covariance[i + 1]


def smoothed_trajectory(regressor, t_start, t_end, cutoff_hz=DEFAULT_CUTOFF_HZ,
                        grid_period=DEFAULT_GRID_PERIOD):
    """regressor.predict(t) -> (mean, covariance) of the output given time (gmr's regressor)."""
    grid = np.arange(t_start, t_end + 0.5 * grid_period, grid_period)
    means, covariances = regressor.predict(grid[:, None])
    means = np.asarray(means).reshape(len(grid), -1)
    covariances = np.asarray(covariances).reshape(len(grid), means.shape[1], means.shape[1])
    nyquist = 0.5 / grid_period
    if cutoff_hz is not None and 0 < cutoff_hz < nyquist:
        sos = butter(2, cutoff_hz / nyquist, output="sos")
        means = sosfiltfilt(sos, means, axis=0, padtype="odd", padlen=min(len(grid) - 1, 200))
    return SmoothedTrajectory(grid, CubicSpline(grid, means, axis=0), covariances)
