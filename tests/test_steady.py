"""Steady state, measured (gslrun.law.steady), on synthetic series whose answer is known."""

import math

import numpy as np
import pandas as pd
import pytest

from gslrun.law import steady

DT = 0.005
T = np.arange(2, 301) * DT  # a 1.5 s drive sampled like the standard preset, first line dropped
PITCH = 2 * math.pi / (24 * math.pi)  # 24 grousers at omega = pi: 1/12 s


def ripple(t):
    return 0.02 * np.sin(2 * math.pi * t / PITCH)


def test_a_series_still_falling_is_not_steady():
    rng = np.random.default_rng(1)
    s = 0.2 + 0.3 * np.exp(-T / 0.8) + ripple(T) + 0.01 * rng.standard_normal(len(T))
    found = steady.steady_state(T, s, PITCH, "s")
    assert not found.steady
    assert found.t_steady is None
    assert found.drift < 0 and abs(found.drift) > found.tolerance
    assert "differs" in found.reason


def test_a_stationary_noisy_series_is_steady_and_its_mean_is_right():
    rng = np.random.default_rng(2)
    s = 0.2 + ripple(T) + 0.03 * rng.standard_normal(len(T))
    found = steady.steady_state(T, s, PITCH, "s")
    assert found.steady, found.reason
    assert 0 <= found.t_steady <= T[-1] / 2
    assert found.unit_s == pytest.approx(PITCH)
    assert found.units_per_quarter == 4  # 0.375 s of 1/12 s pitches
    assert abs(found.mean - 0.2) < 3 * found.se


def test_steady_after_a_transient_and_when():
    """A transient that has died out by about 0.4 s: steady, and MSER says so."""
    rng = np.random.default_rng(3)
    s = 0.2 + 0.3 * np.exp(-T / 0.08) + 0.01 * rng.standard_normal(len(T))
    found = steady.steady_state(T, s, PITCH, "s", floor=0.0)
    assert found.steady, found.reason
    assert 0.25 <= found.t_steady <= 0.75


def test_the_batch_means_se_of_white_noise_matches_theory():
    """sigma / sqrt(n) for the mean of the n samples of the last half's whole pitches."""
    rng = np.random.default_rng(4)
    sigma = 0.05
    means, ses, n_samples = [], [], None
    for _ in range(400):
        found = steady.steady_state(T, 0.3 + sigma * rng.standard_normal(len(T)), PITCH, "s")
        means.append(found.mean)
        ses.append(found.se)
        n_samples = round(2 * found.units_per_quarter * found.unit_s / DT)
    theory = sigma / math.sqrt(n_samples)
    assert math.sqrt(np.mean(np.square(ses))) == pytest.approx(theory, rel=0.1)
    assert np.std(means) == pytest.approx(theory, rel=0.15)  # and it is the real scatter of the mean


def test_batch_means_se_direct():
    rng = np.random.default_rng(5)
    sigma, n = 1.0, 400
    ses = [steady.batch_means_se(sigma * rng.standard_normal(n), 20)[0] for _ in range(300)]
    assert math.sqrt(np.mean(np.square(ses))) == pytest.approx(sigma / math.sqrt(n), rel=0.1)
    assert steady.batch_means_se(np.ones(3), 2) == (pytest.approx(math.nan, nan_ok=True), 1)


def test_stationary_noise_is_rarely_called_unsteady():
    """The quarters test is a 95 % test: pure noise fails it about 5 % of the time."""
    rng = np.random.default_rng(6)
    fails = sum(
        not steady.steady_state(T, 0.2 + 0.03 * rng.standard_normal(len(T)), PITCH, "s", floor=0.0).steady
        for _ in range(400)
    )
    assert fails / 400 < 0.09


def test_the_floor_forgives_a_drift_that_does_not_matter():
    """A clean drift of 0.002 per quarter in slip is below the 0.005 floor, but not with no floor."""
    s = 0.2 - 0.002 * T / 0.375
    assert steady.steady_state(T, s, PITCH, "s").steady
    assert not steady.steady_state(T, s, PITCH, "s", floor=0.0).steady


def test_a_constant_series_is_steady_from_the_start():
    found = steady.steady_state(T, np.full(len(T), 0.25), PITCH, "s", floor=0.0)
    assert found.steady and found.se == pytest.approx(0.0, abs=1e-15)
    assert found.t_steady <= PITCH + 1e-12  # the start of the first whole pitch


def test_units_are_whole_pitches_counted_back_from_the_end():
    t = np.arange(1, 101) * 0.01  # 0.01 .. 1.00 s
    y = np.sin(2 * math.pi * t / 0.1)  # ten samples a pitch: every unit averages to 0
    units = steady.units_of(t, y, 0.1)
    assert len(units) == 10 and np.allclose(units, 0.0, atol=1e-12)
    # a series starting late: the unit it cuts is left out
    assert len(steady.units_of(t[25:], y[25:], 0.1)) == 7
    # the last unit holds the samples of (t_end - 0.1, t_end]
    assert steady.units_of(t, t, 0.1)[-1] == pytest.approx(np.mean(t[-10:]))


def test_few_pitches_fall_back_to_sixteenths_and_too_few_samples_are_not_judged():
    t = np.arange(1, 51) * 0.01  # 0.5 s: one pitch of 1/12 s is a third of a quarter
    found = steady.steady_state(t, np.full(len(t), 0.1), PITCH, "s")
    assert found.unit_s == pytest.approx(t[-1] / 16) and found.steady
    short = steady.steady_state(t[:5], t[:5], PITCH, "s")
    assert not short.steady and "fewer than 8" in short.reason
    no_grousers = steady.steady_state(T, np.full(len(T), 0.1), 0.0, "s")
    assert no_grousers.unit_s == pytest.approx(T[-1] / 16)


