"""The statistics of a GSL verdict (gslrun.law.gsl_stats): t quantiles, per-condition intervals, the common bias."""

import math

import numpy as np
import pytest

from gslrun.law import gsl_stats as gs

# Student t quantiles t_p(dof) to 10+ digits (scipy.stats.t.ppf; the 3-decimal values agree
# with the NIST/SEMATECH e-Handbook table 1.3.6.7.2)
KNOWN_T = [
    (0.975, 1, 12.706204736174698),
    (0.975, 2, 4.302652729749464),
    (0.975, 3, 3.182446305284263),
    (0.975, 4, 2.7764451051977987),
    (0.975, 5, 2.570581835636314),
    (0.975, 6, 2.4469118511449692),
    (0.975, 10, 2.2281388519649385),
    (0.975, 11, 2.200985160082949),
    (0.975, 30, 2.0422724563012373),
    (0.975, 100, 1.9839715184496334),
    (0.995, 5, 4.032142983557536),
    (0.95, 7, 1.894578605061305),
    (0.975, math.inf, 1.959963984540054),
]


@pytest.mark.parametrize("p, dof, value", KNOWN_T)
def test_t_quantiles_match_the_tables(p, dof, value):
    assert gs.t_ppf(p, dof) == pytest.approx(value, abs=1e-9)
    assert gs.t_ppf(1 - p, dof) == pytest.approx(-value, abs=1e-9)


def test_t_quantiles_match_closed_forms_and_invert_the_cdf():
    for p in np.linspace(0.51, 0.999, 40):
        assert gs.t_ppf(p, 1) == pytest.approx(math.tan(math.pi * (p - 0.5)), rel=1e-12)
        assert gs.t_ppf(p, 2) == pytest.approx((2 * p - 1) / math.sqrt(2 * p * (1 - p)), rel=1e-12)
        # dof = 4: t = 2 sqrt(q - 1), q = cos(arccos(sqrt(a)) / 3) / sqrt(a), a = 4 p (1 - p)
        a = 4 * p * (1 - p)
        q = math.cos(math.acos(math.sqrt(a)) / 3) / math.sqrt(a)
        assert gs.t_ppf(p, 4) == pytest.approx(2 * math.sqrt(q - 1), rel=1e-9)
        for dof in (3, 7, 2.5, 40, 500):
            assert gs.t_cdf(gs.t_ppf(p, dof), dof) == pytest.approx(p, abs=1e-12)
    assert gs.t_two_sided(2) == pytest.approx(4.302652729749464)
    assert all(gs.t_two_sided(d) > gs.t_two_sided(d + 1) > 1.96 for d in range(1, 300))
    assert math.isnan(gs.t_two_sided(0)) and math.isnan(gs.t_ppf(0.0, 3)) and math.isnan(gs.t_ppf(0.5, 0))


def test_incomplete_beta_known_values():
    for x in (0.01, 0.3, 0.5, 0.77, 0.999):
        assert gs.betainc(1, 1, x) == pytest.approx(x, rel=1e-13)
        assert gs.betainc(3.5, 1, x) == pytest.approx(x**3.5, rel=1e-12)
        assert gs.betainc(1, 2.5, x) == pytest.approx(1 - (1 - x) ** 2.5, rel=1e-12)
        assert gs.betainc(2.2, 4.1, x) == pytest.approx(1 - gs.betainc(4.1, 2.2, 1 - x), abs=1e-14)
    assert gs.betainc(7.3, 7.3, 0.5) == pytest.approx(0.5, abs=1e-14)
    # I_0.4(2, 3) = 1 - (1-x)^4 - 4 x (1-x)^3 (binomial tail) = 0.5248
    assert gs.betainc(2, 3, 0.4) == pytest.approx(0.5248, abs=1e-13)
    with pytest.raises(ValueError):
        gs.betainc(0, 1, 0.5)


