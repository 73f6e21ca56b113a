"""The statistics of a GSL verdict: per-condition t intervals, and a common bias across conditions.

Pure numpy arithmetic on steady differences (prediction minus target), no
I/O; :mod:`gslrun.analysis.compare` reports with it and :mod:`gslrun.batch.seeding` stops
adding seeds by it. Issue 39 item 2.

The data: a study's conditions i = 1 .. C (omega, theta), each with its seeds
j (3 .. 12 of them in a precision study), and per (i, j) the steady
difference y_ij of one GSL pair. A seed fixes the beds: every theta of an
omega (the slope tilts gravity, the bed is the same) and, where the bed
sizes agree, every omega runs on the same lunar bed and the same Earth bed
of that seed. So the y_ij of one seed are not independent across
conditions; different seeds are (a seed is in every bed's key).

- **Per condition** (:func:`condition_interval`): the mean over the seeds
  and the Student t interval with n - 1 degrees of freedom around it; the
  standard error is the spread across seeds, std / sqrt(n), never less than
  the batch-means SE of the mean (a lower bound of the true SE, which misses
  the packing; so that two or three seeds that agree by luck do not pass for
  precise). One seed gives no interval (no spread to judge it by).
- **Common bias** (:func:`common_bias`): the model is
  y_ij = mu + a_i + b_j + e_ij, a_i the condition's own offset (fixed, summing
  to zero: the scatter of conditions), b_j the seed's shared bed effect
  (random) and e_ij the rest, whose variance may differ by condition. The
  bias is the mean of the condition means, mu = (1/C) sum_i ybar_i: each
  condition weighs the same, however many seeds it got. Its variance is
  (1/C^2) sum_ik Cov(ybar_i, ybar_k), and Cov(ybar_i, ybar_k) = m_ik c_ik /
  (n_i n_k), where m_ik is the number of seeds the two conditions share and
  c_ik the covariance of y_i. and y_k. at one seed (the shared bed; c_ii is
  the condition's variance across seeds). c_ik is estimated from the m_ik
  shared seeds (sample covariance, m_ik - 1 divisor), no model of the
  correlation needed. Balanced (every condition on the same J seeds) this is
  exactly the variance of the seed means m_j = mean_i y_ij over J: "pair by
  bed". Degrees of freedom: the seeds every condition shares, minus one
  (balanced: J - 1). In a precision study the noisy conditions have more
  seeds, but the shared part (the seed effect, which dominates the bias's
  variance when conditions move together) is known only from the seeds they
  all share, so this is the conservative count (chosen over a Satterthwaite
  approximation, whose terms here can be negative).
- **Scatter of the conditions around the bias** (:func:`common_bias`): the
  method-of-moments between-condition variance tau^2 = max(0, S^2 - N), with
  S^2 the sample variance of the condition means and N its expectation when
  every a_i = 0, N = (tr V - 1' V 1 / C) / (C - 1) from the same covariance
  matrix V of the condition means. Shared beds move conditions together, so
  they add to the noise of the bias but not to the scatter; independent noise
  adds to both.
- **A floor**, as per condition: when the runs' batch-means SEs are given,
  the bias's variance is never less than (1/C^2) sum_i se_within_i^2, the
  conditions' batch-means variances of their means (a lower bound: it misses
  the packing), so that seeds that agree by luck do not pass for precise.
"""

from __future__ import annotations

import math
from collections.abc import Hashable, Iterable
from dataclasses import asdict, dataclass
from functools import lru_cache
from statistics import NormalDist

import numpy as np

__all__ = [
    "LEVEL",
    "t_cdf",
    "t_ppf",
    "t_two_sided",
    "betainc",
    "ConditionInterval",
    "condition_interval",
    "CommonBias",
    "common_bias",
]

#: The confidence level of every interval reported (two-sided).
LEVEL = 0.95


# --- Student t, without scipy -------------------------------------------------------------------


