"""Does ``seeds: {precision: ...}`` stop with an interval that covers the truth? (a script, and the
helpers of tests/test_seeding_coverage.py)

    .venv/bin/python scripts/precision_coverage.py [studies]

Synthetic precision studies whose true steady GSL slip differences are
known: every condition's seed j gives y_ij = delta_i + b_j + e_ij, b_j a bed
effect shared by all conditions of seed j (SD ``seed_sd``), e_ij normal noise
(SD ``sd_i``), and a batch-means SE of each pair of ``within_frac`` times the
per-seed SD (a lower bound of the true SE, as in the runs). The rule of
:mod:`gslrun.batch.seeding` (``judge``, ``next_seeds``: rounds until each
condition's 95 % t half-width is at most the precision, or ``max`` seeds)
decides the seeds; at the end the script counts how often each condition's
final 95 % t interval holds its delta, and how often the common-bias
interval of :func:`gslrun.law.gsl_stats.common_bias` holds the mean delta. The
rule before issue 39 (2 SE <= precision, 2 SE intervals) is run on the same
draws for comparison. Quoted in gslrun/batch/seeding.py and docs/explanation/gsl-statistics.md.
"""

from __future__ import annotations

import math
import sys
from dataclasses import dataclass

import numpy as np

from gslrun.batch import seeding
from gslrun.law import gsl_stats
from gslrun.plan.study import Condition, SeedPrecision


@dataclass(frozen=True)
class Scenario:
    name: str
    deltas: tuple[float, ...]  # true difference per condition
    sds: tuple[float, ...]  # seed-to-seed SD of the independent part, per condition
    seed_sd: float = 0.0  # SD of the bed effect shared by all conditions of a seed
    within_frac: float = 0.3
    policy: SeedPrecision = SeedPrecision(precision=0.02, min=3, max=12)


#: A single condition, normal noise whose SD asks for about seven seeds at the precision.
NORMAL = Scenario("normal, one condition, sd 0.02", (-0.015,), (0.02,))
#: Five conditions of one omega sharing their beds per seed; from quiet to capped at 12 seeds.
SHARED = Scenario(
    "five conditions, shared bed effect sd 0.01",
    (-0.02, -0.015, -0.01, -0.03, -0.04),
    (0.005, 0.01, 0.015, 0.02, 0.03),
    seed_sd=0.01,
)


def _old_rule_stop(y: np.ndarray, within: float, policy: SeedPrecision) -> int:
    """Seeds the rule before issue 39 stopped at: 2 max(SE) <= precision, 1 / sqrt(n) growth."""
    n = policy.min
    while True:
        d = y[:n]
        se = max(d.std(ddof=1) / math.sqrt(n), within / math.sqrt(n))
        if 2 * se <= policy.precision or n >= policy.max:
            return n
        want = math.ceil(n * (2 * se / policy.precision) ** 2 - 1e-9) - n
        n += max(1, min(want, n, policy.max - n))


def run(scenario: Scenario, studies: int, rng: np.random.Generator) -> dict:
    """Coverage figures of ``studies`` synthetic studies of ``scenario``."""
    policy = scenario.policy
    C = len(scenario.deltas)
    conditions = [Condition(math.pi, float(5 * i)) for i in range(C)]
    deltas, sds = np.array(scenario.deltas), np.array(scenario.sds)
    per_seed_sd = np.sqrt(sds**2 + scenario.seed_sd**2)
    within = scenario.within_frac * per_seed_sd
    covered, reached, capped, seeds_used = [], [], [], []
    covered_reached, covered_capped = [], []
    bias_covered, bias_naive = [], []
    old_covered, old_seeds = [], []
    for _ in range(studies):
        b = scenario.seed_sd * rng.standard_normal(policy.max)
        y = deltas[:, None] + b[None, :] + sds[:, None] * rng.standard_normal((C, policy.max))
        seeds = {c: list(range(1, policy.min + 1)) for c in conditions}
        while True:
            statuses = [
                seeding.judge(c, tuple(seeds[c]), y[i, [s - 1 for s in seeds[c]]], [within[i]] * len(seeds[c]), policy)
                for i, c in enumerate(conditions)
            ]
            extra = seeding.next_seeds(statuses)
            if not extra:
                break
            for c, new in extra.items():
                seeds[c] += new
        for i, status in enumerate(statuses):
            hit = abs(status.mean - deltas[i]) <= status.ci_half_width
            covered.append(hit)
            (covered_reached if status.reached else covered_capped).append(hit)
            reached.append(status.reached)
            capped.append(status.capped and not status.reached)
            seeds_used.append(status.n)
            n_old = _old_rule_stop(y[i], within[i], policy)
            d = y[i, :n_old]
            old_se = max(d.std(ddof=1) / math.sqrt(n_old), within[i] / math.sqrt(n_old))
            old_covered.append(abs(d.mean() - deltas[i]) <= 2 * old_se)
            old_seeds.append(n_old)
        if C >= 2:
            cells = [(i, s, y[i, s - 1]) for i, c in enumerate(conditions) for s in seeds[c]]
            found = gsl_stats.common_bias(cells)
            bias_covered.append(abs(found.bias - deltas.mean()) <= found.half_width)
            bias_naive.append(abs(found.bias - deltas.mean()) <= 2 * found.se_independent)

    def mean(xs):
        return float(np.mean(xs)) if xs else math.nan

    return {
        "scenario": scenario.name,
        "studies": studies,
        "intervals": len(covered),
        "coverage": mean(covered),
        "coverage_reached": mean(covered_reached),
        "coverage_capped": mean(covered_capped),
        "reached": mean(reached),
        "capped": mean(capped),
        "mean_seeds": mean(seeds_used),
        "old_rule_coverage": mean(old_covered),
        "old_rule_mean_seeds": mean(old_seeds),
        "bias_coverage": mean(bias_covered),
        "bias_naive_coverage": mean(bias_naive),
    }


def main(studies: int = 4000) -> None:
    rng = np.random.default_rng(39)
    print(f"95 % intervals after seeds: {{precision: 0.02, min: 3, max: 12}}; {studies} synthetic studies each\n")
    print(
        "| scenario | intervals | coverage | of reached | of capped at max | reached | mean seeds "
        "| old rule (2 SE): coverage, mean seeds | common bias coverage | naive 2 SE (independent) |"
    )
    print("|---|---|---|---|---|---|---|---|---|---|")
    for scenario in (NORMAL, SHARED):
        r = run(scenario, studies, rng)
        print(
            f"| {r['scenario']} | {r['intervals']} | {r['coverage']:.3f} | {r['coverage_reached']:.3f} "
            f"| {r['coverage_capped']:.3f} | {r['reached']:.2f} | {r['mean_seeds']:.1f} "
            f"| {r['old_rule_coverage']:.3f}, {r['old_rule_mean_seeds']:.1f} | {r['bias_coverage']:.3f} | {r['bias_naive_coverage']:.3f} |"
        )


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 4000)
