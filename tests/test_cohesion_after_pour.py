"""Cohesion that acts once the soil lies (`cohesion.after_pour`): which decks get it, and the keys."""

import dataclasses
from pathlib import Path

import pytest
from conftest import tiny_drive_context

from gslrun.calibration import runner
from gslrun.calibration.settings import settings_for
from gslrun.model.geometry import WheelGeometry
from gslrun.model.materials import dump_material, load_material
from gslrun.model.presets import get_fidelity
from gslrun.model.run_spec import RunSpec
from gslrun.run import wheel_run
from gslrun.scene import decks

ROOT = Path(__file__).resolve().parents[1]
AFTER_POUR = ROOT / "studies" / "materials" / "fjs1-search-after-pour.yaml"
CLASSIC = ROOT / "studies" / "materials" / "fjs1-search-epsd2.yaml"


@pytest.fixture(scope="module")
def soil():
    return load_material(AFTER_POUR)


def test_the_file_says_so_and_names_why(soil):
    assert soil.cohesion_after_pour
    assert soil.cohesion_energy_density > 0
    assert "modelling choice" in soil.sources["cohesion.after_pour"]


def test_the_poured_soil_has_no_cohesion_and_the_rest_unchanged(soil):
    poured = soil.as_poured()
    assert poured.cohesion_energy_density == 0 and poured.wall_cohesion_energy_density == 0
    assert poured.soil_soil == soil.soil_soil and poured.grain_density == soil.grain_density
    assert not decks.contact_context(poured, 1e7, 9.81)["use_cohesion"]
    assert decks.contact_context(soil, 1e7, 9.81)["use_cohesion"]


def test_a_soil_without_the_option_pours_as_it_is():
    classic = load_material(CLASSIC)
    assert not classic.cohesion_after_pour
    assert classic.as_poured() is classic
    # the key of every case run before the option existed stays what it was
    assert "cohesion_after_pour" not in classic.physics()


def test_the_option_survives_a_round_trip(soil, tmp_path):
    dump_material(soil, tmp_path / "m.yaml")
    again = load_material(tmp_path / "m.yaml")
    assert again.cohesion_after_pour and again.physics() == soil.physics()
    assert again.sources["cohesion.after_pour"] == soil.sources["cohesion.after_pour"]


def test_pours_are_shared_across_cohesion_and_shears_are_not(soil):
    st = settings_for("tiny")
    weaker = soil.with_contact(cohesion_energy_density=soil.cohesion_energy_density / 2)
    # one specimen and one mould per friction pair: the search reuses them
    assert runner._fill_identity(soil, st) == runner._fill_identity(weaker, st)
    assert runner._shear_identity(soil, st, 5e3) != runner._shear_identity(weaker, st, 5e3)
    # and a shear names the fill it starts from
    assert runner._shear_identity(soil, st, 5e3)["fill"] == runner._fill_identity(soil, st)


def test_the_wheel_bed_is_poured_without_it_and_the_drive_deck_switches_it_on(soil):
    run = RunSpec(
        gravity=1.635,
        theta_deg=0.0,
        omega=3.14,
        wheel=WheelGeometry(),
        sink_time=0.2,
        drive_time=0.3,
        output_interval=0.05,
    )
    spec = wheel_run.WheelRunSpec(run, soil, get_fidelity("tiny"))
    weaker = dataclasses.replace(spec, material=soil.with_contact(cohesion_energy_density=1.0))
    bed = wheel_run.bed_spec_for(spec)
    assert bed.material.cohesion_energy_density == 0
    assert bed.key() == wheel_run.bed_spec_for(weaker).key()  # one bed for any cohesion
    from gslrun.run import bed as bed_module

    bed_deck = decks.render_text("bed_settle.j2", bed_module.settle_context(bed))
    assert "cohesion sjkr" not in bed_deck and "cohesionEnergyDensity" not in bed_deck
    drive_deck = decks.render_text(
        "wheel_drive.j2",
        tiny_drive_context(get_fidelity("tiny"), omega=3.14, sink_time=0.2, material=soil, gravity=1.635),
    )
    assert "cohesion sjkr" in drive_deck
    lunar = soil.cohesion_at(1.635)
    line = next(ln for ln in drive_deck.splitlines() if "cohesionEnergyDensity" in ln)
    assert float(line.split()[7]) == pytest.approx(lunar, rel=1e-6)  # after the type count: soil-soil


def test_fixed_and_scaled_cohesion_share_the_runs_at_the_reference_gravity(tmp_path):
    """A study on the soil with cohesion fixed reruns only its low-gravity targets."""
    from gslrun.batch import sweep
    from gslrun.plan.study import load_study

    fixed_file = tmp_path / "fixed.yaml"
    fixed_file.write_text(AFTER_POUR.read_text().replace("scales_with_gravity: true", "scales_with_gravity: false"))
    assert not load_material(fixed_file).cohesion_scales_with_gravity
    keys = {}
    for name, material in (("scaled", AFTER_POUR), ("fixed", fixed_file)):
        study_file = tmp_path / f"{name}.study.yaml"
        study_file.write_text(
            (ROOT / "studies" / "quick.yaml").read_text().replace("materials/fjs1.yaml", str(material))
        )
        study = load_study(study_file, tmp_path / name)
        case = study.cases[0]
        keys[name] = {
            "target": sweep.run_key(study, case.target, "fp"),
            "test": sweep.run_key(study, case.tests["gsl"], "fp"),
        }
        spec = sweep.wheel_spec(study, sweep.RunState("k", "l", case.target, tmp_path, "fp"))
        keys[name]["bed"] = wheel_run.bed_spec_for(spec).key()
    assert keys["scaled"]["test"] == keys["fixed"]["test"]  # Earth: the same k_c either way
    assert keys["scaled"]["target"] != keys["fixed"]["target"]  # Moon: 6x the k_c when fixed
    assert keys["scaled"]["bed"] == keys["fixed"]["bed"]  # poured without cohesion: one bed
