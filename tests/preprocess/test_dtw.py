"""DTW against dtaidistance (independent implementation) and on a known time warp."""

import numpy as np
import pytest
from dtaidistance import dtw, dtw_ndim

from drake_lfd.preprocess.dtw import choose_reference, dtw_cost, dtw_path, warp, warping_function


@pytest.mark.parametrize("n, m, seed", [(40, 55, 0), (60, 31, 1), (25, 25, 2)])
def test_distance_and_path_match_dtaidistance_1d(n, m, seed):
    rng = np.random.default_rng(seed)
    a, b = rng.normal(size=n), rng.normal(size=m)
    cost, path = dtw_path(a, b)
    # dtaidistance reports sqrt of the summed squared differences along the path.
    assert np.sqrt(cost) == pytest.approx(dtw.distance(a, b), rel=1e-12)
    assert np.array_equal(path, np.array(dtw.warping_path(a, b)))


def test_distance_and_path_match_dtaidistance_ndim():
    rng = np.random.default_rng(3)
    a, b = rng.normal(size=(45, 4)), rng.normal(size=(52, 4))
    cost, path = dtw_path(a, b)
    assert np.sqrt(cost) == pytest.approx(dtw_ndim.distance(a, b), rel=1e-12)
    assert np.array_equal(path, np.array(dtw_ndim.warping_path(a, b)))
    assert dtw_cost(a, b) == pytest.approx(cost, rel=1e-15)


def test_known_time_warp_is_recovered():
    n = 300
    u = np.linspace(0, 1, n)
    reference = np.column_stack([np.sin(6 * u), np.cos(9 * u ** 2)])
    # The demo is the reference played with a monotone time warp u -> u^1.5.
    warped_u = np.linspace(0, 1, 420)
    demo = np.column_stack([np.sin(6 * warped_u ** 1.5), np.cos(9 * warped_u ** 3)])
    _, path = dtw_path(reference, demo)
    j_of_i = warping_function(path, n)
    expected_j = (u ** (1 / 1.5)) * (len(warped_u) - 1)
    assert np.max(np.abs(j_of_i - expected_j)) < 3.0   # samples (path resolution: 1-2)
    aligned = warp(demo, j_of_i)
    assert np.max(np.abs(aligned - reference)) < 0.05


def test_reference_has_least_total_cost_by_dtaidistance():
    rng = np.random.default_rng(4)
    base = np.sin(np.linspace(0, 6, 80))
    series = [base + s + 0.1 * rng.normal(size=80) for s in (0.0, 0.5, -0.5, 1.2, 0.1)]
    index, costs = choose_reference(series)
    expected = dtw.distance_matrix(series, use_c=False) ** 2
    np.fill_diagonal(expected, 0.0)
    assert np.allclose(costs, expected, rtol=1e-10)
    assert index == int(np.argmin(expected.sum(axis=1)))