def _betacf(a: float, b: float, x: float) -> float:
    """Continued fraction of the incomplete beta (modified Lentz; Numerical Recipes 6.4)."""
    tiny, eps = 1e-300, 1e-15
    qab, qap, qam = a + b, a + 1.0, a - 1.0
    c, d = 1.0, 1.0 - qab * x / qap
    d = 1.0 / (d if abs(d) > tiny else tiny)
    h = d
    for m in range(1, 400):
        m2 = 2 * m
        aa = m * (b - m) * x / ((qam + m2) * (a + m2))
        d = 1.0 + aa * d
        d = 1.0 / (d if abs(d) > tiny else tiny)
        c = 1.0 + aa / c
        c = c if abs(c) > tiny else tiny
        h *= d * c
        aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2))
        d = 1.0 + aa * d
        d = 1.0 / (d if abs(d) > tiny else tiny)
        c = 1.0 + aa / c
        c = c if abs(c) > tiny else tiny
        delta = d * c
        h *= delta
        if abs(delta - 1.0) < eps:
            return h
    raise ArithmeticError(f"incomplete beta: no convergence at a={a}, b={b}, x={x}")


def betainc(a: float, b: float, x: float) -> float:
    """The regularized incomplete beta function I_x(a, b), for a, b > 0 and 0 <= x <= 1."""
    if not (a > 0 and b > 0) or not 0.0 <= x <= 1.0:
        raise ValueError(f"betainc: need a, b > 0 and 0 <= x <= 1, got a={a}, b={b}, x={x}")
    if x == 0.0 or x == 1.0:
        return x
    log_front = math.lgamma(a + b) - math.lgamma(a) - math.lgamma(b) + a * math.log(x) + b * math.log1p(-x)
    if x < (a + 1.0) / (a + b + 2.0):
        return math.exp(log_front) * _betacf(a, b, x) / a
    return 1.0 - math.exp(log_front) * _betacf(b, a, 1.0 - x) / b


def t_cdf(t: float, dof: float) -> float:
    """P(T <= t) for Student's t with ``dof`` > 0 degrees of freedom (``inf``: the normal)."""
    if math.isinf(dof):
        return NormalDist().cdf(t)
    if t == 0:
        return 0.5
    tail = 0.5 * betainc(dof / 2.0, 0.5, dof / (dof + t * t))  # P(T > |t|)
    return 1.0 - tail if t > 0 else tail


@lru_cache(maxsize=4096)
def t_ppf(p: float, dof: float) -> float:
    """The ``p`` quantile of Student's t with ``dof`` > 0 degrees of freedom (``inf``: the normal).

    Newton's method on :func:`t_cdf` (its derivative is the t density),
    started from the normal quantile's Cornish-Fisher expansion and kept
    inside a bracket by bisection; closed forms for 1 and 2 degrees of
    freedom. NaN for ``dof`` not > 0 or ``p`` outside (0, 1).
    """
    if not (0.0 < p < 1.0) or not dof > 0:
        return math.nan
    if p == 0.5:
        return 0.0
    if math.isinf(dof):
        return NormalDist().inv_cdf(p)
    if dof == 1:
        return math.tan(math.pi * (p - 0.5))
    if dof == 2:
        return (2 * p - 1) / math.sqrt(2 * p * (1 - p))
    if p < 0.5:
        return -t_ppf(1.0 - p, dof)
    z = NormalDist().inv_cdf(p)
    # Cornish-Fisher (Abramowitz & Stegun 26.7.5), good to a few digits already for dof >= 3
    g1 = (z**3 + z) / 4
    g2 = (5 * z**5 + 16 * z**3 + 3 * z) / 96
    g3 = (3 * z**7 + 19 * z**5 + 17 * z**3 - 15 * z) / 384
    x = z + g1 / dof + g2 / dof**2 + g3 / dof**3
    lo, hi = 0.0, max(2 * x, 1.0)
    while t_cdf(hi, dof) < p:
        lo, hi = hi, 2 * hi
    log_norm = math.lgamma((dof + 1) / 2) - math.lgamma(dof / 2) - 0.5 * math.log(dof * math.pi)
    x = min(max(x, lo), hi)
    for _ in range(100):
        f = t_cdf(x, dof) - p
        if f > 0:
            hi = x
        else:
            lo = x
        density = math.exp(log_norm - (dof + 1) / 2 * math.log1p(x * x / dof))
        step = f / density
        new = x - step
        if not lo < new < hi:
            new = 0.5 * (lo + hi)
        if abs(new - x) <= 1e-13 * max(1.0, abs(x)):
            return new
        x = new
    return x


