"""Seeds where the noise is (gslrun.batch.seeding): the planner, and the loop above the sweep.

The solver is replaced by a stand-in that writes a series whose steady slip
is set by the seed, so the answers are known; tests/test_seeding_solver.py
runs the real binary.
"""

import math
from dataclasses import replace

import numpy as np
import pandas as pd
import pytest
from typer.testing import CliRunner

from gslrun.batch import seeding, sweep
from gslrun.batch.results import read_series
from gslrun.cli import app
from gslrun.errors import ConfigError, SolverError
from gslrun.law import gsl_stats
from gslrun.plan.study import Condition, load_study

#: Seed-to-seed scatter of the steady slip, per slope: the steep condition is the noisy one.
SCATTER = {0.0: 0.002, 10.0: 0.03}


def fake_execute(calls, fail=()):
    """Each run: a flat slip, 0.2 plus a scatter fixed by (seed, gravity, slope), and a little noise."""

    def execute(study, state, profile, write_vtk=False):
        spec = state.spec
        calls.append(state.label)
        if (spec.seed, spec.gravity > 5) in fail:
            raise SolverError(f"made to fail: {state.label}", folder=state.folder)
        rng = np.random.default_rng([spec.seed, int(spec.gravity * 100), int(spec.theta_deg) + 100])
        t = np.arange(1, round(spec.drive_time / spec.output_interval) + 1) * spec.output_interval
        s = 0.2 + SCATTER[spec.theta_deg] * rng.standard_normal() + 1e-4 * rng.standard_normal(len(t))
        state.folder.mkdir(parents=True, exist_ok=True)
        pd.DataFrame({"t": t, "s": s, "h": 0.01, "P": 1.0, "V": 0.1}).to_csv(state.folder / "series.csv", index=False)
        return {"solver_wall_s": 0.0}

    return execute


def status(n_seeds=3, n=3, half_width=0.05, precision=0.02, max_seeds=12):
    """A condition whose 95 % t half-width (t(n - 1) SE) is ``half_width``."""
    se = half_width / gsl_stats.t_two_sided(n - 1) if n >= 2 else half_width / 2
    return seeding.ConditionSeeds(
        Condition(math.pi, 0.0), tuple(range(1, n_seeds + 1)), n, 0.0, se, se / 2, 2 * se, precision, max_seeds
    )


def test_seeds_to_add_follows_the_t_interval_within_bounds():
    assert status(half_width=0.019).ci_half_width == pytest.approx(0.019)
    assert seeding.seeds_to_add(status(half_width=0.019)) == 0  # reached
    assert seeding.seeds_to_add(status(n_seeds=12, n=12)) == 0  # capped
    # 0.05 at n = 3 is an SD of 0.0201: t(n - 1) SD / sqrt(n) <= 0.02 first at n = 7;
    # one round at most doubles the seeds
    assert seeding.seeds_to_add(status(half_width=0.05)) == 3
    # SD 0.0225 at n = 6: t(6) / sqrt(7) = 0.925 > 0.02 / 0.0225 = 0.889 >= t(7) / sqrt(8) = 0.836 -> 8
    assert seeding.seeds_to_add(status(n_seeds=6, n=6, half_width=2.5706 * 0.0225 / math.sqrt(6))) == 2
    assert seeding.seeds_to_add(status(n_seeds=10, n=10, half_width=0.1)) == 2  # the cap
    assert seeding.seeds_to_add(status(n=0, half_width=math.nan)) == 1  # nothing finished: one more
    # the 2 SE of before issue 39 (0.0116 here) passed; the t interval with 2 dof (0.025) does not
    three = status(half_width=4.3027 * 0.01 / math.sqrt(3))
    assert three.half_width < 0.02 < three.ci_half_width and seeding.seeds_to_add(three) == 1


def test_next_seeds_are_the_lowest_numbers_not_used():
    gaps = seeding.ConditionSeeds(Condition(math.pi, 0.0), (1, 2, 5), 3, 0.0, 0.02, 0.01, 0.04, 0.02, 12)
    assert seeding.next_seeds([gaps, status(half_width=0.01)]) == {Condition(math.pi, 0.0): [3, 4, 6]}


def grid_study(write_study, tmp_path, seeds):
    return load_study(
        write_study({"seeds": seeds, "durations": {"sink": 0.2, "drive": 1.5}}), output_dir=tmp_path / "out"
    )


