"""Pure metrics of wheel-run series: map a test to its target, compare, average.

Arithmetic on DataFrames (``t`` plus output columns), no I/O. Every error is
computed over the whole driving time, transient included, on the target
run's time grid; steady values come from the one steady window of
:mod:`gslrun.io.series`, which the runs' own summaries use too. Whether a
series reached steady state, and the noise of its steady mean, come from
:mod:`gslrun.law.steady`.
"""

from __future__ import annotations

import itertools
import math

import numpy as np
import pandas as pd

from ..io.series import STEADY_FRACTION, steady_window
from . import gsl, steady

__all__ = [
    "METRICS",
    "UNITS",
    "STEADY_FRACTION",
    "map_to_target",
    "interpolate_onto",
    "pitch_average",
    "rmse",
    "steady_mean",
    "grouser_pitch_time",
    "compare_series",
    "seed_spread",
    "seed_mean",
    "steady_difference",
    "difference_over_seeds",
    "PRECISION_SE",
]

METRICS = ("s", "h", "P", "V")
UNITS = {"s": "-", "h": "m", "P": "W", "V": "m/s", "T": "N m"}


def map_to_target(series: pd.DataFrame, factors: gsl.ScalingFactors) -> pd.DataFrame:
    """Test series expressed as the target's prediction (values and time)."""
    out = series.copy()
    for column in out.columns:
        if column in gsl.OUTPUT_SCALE:
            out[column] = out[column] * gsl.output_factor(column, factors)
    return out


def interpolate_onto(series: pd.DataFrame, t: np.ndarray, columns=METRICS) -> pd.DataFrame:
    """Linear interpolation of ``columns`` onto ``t``; NaN outside the series' span."""
    src_t = series["t"].to_numpy(float)
    data = {"t": t}
    inside = (t >= src_t.min() - 1e-12) & (t <= src_t.max() + 1e-12)
    for column in columns:
        values = np.interp(t, src_t, series[column].to_numpy(float))
        data[column] = np.where(inside, values, np.nan)
    return pd.DataFrame(data)


