"""The integrated switcher + pose source run offline over one recorded wrench sequence,
sample by sample, exactly as the controller decides online."""

import numpy as np

from drake_lfd.learning.switch_thresholds import DecisionState, decision_step


def integrated_rollout(skill, wrench):
    """Feeds wrench (S, 6) through the switcher's decision rule (skill.hmm with
    skill.switch_thresholds, learning/switch_thresholds.py) and queries the merged GMR at the
    time elapsed within the decided primitive (reset when it changes).

    `skill` needs hmm, switch_thresholds, features, pose_regressor, merged_time(primitive,
    elapsed) and sample_period. Returns (primitives (S,) 0-based, beliefs (S, K), poses (S, 6)).
    """
    features = skill.features(wrench)
    dt = skill.sample_period
    state, active, entered = DecisionState(), -1, 0
    primitives = np.empty(len(features), dtype=int)
    beliefs = np.empty((len(features), skill.hmm.n_states))
    times = np.empty(len(features))
    for t, x in enumerate(features):
        state = decision_step(skill.hmm, skill.switch_thresholds, state, x)
        primitive = state.decided - 1
        if primitive != active:
            active, entered = primitive, t
        primitives[t], beliefs[t] = primitive, skill.hmm.state_belief(state.filter_state)
        times[t] = skill.merged_time(primitive, (t - entered) * dt)
    return primitives, beliefs, skill.pose_regressor.predict_mean(times)