def test_the_noisy_condition_gets_more_seeds_and_both_run_in_parallel_rounds(write_study, tmp_path, monkeypatch):
    calls = []
    monkeypatch.setattr(sweep, "execute_run", fake_execute(calls))
    study = grid_study(write_study, tmp_path, {"precision": 0.02, "max": 8, "min": 2})
    rounds, heard = [], []
    done = seeding.sweep_to_precision(
        study,
        lambda s: rounds.append(s) or sweep.sweep(s, jobs=2),
        lambda number, statuses, extra: heard.append((number, extra)),
    )
    quiet, steep = done.conditions
    assert quiet.condition.theta_deg == 0 and steep.condition.theta_deg == 10
    assert len(quiet.seeds) == 2 and quiet.reached  # scatter 0.002: done after min seeds
    assert len(steep.seeds) > 2  # scatter 0.03: 2 SE = 0.06 / sqrt(n) needs about 9 seeds
    assert steep.reached or steep.capped
    assert done.rounds == len(rounds) >= 2
    # the first round holds both conditions' seeds, at once
    assert {c.condition.theta_deg for c in rounds[0].cases} == {0.0, 10.0}
    assert done.summary.ok and len(calls) == 2 * (len(quiet.seeds) + len(steep.seeds))
    assert {c.seed for c in done.study.cases if c.condition == steep.condition} == set(steep.seeds)
    # the hook hears every round, and what it hears is what the next round runs
    assert [n for n, _ in heard] == list(range(1, done.rounds + 1)) and heard[-1][1] == {}
    for (_, extra), later in zip(heard, rounds[1:]):
        assert {(c.condition, c.seed) for c in later.cases} == {(c, s) for c, seeds in extra.items() for s in seeds}


def test_a_second_sweep_resumes_with_every_seed_already_run(write_study, tmp_path, monkeypatch):
    calls = []
    monkeypatch.setattr(sweep, "execute_run", fake_execute(calls))
    study = grid_study(write_study, tmp_path, {"precision": 0.02, "max": 8, "min": 2})
    first = seeding.sweep_to_precision(study, lambda s: sweep.sweep(s, jobs=2))
    n_calls = len(calls)
    again = seeding.sweep_to_precision(study, lambda s: sweep.sweep(s, jobs=2))
    assert len(calls) == n_calls and again.rounds == 1  # all reused, nothing more asked for
    assert [c.seeds for c in again.conditions] == [c.seeds for c in first.conditions]
    assert sweep.plan(seeding.realised(study)) and all(
        s.status == sweep.Status.REUSED for s in sweep.plan(seeding.realised(study))
    )


def test_a_failed_pair_is_tried_once_per_sweep_and_the_cap_holds(write_study, tmp_path, monkeypatch):
    calls = []
    # seed 2's Earth test always fails: its pair never counts
    monkeypatch.setattr(sweep, "execute_run", fake_execute(calls, fail={(2, True)}))
    study = grid_study(write_study, tmp_path, {"precision": 1e-6, "max": 3, "min": 2})
    done = seeding.sweep_to_precision(study, lambda s: sweep.sweep(s, jobs=2))
    for c in done.conditions:
        assert c.seeds == (1, 2, 3) and c.n == 2 and c.capped and not c.reached
    assert not done.summary.ok
    assert sum("gsl" in c and "s2" in c for c in calls) == 2  # once per condition, not once per round


def test_a_precision_study_loads_with_min_seeds(write_study):
    study = load_study(write_study({"seeds": {"precision": 0.01, "max": 12}}))
    assert study.seed_precision.precision == 0.01 and study.seed_precision.max == 12
    assert sorted({c.seed for c in study.cases}) == [1, 2, 3]  # min defaults to 3
    assert sorted({c.seed for c in load_study(write_study({"seeds": 4})).cases}) == [1, 2, 3, 4]


def test_with_seeds_changes_only_the_seed(write_study):
    study = load_study(write_study())
    cond = study.conditions[0]
    more = study.with_seeds({cond: [1, 7]})
    cases = [c for c in more.cases if c.condition == cond]
    assert [c.seed for c in cases] == [1, 7]
    assert cases[1].target == cases[0].target.__class__(**{**cases[0].target.__dict__, "seed": 7})
    assert len(more.cases) == len(study.cases) + 1  # the other condition kept its seed


