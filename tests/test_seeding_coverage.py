"""The precision rule of gslrun.batch.seeding on synthetic studies whose truth is known (issue 39 item 2).

Seeded, so deterministic; the figures for many more studies come from
``scripts/precision_coverage.py`` (quoted in gslrun/batch/seeding.py).
"""

import math

import numpy as np
import pytest
from precision_coverage import NORMAL, SHARED, run  # scripts/: tests/conftest.py puts it on the path

from gslrun.batch import seeding
from gslrun.law import gsl_stats
from gslrun.plan.study import Condition, SeedPrecision

POLICY = SeedPrecision(precision=0.02, min=3, max=12)


def status(diffs, within=0.001, seeds=None):
    seeds = tuple(seeds or range(1, len(diffs) + 1))
    return seeding.judge(Condition(math.pi, 0.0), seeds, diffs, [within] * len(diffs), POLICY)


def test_the_precision_is_judged_by_the_t_interval_compare_reports():
    # three seeds with SD 0.01: 2 SE = 0.0115 passed the old rule; t(2) = 4.30 gives 0.0248
    three = status([-0.01, 0.0, 0.01])
    assert three.half_width == pytest.approx(2 * 0.01 / math.sqrt(3))  # the old 2 SE, still in seeds.csv
    assert three.dof == 2 and three.t == pytest.approx(4.302652729749464)
    ci = gsl_stats.condition_interval([-0.01, 0.0, 0.01], [0.001] * 3)
    assert three.ci_half_width == pytest.approx(ci.half_width) == pytest.approx(4.302652729749464 * 0.01 / math.sqrt(3))
    assert not three.reached and seeding.seeds_to_add(three) == 1  # t(3) 0.01 / 2 = 0.0159 at 4 seeds
    four = status([-0.01, 0.0, 0.01, 0.0])
    assert four.reached and seeding.seeds_to_add(four) == 0
    # one pair never reaches a precision, however small its batch-means SE
    one = status([0.0])
    assert math.isnan(one.ci_half_width) and not one.reached and seeding.seeds_to_add(one) == 1


def test_seeds_to_add_asks_for_the_seeds_the_t_interval_needs():
    # SD 0.02 over 3 seeds: t(n - 1) 0.02 / sqrt(n) <= 0.02 first at n = 7; a round at most doubles
    sd02 = status(list(0.02 * np.array([-1.0, 0.0, 1.0])))
    assert sd02.ci_half_width > 0.02 and seeding.seeds_to_add(sd02) == 3
    six = status([-0.02, 0.02] * 3)  # SD 0.0219: t(7) / sqrt(8) = 0.836 <= 0.02 / 0.0219 first at n = 8
    assert six.n == 6 and not six.reached and seeding.seeds_to_add(six) == 2
    capped = seeding.judge(Condition(math.pi, 0.0), tuple(range(1, 13)), [0.1, -0.1] * 6, [0.0] * 12, POLICY)
    assert capped.capped and not capped.reached and seeding.seeds_to_add(capped) == 0


def test_stopping_at_the_precision_covers_close_to_nominal():
    """Sequential stopping favours seeds that agree by chance: the final 95 % interval covers the
    true difference in 93.8 % of studies (normal noise; 20000 studies in scripts/precision_coverage.py)
    and 94.4 % in five conditions sharing a bed effect; the 2 SE rule before issue 39 covered 82 %."""
    normal = run(NORMAL, 2000, np.random.default_rng(1))
    assert normal["intervals"] == 2000 and 0.92 <= normal["coverage"] <= 0.955
    assert normal["reached"] > 0.95 and 5 < normal["mean_seeds"] < 8
    assert normal["old_rule_coverage"] < 0.87  # the old rule's 2 SE interval falls well short

    shared = run(SHARED, 400, np.random.default_rng(2))
    assert shared["intervals"] == 2000 and 0.93 <= shared["coverage"] <= 0.965
    assert shared["coverage_capped"] >= 0.95  # stopped by max: their spread is large, so is the interval
    # the common bias across the five: its interval with the seed as a shared effect holds the mean
    # truth at least at the nominal level (conservative dof); as if independent, it would not
    assert 0.93 <= shared["bias_coverage"] <= 0.995
    assert shared["bias_naive_coverage"] < 0.85
