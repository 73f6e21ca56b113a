"""Scaled-down test wheels (methods.scaled_wheels): the Earth tests they ask for."""

import math
from pathlib import Path

import pytest

from gslrun.errors import ConfigError
from gslrun.plan.study import load_study

ROOT = Path(__file__).resolve().parents[1]
STUDY = ROOT / "studies" / "scaled-wheel.yaml"


def _variant(tmp_path, name, text):
    path = tmp_path / name
    path.write_text(text.replace("materials/fjs1.yaml", str(ROOT / "studies" / "materials" / "fjs1.yaml")))
    return path


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    return load_study(STUDY, tmp_path_factory.mktemp("sw") / "out")


def test_each_gamma_is_a_gsl_test_of_a_smaller_wheel_of_the_same_width(study):
    names = [m.name for m in study.methods]
    assert names == ["gsl", "gsl_g0.75", "gsl_g0.5"]
    case = study.cases[0]
    target = case.target
    for gamma in (0.75, 0.5):
        test = case.tests[f"gsl_g{gamma:g}"]
        assert test.gravity == pytest.approx(9.81)
        wheel, full = test.wheel, target.wheel
        assert wheel.diameter == pytest.approx(gamma * full.diameter)
        assert wheel.width == pytest.approx(full.width)  # beta = gamma^2 keeps B
        assert wheel.mass == pytest.approx(gamma**2 * full.mass)
        assert wheel.grouser_height == pytest.approx(gamma * full.grouser_height)
        assert wheel.n_grousers == full.n_grousers
        alpha = 9.81 / target.gravity
        assert test.omega == pytest.approx(math.sqrt(alpha / gamma) * target.omega)
        assert test.drive_time == pytest.approx(target.drive_time / math.sqrt(alpha / gamma))
    method = next(m for m in study.methods if m.name == "gsl_g0.5")
    assert method.kind == "gsl" and method.factors.gamma == 0.5 and method.factors.beta == 0.25
    # sinkage maps back by 1/gamma: a 2 mm sinkage of the half wheel predicts 4 mm
    assert method.factors.length == pytest.approx(2.0)


def test_beta_may_be_given_and_a_gamma_may_not_be_listed_twice(tmp_path):
    text = STUDY.read_text().replace("- {gamma: 0.5}", "- {gamma: 0.5, beta: 0.125}")
    path = _variant(tmp_path, "beta.yaml", text)
    test = load_study(path, tmp_path / "o").cases[0].tests["gsl_g0.5"]
    assert test.wheel.width == pytest.approx(0.5 * 0.080)  # beta = gamma^3: a geometrically similar wheel
    assert test.wheel.mass == pytest.approx(0.125 * 3.0)
    twice = _variant(tmp_path, "twice.yaml", STUDY.read_text().replace("- {gamma: 0.75}", "- {gamma: 0.5}"))
    with pytest.raises(ConfigError, match=r"methods\.scaled_wheels\.1\.gamma: gamma = 0.5 is listed twice"):
        load_study(twice, tmp_path / "o2")
    bad = _variant(tmp_path, "bad.yaml", STUDY.read_text().replace("- {gamma: 0.5}", "- {gamma: -0.5}"))
    with pytest.raises(ConfigError, match=r"methods\.scaled_wheels\.1\.gamma"):
        load_study(bad, tmp_path / "o3")
