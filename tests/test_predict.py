"""gslrun predict and export: the mapping, the setup, and the round trip through compare.

The shipped example (studies/examples/predict-example-*.csv) is a real DEM
Earth test at the tiny preset and the direct lunar run it predicts,
exported from studies/examples/predict-example.yaml.
"""

import math
from pathlib import Path

import pandas as pd
import pytest
from typer.testing import CliRunner

from gslrun.analysis import compare, predict
from gslrun.batch import results, sweep
from gslrun.cli import app
from gslrun.errors import ConfigError
from gslrun.io import measured
from gslrun.law import metrics
from gslrun.law.gsl import EARTH_GRAVITY
from gslrun.plan.study import load_study

ROOT = Path(__file__).resolve().parent.parent
EXAMPLES = ROOT / "studies" / "examples"
EARTH = EXAMPLES / "predict-example-earth.csv"
MOON = EXAMPLES / "predict-example-moon.csv"
STUDY = EXAMPLES / "predict-example.yaml"
GSL_RUN, TARGET_RUN = "gsl w=1pi th=+0 s1", "target w=1pi th=+0 s1"
runner = CliRunner()


def test_the_mapping_is_eq4_on_values_and_time():
    """Written from the paper's rules, not from gsl.py: V (a c)^-1/2, s, h/c, P a^-3/2 b^-1 c^-1/2,
    T 1/(a b c), t (a/c)^1/2."""
    a, b, c = 6.0, 2.0, 0.5
    setup = predict.setup_from_options(alpha=a, beta=b, gamma=c, omega="2 pi")
    test = measured.parse_measured("t,V,s,h,P,T\n0,0.2,0.3,0.01,4.0,1.0\n0.5,0.3,0.2,0.02,5.0,2.0\n")
    out = predict.predict_series(test, setup.factors)
    assert out["t"].tolist() == pytest.approx([0, 0.5 * math.sqrt(a / c)])
    assert out["V"].tolist() == pytest.approx([0.2 / math.sqrt(a * c), 0.3 / math.sqrt(a * c)])
    assert out["s"].tolist() == [0.3, 0.2]
    assert out["h"].tolist() == pytest.approx([0.02, 0.04])
    assert out["P"].tolist() == pytest.approx([4.0 * a**-1.5 / b * c**-0.5, 5.0 * a**-1.5 / b * c**-0.5])
    assert out["T"].tolist() == pytest.approx([1 / (a * b * c), 2 / (a * b * c)])


def test_the_setup_reads_eq4_backwards_from_the_test():
    setup = predict.setup_from_options(
        target="moon",
        omega=math.sqrt(6) * math.pi,
        mass=6.0,
        diameter=0.075,
        width=0.64,
        beta=2,
        gamma=0.5,
        theta_deg=5,
    )
    assert setup.factors.alpha == pytest.approx(6)  # Earth's gravity over the paper's lunar 9.81/6
    tgt = setup.target
    assert (tgt.gravity, tgt.mass, tgt.diameter, tgt.width) == pytest.approx((9.81 / 6, 3.0, 0.15, 0.08))
    assert tgt.omega == pytest.approx(math.sqrt(0.5) * math.pi)  # omega' / (alpha/gamma)^1/2
    assert tgt.theta_deg == pytest.approx(5)
    # alpha alone puts the test at alpha x the target's gravity; a test gravity alone gives alpha
    assert predict.setup_from_options(alpha=2, omega=1).test.gravity == pytest.approx(2 * 9.81 / 6)
    assert predict.setup_from_options(gravity="3.71", target="moon", omega=1).factors.alpha == pytest.approx(
        3.71 / (9.81 / 6)
    )
    assert predict.setup_from_options(omega=1).test.gravity == EARTH_GRAVITY


@pytest.mark.parametrize(
    "options,says",
    [
        ({"alpha": 2, "gravity": "earth", "omega": 1}, "--alpha 2 and --gravity 9.81 m/s2 disagree"),
        ({}, "--omega: give the test's angular velocity"),
        ({"omega": "fast"}, "--omega: expected rad/s"),
        ({"omega": 1, "mass": -1}, "the test's wheel: mass must be a positive"),
        ({"omega": 1, "target": "pluto"}, "neither a number nor one of"),
    ],
)
def test_bad_options_are_refused(options, says):
    with pytest.raises(ConfigError, match=says):
        predict.setup_from_options(**options)


