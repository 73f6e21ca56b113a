"""Comparison arithmetic (gslrun.law.metrics) on synthetic series whose answers are known."""

import math

import numpy as np
import pandas as pd
import pytest

from gslrun.io import series as series_mod
from gslrun.law import gsl, metrics


def series(t, s=None, h=None, P=None, V=None):
    n = len(t)
    return pd.DataFrame(
        {
            "t": t,
            "s": s if s is not None else np.zeros(n),
            "h": h if h is not None else np.zeros(n),
            "P": P if P is not None else np.zeros(n),
            "V": V if V is not None else np.zeros(n),
        }
    )


def test_map_to_target_scales_values_and_time():
    f = gsl.ScalingFactors(alpha=6)
    test = series(
        np.array([0.0, 1.0]),
        s=np.array([0.2, 0.3]),
        h=np.array([0.01, 0.02]),
        P=np.array([6**1.5, 2 * 6**1.5]),
        V=np.array([math.sqrt(6), 0.0]),
    )
    mapped = metrics.map_to_target(test, f)
    assert mapped["t"].tolist() == pytest.approx([0.0, math.sqrt(6)])
    assert mapped["s"].tolist() == pytest.approx([0.2, 0.3])
    assert mapped["h"].tolist() == pytest.approx([0.01, 0.02])
    assert mapped["P"].tolist() == pytest.approx([1.0, 2.0])
    assert mapped["V"].tolist() == pytest.approx([1.0, 0.0])


def test_rmse_of_a_constant_offset_is_the_offset():
    t = np.linspace(0, 2, 201)
    target = series(t, s=0.3 + 0 * t, h=0.02 + 0 * t, P=5 + 0 * t, V=0.1 + 0 * t)
    pred = series(t, s=0.32 + 0 * t, h=0.02 + 0 * t, P=4 + 0 * t, V=0.1 + 0 * t)
    rows = {r["metric"]: r for r in metrics.compare_series(target, pred, pitch_s=0.0)}
    assert rows["s"]["rmse_raw"] == pytest.approx(0.02)
    assert rows["P"]["rmse_raw"] == pytest.approx(1.0)
    assert rows["h"]["rmse_raw"] == pytest.approx(0.0, abs=1e-15)
    assert rows["s"]["steady_diff"] == pytest.approx(0.02)
    assert rows["P"]["steady_diff"] == pytest.approx(-1.0)


def test_interpolation_onto_a_finer_grid_and_coverage():
    t_pred = np.linspace(0, 1, 11)
    pred = series(t_pred, s=t_pred)  # s = t, linear: interpolation is exact
    target_t = np.linspace(0, 2, 201)
    target = series(target_t, s=target_t)
    rows = {r["metric"]: r for r in metrics.compare_series(target, pred, pitch_s=0.0)}
    assert rows["s"]["rmse_raw"] == pytest.approx(0.0, abs=1e-12)  # only the overlap counts
    assert rows["s"]["coverage"] == pytest.approx(101 / 201)


def test_pitch_average_removes_the_grouser_ripple():
    omega, n = math.pi, 24
    pitch = metrics.grouser_pitch_time(n, omega)
    assert pitch == pytest.approx(2 * math.pi / (n * omega))
    t = np.arange(0, 2, pitch / 20)
    ripple = 0.05 * np.sin(2 * math.pi * t / pitch)
    target = series(t, s=0.3 + ripple)
    pred = series(t, s=0.3 - ripple)  # same mean, opposite ripple
    rows = {r["metric"]: r for r in metrics.compare_series(target, pred, pitch)}
    assert rows["s"]["rmse_raw"] == pytest.approx(0.1 / math.sqrt(2), rel=0.02)
    assert rows["s"]["rmse_pitch_avg"] < 0.01 * rows["s"]["rmse_raw"] * 10


def test_steady_mean_uses_the_last_part_only():
    t = np.linspace(0, 2, 2001)
    s = np.where(t < 1, 1.0, 0.25)  # a transient, then steady
    assert metrics.steady_mean(series(t, s=s), "s") == pytest.approx(0.25, abs=1e-3)


def test_seed_spread_of_identical_series_is_zero_and_of_offset_is_offset():
    t = np.linspace(0, 1, 101)
    a, b = series(t, s=0.3 + 0 * t), series(t, s=0.3 + 0 * t)
    assert metrics.seed_spread([a, b], 0.0)["s"]["seed_rmse_raw"] == pytest.approx(0.0)
    c = series(t, s=0.35 + 0 * t)
    spread = metrics.seed_spread([a, c], 0.0)["s"]
    assert spread["seed_rmse_raw"] == pytest.approx(0.05)
    assert spread["seed_steady_std"] == pytest.approx(np.std([0.3, 0.35], ddof=1))


