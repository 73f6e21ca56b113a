"""Has a wheel run's series reached steady state, and how well is its steady mean known?

Pure arithmetic on arrays (no I/O, no solver), so every rule here is tested
on synthetic series whose answer is known (tests/test_steady.py). The
criterion is described for users in docs/explanation/steady-state.md.

- **Units.** The drive is cut into whole grouser pitches, 2 pi / (N omega),
  counted back from its last sample (so the last unit ends where the drive
  ends); a unit's value is the mean of the samples in it, which averages out
  the grouser ripple. A wheel without grousers, or a drive with fewer than
  :data:`MIN_UNITS_PER_QUARTER` pitches per quarter, uses units of a
  sixteenth of the drive instead (then the ripple is not averaged out).
- **Quarters test.** The last two quarter-windows of the drive, each a whole
  number of units, are compared: steady when their means differ by at most
  ``t * SE + floor``. SE is the standard error of that difference from batch
  means (batches of whole units, at most :data:`TARGET_BATCHES` per quarter,
  their scatter taken about a straight line through both quarters, so that
  a drift is not mistaken for noise), t the two-sided 95 % Student t
  quantile at those 2 B - 2 degrees of freedom, and ``floor`` an engineering
  tolerance below which a drift does not matter (:data:`FLOORS`).
- **When.** For a steady series, the time it reached steady state is the
  truncation point of the marginal standard error rule (MSER, White 1997):
  the unit boundary d that minimises sum_{i>d} (x_i - mean_d)^2 / (M - d)^2
  over the unit means, searched from the start up to the start of the last
  half. Not steady: no time (the run needs a longer drive).
- **Steady mean and its noise.** The mean of the units of the last half (two
  quarters) and its batch-means standard error, which also holds any drift
  left in it.
- **Over the seeds of a condition** (:func:`ensemble_steady`). The same
  quarters, judged over independent runs: the condition is steady when the
  runs' mean drift is within t(n - 1) times its standard error over the
  runs, plus the floor. A slow wander of either sign passes; a transient
  common to all runs does not.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np

__all__ = [
    "CRITERION",
    "ENSEMBLE_CRITERION",
    "FLOORS",
    "METRICS",
    "SteadyState",
    "EnsembleSteady",
    "steady_state",
    "ensemble_steady",
    "batch_means_se",
    "t_quantile",
    "record",
    "units_of",
]

#: Bumped when the rule changes; recorded with every result.
CRITERION = "last two quarters agree within t95 * SE(batch means) + floor; MSER time (v1)"
#: The quantities whose steady state a run reports.
METRICS = ("s", "h", "P")
#: Fewest whole pitches a quarter-window must hold to be cut into pitches.
MIN_UNITS_PER_QUARTER = 4
#: Batches per quarter-window aimed at: batches are whole units, at least one each.
TARGET_BATCHES = 10
#: Drifts that do not matter whatever the noise: ("abs", v) in the metric's
#: units, or ("rel", f) of the steady mean's magnitude. Assumed (engineering
#: tolerances, not measured): a quarter of the 0.02 slip precision the
#: project aims at (issue #13), and 1 % of sinkage and power.
FLOORS = {"s": ("abs", 0.005), "h": ("rel", 0.01), "P": ("rel", 0.01), "V": ("rel", 0.01)}

# Two-sided 95 % quantiles of Student's t by degrees of freedom (any
# statistics table, e.g. the NIST/SEMATECH e-Handbook of Statistical
# Methods, section 1.3.6.7.2); in between, interpolated in 1/dof.
_T95 = {
    1: 12.706,
    2: 4.303,
    3: 3.182,
    4: 2.776,
    5: 2.571,
    6: 2.447,
    7: 2.365,
    8: 2.306,
    9: 2.262,
    10: 2.228,
    12: 2.179,
    15: 2.131,
    20: 2.086,
    30: 2.042,
    60: 2.000,
    120: 1.980,
}
_Z95 = 1.960


def t_quantile(dof: float) -> float:
    """Two-sided 95 % Student t quantile (NaN below one degree of freedom)."""
    if not dof >= 1:
        return math.nan
    keys = sorted(_T95)
    if dof in _T95:
        return _T95[int(dof)]
    if dof > keys[-1]:
        lo, hi, x_lo, x_hi = keys[-1], math.inf, _T95[keys[-1]], _Z95
    else:
        hi = next(k for k in keys if k > dof)
        lo = max(k for k in keys if k < dof)
        x_lo, x_hi = _T95[lo], _T95[hi]
    w = (1 / lo - 1 / dof) / (1 / lo - (0 if hi == math.inf else 1 / hi))
    return x_lo + w * (x_hi - x_lo)


def units_of(t: np.ndarray, values: np.ndarray, unit_s: float) -> np.ndarray:
    """Means of ``values`` over whole units of ``unit_s``, oldest first, counted back from the last sample.

    A unit holds the samples in (t_end - (k + 1) unit, t_end - k unit]; units
    the series does not fully cover (the oldest, cut by the start) and units
    without a finite sample are left out.
    """
    t, values = np.asarray(t, float), np.asarray(values, float)
    ok = np.isfinite(t) & np.isfinite(values)
    t, values = t[ok], values[ok]
    if len(t) < 2 or not unit_s > 0:
        return np.zeros(0)
    t_end = float(t[-1])
    spacing = float(np.median(np.diff(t)))
    # the small offset keeps a sample on a boundary (t_end - k unit) in unit k despite round-off
    index = np.floor((t_end - t) / unit_s + 1e-9).astype(int)
    # a unit is complete when it does not reach before the first sample's own interval
    complete = int(math.floor((t_end - float(t[0]) + spacing) / unit_s + 1e-9))
    means = []
    for k in range(complete - 1, -1, -1):
        chosen = values[index == k]
        if len(chosen):
            means.append(float(chosen.mean()))
    return np.asarray(means, float)


def batch_means_se(units: np.ndarray, per_batch: int) -> tuple[float, int]:
    """Standard error of the mean of ``units`` from batches of ``per_batch`` of them, and the batch count.

    Batches are taken from the newest end (a remainder at the old end is
    left out); NaN with fewer than two batches.
    """
    units = np.asarray(units, float)
    n = len(units) // per_batch if per_batch > 0 else 0
    if n < 2:
        return math.nan, n
    batches = units[len(units) - n * per_batch :].reshape(n, per_batch).mean(axis=1)
    return float(batches.std(ddof=1) / math.sqrt(n)), n


@dataclass(frozen=True)
class SteadyState:
    """What the quarters test found for one quantity of one run."""

    steady: bool
    t_steady: float | None  # time from the start of driving at which it was reached (None: not steady)
    mean: float  # over the last half's units
    se: float  # batch-means standard error of ``mean``
    quarter_means: tuple[float, float]  # the second-last and the last quarter
    drift: float  # last quarter minus second-last
    drift_se: float
    tolerance: float  # t * drift_se + floor: the largest drift called steady
    unit_s: float  # length of a unit (a grouser pitch, or a sixteenth of the drive)
    units_per_quarter: int
    batches_per_quarter: int
    reason: str = ""  # why it is not steady, or why it could not be judged

    def to_dict(self) -> dict:
        return asdict(self)


def _floor(metric: str | None, mean: float) -> float:
    kind, value = FLOORS.get(metric, ("abs", 0.0)) if metric else ("abs", 0.0)
    return value if kind == "abs" else value * abs(mean)


def steady_state(t, values, pitch_s: float, metric: str | None = None, floor: float | None = None) -> SteadyState:
    """Whether ``values`` (sampled at ``t``, t = 0 the start of driving) reached steady state.

    ``pitch_s`` is the grouser pitch in the series' own time (0: no grousers).
    ``floor`` overrides the metric's tolerance from :data:`FLOORS`.
    """
    t, values = np.asarray(t, float), np.asarray(values, float)
    ok = np.isfinite(t) & np.isfinite(values)
    nan = math.nan
    if ok.sum() < 8:
        return SteadyState(False, None, nan, nan, (nan, nan), nan, nan, nan, nan, 0, 0, "fewer than 8 finite samples")
    t_end = float(t[ok][-1])
    unit = pitch_s if pitch_s and pitch_s > 0 else t_end / 16
    per_quarter = int(math.floor(0.25 * t_end / unit + 1e-9))
    if per_quarter < MIN_UNITS_PER_QUARTER:
        unit, per_quarter = t_end / 16, MIN_UNITS_PER_QUARTER
    units = units_of(t, values, unit)
    if len(units) < 2 * per_quarter:
        return SteadyState(
            False,
            None,
            nan,
            nan,
            (nan, nan),
            nan,
            nan,
            nan,
            unit,
            per_quarter,
            0,
            f"{len(units)} whole units of {unit:.4g} s, {2 * per_quarter} needed",
        )
    per_batch = max(1, per_quarter // TARGET_BATCHES)
    batches = per_quarter // per_batch
    q3 = units[len(units) - 2 * per_quarter : len(units) - per_quarter]
    q4 = units[len(units) - per_quarter :]
    b3 = q3[len(q3) - batches * per_batch :].reshape(batches, per_batch).mean(axis=1)
    b4 = q4[len(q4) - batches * per_batch :].reshape(batches, per_batch).mean(axis=1)
    m3, m4 = float(q3.mean()), float(q4.mean())
    # the batches' scatter about a straight line through the last half: a drift
    # does not count as noise (it would hide itself), and 2 B - 2 dof remain
    both = np.concatenate([b3, b4])
    x = np.arange(len(both), dtype=float)
    residual = both - np.polyval(np.polyfit(x, both, 1), x)
    pooled = float((residual**2).sum()) / (2 * batches - 2)
    drift_se = float(math.sqrt(pooled * 2 / batches))
    half = units[len(units) - 2 * per_quarter :]
    mean = float(half.mean())
    se, _ = batch_means_se(half, per_batch)
    scale = float(np.nanmax(np.abs(values[ok]))) or 1.0
    extra = (floor if floor is not None else _floor(metric, mean)) + 1e-12 * scale  # round-off of a constant
    tolerance = t_quantile(2 * batches - 2) * drift_se + extra
    drift = m4 - m3
    steady = abs(drift) <= tolerance
    reason = (
        ""
        if steady
        else (
            f"the last quarter's mean differs from the one before by {drift:+.3g} (at most {tolerance:.3g} is steady)"
        )
    )
    t_steady = _mser_time(units, unit, t_end, len(units) - 2 * per_quarter) if steady else None
    return SteadyState(
        bool(steady), t_steady, mean, se, (m3, m4), drift, drift_se, tolerance, unit, per_quarter, batches, reason
    )


def _mser_time(units: np.ndarray, unit: float, t_end: float, last_d: int) -> float:
    """Start time of the MSER truncation unit, searched over boundaries 0 .. ``last_d``."""
    n = len(units)
    stats = np.array(
        [float(((units[d:] - units[d:].mean()) ** 2).sum()) / (n - d) ** 2 for d in range(0, max(0, last_d) + 1)]
    )
    # the earliest of the boundaries that tie within round-off (a constant series: all of them)
    slack = 1e-9 * float(stats.min()) + 1e-24 * float(np.mean(units**2))
    best_d = int(np.flatnonzero(stats <= stats.min() + slack)[0])
    return max(0.0, t_end - (n - best_d) * unit)


def record(series, pitch_s: float, metrics=METRICS) -> dict:
    """The steady-state report of a run's tidy series (a DataFrame with ``t`` and ``metrics``), as plain data."""
    found = {m: steady_state(series["t"], series[m], pitch_s, m) for m in metrics if m in series}
    return {
        "criterion": CRITERION,
        "pitch_s": pitch_s,
        "all_steady": all(s.steady for s in found.values()),
        **{m: s.to_dict() for m, s in found.items()},
    }