def t_two_sided(dof: float, level: float = LEVEL) -> float:
    """The t multiplier of a two-sided ``level`` interval: t_{(1 + level) / 2}(dof); NaN below one dof."""
    if not dof >= 1:
        return math.nan
    return t_ppf(0.5 + level / 2.0, float(dof))


# --- one condition --------------------------------------------------------------------------------


@dataclass(frozen=True)
class ConditionInterval:
    """A condition's steady difference over its seeds and its t interval."""

    n: int  # seeds with a finite difference
    mean: float
    sd: float  # across seeds (NaN with one)
    se: float  # across seeds, sd / sqrt(n); with one seed the batch-means SE of the pair
    se_within: float  # batch-means SE of the mean (NaN when not given)
    se_used: float  # the SE the interval uses: the larger of se and se_within (n >= 2)
    dof: int  # n - 1
    t: float  # the two-sided t multiplier at dof (NaN with one seed)
    half_width: float  # t * se_used (NaN with one seed)
    level: float = LEVEL

    @property
    def low(self) -> float:
        return self.mean - self.half_width

    @property
    def high(self) -> float:
        return self.mean + self.half_width

    def to_dict(self) -> dict:
        return {**asdict(self), "low": self.low, "high": self.high}


def condition_interval(
    diffs: Iterable[float], within_se: Iterable[float] | None = None, level: float = LEVEL
) -> ConditionInterval:
    """The mean of a condition's seeds' differences with its Student t interval (n - 1 dof).

    ``within_se``: each seed's batch-means SE of its difference (optional);
    non-finite differences are left out with their SE. See the module's
    docstring for the SE used; with one seed the interval is NaN.
    """
    d = np.asarray(list(diffs), float)
    e = np.full(len(d), math.nan) if within_se is None else np.asarray(list(within_se), float)
    if len(e) != len(d):
        raise ValueError("condition_interval: one within-seed SE per difference")
    ok = np.isfinite(d)
    d, e = d[ok], e[ok]
    n = len(d)
    if n == 0:
        return ConditionInterval(0, math.nan, math.nan, math.nan, math.nan, math.nan, -1, math.nan, math.nan, level)
    se_within = float(math.sqrt(np.sum(e**2)) / n) if len(e) and np.isfinite(e).all() else math.nan
    if n == 1:
        return ConditionInterval(1, float(d[0]), math.nan, se_within, se_within, math.nan, 0, math.nan, math.nan, level)
    sd = float(d.std(ddof=1))
    se = sd / math.sqrt(n)
    used = max(se, se_within) if math.isfinite(se_within) else se
    t = t_two_sided(n - 1, level)
    return ConditionInterval(n, float(d.mean()), sd, se, se_within, used, n - 1, t, t * used, level)


# --- across conditions ----------------------------------------------------------------------------


@dataclass(frozen=True)
class CommonBias:
    """The difference common to a set of conditions, and their scatter around it."""

    conditions: int  # conditions counted (two or more seeds each)
    seeds: int  # distinct seeds among them
    seeds_common: int  # seeds every counted condition has
    left_out: int  # conditions with fewer than two seeds (no variance: not counted)
    bias: float  # mean of the condition means
    se: float  # its standard error, shared beds accounted for (never below the batch-means floor)
    se_independent: float  # what the SE would be if the conditions were independent (for comparison)
    dof: int  # seeds_common - 1
    t: float
    half_width: float  # t * se
    spread_sd: float  # sample SD of the condition means around the bias
    noise_sd: float  # the SD of the condition means that noise alone would give
    scatter_sd: float  # sqrt(tau^2): the conditions' own scatter around the bias, beyond the noise
    seed_correlation: float  # mean correlation of two conditions' differences at one seed
    level: float = LEVEL

    @property
    def low(self) -> float:
        return self.bias - self.half_width

    @property
    def high(self) -> float:
        return self.bias + self.half_width

    def to_dict(self) -> dict:
        return {**asdict(self), "low": self.low, "high": self.high}


