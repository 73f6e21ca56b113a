"""`gslrun calibrate --grain-diameter`: a preset's scene with another grain, as the
convergence studies run it (studies/convergence/), pure logic and refusals."""

from pathlib import Path

import pytest
from cli_checks import assert_refused, invoke

from gslrun.calibration.options import default_folder, preset_grain
from gslrun.calibration.settings import settings_for
from gslrun.errors import ConfigError
from gslrun.model.presets import get_fidelity
from gslrun.plan.study import load_study


def test_the_grain_changes_and_the_rest_of_the_preset_stays():
    standard = get_fidelity("standard")
    fine = preset_grain("standard", 0.007)
    assert fine.particle_radius == pytest.approx(0.0035)
    assert fine.youngs_modulus == standard.youngs_modulus
    assert fine.rayleigh_fraction == standard.rayleigh_fraction
    assert preset_grain("standard", None) == standard


def test_the_settings_are_those_of_the_convergence_study_scene():
    # the 7 mm study's scene is the standard with particle_radius 3.5 mm
    study = load_study(Path("studies/convergence/grain-7mm.yaml"))
    ours = settings_for(preset_grain("standard", 0.007))
    theirs = settings_for(study.fidelity)
    assert ours.identity() == theirs.identity()
    assert ours.identity() != settings_for("standard").identity()  # another case key


def test_the_default_folder_names_the_grain():
    mat = Path("studies/materials/fjs1.yaml")
    assert default_folder(mat, settings_for(preset_grain("standard", 0.007)), 0.007) == "fjs1-standard-d7mm"
    assert default_folder(mat, settings_for("standard"), None) == "fjs1-standard"


@pytest.mark.parametrize("value", [0.0, -0.007, 0.2, float("nan")])
def test_a_diameter_outside_its_range_is_refused(value):
    with pytest.raises(ConfigError, match="--grain-diameter"):
        preset_grain("standard", value)


def test_the_command_refuses_a_diameter_in_millimetres(tmp_path):
    out = tmp_path / "cal"
    assert_refused(invoke(["calibrate", "--grain-diameter", "7", "--out", out], out), "--grain-diameter", "metres")


def test_set_reproduces_a_scene_of_another_day():
    # the reference preset until 2026-12-23 (docs/results/soil-calibration.md, "At another stiffness")
    from gslrun.model.presets import fidelity_with_settings as with_settings

    old = ["particle_radius=0.0035", "youngs_modulus=2e7", "rayleigh_fraction=0.15"]
    scene = with_settings(get_fidelity("standard"), old)
    assert (scene.particle_radius, scene.youngs_modulus, scene.rayleigh_fraction) == (0.0035, 2e7, 0.15)
    assert with_settings(get_fidelity("standard"), []) == get_fidelity("standard")
    mat = Path("studies/materials/fjs1.yaml")
    named = default_folder(mat, settings_for(scene), None, old)
    assert named.startswith("fjs1-standard-set") and named != default_folder(mat, settings_for(scene), None, old[:2])


def test_the_command_refuses_an_unknown_or_bad_setting(tmp_path):
    out = tmp_path / "cal"
    assert_refused(invoke(["calibrate", "--set", "grain=7", "--out", out], out), "--set", "grain")
    assert_refused(invoke(["calibrate", "--set", "youngs_modulus=soft", "--out", out], out), "youngs_modulus")