# --- Over the seeds of one condition -------------------------------------------------------------
#
# A single run's quarters test takes its noise from batches one grouser pitch
# long, so a slow wander (a slip that drifts up in one run and down in the
# next, over a second or so) counts against that run although no time of
# driving would remove it. Across the independent seeds of a condition a
# wander has either sign and averages out, while a transient that has not
# died out has one sign in every run. So the condition's test is a t test on
# the runs' drifts: steady when their mean is within t(n - 1) * SE(over runs)
# + floor. Its noise comes from independent runs only, so it holds whatever
# the autocorrelation inside a run.

#: Bumped when the condition-level rule changes; recorded with every result.
ENSEMBLE_CRITERION = (
    "mean over runs of the last-quarter drift within t95(n-1) * SE(over runs) + floor; "
    "MSER time of the run-averaged units (v1)"
)


@dataclass(frozen=True)
class EnsembleSteady:
    """What the quarters test found for one quantity over the runs (seeds) of one condition."""

    steady: bool | None  # None: fewer than two runs, so not judged
    runs: int
    runs_steady: int  # runs that pass their own quarters test
    t_steady: float | None  # MSER time of the run-averaged units (None: not steady)
    mean: float  # mean over the runs of their steady means
    drift: float  # mean over the runs of last quarter minus second-last
    drift_se: float  # its standard error over the runs
    tolerance: float  # t(n - 1) * drift_se + floor: the largest mean drift called steady
    reason: str = ""

    def to_dict(self) -> dict:
        return asdict(self)