def test_condition_interval_uses_t_with_n_minus_one_dof():
    ci = gs.condition_interval([0.01, 0.03, 0.05, math.nan], [0.001, 0.001, 0.001, 0.001])
    assert ci.n == 3 and ci.dof == 2 and ci.mean == pytest.approx(0.03)
    assert ci.sd == pytest.approx(0.02) and ci.se == pytest.approx(0.02 / math.sqrt(3))
    assert ci.t == pytest.approx(4.302652729749464)
    assert ci.half_width == pytest.approx(4.302652729749464 * 0.02 / math.sqrt(3))
    assert ci.low == pytest.approx(0.03 - ci.half_width) and ci.high == pytest.approx(0.03 + ci.half_width)
    # seeds that agree by luck: the batch-means SE of the mean is the floor
    lucky = gs.condition_interval([0.02, 0.02], [0.01, 0.01])
    assert lucky.se == 0 and lucky.se_used == pytest.approx(math.sqrt(2) * 0.01 / 2)
    assert lucky.half_width == pytest.approx(12.706204736174698 * lucky.se_used)
    # one seed: no spread, no interval
    one = gs.condition_interval([0.03], [0.01])
    assert one.n == 1 and one.se == pytest.approx(0.01) and math.isnan(one.half_width)
    assert gs.condition_interval([], []).n == 0
    assert gs.condition_interval([0.0, 0.1]).se_used == pytest.approx(0.05)  # no within SE given


def test_common_bias_balanced_is_the_seed_means_interval():
    """Balanced: the SE of the bias is the SE of the seed means (pairs by bed), with J - 1 dof."""
    rng = np.random.default_rng(3)
    seed_effect = 0.02 * rng.standard_normal(4)
    y = -0.015 + 0.01 * rng.standard_normal((5, 4)) + seed_effect  # 5 conditions x 4 seeds
    cells = [(f"c{i}", j + 1, y[i, j]) for i in range(5) for j in range(4)]
    cb = gs.common_bias(cells)
    seed_means = y.mean(axis=0)
    assert cb.conditions == 5 and cb.seeds == cb.seeds_common == 4 and cb.dof == 3 and cb.left_out == 0
    assert cb.bias == pytest.approx(y.mean())
    assert cb.se == pytest.approx(seed_means.std(ddof=1) / 2)
    assert cb.half_width == pytest.approx(3.182446305284263 * cb.se)
    # the shared beds make the conditions move together: the bias is less certain than five
    # independent conditions would say, and the conditions correlate
    assert cb.se > 1.5 * cb.se_independent and cb.seed_correlation > 0.3
    # the scatter: sample variance of the condition means minus what noise gives, by moments
    cond_means = y.mean(axis=1)
    resid = y - cond_means[:, None] - seed_means[None, :] + y.mean()  # the two-way residuals
    noise2 = np.sum(resid**2) / ((5 - 1) * (4 - 1)) / 4  # balanced: the interaction mean square / J
    assert cb.noise_sd**2 == pytest.approx(noise2)
    assert cb.spread_sd == pytest.approx(cond_means.std(ddof=1))
    assert cb.scatter_sd == pytest.approx(math.sqrt(max(0.0, cond_means.var(ddof=1) - noise2)))


def test_common_bias_sees_a_real_scatter_of_conditions_and_none_where_there_is_none():
    rng = np.random.default_rng(5)
    offsets = np.array([-0.04, -0.02, 0.0, 0.02, 0.04])  # SD 0.0316
    noise = 0.002 * rng.standard_normal((5, 6))
    scattered = gs.common_bias([(i, j, offsets[i] + noise[i, j]) for i in range(5) for j in range(6)])
    assert scattered.scatter_sd == pytest.approx(offsets.std(ddof=1), rel=0.05)
    assert scattered.bias == pytest.approx(0.0, abs=0.002)
    flat = gs.common_bias([(i, j, noise[i, j]) for i in range(5) for j in range(6)])
    assert flat.scatter_sd < 0.001 and flat.noise_sd == pytest.approx(0.002 / math.sqrt(6), rel=0.3)


