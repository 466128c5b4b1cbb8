"""The skill's pose trajectory: the merged GMR evaluated once on a fine time grid, smoothed.

GMR's conditional mean switches between its components' local regressions as fast as the
components are narrow in time: with the 15-35 components BIC picks, the mean wiggles with
accelerations of several m/s^2 (the demonstrations' own: below 1 m/s^2), which a stiff arm
turns into inertial forces the wrench-driven switcher then mistakes for contact. So the
controller follows the GMR mean low-passed at `cutoff_hz` (zero-phase: no lag), tabulated
on a 2 ms grid and interpolated linearly (for a signal below 4 Hz the interpolation error is
below a micrometre); the covariance likewise. One query costs a table lookup instead of a
mixture regression.
"""

from dataclasses import dataclass

import numpy as np

# Demonstrated motions are minimum-jerk segments of 0.3 s or longer: below ~3 Hz.
DEFAULT_CUTOFF_HZ = 4.0
DEFAULT_GRID_PERIOD = 0.002


@dataclass(frozen=True)
class SmoothedTrajectory:
    t0: float                 # the grid's first time
    period: float             # its spacing
    means: np.ndarray         # (G, D)
    covariances: np.ndarray   # (G, D, D)

    def _locate(self, t):
        x = min(max((float(t) - self.t0) / self.period, 0.0), len(self.means) - 1.0)
        i = min(int(x), len(self.means) - 2)
        return i, x - i

    def mean(self, t):
        """The mean (D,) at time t (clamped to the grid)."""
        i, w = self._locate(t)
        return (1.0 - w) * self.means[i] + w * self.means[i + 1]

    def __call__(self, t):
        """(mean (D,), covariance (D, D)) at time t (clamped to the grid)."""
        i, w = self._locate(t)
        return self.mean(t), (1.0 - w) * self.covariances[i] + w * self.covariances[i + 1]


def monotone_progress(positions, direction):
    """positions (G, 3) with the progress along `direction` made non-decreasing (a running
    maximum): the slide only ever advances. Averaging demos whose
    strokes differ (each object its own depth) gives a mean that wiggles back and forth by
    centimetres where they stop; a blade that backs up under a riding object lets the stack
    hold the object while the blade withdraws, and ratchets it off the tip."""
    positions = np.asarray(positions, dtype=float)
    direction = np.asarray(direction, dtype=float)
    norm = np.linalg.norm(direction)
    if norm == 0.0:
        return positions.copy()
    direction /= norm
    progress = (positions - positions[0]) @ direction
    return positions + np.outer(np.maximum.accumulate(progress) - progress, direction)


def smoothed_trajectory(regressor, t_start, t_end, cutoff_hz=DEFAULT_CUTOFF_HZ,
                        grid_period=DEFAULT_GRID_PERIOD, monotone_segments=()):
    """regressor.predict(t) -> (mean, covariance) of the output given time (gmr's regressor).

    monotone_segments: (t0, t_direction, t1) triples: from t0 to t1 the position progress
    (the first 3 outputs) is made non-decreasing, after smoothing, along the direction the
    trajectory moves from t0 to t_direction (monotone_progress).
    """
    grid = np.arange(t_start, t_end + 0.5 * grid_period, grid_period)
    means, covariances = regressor.predict(grid[:, None])
    means = np.asarray(means).reshape(len(grid), -1)
    covariances = np.asarray(covariances).reshape(len(grid), means.shape[1], means.shape[1])
    nyquist = 0.5 / grid_period
    if cutoff_hz is not None and 0 < cutoff_hz < nyquist:
        from scipy.signal import butter, sosfiltfilt  # here: ~0.4 s to import, which `drake-lfd --help` needs not

        sos = butter(2, cutoff_hz / nyquist, output="sos")
        means = sosfiltfilt(sos, means, axis=0, padtype="odd", padlen=min(len(grid) - 1, 200))
    for t0, t_direction, t1 in monotone_segments:
        half = 0.5 * grid_period  # the skill's float32 time axis may end a hair before the grid
        inside = (grid >= t0 - half) & (grid <= t1 + half)
        if inside.sum() > 1:
            i0, i1 = np.searchsorted(grid, [t0, t_direction])
            direction = means[min(i1, len(grid) - 1), :3] - means[i0, :3]
            means[inside, :3] = monotone_progress(means[inside, :3], direction)
    return SmoothedTrajectory(float(grid[0]), float(grid_period), means, covariances)