def ensemble_steady(runs, pitch_s: float, metric: str | None = None, floor: float | None = None) -> EnsembleSteady:
    """Whether ``metric`` reached steady state over the runs of one condition.

    ``runs``: ``(t, values)`` per run, t = 0 the start of driving, all of one
    drive length; ``pitch_s`` as for :func:`steady_state`.
    """
    runs = [(np.asarray(t, float), np.asarray(v, float)) for t, v in runs]
    states = [steady_state(t, v, pitch_s, metric, floor) for t, v in runs]
    judged = [(s, r) for s, r in zip(states, runs) if math.isfinite(s.drift)]
    n, nan = len(judged), math.nan
    passed = sum(s.steady for s in states)
    if n < 2:
        return EnsembleSteady(
            None,
            len(runs),
            passed,
            None,
            nan,
            nan,
            nan,
            nan,
            f"{n} run(s) with a drift: two are needed to judge over runs",
        )
    drifts = np.array([s.drift for s, _ in judged])
    mean = float(np.mean([s.mean for s, _ in judged]))
    drift, drift_se = float(drifts.mean()), float(drifts.std(ddof=1) / math.sqrt(n))
    scale = max(float(np.nanmax(np.abs(v))) for _, (_, v) in judged) or 1.0
    extra = (floor if floor is not None else _floor(metric, mean)) + 1e-12 * scale
    tolerance = t_quantile(n - 1) * drift_se + extra
    steady = bool(abs(drift) <= tolerance)
    reason = (
        ""
        if steady
        else (
            f"over {n} runs the last quarter's mean differs from the one before by "
            f"{drift:+.3g} on average (at most {tolerance:.3g} is steady)"
        )
    )
    t_steady = None
    if steady:
        unit = judged[0][0].unit_s
        per_run = [units_of(t, v, unit) for _, (t, v) in judged]
        length = min(len(u) for u in per_run)
        averaged = np.mean([u[len(u) - length :] for u in per_run], axis=0)
        t_end = min(float(t[np.isfinite(t)][-1]) for _, (t, _) in judged)
        t_steady = _mser_time(averaged, unit, t_end, length - 2 * judged[0][0].units_per_quarter)
    return EnsembleSteady(steady, len(runs), passed, t_steady, mean, drift, drift_se, tolerance, reason)