def test_nan_samples_are_left_out():
    rng = np.random.default_rng(7)
    s = 0.2 + 0.01 * rng.standard_normal(len(T))
    s[:20] = np.nan  # a seed mean that starts late
    assert steady.steady_state(T, s, PITCH, "s").steady


def test_t_quantiles():
    assert steady.t_quantile(6) == pytest.approx(2.447)
    assert steady.t_quantile(11) == pytest.approx(2.2, abs=0.01)
    assert 1.96 < steady.t_quantile(500) < 1.98
    assert all(steady.t_quantile(a) > steady.t_quantile(a + 1) for a in range(1, 200))
    assert math.isnan(steady.t_quantile(0))


def test_record_is_plain_data_per_metric():
    rng = np.random.default_rng(8)
    df = pd.DataFrame(
        {"t": T, "s": 0.2 + 0.01 * rng.standard_normal(len(T)), "h": 0.01 + 0.001 * T, "P": np.full(len(T), 2.0)}
    )
    found = steady.record(df, PITCH)
    assert found["criterion"] == steady.CRITERION and found["pitch_s"] == PITCH
    assert found["s"]["steady"] and found["P"]["steady"]
    assert not found["h"]["steady"]  # sinking 1 mm/s out of 10 mm: 3.75 % a quarter
    assert found["all_steady"] is False


# --- over the seeds of one condition (steady.ensemble_steady) ---


def _wander(rng, tau=0.4, amp=0.03):
    """A slow random wander (AR(1), correlation time ``tau`` s): noise no drive length removes."""
    x, a = np.zeros(len(T)), math.exp(-DT / tau)
    for i in range(1, len(T)):
        x[i] = a * x[i - 1] + amp * math.sqrt(1 - a * a) * rng.standard_normal()
    return x


def test_a_slow_wander_fails_single_runs_but_not_the_condition():
    """Wander of either sign averages out over seeds: the condition's test is a 95 % test again."""
    rng = np.random.default_rng(7)
    per_run = over_runs = 0
    trials = 150
    for _ in range(trials):
        runs = [(T, 0.2 + _wander(rng) + 0.01 * rng.standard_normal(len(T))) for _ in range(4)]
        per_run += sum(not steady.steady_state(t, v, PITCH, "s", floor=0.0).steady for t, v in runs)
        over_runs += not steady.ensemble_steady(runs, PITCH, "s", floor=0.0).steady
    assert per_run / (4 * trials) > 0.25  # the single-run test mistakes the wander for a drift
    assert over_runs / trials < 0.1


def test_a_transient_common_to_all_seeds_fails_the_condition_even_where_single_runs_pass():
    rng = np.random.default_rng(8)
    per_run = over_runs = 0
    trials = 60
    for _ in range(trials):
        runs = [(T, 0.2 + 0.25 * np.exp(-T / 0.5) + 0.03 * rng.standard_normal(len(T))) for _ in range(8)]
        per_run += sum(not steady.steady_state(t, v, PITCH, "s").steady for t, v in runs)
        found = steady.ensemble_steady(runs, PITCH, "s")
        over_runs += not found.steady
    assert per_run / (8 * trials) < 0.7  # many single runs look steady
    assert over_runs == trials
    assert found.drift < 0 and found.t_steady is None and "over 8 runs" in found.reason


def test_the_condition_steady_after_a_transient_and_when():
    rng = np.random.default_rng(9)
    runs = [(T, 0.2 + 0.3 * np.exp(-T / 0.08) + 0.01 * rng.standard_normal(len(T))) for _ in range(4)]
    found = steady.ensemble_steady(runs, PITCH, "s", floor=0.0)
    assert found.steady, found.reason
    assert found.runs == 4 and found.runs_steady <= 4
    assert 0.25 <= found.t_steady <= 0.75
    assert found.mean == pytest.approx(0.2, abs=0.005)


def test_one_run_is_not_judged_over_runs():
    found = steady.ensemble_steady([(T, 0.2 + 0 * T)], PITCH, "s")
    assert found.steady is None and found.runs == 1 and "two are needed" in found.reason


def test_the_report_counts_the_failed_verdicts_against_chance():
    from gslrun.analysis.compare import over_seeds_summary

    table = pd.DataFrame(
        {
            "metric": ["s", "h", "P", "V"],
            "target_steady_over_seeds": ["yes", "no", "yes", "no"],  # V is not judged
            "prediction_steady_over_seeds": ["yes", "yes", "", "yes"],
        }
    )
    text = over_seeds_summary(table)
    assert "1 of 5 verdicts" in text and "about 0.2 of 5" in text
    assert "not judged" in over_seeds_summary(
        table.assign(target_steady_over_seeds="", prediction_steady_over_seeds="")
    )
    # two methods of one condition share its targets: their verdict counts once
    two = pd.DataFrame(
        {
            "method": ["gsl", "gsl", "scaled", "scaled"],
            "omega": [3.14] * 4,
            "theta_deg": [0] * 4,
            "metric": ["s", "h", "s", "h"],
            "target_steady_over_seeds": ["no", "yes", "no", "yes"],
            "prediction_steady_over_seeds": ["yes", "yes", "yes", "no"],
        }
    )
    assert "2 of 6 verdicts" in over_seeds_summary(two)
