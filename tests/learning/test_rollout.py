"""The integrated switcher + GMR rollout on synthetic demos with known phases."""

import numpy as np

from drake_lfd.learning.rollout import integrated_rollout


def test_rollout_tracks_phases_and_pose(skill, synthetic_dataset):
    d = synthetic_dataset
    for n in np.flatnonzero(d.split == "test"):
        primitives, beliefs, poses = integrated_rollout(skill, d.wrench[n])
        # The lift is decided from the slide's duration model (a commanded switch): the
        # demos' own slides spread by +-12 samples (std 7) around it, 440 samples each.
        assert np.mean(primitives == d.labels[n] - 1) >= 0.97
        np.testing.assert_allclose(beliefs.sum(axis=1), 1.0)
        # Until the contact decision, the beliefs are the batch forward filter's (then the model
        # is conditioned on the decision and the lift's evidence is taken as the slide's, see
        # learning/switch_thresholds.py): the approach gets no more mass.
        contact = int(np.flatnonzero(primitives >= 1)[0])
        np.testing.assert_allclose(beliefs[:contact], skill.hmm.filter(skill.features(d.wrench[n]))[:contact],
                                   atol=1e-12)
        assert np.all(beliefs[contact:, 0] == 0.0)
        # Poses: within the demo-to-demo variation (0.02 per dim) plus the phase jitter.
        assert np.sqrt(np.mean((poses - d.pose[n]) ** 2)) < 0.05
