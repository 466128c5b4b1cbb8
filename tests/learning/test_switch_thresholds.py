"""The switch thresholds' choice on the training demos (learning/switch_thresholds.py): exact ties
by default, and with a tolerance the threshold nearest 1/2 among those within it of the least
error."""

import numpy as np
import pytest

from drake_lfd.learning.skill import training_mask
from drake_lfd.learning.switch_thresholds import THRESHOLD_GRID, learn_thresholds
from drake_lfd.learning.training import TrainingConfig


@pytest.fixture(scope="module")
def demos(skill, synthetic_dataset):
    """The skill's training demos: their switcher features and labels."""
    mask = training_mask(synthetic_dataset, TrainingConfig())
    return [skill.features(w) for w in synthetic_dataset.wrench[mask]], np.asarray(synthetic_dataset.labels)[mask]


def test_without_a_tolerance_the_skill_keeps_the_thresholds_it_learned(skill, demos):
    np.testing.assert_array_equal(learn_thresholds(skill.hmm, *demos).thresholds, skill.switch_thresholds)


@pytest.mark.parametrize("tolerance", [0.0, 0.5, 2.0, 1e9])
def test_the_choice_is_the_threshold_nearest_one_half_within_the_tolerance(skill, demos, tolerance):
    choice = learn_thresholds(skill.hmm, *demos, tolerance=tolerance)
    grid = np.array(THRESHOLD_GRID)
    for chosen, errors in zip(choice.thresholds, choice.grid_errors):
        within = errors <= errors.min() + max(tolerance, 1e-12)
        assert within[np.flatnonzero(grid == chosen)[0]]
        assert np.all(np.abs(grid[within] - 0.5) >= abs(chosen - 0.5))
    if tolerance == 1e9:   # every threshold ties: each boundary at 1/2
        np.testing.assert_array_equal(choice.thresholds, [0.5, 0.5])