def test_without_a_direct_run_the_table_holds_the_steady_prediction():
    setup = predict.setup_from_options(omega=math.sqrt(6) * math.pi)
    test = measured.parse_measured("t,s,h\n0,0.5,0.01\n1,0.4,0.02\n2,0.3,0.03\n3,0.2,0.04\n")
    table = predict.prediction_table(setup, predict.predict_series(test, setup.factors))
    assert list(table["metric"]) == ["s", "h"]
    assert list(table.columns) == predict.TABLE_COLUMNS
    # the last half of the driving time: t >= 1.5 of 3 (test time), the last two samples
    assert table["steady_predicted"].tolist() == pytest.approx([0.25, 0.035])
    assert table["rmse_raw"].isna().all() and table["steady_target"].isna().all()


# ---- the round trip: a DEM Earth test exported and predicted is compare's prediction -----------


@pytest.fixture
def swept(tmp_path, monkeypatch):
    """The example study, "swept" with the shipped example's two real series as its results."""
    study = load_study(STUDY, output_dir=tmp_path / "out")
    series = {"target": measured.read_measured(MOON).series, "gsl": measured.read_measured(EARTH).series}

    def execute(study, state, profile, write_vtk=False):
        state.folder.mkdir(parents=True, exist_ok=True)
        series[state.label.split()[0]].to_csv(state.folder / "series.csv", index=False)
        return {"solver_wall_s": 0.0}

    monkeypatch.setattr(sweep, "execute_run", execute)
    assert sweep.sweep(study, jobs=1).ok
    return study


def test_an_exported_earth_test_predicts_what_compare_predicts(swept):
    compared = compare.compare_study(swept, plots=False).table
    compared = compared[compared["method"] == "gsl"].reset_index(drop=True)

    earth = measured.parse_measured(predict.export_run(swept, GSL_RUN))
    moon = measured.parse_measured(predict.export_run(swept, TARGET_RUN))
    setup = predict.setup_from_study(swept)
    prediction = predict.predict_series(earth, setup.factors)

    # the series: compare's mapping of the stored Earth run, every number
    (case,) = swept.cases
    stored, _ = results.read_series(swept)
    expected = metrics.map_to_target(stored[case.tests["gsl"]], swept.methods[0].factors)
    pd.testing.assert_frame_equal(prediction, expected[list(prediction.columns)], check_exact=True)

    # the table: compare's row for that run, every number
    table = predict.prediction_table(setup, prediction, moon.series)
    ours = table[table["metric"].isin(metrics.METRICS)].reset_index(drop=True)
    columns = [c for c in predict.TABLE_COLUMNS if c in compared]
    pd.testing.assert_frame_equal(ours[columns], compared[columns], check_exact=True)
    assert setup.target == case.target.condition


def test_the_cli_round_trip_export_then_predict_equals_compare(swept, tmp_path):
    where = [str(STUDY), "--output", str(swept.output_dir)]
    for label, name in ((GSL_RUN, "earth.csv"), (TARGET_RUN, "moon.csv")):
        result = runner.invoke(app, ["export", *where, "--run", label, "-o", str(tmp_path / name)])
        assert result.exit_code == 0, result.output
    assert runner.invoke(app, ["compare", *where, "--no-plots"]).exit_code == 0
    result = runner.invoke(
        app,
        [
            "predict",
            str(tmp_path / "earth.csv"),
            "--study",
            str(STUDY),
            "--against",
            str(tmp_path / "moon.csv"),
            "--out",
            str(tmp_path / "p"),
        ],
    )
    assert result.exit_code == 0, result.output
    ours = pd.read_csv(tmp_path / "p" / "errors.csv")
    theirs = pd.read_csv(swept.output_dir / "report" / "errors.csv")
    ours = ours[ours["metric"].isin(metrics.METRICS)].reset_index(drop=True)
    columns = [c for c in ours.columns if c in theirs]
    pd.testing.assert_frame_equal(ours[columns], theirs[columns], check_exact=True)
    for name in ("prediction.csv", "errors.md", "timeseries_gsl_omega1pi.png", "rmse_gsl.png"):
        assert (tmp_path / "p" / name).is_file(), name


