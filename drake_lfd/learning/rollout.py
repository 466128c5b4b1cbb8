"""The integrated switcher + pose source run offline over one recorded wrench sequence,
sample by sample, exactly as the controller does online."""

import numpy as np


def integrated_rollout(skill, wrench):
    """Feeds wrench (S, 6) through skill.hmm.filter_step and queries the merged GMR at the
    time elapsed within the active primitive (reset when the primitive changes).

    `skill` needs hmm, features, pose_regressor, merged_time(primitive, elapsed) and
    sample_period. Returns (primitives (S,) 0-based, beliefs (S, K), poses (S, 6)).
    """
    features = skill.features(wrench)
    dt = skill.sample_period
    belief, active, entered = None, -1, 0
    primitives = np.empty(len(features), dtype=int)
    beliefs = np.empty((len(features), skill.hmm.n_states))
    times = np.empty(len(features))
    for t, x in enumerate(features):
        belief = skill.hmm.filter_step(belief, x)
        primitive = int(belief.argmax())
        if primitive != active:
            active, entered = primitive, t
        primitives[t], beliefs[t] = primitive, belief
        times[t] = skill.merged_time(primitive, (t - entered) * dt)
    return primitives, beliefs, skill.pose_regressor.predict_mean(times)
