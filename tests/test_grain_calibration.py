"""A material's contact values for another grain (``grains:`` entries), pure logic:
the entry of the scene's grain replaces the soil-soil friction, rolling friction
and cohesion; any other grain keeps the top-level values; bad entries are refused
naming the field."""

import copy

import pytest
import yaml

from gslrun.errors import ConfigError
from gslrun.io.shipped import material_path
from gslrun.model.materials import load_material, material_to_dict

FINE = {
    "particle_radius": {"value": 3.5, "unit": "mm", "source": "test grain"},
    "youngs_modulus": {"value": 2.0e7, "unit": "Pa", "source": "test preset"},
    "sliding_friction": {"value": 0.31, "source": "tuned (test)"},
    "rolling_friction": {"value": 0.37, "source": "tuned (test)"},
    "cohesion_energy_density": {"value": 3.6e5, "unit": "J/m3", "source": "tuned (test)"},
}


def write(tmp_path, grains, name="m.yaml"):
    data = yaml.safe_load(material_path().read_text())
    data["grains"] = grains
    path = tmp_path / name
    path.write_text(yaml.safe_dump(data))
    return path


def test_the_entry_of_the_scene_grain_replaces_the_contact_values(tmp_path):
    mat = load_material(write(tmp_path, [FINE]))
    fine = mat.for_grain(0.0035, 2.0e7)
    assert fine.soil_soil.sliding_friction == 0.31
    assert fine.soil_soil.rolling_friction == 0.37
    assert fine.cohesion_energy_density == 3.6e5
    # told at the file's reference E, as the top-level k_c: the law carries both alike
    assert fine.cohesion_reference_youngs_modulus == mat.cohesion_reference_youngs_modulus
    # the key of a file that holds the same values at top level
    top = mat.with_contact(sliding_friction=0.31, rolling_friction=0.37, cohesion_energy_density=3.6e5)
    assert fine.physics() == top.physics()
    assert fine.sources["soil_soil.rolling_friction"] == "tuned (test)"
    # what is not the soil-soil contact stays the file's
    assert fine.soil_wall == mat.soil_wall and fine.grain_density == mat.grain_density


def test_another_grain_keeps_the_top_level_values_and_keys(tmp_path):
    shipped = load_material(material_path())
    mat = load_material(write(tmp_path, [FINE]))
    assert mat.physics() == shipped.physics()  # entries are not physics until picked
    for radius, youngs in ((0.0035, 1.0e7), (0.003, 2.0e7)):
        assert mat.for_grain(radius, youngs) is mat
    # the top-level grain: its values, with its measured lunar k_c picked (cohesion.measured_at)
    top = mat.for_grain(0.005, 1.0e7)
    assert top.physics_besides_cohesion() == mat.physics_besides_cohesion()
    assert top.cohesion_measured_here == mat.cohesion_measurements != ()
    assert mat.for_grain(0.0035, 2.0e7).physics() != shipped.physics()


def test_entries_round_trip_through_the_file_form(tmp_path):
    mat = load_material(write(tmp_path, [FINE]))
    again = tmp_path / "again.yaml"
    again.write_text(yaml.safe_dump(material_to_dict(mat)))
    assert load_material(again).grains == mat.grains


@pytest.mark.parametrize(
    "change, field",
    [
        (("particle_radius", "unit", "kg"), "grains[0].particle_radius.unit"),
        (("rolling_friction", "value", 1.5), "grains[0].rolling_friction.value"),
        (("youngs_modulus", "value", -1.0), "grains[0].youngs_modulus.value"),
    ],
)
def test_bad_entries_are_refused_naming_the_field(tmp_path, change, field):
    entry = copy.deepcopy(FINE)
    name, key, value = change
    entry[name][key] = value
    with pytest.raises(ConfigError, match=field.replace("[", r"\[").replace("]", r"\]")):
        load_material(write(tmp_path, [entry]))


def test_a_grain_given_twice_is_refused(tmp_path):
    with pytest.raises(ConfigError, match=r"grains\[1\].*once"):
        load_material(write(tmp_path, [FINE, copy.deepcopy(FINE)]))


def test_an_entry_without_a_source_is_refused(tmp_path):
    entry = copy.deepcopy(FINE)
    del entry["sliding_friction"]["source"]
    with pytest.raises(ConfigError, match="sliding_friction"):
        load_material(write(tmp_path, [entry]))


def test_a_study_runs_on_the_entry_of_its_grain_only(write_study, tmp_path):
    from gslrun.batch.sweep import run_key
    from gslrun.model.presets import get_fidelity
    from gslrun.plan.study import load_study

    material_file = tmp_path / "materials" / "fjs1.yaml"
    tiny = get_fidelity("tiny")
    entry = copy.deepcopy(FINE)
    entry["particle_radius"] = {"value": tiny.particle_radius, "unit": "m", "source": "the tiny grain"}
    entry["youngs_modulus"] = {"value": tiny.youngs_modulus, "unit": "Pa", "source": "the tiny E"}
    study_path = write_study()
    data = yaml.safe_load(material_file.read_text())
    data["grains"] = [entry]
    material_file.write_text(yaml.safe_dump(data))
    on_tiny = load_study(study_path)
    assert on_tiny.material.soil_soil.rolling_friction == 0.37
    # the runs' keys carry the entry's values: a run on them is another run
    plain_key = run_key(load_study(study_path), on_tiny.cases[0].target)
    data["grains"] = []
    material_file.write_text(yaml.safe_dump(data))
    assert run_key(load_study(study_path), on_tiny.cases[0].target) != plain_key
    data["grains"] = [entry]
    material_file.write_text(yaml.safe_dump(data))
    on_quick = load_study(write_study({"fidelity": "quick"}, name="quick.yaml"))
    assert on_quick.material.soil_soil.rolling_friction == load_material(material_path()).soil_soil.rolling_friction


def test_the_fine_preset_runs_on_the_shipped_7mm_entry():
    # the `fine` preset is chosen for its absolute figures, which rest on its own calibrated soil
    from gslrun.model.presets import get_fidelity

    shipped = load_material(material_path())
    fine = shipped.for_fidelity(get_fidelity("fine"))
    assert fine is not shipped
    assert fine.cohesion_energy_density == 2.2e5  # the 7 mm entry's, not the top level's 1.94e5
    assert shipped.for_fidelity(get_fidelity("standard")).cohesion_energy_density == shipped.cohesion_energy_density
