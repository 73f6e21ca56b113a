"""Benchmark: the Pareto front and the scores (pure, gslrun.analysis.scoring) and the quick benchmark on the real binary."""

import dataclasses
import math

import pytest

from gslrun.analysis import bench, scoring
from gslrun.errors import ConfigError
from gslrun.model.presets import get_fidelity


def test_pareto_front_keeps_only_undominated_points():
    costs = [1, 2, 3, 4, 2]
    errors = [0.5, 0.2, 0.3, 0.1, 0.2]
    # 3 is dominated by 2 (cheaper and better); the duplicate 2 is not dominated
    assert scoring.pareto_front(costs, errors) == [True, True, False, True, True]


def test_pareto_front_ignores_points_without_numbers():
    assert scoring.pareto_front([1, math.nan], [0.1, 0.0]) == [True, False]


def test_combined_error_weighs_slip_against_the_targets():
    # slip 0.03 is as bad as 10 % in h or P
    assert scoring.combined_error(
        {"err_s_steady": 0.03, "err_h_steady_rel": 0.05, "err_P_steady_rel": 0.02}
    ) == pytest.approx(0.1)
    assert scoring.combined_error(
        {"err_s_steady": 0.0, "err_h_steady_rel": 0.2, "err_P_steady_rel": 0.1}
    ) == pytest.approx(0.2)


def test_knob_variants_move_one_knob_at_a_time():
    from conftest import FJS1

    from gslrun.model.materials import load_material
    from gslrun.model.presets import get_fidelity

    base = get_fidelity("standard")
    material = load_material(FJS1)
    variants = bench.knob_variants(base, material, bench.full_plan().knob_steps)
    assert len(variants) > 10
    assert variants[0].fidelity == base
    for v in variants[1:]:
        changed = [f.name for f in dataclasses.fields(base) if getattr(v.fidelity, f.name) != getattr(base, f.name)]
        changed += ["rolling_model"] if v.material.rolling_model != material.rolling_model else []
        assert changed == [v.knob], v.name


@pytest.mark.solver
def test_quick_benchmark_writes_tables_and_a_pareto_plot(tmp_path):
    from conftest import FJS1

    from gslrun.model.materials import load_material

    written = bench.run_bench(
        load_material(FJS1), tmp_path, bench.quick_plan(), sections=("knobs", "gsl", "stability", "spread", "frozen")
    )
    for name in ("knobs", "pareto", "gsl", "stability", "spread", "frozen"):
        assert written[name].is_file(), name
    import pandas as pd

    knobs = pd.read_csv(tmp_path / "knobs.csv")
    assert (knobs["status"] == "ok").all()
    assert knobs["pareto"].any()
    assert (knobs["grains"] > 500).all() and (knobs["psteps_per_s_per_core"] > 1e5).all()
    gsl_rows = pd.read_csv(tmp_path / "gsl_error.csv")
    assert gsl_rows["gsl_rmse_s"].between(0, 1).all()
    stability = pd.read_csv(tmp_path / "stability.csv")
    statuses = dict(zip(stability["rayleigh_fraction"], stability["status"]))
    assert statuses[0.25] == "ok"
    assert statuses[3.0].startswith("blow-up"), "a time step of 3 t_R must be caught, not returned"
    spread = pd.read_csv(tmp_path / "spread.csv").set_index("variant")
    assert set(spread.index) == {"tiny-fine", "tiny", "tiny (bed seeds)"}
    assert (spread["ok"] == 2).all()
    # a shifted start and another bed seed each give a different run
    assert spread.loc["tiny", "s_sd"] > 0 and spread.loc["tiny (bed seeds)", "h_sd"] > 0
    assert spread.loc["tiny", "noise_h"] > 0 and math.isfinite(spread.loc["tiny", "err_h"])
    frozen = pd.read_csv(tmp_path / "frozen_cost.csv").set_index("layout")
    assert (frozen["ok"] == frozen["runs"]).all()
    assert set(frozen.index) == {"nothing frozen", "parked", "resident"}
    assert frozen.loc["nothing frozen", "cost_vs_active_only"] == pytest.approx(1.0)
    # parked: fewer grains in the scene than frozen-but-resident, the same active window
    assert frozen.loc["parked", "resident_share"] < frozen.loc["resident", "resident_share"] == pytest.approx(1.0)
    assert frozen.loc["parked", "active_share"] == pytest.approx(frozen.loc["resident", "active_share"], rel=0.05)