def test_common_bias_unbalanced_seeds_weighs_each_condition_once():
    # a precision study: the noisy condition got 12 seeds, the others 3
    cells = [("quiet", j, 0.01 + 0.001 * (j - 2)) for j in (1, 2, 3)]
    cells += [("noisy", j, -0.03 + 0.01 * ((-1) ** j)) for j in range(1, 13)]
    cells += [("once", 1, 5.0)]  # one seed: no variance, left out
    cb = gs.common_bias(cells)
    assert cb.conditions == 2 and cb.left_out == 1 and cb.seeds == 12 and cb.seeds_common == 3
    assert cb.dof == 2 and cb.t == pytest.approx(4.302652729749464)
    assert cb.bias == pytest.approx((0.01 + -0.03) / 2)  # each condition once, not each seed
    # V: quiet var 1e-6 / 3, noisy: var of +-0.01 over 12 / 12; covariance over seeds 1-3
    quiet = np.array([-0.001, 0.0, 0.001])
    noisy12 = np.array([0.01 * (-1) ** j for j in range(1, 13)])
    noisy3 = noisy12[:3]
    cov = np.sum((quiet - quiet.mean()) * (noisy3 - noisy3.mean())) / 2
    var = (quiet.var(ddof=1) / 3 + noisy12.var(ddof=1) / 12 + 2 * 3 * cov / (3 * 12)) / 4
    assert cb.se == pytest.approx(math.sqrt(var))
    with pytest.raises(ValueError, match="twice"):
        gs.common_bias([("a", 1, 0.0), ("a", 1, 0.1)])


def test_common_bias_of_one_condition_is_its_own_interval():
    cb = gs.common_bias([("a", j, v) for j, v in enumerate([0.01, 0.03, 0.05])])
    ci = gs.condition_interval([0.01, 0.03, 0.05])
    assert cb.conditions == 1 and cb.bias == pytest.approx(ci.mean) and cb.half_width == pytest.approx(ci.half_width)
    assert math.isnan(cb.scatter_sd)
    assert math.isnan(gs.common_bias([]).bias)


def test_common_bias_interval_covers_at_the_nominal_level_with_a_shared_seed_effect():
    """3 seeds x 5 conditions, the seed effect as large as the rest of the noise: the interval of
    the bias covers the truth about 95 % of the time (t with 2 dof); the naive 2 SE of five
    independent conditions (what "within the noise" was judged by) covers far less."""
    rng = np.random.default_rng(11)
    hits = naive = 0
    trials = 1500
    for _ in range(trials):
        seed_effect = 0.01 * rng.standard_normal(3)
        y = -0.015 + seed_effect + 0.01 * rng.standard_normal((5, 3))
        cb = gs.common_bias([(i, j, y[i, j]) for i in range(5) for j in range(3)])
        hits += abs(cb.bias + 0.015) <= cb.half_width
        naive += abs(cb.bias + 0.015) <= 2 * cb.se_independent
    assert 0.935 <= hits / trials <= 0.965
    assert naive / trials < 0.80


def test_common_bias_never_below_the_batch_means_floor():
    """Seeds that agree by luck: the runs' own batch-means SEs bound the bias's SE from below."""
    cells = [(c, j, 0.01) for c in ("a", "b") for j in (1, 2, 3)]
    assert gs.common_bias(cells).se == 0
    floored = gs.common_bias([(c, j, v, 0.006) for c, j, v in cells])
    # each condition's mean: sqrt(3 x 0.006^2) / 3; the bias, two of them averaged
    assert floored.se == pytest.approx(math.sqrt(2 * (0.006**2 / 3)) / 2)
    assert floored.half_width == pytest.approx(4.302652729749464 * floored.se)
    # a spread above the floor is not touched
    spread = [(c, j, 0.01 * j + (0.005 if c == "a" else 0.0), 1e-6) for c in ("a", "b") for j in (1, 2, 3)]
    assert gs.common_bias(spread).se == pytest.approx(gs.common_bias([s[:3] for s in spread]).se)
