"""Seeds where the noise is: ``seeds: {precision: 0.01, max: 12, min: 3}``.

A layer above the sweep. Each condition starts with seeds 1 .. min; after
every round of runs the steady GSL slip difference of each condition (its
seeds' mean) is read from the store, and a condition whose 95 % Student t
half-width (:func:`gslrun.law.gsl_stats.condition_interval`: t at n - 1 degrees
of freedom times the SE across seeds, never less than the batch-means SE of
the mean; the interval ``compare`` reports) is still above the precision
gets more seeds, up to ``max``. One seed gives no interval: it never
reaches a precision.

What the stopping does to the interval (issue 39): a condition stops when
its seeds happen to agree, so the final interval covers the true difference
a little less often than a fixed number of seeds would. Measured on 20000
synthetic studies with a known truth (``scripts/precision_coverage.py``;
tests/test_seeding_coverage.py checks 2000; docs/explanation/gsl-statistics.md), the final
95 % interval covers the truth in 93.8 % of conditions (normal noise, one
condition) and 94.4 % (five conditions sharing a bed effect per seed; 94.0 %
of those that reached the precision, 98.5 % of those stopped at ``max``).
So the rule's claim is "a 95 % interval, less 1-1.5 points for the
stopping"; the 2 SE rule before covered 82 %. One round runs the new seeds of every
condition together (``run_round``, by default :func:`gslrun.batch.sweep.sweep`),
so conditions run in parallel; the sweep itself, its executor and its store
are not touched here.

Resume: the seeds a study has ever started in its output folder count as
planned (:func:`realised`), so a second sweep starts where the first
stopped, reuses every finished run and goes on adding seeds by the same
rule; ``compare`` reads the same seeds.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Callable
from dataclasses import asdict, dataclass, field, replace
from typing import TYPE_CHECKING

import pandas as pd

from ..law import gsl_stats
from ..law.metrics import PRECISION_SE, difference_over_seeds, grouser_pitch_time, map_to_target, steady_difference
from ..model.run_spec import RunSpec
from ..plan.study import Condition, SeedPrecision, Study

if TYPE_CHECKING:  # sweep imports this module
    from .sweep import SweepSummary

log = logging.getLogger(__name__)

#: The steady quantity a precision is asked of, for every method of this kind
#: (``gsl`` and each scaled wheel): a condition is done once all of them are.
METHOD_KIND, METRIC = "gsl", "s"


@dataclass(frozen=True)
class ConditionSeeds:
    """Where one condition stands: its seeds and what their steady GSL slip difference says."""

    condition: Condition
    seeds: tuple[int, ...]  # planned (run, or to run)
    n: int  # pairs (target and GSL test both finished) with a steady difference
    mean: float  # mean steady slip difference, GSL prediction minus target
    se: float  # across seeds (n >= 2), else the pair's batch-means SE
    se_within: float  # batch-means SE of the mean
    half_width: float  # PRECISION_SE x the larger SE (the "2 SE" of before issue 39; not what decides)
    precision: float
    max_seeds: int
    method: str = "gsl"  # the GSL test whose difference is known least well (it decides)

    @property
    def dof(self) -> int:
        """Degrees of freedom of the interval: n - 1."""
        return self.n - 1

    @property
    def t(self) -> float:
        """The two-sided 95 % Student t multiplier at n - 1 degrees of freedom (NaN below two pairs)."""
        return gsl_stats.t_two_sided(self.dof)

    @property
    def ci_half_width(self) -> float:
        """Half-width of the 95 % t interval: t(n - 1) x the larger of the two SEs; what the precision is asked of."""
        se = max(self.se, self.se_within) if math.isfinite(self.se_within) else self.se
        return self.t * se if self.n >= 2 else math.nan

    @property
    def reached(self) -> bool:
        width = self.ci_half_width
        return math.isfinite(width) and width <= self.precision

    @property
    def capped(self) -> bool:
        return len(self.seeds) >= self.max_seeds

    @property
    def done(self) -> bool:
        return self.reached or self.capped

    def to_dict(self) -> dict:
        row = asdict(self)
        row.pop("condition")
        return {
            "omega": self.condition.omega,
            "theta_deg": self.condition.theta_deg,
            **row,
            "seeds": " ".join(str(s) for s in self.seeds),
            "dof": self.dof,
            "t95": self.t,
            "ci95_half_width": self.ci_half_width,
            "reached": self.reached,
            "capped": self.capped,
        }


def evaluate(study: Study, series: dict[RunSpec, pd.DataFrame]) -> list[ConditionSeeds]:
    """Each condition's steady GSL slip difference over its finished seeds.

    With several GSL tests (scaled wheels), the one whose half-width is widest
    (unknown counts as widest) stands for the condition.
    """
    policy = study.seed_precision
    methods = [m for m in study.methods if m.kind == METHOD_KIND]
    found = []
    for condition in study.conditions:
        cases = [c for c in study.cases if c.condition == condition]
        seeds = tuple(c.seed for c in cases)
        per_method = [judge(condition, seeds, *_over_seeds(cases, m, series), policy, m.name) for m in methods]
        found.append(max(per_method, key=_widest_first))
    return found


def judge(
    condition: Condition, seeds: tuple[int, ...], diffs, within_se, policy: SeedPrecision, method: str = METHOD_KIND
) -> ConditionSeeds:
    """Where a condition stands from its finished pairs' steady differences and their batch-means SEs.

    Pure: the rule of :func:`evaluate` on numbers, which the synthetic
    studies of scripts/precision_coverage.py run too.
    """
    stats = difference_over_seeds(diffs, within_se)
    return ConditionSeeds(
        condition,
        tuple(seeds),
        stats["n"],
        stats["mean"],
        stats["se"],
        stats["se_within"],
        stats["half_width"],
        policy.precision,
        policy.max,
        method,
    )


def _over_seeds(cases, method, series: dict[RunSpec, pd.DataFrame]) -> tuple[list[float], list[float]]:
    """One method's steady slip differences over a condition's finished pairs, and their batch-means SEs."""
    diffs, ses = [], []
    for case in cases:
        target, test = series.get(case.target), series.get(case.tests[method.name])
        if target is None or test is None:
            continue
        pitch = grouser_pitch_time(case.target.wheel.n_grousers, case.target.omega)
        diff, se = steady_difference(target, map_to_target(test, method.factors), METRIC, pitch)
        diffs.append(diff)
        ses.append(se)
    return diffs, ses


def _widest_first(status: ConditionSeeds) -> float:
    width = status.ci_half_width
    return math.inf if not math.isfinite(width) else width


def several_tests(statuses: list[ConditionSeeds]) -> bool:
    """Whether any condition was decided by another test than ``gsl`` (scaled
    wheels), so that a table of them names the deciding test."""
    return any(s.method != METHOD_KIND for s in statuses)


def seeds_to_add(status: ConditionSeeds) -> int:
    """How many seeds a condition gets next round (0: it is done).

    The half-width is t(n - 1) SD / sqrt(n): with the SD measured so far,
    the smallest n' whose t(n' - 1) SD / sqrt(n') is at most the precision
    would reach it; a round adds what that estimate asks for, at least one
    seed and at most as many as the condition has (a noisy estimate from
    few seeds does not overshoot far), and never beyond ``max``.
    """
    if status.done:
        return 0
    room = status.max_seeds - len(status.seeds)
    width = status.ci_half_width
    if status.n < 2 or not math.isfinite(width):
        want = 1
    else:
        sd = width / status.t * math.sqrt(status.n)
        need = status.n + 1
        while need < status.max_seeds and gsl_stats.t_two_sided(need - 1) * sd / math.sqrt(need) > status.precision:
            need += 1
        want = need - status.n
    return max(1, min(want, len(status.seeds), room))


def next_seeds(statuses: list[ConditionSeeds]) -> dict[Condition, list[int]]:
    """The new seeds of every condition that needs more: the lowest numbers it has not used."""
    extra = {}
    for status in statuses:
        count = seeds_to_add(status)
        if not count:
            continue
        used, new, seed = set(status.seeds), [], 1
        while len(new) < count:
            if seed not in used:
                new.append(seed)
            seed += 1
        extra[status.condition] = new
    return extra


def realised(study: Study) -> Study:
    """The study with the seeds planned so far: 1 .. min, and every seed up to max that
    any run of the condition has started in the output folder (finished, failed or
    interrupted). A study without a precision is returned as it is."""
    policy = study.seed_precision
    if policy is None:
        return study
    from ..store import cases as store
    from . import study_runs

    every = study.with_seeds({c: list(range(1, policy.max + 1)) for c in study.conditions})
    located = study_runs.locate(every)
    seeds = {}
    for condition in study.conditions:
        chosen = set(study.seeds_of(condition))
        for case in every.cases:
            if case.condition != condition or case.seed in chosen:
                continue
            runs = [case.target, *case.tests.values()]
            if any(located[spec].found.state != store.CaseState.MISSING for spec in runs):
                chosen.add(case.seed)
        seeds[condition] = sorted(chosen)
    return study.with_seeds(seeds)


@dataclass
class PrecisionSweep:
    """What a sweep to a precision did: its rounds, every run, and where each condition stands."""

    study: Study  # with the seeds planned at the end
    rounds: int
    summary: SweepSummary  # the rounds' summaries merged
    conditions: list[ConditionSeeds] = field(default_factory=list)


RoundRunner = Callable[[Study], "SweepSummary"]  # runs a study's pending runs


RoundReport = Callable[[int, list[ConditionSeeds], dict[Condition, list[int]]], None]


def sweep_to_precision(
    study: Study, run_round: RoundRunner | None = None, on_round: RoundReport | None = None
) -> PrecisionSweep:
    """Run rounds of the sweep until every condition reached the precision or its cap.

    ``run_round(study)`` runs what is pending of a study (the CLI passes the
    sweep with its progress display; default :func:`gslrun.batch.sweep.sweep`).
    The first round is every seed planned so far (:func:`realised`: a resumed
    sweep reruns what failed or was interrupted, as a sweep does); each later
    round holds only the new seeds of the conditions that need more.
    A round that stops early (a full disk) ends the loop; Ctrl-C propagates
    from the sweep as it does without a precision. ``on_round(round, statuses,
    extra)`` hears after each finished round where the conditions stand and
    which seeds the next round adds (none: the last round).
    """
    from . import sweep
    from .results import read_series

    run_round = run_round or sweep.sweep
    current = realised(study)
    this_round = current  # the first round: every planned seed (what is done is reused)
    by_key: dict[str, object] = {}
    wall = solver = overhead = 0.0
    stopped = None
    rounds = 0
    statuses: list[ConditionSeeds] = []
    while True:
        rounds += 1
        summary = run_round(this_round)
        for state in summary.runs:
            by_key[state.key] = state
        wall += summary.wall_s
        solver += summary.solver_s
        overhead += summary.overhead_s
        series, _ = read_series(current)
        statuses = evaluate(current, series)
        if summary.stopped:
            stopped = summary.stopped
            break
        extra = next_seeds(statuses)
        if on_round is not None:
            on_round(rounds, statuses, extra)
        if not extra:
            break
        log.info("round %d: %s", rounds, "; ".join(f"{c.label}: +{len(s)} seed(s)" for c, s in extra.items()))
        current = current.with_seeds({c: list(current.seeds_of(c)) + s for c, s in extra.items()})
        # later rounds run only their new seeds: a run that failed in this sweep is not tried again
        this_round = replace(current, cases=tuple(c for c in current.cases if c.seed in extra.get(c.condition, ())))
    merged = sweep.SweepSummary(list(by_key.values()), wall, solver, overhead, stopped)
    return PrecisionSweep(current, rounds, merged, statuses)


def status_lines(statuses: list[ConditionSeeds]) -> list[str]:
    """The seeds table as Markdown lines."""
    from ..io import tables

    if not statuses:
        return []
    frame = pd.DataFrame([s.to_dict() for s in statuses])
    frame["n_seeds"] = [len(s.seeds) for s in statuses]
    frame["reached"] = ["yes" if s.reached else "no" for s in statuses]
    frame["capped"] = ["yes" if s.capped else "" for s in statuses]
    frame = frame.rename(columns={"mean": "steady_s_diff", "half_width": f"{PRECISION_SE:g}_se"})
    columns = [
        "omega",
        "theta_deg",
        "n_seeds",
        "n",
        "steady_s_diff",
        "se",
        "se_within",
        f"{PRECISION_SE:g}_se",
        "dof",
        "t95",
        "ci95_half_width",
        "precision",
        "reached",
        "capped",
    ]
    if several_tests(statuses):
        columns.insert(2, "method")
    return tables.markdown(frame, columns, tables.OMEGA)