def test_report_only_runs_nothing_and_marks_missing_points(tmp_path):
    import pandas as pd
    from conftest import FJS1

    from gslrun.model.materials import load_material

    written = bench.run_bench(
        load_material(FJS1), tmp_path, bench.quick_plan(), sections=("knobs", "stability"), run=False
    )
    assert not (tmp_path / "runs").exists()
    knobs = pd.read_csv(written["knobs"].with_suffix(".csv"))
    assert (knobs["status"] == "not run").all()


def _fake_point(s, h, P, cpu=10.0, omega=math.pi, h_start=None):
    import numpy as np
    import pandas as pd

    t = np.linspace(0.01, 1.0, 100)
    h_series = np.where(t <= scoring.DRIVE_START_WINDOW, h if h_start is None else h_start, h)
    series = pd.DataFrame(
        {
            "t": t,
            "s": s + 0 * t,
            "h": h_series,
            "P": P + 0 * t,
            "V": 0.2 + 0 * t,
            "x": t,
            "z": 0.1 + 0 * t,
            "T": 0.1 + 0 * t,
            "Fx": 0 * t,
            "Fz": 5 + 0 * t,
        }
    )
    meta = {
        "steady": {"s_mean": s, "h_mean": h, "P_mean": P, "Fz_mean": 5.0},
        "solver_cpu_time_s": cpu,
        "particle_count": 1000,
        "inputs": {"wheel": {"mass": 3.0}},
    }
    cond = bench.Condition("c", 1.635, omega, 0.0)
    variant = bench.Variant("v", "preset", None, None)
    p = bench.Point(variant=variant, condition=cond, gravity=1.635, omega=omega)
    p.status, p.meta, p.series = "ok", meta, series
    return p


def test_spread_rows_give_errors_of_means_with_their_noise():
    ref = [_fake_point(0.10, 0.010, 0.50, cpu=100), _fake_point(0.12, 0.012, 0.50, cpu=100)]
    cand = [_fake_point(0.20, 0.010, 0.55, cpu=10), _fake_point(0.20, 0.010, 0.45, cpu=10)]
    rows = {r["variant"]: r for r in scoring.spread_rows({"ref": ref, "cand": cand}, "ref", cand, "cand", 24)}
    c = rows["cand"]
    assert c["err_s"] == pytest.approx(0.09)
    assert c["err_h"] == pytest.approx(1 / 11)
    assert c["err_P"] == pytest.approx(0.0)
    # two standard errors of the difference: slip sd 0.0141 (ref) and 0 (cand), 2 runs each
    assert c["noise_s"] == pytest.approx(2 * math.sqrt(0.02**2 / 2 / 2))
    assert c["cost_vs_reference"] == pytest.approx(0.1)
    # constant series 0.02 apart in slip: the RMSE between the two reference runs
    assert rows["ref"]["rmse_s_between_runs"] == pytest.approx(0.02)
    assert "err_s" not in rows["ref"]


def test_spread_rows_split_sinkage_into_standing_and_digging():
    dug = [_fake_point(0.1, 0.013, 0.5, h_start=0.009), _fake_point(0.1, 0.013, 0.5, h_start=0.010)]
    row = scoring.spread_rows({"a": dug}, "a", [], "a", 24)[0]
    assert row["h_start_mean"] == pytest.approx(0.0095)
    assert row["h_dug_mean"] == pytest.approx(0.0035)


def test_a_candidate_from_the_command_line_is_checked_and_joins_the_spread_section():
    base = get_fidelity("standard")
    name, changes = bench.parse_candidate("finer, stiffer: particle_radius=0.00425, youngs_modulus=2e7", base)
    assert name == "finer, stiffer" and changes == {"particle_radius": 0.00425, "youngs_modulus": 2e7}
    assert bench.parse_candidate("whole bed: freeze_beyond=null", base)[1] == {"freeze_beyond": None}
    plan = bench.with_candidates(bench.full_plan(), [(name, changes)])
    assert plan.spread[-1] == (name, changes)
    for bad, says in (
        ("no colon here", "expected 'NAME"),
        ("x: particle_radiu=0.004", "particle_radiu"),
        ("x: youngs_modulus=soft", "youngs_modulus"),
        ("x: particle_radius", "not field=value"),
    ):
        with pytest.raises(ConfigError, match=says):
            bench.parse_candidate(bad, base)
    with pytest.raises(ConfigError, match="already a scene"):
        bench.with_candidates(plan, [("standard", {})])