def test_export_names_the_runs_and_refuses_an_unfinished_one(write_study, swept, tmp_path):
    result = runner.invoke(
        app, ["export", str(STUDY), "--output", str(swept.output_dir), "--run", "gsl w=2pi th=+0 s1"]
    )
    assert result.exit_code == 2 and "no such run" in result.output and GSL_RUN in result.output
    study = write_study({"output": str(tmp_path / "nothing")})
    result = runner.invoke(app, ["export", str(study), "--run", "gsl w=1pi th=+0 s1"])
    assert result.exit_code == 2 and "gslrun sweep" in result.output and "Traceback" not in result.output


# ---- the shipped example ---------------------------------------------------------


def test_predict_runs_on_the_shipped_example(tmp_path):
    assert EARTH.stat().st_size < 50_000 and MOON.stat().st_size < 50_000
    out = tmp_path / "report"
    result = runner.invoke(app, ["predict", str(EARTH), "--target", "moon", "--omega", "7.6953", "--out", str(out)])
    assert result.exit_code == 0, result.output
    assert "the test predicts g = 1.635 m/s2" in result.output and "omega = 3.142 rad/s" in result.output
    earth = measured.read_measured(EARTH).series
    predicted = measured.read_measured(out / "prediction.csv").series
    alpha = 6.0
    assert predicted["t"].to_numpy() == pytest.approx(earth["t"].to_numpy() * math.sqrt(alpha), rel=1e-14)
    assert predicted["P"].to_numpy() == pytest.approx(earth["P"].to_numpy() * alpha**-1.5, rel=1e-14)
    assert (predicted["s"] == earth["s"]).all()
    assert (out / "timeseries_gsl_omega1pi.png").stat().st_size > 10_000
    assert not (out / "rmse_gsl.png").exists()  # nothing to compare with
    assert "No direct run at the target was given" in (out / "errors.md").read_text()


def test_predict_with_some_outputs_and_the_study_options_refused_together(tmp_path):
    rig = tmp_path / "rig.csv"
    rig.write_text("t [s],s [%],sinkage [mm],current [A]\n0,40,10,2\n0.2,30,12,2\n0.4,20,13,2\n")
    result = runner.invoke(app, ["predict", str(rig), "--omega", "2.449 pi", "--out", str(tmp_path / "r")])
    assert result.exit_code == 0, result.output
    assert "column 4 (current [A]) is not an output gslrun maps" in result.output
    table = pd.read_csv(tmp_path / "r" / "errors.csv")
    assert list(table["metric"]) == ["s", "h"]
    assert table["steady_predicted"].tolist() == pytest.approx([0.25, 0.0125])
    assert (tmp_path / "r" / "timeseries_gsl_omega1pi.png").is_file()

    bad = tmp_path / "direct.csv"
    bad.write_text("t,s\n0,0.1\n0.1,oops\n")
    result = runner.invoke(
        app, ["predict", str(rig), "--omega", "7.7", "--against", str(bad), "--out", str(tmp_path / "d")]
    )
    assert result.exit_code == 2 and "direct.csv: line 3, column 2 (s): 'oops' is not a number" in result.output
    assert not (tmp_path / "d").exists()

    result = runner.invoke(
        app,
        ["predict", str(rig), "--study", str(STUDY), "--alpha", "6", "--gamma", "0.5", "--out", str(tmp_path / "s")],
    )
    assert result.exit_code == 2
    assert "--alpha, --gamma: --study" in result.output and not (tmp_path / "s").exists()


def test_a_study_of_several_conditions_needs_the_test_omega(write_study):
    study = load_study(write_study())  # omega pi at 0 and 10 degrees
    with pytest.raises(ConfigError, match=r"2 conditions; give the test's --omega \(rad/s; its GSL tests run at 7.695"):
        predict.setup_from_study(study)
    setup = predict.setup_from_study(study, omega=math.sqrt(6) * math.pi, theta_deg=10)
    assert setup.target.omega == pytest.approx(math.pi) and setup.target.theta_deg == pytest.approx(10)