def _empty_bias(conditions: int, seeds: int, common: int, left_out: int, level: float) -> CommonBias:
    nan = math.nan
    return CommonBias(
        conditions, seeds, common, left_out, nan, nan, nan, max(common - 1, -1), nan, nan, nan, nan, nan, nan, level
    )


def common_bias(cells: Iterable[tuple], level: float = LEVEL) -> CommonBias:
    """The common bias of ``cells`` with its t interval, and the scatter of the conditions around it.

    ``cells``: (condition, seed, difference) or (condition, seed,
    difference, batch-means SE of the difference) triples / quadruples. A
    seed is the shared random effect: the conditions of one seed share its
    beds. Non-finite differences are left out; a condition with fewer than
    two seeds is left out (counted in ``left_out``); a (condition, seed)
    given twice is an error. The estimators and the degrees of freedom are
    in the module's docstring. Fewer than two conditions: the bias is the
    one condition's mean with its own t interval and no scatter.
    """
    by_condition: dict[Hashable, dict[Hashable, float]] = {}
    within: dict[Hashable, list[float]] = {}
    for cell in cells:
        condition, seed, value = cell[:3]
        value = float(value)
        if not math.isfinite(value):
            continue
        seeds = by_condition.setdefault(condition, {})
        if seed in seeds:
            raise ValueError(f"common_bias: condition {condition!r} has seed {seed!r} twice")
        seeds[seed] = value
        within.setdefault(condition, []).append(float(cell[3]) if len(cell) > 3 else math.nan)
    left_out = sum(len(s) < 2 for s in by_condition.values())
    kept_keys = [c for c, s in by_condition.items() if len(s) >= 2]
    kept = [by_condition[c] for c in kept_keys]
    all_seeds = set().union(*kept) if kept else set()
    common = set.intersection(*(set(s) for s in kept)) if kept else set()
    C = len(kept)
    if C == 0:
        return _empty_bias(0, 0, 0, left_out, level)
    means = np.array([np.mean(list(s.values())) for s in kept])
    counts = np.array([len(s) for s in kept], float)
    V = np.zeros((C, C))
    corr = []
    for i in range(C):
        for k in range(i, C):
            shared = sorted(set(kept[i]) & set(kept[k]), key=repr)
            m = len(shared)
            if m < 2:
                continue
            a = np.array([kept[i][s] for s in shared])
            b = np.array([kept[k][s] for s in shared])
            c_ik = float(np.sum((a - a.mean()) * (b - b.mean())) / (m - 1))
            V[i, k] = V[k, i] = m * c_ik / (counts[i] * counts[k])
            if i != k:
                sa, sb = a.std(ddof=1), b.std(ddof=1)
                if sa > 0 and sb > 0:
                    corr.append(c_ik / (sa * sb))
    var_independent = float(np.trace(V)) / C**2
    var = float(V.sum()) / C**2
    if var <= 0:  # possible with few shared seeds and negative sample covariances: fall back
        var = var_independent
    floors = [np.sum(np.square(within[c])) / len(within[c]) ** 2 for c in kept_keys]
    if all(math.isfinite(f) for f in floors):
        var = max(var, float(np.sum(floors)) / C**2)
    dof = len(common) - 1
    t = t_two_sided(dof, level)
    se = math.sqrt(var)
    bias = float(means.mean())
    if C >= 2:
        spread2 = float(means.var(ddof=1))
        noise2 = max(0.0, (float(np.trace(V)) - float(V.sum()) / C) / (C - 1))
        scatter = math.sqrt(max(0.0, spread2 - noise2))
        spread, noise = math.sqrt(spread2), math.sqrt(noise2)
    else:
        spread = noise = scatter = math.nan
    return CommonBias(
        C,
        len(all_seeds),
        len(common),
        left_out,
        bias,
        se,
        math.sqrt(var_independent),
        dof,
        t,
        t * se,
        spread,
        noise,
        scatter,
        float(np.mean(corr)) if corr else math.nan,
        level,
    )