def test_the_shipped_plans_are_data_and_load():
    from gslrun.io import shipped
    from gslrun.plan import benchplan

    full, quick = bench.full_plan(), bench.quick_plan()
    assert full.base == "standard" and full.reference.name == "reference-7mm"
    # the scene docs/results/presets.md measured against: the reference preset until 2026-12-23
    assert (
        full.reference.particle_radius,
        full.reference.youngs_modulus,
        full.reference.rayleigh_fraction,
        full.reference.freeze_beyond,
    ) == (0.0035, 2e7, 0.15, None)
    assert [c.name for c in full.conditions] == ["reference", "climbing", "fast"]
    assert full.conditions[2].omega == pytest.approx(2 * math.pi)
    # the stability condition is the scaling law's Earth test of the reference condition
    earth = full.stability_condition
    assert earth.gravity == pytest.approx(9.81) and earth.omega == pytest.approx(math.pi * math.sqrt(6))
    assert full.knob_steps["freeze_beyond"] == (None, 1.0, 0.5) and len(full.spread) == 5
    assert quick.reference.name == "tiny-fine" and quick.reference.rayleigh_fraction == 0.1
    assert quick.stability_condition is None and quick.dt_fractions == (0.25, 3.0)
    # plans are not example studies (the example "quick" is studies/quick.yaml)
    assert "full" not in shipped.examples()
    assert shipped.examples()["quick"].parent.name == "studies"
    assert benchplan.plan_path("full").parent.name == "plans"


@pytest.mark.parametrize(
    "change, says",
    [
        ({"base": "huge"}, "base: unknown fidelity preset 'huge'"),
        ({"knobs": {"particle_radiu": [0.006]}}, "knobs.particle_radiu: not a fidelity field"),
        ({"knobs": {"youngs_modulus": [-5.0]}}, "knobs.youngs_modulus: must lie in"),
        ({"knobs": {"rolling_model": ["sticky"]}}, "knobs.rolling_model: must be one of"),
        ({"presets": ["tiny", "fast"]}, "presets[1]: unknown fidelity preset 'fast'"),
        ({"reference": {"preset": "tiny", "rayleigh_fraction": "small"}}, "reference.rayleigh_fraction"),
        (
            {
                "conditions": [
                    {"name": "a", "gravity": "moon", "omega": "pi"},
                    {"name": "a", "gravity": "moon", "omega": "2 pi"},
                ]
            },
            "'a' is given twice",
        ),
        ({"conditions": [{"name": "a", "gravity": "moon", "omega": ".nan"}]}, "conditions.0.omega"),
        (
            {
                "stability": {
                    "condition": {"name": "e", "earth_test_of": "nowhere"},
                    "durations": {"sink": 0.1, "drive": 0.2},
                }
            },
            "stability.condition.earth_test_of: 'nowhere'",
        ),
        (
            {"spread": {"scenes": [{"name": "x", "changes": {"freeze_beyond": "far"}}]}},
            "spread.scenes[0].changes.freeze_beyond",
        ),
        ({"spread": {"replicas": True}}, "spread.replicas"),
        ({"durations": {"sink": 0.2}}, "durations.drive: required field is missing"),
        ({"sections": ["knobs"]}, "sections: unknown key"),
    ],
)
def test_a_bad_plan_is_refused_naming_the_file_and_the_field(tmp_path, change, says):
    import yaml

    from gslrun.plan import benchplan

    data = yaml.safe_load(benchplan.plan_path("quick").read_text())
    data.update(change)
    path = tmp_path / "plan.yaml"
    path.write_text(yaml.safe_dump(data))
    with pytest.raises(ConfigError) as info:
        benchplan.load_plan(path)
    assert str(path) in str(info.value) and says in str(info.value), str(info.value)


def test_the_bench_command_takes_a_plan_file(tmp_path):
    from typer.testing import CliRunner

    from gslrun.cli import app

    bad = tmp_path / "plan.yaml"
    bad.write_text("base: tiny\n")
    result = CliRunner().invoke(app, ["bench", "--plan", str(bad), "--report-only", "--out", str(tmp_path / "b")])
    assert result.exit_code != 0 and "reference: required field is missing" in result.output
    assert "Traceback" not in result.output
    both = CliRunner().invoke(app, ["bench", "--plan", str(bad), "--quick", "--report-only"])
    assert both.exit_code != 0 and "give one of them" in both.output
