"""Local maxima on synthetic grids: peaks, plateaus counted once, shelves, zeros, failures."""

from __future__ import annotations

import numpy as np
import pytest

from tgpso.landscape.maxima import Maximum, local_maxima


def test_a_single_peak() -> None:
    grid = np.zeros((4, 3, 5))
    grid[2, 1, 3] = 0.7
    assert local_maxima(grid) == [Maximum((2, 1, 3), 0.7, 1)]


def test_two_peaks_highest_first() -> None:
    grid = np.zeros((5, 3, 5))
    grid[0, 0, 0], grid[4, 2, 4] = 0.4, 0.9
    assert [(m.index, m.value) for m in local_maxima(grid)] == [((4, 2, 4), 0.9),
                                                                ((0, 0, 0), 0.4)]


def test_diagonal_neighbours_count() -> None:
    """Two peaks touching only by a corner are one neighbourhood: the lower is no maximum."""
    grid = np.zeros((3, 3, 3))
    grid[0, 0, 0], grid[1, 1, 1] = 0.5, 0.6
    assert [m.index for m in local_maxima(grid)] == [(1, 1, 1)]


def test_a_plateau_counts_once_at_its_first_point() -> None:
    grid = np.full((5, 2, 5), 0.1)
    grid[1:3, :, 2:4] = 0.8
    (top, *_rest) = local_maxima(grid)
    assert top == Maximum((1, 0, 2), 0.8, 8)
    assert len(local_maxima(grid)) == 1


def test_a_shelf_beside_a_higher_point_is_no_maximum() -> None:
    grid = np.zeros((6, 1, 1))
    grid[1:4, 0, 0] = 0.5
    grid[4, 0, 0] = 0.6
    assert local_maxima(grid) == [Maximum((4, 0, 0), 0.6, 1)]


def test_a_plateau_of_zeros_is_no_maximum_beside_a_walking_gait() -> None:
    grid = np.zeros((4, 4, 4))
    grid[3, 3, 3] = 0.2
    assert local_maxima(grid) == [Maximum((3, 3, 3), 0.2, 1)]


def test_a_grid_of_zeros_is_one_maximum() -> None:
    failed = np.ones((2, 3, 2), dtype=bool)
    assert local_maxima(np.zeros((2, 3, 2)), failed) == [Maximum((0, 0, 0), 0.0, 12)]


def test_a_failed_plateau_counts_only_when_it_is_the_global_best() -> None:
    grid = np.full((7, 1, 1), -0.5)  # a synthetic reward that can fall below a failure's
    grid[1, 0, 0] = 0.0
    grid[5, 0, 0] = 0.3
    failed = grid == 0.0
    assert [m.index for m in local_maxima(grid)] == [(5, 0, 0), (1, 0, 0)]
    assert [m.index for m in local_maxima(grid, failed)] == [(5, 0, 0)]
    grid[5, 0, 0] = -0.1
    assert [m.index for m in local_maxima(grid, failed)] == [(1, 0, 0), (5, 0, 0)]


def test_edges_are_clipped_and_nan_is_lowest() -> None:
    grid = np.full((3, 3), np.nan)
    grid[0, 2] = 0.1
    assert local_maxima(grid) == [Maximum((0, 2), 0.1, 1)]
    assert local_maxima(np.full((2, 2), np.nan)) == []


def test_bad_input_is_an_error() -> None:
    with pytest.raises(ValueError, match="empty"):
        local_maxima(np.zeros((0, 2, 2)))
    with pytest.raises(ValueError, match="shape"):
        local_maxima(np.zeros((2, 2, 2)), np.zeros((2, 2), dtype=bool))


def test_values_equal_to_within_the_tolerance_are_one_plateau() -> None:
    """A standing robot's reward differs in the 16th digit from cell to cell: one plateau."""
    grid = np.zeros((6, 1, 1))
    grid[0:5, 0, 0] = [0.2 + 3e-17, 0.2 - 1e-16, 0.2 + 2e-16, 0.2, 0.2 - 5e-17]
    assert local_maxima(grid, tol=0.0) != local_maxima(grid)
    (top,) = local_maxima(grid)
    assert top.index == (0, 0, 0) and top.size == 5 and top.value == max(grid.ravel())
    # differences above the tolerance are physics: two peaks stay two
    grid[0:3, 0, 0] = [0.5, 0.4, 0.5 + 1e-6]
    assert len(local_maxima(grid)) == 2
    with pytest.raises(ValueError, match="tol"):
        local_maxima(grid, tol=-1.0)
