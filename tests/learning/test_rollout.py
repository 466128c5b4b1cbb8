"""The integrated HMM + GMR rollout on synthetic demos with known phases."""

import numpy as np

from drake_lfd.learning.rollout import integrated_rollout


def test_rollout_tracks_phases_and_pose(skill, synthetic_dataset):
    d = synthetic_dataset
    for n in np.flatnonzero(d.split == "test"):
        primitives, beliefs, poses = integrated_rollout(skill, d.wrench[n])
        assert np.mean(primitives == d.labels[n] - 1) >= 0.99
        np.testing.assert_allclose(beliefs.sum(axis=1), 1.0)
        # Same beliefs as the batch forward filter.
        np.testing.assert_allclose(beliefs, skill.hmm.filter(skill.features(d.wrench[n])), atol=1e-12)
        # Poses: within the demo-to-demo variation (0.02 per dim) plus the phase jitter.
        assert np.sqrt(np.mean((poses - d.pose[n]) ** 2)) < 0.05
