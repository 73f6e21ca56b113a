"""A study whose grains are not ones its soil was calibrated on is warned about, not refused.

The shipped FJS-1 was tuned at standard's 10 mm, E = 1e7 Pa (and has grains:
entries for three other grains); at 2.4e8 Pa the same values give another soil
(docs/results/soil-calibration.md). The warning names the grain, the points the
file was calibrated on and the calibrate command that checks it.
"""

import yaml
from conftest import FJS1, STUDIES

from gslrun.model.materials import load_material
from gslrun.plan.study import load_study


def calibration_warnings(study) -> list[str]:
    return [w for w in study.warnings if "was calibrated on" in w]


def test_the_paper_study_at_its_stiff_grains_is_warned_with_the_command_that_checks_it():
    (warning,) = calibration_warnings(load_study(STUDIES / "omura2025.yaml"))
    assert "d = 10 mm, E = 2.4e8 Pa" in warning
    assert "d = 10 mm, E = 1e7 Pa" in warning  # where the top-level values were tuned
    assert warning.endswith("--fidelity standard --set youngs_modulus=2.4e8")


def test_a_study_on_the_grain_the_soil_was_tuned_on_is_not_warned():
    assert calibration_warnings(load_study(STUDIES / "omura2025-light-wheel.yaml")) == []


def test_a_grains_entry_counts_as_calibrated(write_study):
    # the file's 3.5 mm entry at E = 1e7 Pa (the grain-size study's)
    path = write_study({"fidelity": {"preset": "standard", "particle_radius": 0.00175 * 2}})
    assert calibration_warnings(load_study(path)) == []
    other = write_study({"fidelity": {"preset": "standard", "particle_radius": 0.003}}, name="other.yaml")
    (warning,) = calibration_warnings(load_study(other))
    assert "d = 6 mm, E = 1e7 Pa" in warning
    assert "--grain-diameter 0.006" in warning and "--set youngs_modulus" not in warning


def test_a_file_that_does_not_say_where_it_was_tuned_is_not_warned(write_study, tmp_path):
    data = yaml.safe_load(FJS1.read_text())
    data.pop("provenance")
    data.pop("grains")
    (tmp_path / "materials" / "fjs1.yaml").write_text(yaml.safe_dump(data))
    path = write_study({"fidelity": {"preset": "standard", "youngs_modulus": 2.4e8}})
    assert calibration_warnings(load_study(path)) == []


def test_where_a_soil_was_tuned_is_not_physics():
    soil = load_material(FJS1)
    assert soil.calibrated_on == (0.005, 1e7)
    assert "calibrated_on" not in soil.physics()  # a run's key does not move with the record