def test_sweep_and_compare_print_the_seeds_per_condition(write_study, tmp_path, monkeypatch, solver_looks_installed):
    monkeypatch.setattr(sweep, "execute_run", fake_execute([]))
    path = write_study({"seeds": {"precision": 0.02, "max": 4, "min": 2}, "durations": {"sink": 0.2, "drive": 1.5}})
    out = tmp_path / "out"
    result = CliRunner().invoke(app, ["sweep", str(path), "--output", str(out), "-j", "2"])
    assert result.exit_code == 0, result.output
    assert "seeds per condition" in result.output and "max seeds" in result.output
    # each round says where the conditions stand and what runs next
    assert "round 1 done: 1 of 2 conditions at 95 % half-width <= 0.02; next round: w=1pi th=+10 +2" in result.output
    assert "round 2 done: 1 of 2 conditions at 95 % half-width <= 0.02, 1 at the seed cap" in result.output
    dry = CliRunner().invoke(app, ["sweep", str(path), "--output", str(out), "--dry-run"])
    assert dry.exit_code == 0 and "0 done already" not in dry.output and "up to 4" in dry.output
    report = CliRunner().invoke(app, ["compare", str(out), "--no-plots"])
    assert report.exit_code == 0, report.output
    assert "1 of 2 conditions reached the precision" in report.output
    seeds = pd.read_csv(out / "report" / "seeds.csv")
    assert seeds["reached"].tolist() == [True, False] and seeds["n"].tolist() == [2, 4]
    text = (out / "report" / "errors.md").read_text()
    assert "## Seeds per condition" in text and "## Steady differences" in text
    steady = pd.read_csv(out / "report" / "steady_differences.csv")
    slip = steady[steady["metric"] == "s"]
    assert slip["seeds"].tolist() == [2, 4] and (slip["steady_diff_se"] > 0).all()
    # every condition has 2+ seeds, so each gets its own verdict over them, with the noise it was held to
    for side in ("target", "prediction"):
        assert set(slip[f"{side}_steady_over_seeds"]) <= {"yes", "no"}
        assert (slip[f"{side}_drift_tolerance"] > 0).all()
    assert "target_steady_over_seeds" in text
    # issue 39: per-condition t intervals at seeds - 1 dof, and the judge of the precision uses them
    assert slip["steady_diff_dof"].tolist() == [1, 3]
    se_used = np.maximum(slip["steady_diff_se"], slip["steady_diff_se_within"])
    assert slip["steady_diff_ci95"].to_numpy() == pytest.approx(
        [12.706204736174698 * se_used.iloc[0], 3.182446305284263 * se_used.iloc[1]]
    )
    assert (slip["steady_diff_ci95_high"] - slip["steady_diff_ci95_low"]).to_numpy() == pytest.approx(
        2 * slip["steady_diff_ci95"].to_numpy()
    )
    assert slip["steady_diff_2se"].to_numpy() == pytest.approx(2 * se_used.to_numpy())  # unchanged meaning
    assert seeds["ci95_half_width"].to_numpy() == pytest.approx(slip["steady_diff_ci95"].to_numpy())
    assert seeds["dof"].tolist() == [1, 3]
    # the common bias over the two conditions: the mean of their means, t at the 2 shared seeds - 1
    bias = pd.read_csv(out / "report" / "gsl_bias.csv")
    row = bias[(bias["method"] == "gsl") & (bias["metric"] == "s") & (bias["scope"] == "all")].iloc[0]
    assert row["conditions"] == 2 and row["seeds"] == 4 and row["seeds_common"] == 2 and row["dof"] == 1
    assert row["bias"] == pytest.approx(slip["steady_diff"].mean())
    assert row["bias_ci95"] == pytest.approx(12.706204736174698 * row["bias_se"])
    assert row["scatter_sd"] >= 0 and row["bias_resolved"] in ("yes", "no")
    assert "## The GSL's error: a common bias" in text and "Common gsl s bias over 2 conditions" in text
    assert "Common gsl s bias over 2 conditions" in report.output


def test_every_gsl_test_counts_and_the_noisiest_decides(write_study, tmp_path, monkeypatch):
    """A scaled wheel whose Earth tests scatter (a small wheel on big grains) gets the
    condition its seeds, though the full-size test alone is known after min seeds."""
    calls = []
    quiet = fake_execute(calls)

    def execute(study, state, profile, write_vtk=False):
        out = quiet(study, state, profile, write_vtk)
        spec = state.spec
        if spec.wheel.diameter < 0.1:  # the gamma = 0.5 wheel: its steady slip scatters by 0.03
            path = state.folder / "series.csv"
            frame = pd.read_csv(path)
            frame["s"] += 0.03 * np.random.default_rng([spec.seed, 7]).standard_normal()
            frame.to_csv(path, index=False)
        return out

    monkeypatch.setattr(sweep, "execute_run", execute)
    study = load_study(
        write_study(
            {
                "seeds": {"precision": 0.02, "max": 8, "min": 2},
                "durations": {"sink": 0.2, "drive": 1.5},
                "conditions": {"cases": [{"omega": "pi", "theta_deg": 0}]},
                "methods": {"gsl": {}, "scaled_wheels": [{"gamma": 0.5}]},
            }
        ),
        output_dir=tmp_path / "out",
    )
    done = seeding.sweep_to_precision(study, lambda s: sweep.sweep(s, jobs=2))
    (condition,) = done.conditions
    assert condition.method == "gsl_g0.5" and len(condition.seeds) > 2
    assert condition.reached or condition.capped
    # the full-size test alone was known to the precision after its first two seeds
    first_two = study.with_seeds({condition.condition: [1, 2]})
    alone = replace(first_two, methods=tuple(m for m in first_two.methods if m.name == "gsl"))
    assert seeding.evaluate(alone, read_series(alone)[0])[0].reached


def test_a_precision_needs_a_gsl_test(write_study):
    with pytest.raises(ConfigError, match="seeds.precision"):
        load_study(write_study({"seeds": {"precision": 0.02, "max": 4}, "methods": {"reduced_weight": {}}}))
