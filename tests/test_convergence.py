"""The converged value of a grain-size study (gslrun/law/convergence.py)."""

import math

import numpy as np
import pytest

from gslrun.law.convergence import Point, converged_value

SIZES = (0.010, 0.007, 0.005, 0.0035)


def test_a_straight_trend_extrapolates_to_zero_grain():
    points = [Point(d, 0.05 - 8.0 * d, 0.002) for d in SIZES]
    fit = converged_value(points)
    assert fit.trend and fit.value == pytest.approx(0.05) and fit.slope == pytest.approx(-8.0)
    assert fit.reduced_chi2 == pytest.approx(0.0, abs=1e-12)
    # the finest point is nearer the limit than the coarsest, by the slope
    coarse, fine = fit.offset(points[0]), fit.offset(points[-1])
    assert coarse[0] == pytest.approx(-0.08) and fine[0] == pytest.approx(-0.028)
    assert coarse[1] > 0.002


def test_no_resolved_trend_gives_the_weighted_mean():
    # flat within the noise: the converged value is the weighted mean, not the noisier intercept
    points = [
        Point(0.010, -0.090, 0.002),
        Point(0.007, -0.091, 0.009),
        Point(0.005, -0.086, 0.005),
        Point(0.0035, -0.089, 0.004),
    ]
    fit = converged_value(points)
    assert not fit.trend
    w = np.array([1 / p.se**2 for p in points])
    assert fit.value == pytest.approx(np.sum(w * [p.mean for p in points]) / np.sum(w))
    assert fit.se < fit.intercept_se


def test_scatter_beyond_the_errors_widens_them():
    tight = [Point(d, m, 0.001) for d, m in zip(SIZES, (0.10, 0.13, 0.09, 0.12))]
    loose = [Point(p.diameter, p.mean, 0.05) for p in tight]
    a, b = converged_value(tight), converged_value(loose)
    assert a.reduced_chi2 > 1 > b.reduced_chi2
    # widened by sqrt(chi2/dof), the tight points' fit is no surer than their scatter
    assert a.intercept_se > 0.001 * 5 and a.intercept == pytest.approx(b.intercept)


def test_a_fit_needs_two_sizes_and_real_errors():
    with pytest.raises(ValueError, match="two or more"):
        converged_value([Point(0.005, 1.0, 0.1), Point(0.005, 1.1, 0.1)])
    with pytest.raises(ValueError, match="standard error"):
        converged_value([Point(0.005, 1.0, 0.0), Point(0.01, 1.1, 0.1)])
    with pytest.raises(ValueError, match="standard error"):
        converged_value([Point(0.005, 1.0, math.nan), Point(0.01, 1.1, 0.1)])
