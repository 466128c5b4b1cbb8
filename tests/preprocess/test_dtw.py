"""DTW against dtaidistance (independent implementation) and on a known time warp."""

import tracemalloc

import numpy as np
import pytest
from dtaidistance import dtw, dtw_ndim

from drake_lfd.errors import ConfigError
from drake_lfd.preprocess import dtw as dtw_module
from drake_lfd.preprocess.dtw import band, choose_reference, dtw_cost, dtw_path, warp, warping_function, window_for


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


@pytest.mark.parametrize("n, m, window, seed", [(60, 60, 5, 5), (50, 70, 8, 6), (80, 45, 3, 7), (40, 41, 1, 8)])
def test_the_banded_distance_and_path_match_dtaidistance_windowed(n, m, window, seed):
    rng = np.random.default_rng(seed)
    a, b = rng.normal(size=n).cumsum(), rng.normal(size=m).cumsum()
    cost, path = dtw_path(a, b, window)
    assert np.sqrt(cost) == pytest.approx(dtw.distance(a, b, window=window), rel=1e-12)
    assert np.array_equal(path, np.array(dtw.warping_path(a, b, window=window)))
    assert dtw_cost(a, b, window) == pytest.approx(cost, rel=1e-15)
    lo, hi = band(n, m, window)
    assert all(lo[i] <= j < hi[i] for i, j in path)


def test_minute_long_recordings_align_in_bounded_memory():
    # The sizes that ran out of memory (an n x m x 9 array: 9.7 GiB): now a byte per cell.
    rng = np.random.default_rng(9)
    n, m = 12_443, 11_582
    a = np.column_stack([np.sin(np.linspace(0, 20, n)), rng.normal(0, 0.01, (n, 8))])
    b = np.column_stack([np.sin(np.linspace(0, 20, m) ** 1.02), rng.normal(0, 0.01, (m, 8))])
    tracemalloc.start()
    cost, path = dtw_path(a, b)
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    assert peak < 1.5 * n * m, f"peak {peak / 2**20:.0f} MiB for {n * m / 2**20:.0f} Mi cells"
    assert path[0].tolist() == [0, 0] and path[-1].tolist() == [n - 1, m - 1]
    assert np.all(np.diff(path, axis=0) >= 0)


def test_a_lattice_beyond_the_bound_is_one_clear_error(monkeypatch):
    monkeypatch.setattr(dtw_module, "MAX_PATH_CELLS", 1000)
    with pytest.raises(ConfigError, match=r"DTW of 40 x 30 samples needs 1,200 lattice cells .* dtw_window_fraction"):
        dtw_path(np.zeros(40), np.zeros(30))
    assert dtw_path(np.zeros(40), np.zeros(30), window_for(40, 30, 0.2))[1][-1].tolist() == [39, 29]
