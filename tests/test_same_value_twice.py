"""Issue 36: two keys or list items that denote one value are refused, and a
scaled value that overflows (or leaves the scene's bounds) is refused before
anything runs, each naming its field. No solver.
"""

import math

import pytest
import yaml
from cli_checks import assert_refused, invoke

from gslrun.errors import ConfigError
from gslrun.plan import benchplan
from gslrun.plan.study import load_study


@pytest.mark.parametrize(
    "drive",
    [
        {"pi": 0.5, math.pi: 1.0},
        {"pi": 0.5, 3.1415926536: 1.0},
        {"2pi": 0.5, "2*pi": 1.0},
        {"2 pi": 0.5, "4 pi / 2": 1.0},
    ],
)
def test_a_drive_per_omega_with_one_omega_written_twice_is_refused(write_study, drive):
    path = write_study({"conditions": {"grid": {"omega": ["pi", "2pi"]}}, "durations": {"sink": 0.2, "drive": drive}})
    with pytest.raises(ConfigError, match=r"durations\.drive: .*are the same omega"):
        load_study(path)


def test_a_drive_per_omega_with_distinct_omegas_still_plans_each(write_study):
    path = write_study(
        {
            "conditions": {"grid": {"omega": ["pi", "2pi"]}},
            "durations": {"sink": 0.2, "drive": {"pi": 0.5, "2 pi": 1.0}},
        }
    )
    drives = {round(c.target.omega / math.pi, 6): c.target.drive_time for c in load_study(path).cases}
    assert drives == {1.0: 0.5, 2.0: 1.0}


@pytest.mark.parametrize(
    "conditions",
    [
        {"grid": {"omega": ["pi", math.pi]}},
        {"grid": {"omega": ["2 pi", 6.283185307179586]}},
        {"cases": [{"omega": "pi"}, {"omega": 3.14159265359}]},
    ],
)
def test_a_condition_written_twice_is_refused(write_study, conditions):
    with pytest.raises(ConfigError, match=r"conditions: the same \(omega, theta\) is listed twice"):
        load_study(write_study({"conditions": conditions}))


@pytest.mark.parametrize(
    "methods, field",
    [
        ({"gsl": {"gamma": 1e-300}}, "methods.gsl.gamma"),
        ({"gsl": {"alpha": 1e-300}}, "methods.gsl.alpha"),
        ({"gsl": {"beta": 1e-300}}, "methods.gsl.beta"),
        ({"scaled_wheels": [{"gamma": 1e-200}]}, "methods.scaled_wheels.0.gamma"),
        ({"gsl": {"gamma": 1000, "beta": 1000}}, "methods.gsl: the test's diameter"),
        ({"gsl": {"alpha": 1000, "gamma": 0.001}}, "methods.gsl: the test's"),
    ],
)
def test_scale_factors_whose_test_overflows_or_leaves_the_scene_are_refused(write_study, tmp_path, methods, field):
    path = write_study({"methods": methods})
    out = tmp_path / "out"
    assert_refused(invoke(["sweep", path, "--dry-run", "--output", out], out), str(path), field)


def _plan(tmp_path, change):
    data = yaml.safe_load(benchplan.plan_path("quick").read_text())
    change(data)
    path = tmp_path / "plan.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


@pytest.mark.parametrize(
    "change, field",
    [
        (lambda d: d.update(presets=["tiny", "tiny"]), "presets: 'tiny' is given twice"),
        (lambda d: d["stability"].update(dt_fractions=[0.1, 0.1]), "stability.dt_fractions"),
        (lambda d: d["stability"].update(stiffnesses=[1e7, 10000000]), "stability.stiffnesses"),
    ],
)
def test_a_bench_plan_value_listed_twice_is_refused(tmp_path, change, field):
    with pytest.raises(ConfigError, match=field.replace(".", r"\.")):
        benchplan.load_plan(_plan(tmp_path, change))