def pitch_average(series: pd.DataFrame, window_s: float, columns=METRICS) -> pd.DataFrame:
    """Centred moving average over ``window_s`` (one grouser pitch in time).

    Grouser impacts put a ripple at the pitch frequency on every signal;
    averaging over exactly one pitch removes it and keeps the trend.
    """
    t = series["t"].to_numpy(float)
    if len(t) < 2:
        return series.copy()
    dt = float(np.median(np.diff(t)))
    n = max(1, int(round(window_s / dt)))
    out = series.copy()
    for column in columns:
        out[column] = series[column].rolling(n, center=True, min_periods=max(1, n // 2)).mean()
    return out


def rmse(a: np.ndarray, b: np.ndarray) -> float:
    a, b = np.asarray(a, float), np.asarray(b, float)
    ok = np.isfinite(a) & np.isfinite(b)
    if not ok.any():
        return math.nan
    return float(np.sqrt(np.mean((a[ok] - b[ok]) ** 2)))


def steady_mean(series: pd.DataFrame, column: str, fraction: float = STEADY_FRACTION) -> float:
    """Mean of the finite values of ``column`` in the steady window (:func:`series.steady_window`)."""
    values = series.loc[steady_window(series["t"], fraction), column].to_numpy(float)
    values = values[np.isfinite(values)]
    return float(values.mean()) if len(values) else math.nan


def grouser_pitch_time(n_grousers: int, omega: float) -> float:
    """Time between two grouser impacts, 2 pi / (N omega), in the target's time."""
    return 2 * math.pi / (n_grousers * omega) if n_grousers else 0.0


def compare_series(target: pd.DataFrame, prediction: pd.DataFrame, pitch_s: float, metrics=METRICS) -> list[dict]:
    """Errors of ``prediction`` (already in target units) against ``target``, per metric.

    ``metrics``: the columns compared (both frames have them); a measured
    test may have only some of :data:`METRICS`, and torque ``T`` too.
    """
    metrics = tuple(metrics)
    on_grid = interpolate_onto(prediction, target["t"].to_numpy(float), metrics)
    coverage = float(np.isfinite(on_grid[metrics[0]]).mean())
    smooth_target = pitch_average(target, pitch_s, metrics) if pitch_s else target
    smooth_pred = pitch_average(on_grid, pitch_s, metrics) if pitch_s else on_grid
    rows = []
    for metric in metrics:
        steady_t = steady_mean(target, metric)
        steady_p = steady_mean(on_grid, metric)
        scale = float(np.nanmax(np.abs(target[metric].to_numpy(float)))) or 1.0
        state_t = steady.steady_state(target["t"], target[metric], pitch_s, metric)
        state_p = steady.steady_state(on_grid["t"], on_grid[metric], pitch_s, metric)
        rows.append(
            {
                "metric": metric,
                "unit": UNITS[metric],
                "rmse_raw": rmse(target[metric], on_grid[metric]),
                "rmse_pitch_avg": rmse(smooth_target[metric], smooth_pred[metric]),
                "steady_target": steady_t,
                "steady_predicted": steady_p,
                "steady_diff": steady_p - steady_t,
                # batch-means standard errors of the steady means (gslrun.law.steady); the
                # two runs are independent, so their variances add
                "steady_target_se": state_t.se,
                "steady_predicted_se": state_p.se,
                "steady_diff_se": math.hypot(state_t.se, state_p.se),
                "target_steady": state_t.steady,
                "predicted_steady": state_p.steady,
                "target_t_steady": state_t.t_steady,
                "predicted_t_steady": state_p.t_steady,
                "signal_max_abs": scale,
                "coverage": coverage,
            }
        )
    return rows


def steady_difference(
    target: pd.DataFrame, prediction: pd.DataFrame, metric: str, pitch_s: float
) -> tuple[float, float]:
    """Steady ``metric`` of ``prediction`` (in target units) minus the target's, and its batch-means SE.

    The same numbers as :func:`compare_series`'s ``steady_diff`` and
    ``steady_diff_se``, for one metric.
    """
    on_grid = interpolate_onto(prediction, target["t"].to_numpy(float), columns=(metric,))
    se_t = steady.steady_state(target["t"], target[metric], pitch_s, metric).se
    se_p = steady.steady_state(on_grid["t"], on_grid[metric], pitch_s, metric).se
    return steady_mean(on_grid, metric) - steady_mean(target, metric), math.hypot(se_t, se_p)


#: The half-width a precision is asked of: this many standard errors.
PRECISION_SE = 2.0


def difference_over_seeds(diffs, within_se) -> dict:
    """A condition's steady difference over its seeds, with its standard errors.

    ``diffs`` are the seeds' steady differences (prediction minus target),
    ``within_se`` their batch-means standard errors (``steady_diff_se``);
    pairs with a non-finite difference are left out.

    - ``se``: across seeds, std(diffs) / sqrt(n), when there are two or
      more; the batch-means SE of the one pair when there is one.
    - ``se_within``: the batch-means SE of the mean, sqrt(sum se_i^2) / n.
      It misses the seed-to-seed part of the noise (the packing), so it is
      a lower bound of the true SE.
    - ``half_width``: :data:`PRECISION_SE` times the larger of the two, so
      that two or three seeds that agree by luck do not pass for precise.
    """
    d = np.asarray(diffs, float)
    e = np.asarray(within_se, float)
    ok = np.isfinite(d)
    d, e = d[ok], e[ok]
    n = len(d)
    if n == 0:
        return {"n": 0, "mean": math.nan, "se": math.nan, "se_within": math.nan, "half_width": math.nan}
    se_within = float(math.sqrt(np.sum(e**2)) / n) if np.isfinite(e).all() else math.nan
    se = float(d.std(ddof=1) / math.sqrt(n)) if n >= 2 else se_within
    both = [v for v in (se, se_within) if math.isfinite(v)]
    return {
        "n": n,
        "mean": float(d.mean()),
        "se": se,
        "se_within": se_within,
        "half_width": PRECISION_SE * max(both) if both else math.nan,
    }


def seed_spread(targets: list[pd.DataFrame], pitch_s: float) -> dict[str, dict[str, float]]:
    """Seed-to-seed yardstick for one condition: mean pairwise RMSE and steady std."""
    spread = {}
    for metric in METRICS:
        raw, smooth = [], []
        for a, b in itertools.combinations(targets, 2):
            b_on_a = interpolate_onto(b, a["t"].to_numpy(float))
            raw.append(rmse(a[metric], b_on_a[metric]))
            if pitch_s:
                smooth.append(rmse(pitch_average(a, pitch_s)[metric], pitch_average(b_on_a, pitch_s)[metric]))
        steadies = [steady_mean(df, metric) for df in targets]
        spread[metric] = {
            "seed_rmse_raw": float(np.nanmean(raw)) if raw else math.nan,
            "seed_rmse_pitch_avg": float(np.nanmean(smooth)) if smooth else math.nan,
            "seed_steady_std": float(np.std(steadies, ddof=1)) if len(steadies) > 1 else math.nan,
        }
    return spread


def seed_mean(series: list[pd.DataFrame]) -> pd.DataFrame:
    """Mean of several runs' series on the first one's time grid; NaN where one does not reach."""
    grid = series[0]["t"].to_numpy(float)
    on_grid = [interpolate_onto(s, grid) for s in series]
    data = {"t": grid}
    for metric in METRICS:
        data[metric] = np.mean([s[metric].to_numpy(float) for s in on_grid], axis=0)
    return pd.DataFrame(data)