def test_seed_mean_cancels_scatter_that_single_pairs_show():
    """Two seeds scatter +-0.02 about the same slip in both target and prediction:
    each single pair is 0.04 off, the means agree."""
    t = np.linspace(0.01, 1, 100)
    targets = [series(t, s=0.30 + 0.02 + 0 * t), series(t + 0.001, s=0.30 - 0.02 + 0 * t)]
    predictions = [series(t, s=0.30 - 0.02 + 0 * t), series(t, s=0.30 + 0.02 + 0 * t)]
    single = metrics.compare_series(targets[0], predictions[0], 0.0)
    assert {r["metric"]: r for r in single}["s"]["rmse_raw"] == pytest.approx(0.04)
    mean_t, mean_p = metrics.seed_mean(targets), metrics.seed_mean(predictions)
    assert mean_t["t"].tolist() == targets[0]["t"].tolist()
    # the second target starts 1 ms later: no mean before it
    assert np.isnan(mean_t["s"].iloc[0]) and mean_t["s"].iloc[1:].to_numpy() == pytest.approx(0.30)
    rows = {r["metric"]: r for r in metrics.compare_series(mean_t, mean_p, 0.0)}
    assert rows["s"]["rmse_raw"] == pytest.approx(0.0, abs=1e-12)


def test_gsl_round_trip_on_synthetic_physics_gives_zero_error():
    """A fake 'test' built from a target by Eq. 4 predicts it exactly."""
    f = gsl.ScalingFactors(alpha=6, beta=0.5, gamma=2)
    t = np.linspace(0, 2, 401)
    target = series(t, s=0.2 + 0.1 * np.exp(-t), h=0.01 + 0.005 * t, P=3 + np.sin(t), V=0.2 * (1 - np.exp(-3 * t)))
    test = pd.DataFrame(
        {
            "t": t / f.time,
            "s": target["s"],
            "h": target["h"] / f.length,
            "P": target["P"] / f.power,
            "V": target["V"] / f.velocity,
        }
    )
    rows = metrics.compare_series(target, metrics.map_to_target(test, f), pitch_s=0.05)
    for row in rows:
        assert row["rmse_raw"] == pytest.approx(0.0, abs=1e-9), row["metric"]


def test_a_runs_summary_and_the_comparison_share_one_steady_window():
    """series.steady_summary (a run's meta.json) and metrics.steady_mean (the report)
    average over the same samples, also when the series starts after t = 0."""
    t = np.arange(2, 41) * 0.01  # a drive series: its first line dropped, so it starts at 2 dt
    s = np.linspace(0.5, 0.1, len(t))
    df = pd.DataFrame(
        {"t": t, "x": 0.1 * t, "z": 0.1, "V": 0.1, "s": s, "h": 0.01, "T": 1.0, "P": 2.0, "Fx": 0.0, "Fz": 30.0}
    )
    assert metrics.steady_mean(df, "s") == pytest.approx(series_mod.steady_summary(df)["s_mean"], rel=1e-12)
    assert metrics.STEADY_FRACTION == series_mod.STEADY_FRACTION


def test_compare_reports_the_steady_difference_with_its_batch_means_se():
    """Two independent noisy runs: the SE of the difference is the two SEs added in quadrature,
    and each run says it reached steady state."""
    rng = np.random.default_rng(11)
    t = np.arange(2, 301) * 0.005
    pitch = metrics.grouser_pitch_time(24, math.pi)
    target = series(t, s=0.30 + 0.02 * rng.standard_normal(len(t)), h=0.01 + 0 * t, P=1 + 0 * t, V=0.1 + 0 * t)
    pred = series(t, s=0.32 + 0.02 * rng.standard_normal(len(t)), h=0.01 + 0 * t, P=1 + 0 * t, V=0.1 + 0 * t)
    row = {r["metric"]: r for r in metrics.compare_series(target, pred, pitch)}["s"]
    assert row["steady_diff_se"] == pytest.approx(math.hypot(row["steady_target_se"], row["steady_predicted_se"]))
    n = 144  # the last half's 8 whole pitches of 1/12 s at 5 ms
    assert row["steady_diff_se"] == pytest.approx(0.02 * math.sqrt(2 / n), rel=0.5)
    assert abs(row["steady_diff"] - 0.02) < 3 * row["steady_diff_se"]
    assert row["target_steady"] and row["predicted_steady"]
    diff, se = metrics.steady_difference(target, pred, "s", pitch)
    assert (diff, se) == (pytest.approx(row["steady_diff"]), pytest.approx(row["steady_diff_se"]))


def test_difference_over_seeds_uses_the_spread_across_seeds_and_never_less_than_within():
    one = metrics.difference_over_seeds([0.03], [0.01])
    assert one["n"] == 1 and one["se"] == pytest.approx(0.01) and one["half_width"] == pytest.approx(0.02)
    many = metrics.difference_over_seeds([0.01, 0.03, 0.05, math.nan], [0.001, 0.001, 0.001, 0.001])
    assert many["n"] == 3 and many["mean"] == pytest.approx(0.03)
    assert many["se"] == pytest.approx(np.std([0.01, 0.03, 0.05], ddof=1) / math.sqrt(3))
    assert many["se_within"] == pytest.approx(math.sqrt(3) * 0.001 / 3)
    assert many["half_width"] == pytest.approx(2 * many["se"])
    # seeds that agree by luck: the batch-means SE is the floor of the half-width
    lucky = metrics.difference_over_seeds([0.02, 0.02], [0.01, 0.01])
    assert lucky["se"] == pytest.approx(0.0) and lucky["half_width"] == pytest.approx(2 * math.sqrt(2) * 0.01 / 2)
    assert metrics.difference_over_seeds([], [])["n"] == 0
