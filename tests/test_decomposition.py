"""The processor grid of a wheel deck (gslrun/scene/decomposition.py): pure logic."""

import pytest

from gslrun.scene.decomposition import MIN_SLAB_CUTOFFS, wheel_grid


def test_one_rank_is_one_box():
    assert wheel_grid(1, 0.2, 0.013, windowed=True) == (1, 1, 1)
    assert wheel_grid(1, 0.2, 0.013, windowed=False) == (1, 1, 1)


def test_an_all_active_bed_is_cut_along_its_length():
    assert wheel_grid(4, 0.2, 0.013, windowed=False) == (4, 1, 1)


def test_a_travelling_window_is_cut_across_the_width():
    assert wheel_grid(2, 0.2, 0.013, windowed=True) == (1, 2, 1)


def test_slabs_thinner_than_the_limit_send_the_other_ranks_along_x():
    cutoff = 0.013  # the standard grain: 11 mm largest diameter plus its 2 mm skin
    width = 0.2
    grid = wheel_grid(16, width, cutoff, windowed=True)
    px, py, pz = grid
    assert px * py * pz == 16 and pz == 1
    assert width / py >= MIN_SLAB_CUTOFFS * cutoff  # no slab below the limit
    assert width / (2 * py) < MIN_SLAB_CUTOFFS * cutoff or 16 % (2 * py)  # and none coarser than needed
    assert grid == (4, 4, 1)


def test_a_prime_rank_count_too_thin_to_cut_goes_along_x():
    assert wheel_grid(7, 0.2, 0.013, windowed=True) == (7, 1, 1)


def test_no_ranks_is_refused():
    with pytest.raises(ValueError, match="ranks"):
        wheel_grid(0, 0.2, 0.013, windowed=True)
