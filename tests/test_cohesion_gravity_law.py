"""How the SJKR cohesion energy density k_c follows gravity (Material.cohesion_at).

SJKR pulls a contact together with k_c times its area; a Hertz contact's area
goes like (F / E)^(2/3) and the loads go like g. The law sets k_c so that the
soil's macroscopic cohesion scales like g (similar soil) or stays fixed.
"""

import dataclasses
from pathlib import Path

import pytest

from gslrun.batch import sweep
from gslrun.errors import ConfigError
from gslrun.model.materials import dump_material, load_material
from gslrun.model.presets import get_fidelity
from gslrun.scene import decks

ROOT = Path(__file__).resolve().parents[1]
FJS1 = ROOT / "studies" / "materials" / "fjs1.yaml"
MOON, EARTH = 1.635, 9.81


def shipped_without_measured_text() -> str:
    """The shipped file without its cohesion.measured_at entries (a prescribed k_c ~ g^n excludes them)."""
    text = FJS1.read_text()
    start = text.index("  measured_at:\n")
    end = text.index("  after_pour:\n", start)
    return text[:start] + text[end:]


@pytest.fixture(scope="module")
def soil():
    return load_material(FJS1)


def test_at_the_reference_gravity_nothing_changes(soil):
    assert soil.cohesion_at(EARTH) == soil.cohesion_energy_density
    fixed = dataclasses.replace(soil, cohesion_scales_with_gravity=False)
    assert fixed.cohesion_at(EARTH) == soil.cohesion_energy_density


def test_similar_soil_at_fixed_stiffness_needs_k_c_like_g_to_the_third(soil):
    ratio = MOON / EARTH
    assert soil.cohesion_at(MOON) / soil.cohesion_energy_density == pytest.approx(ratio ** (1 / 3))
    # and the soil it makes has c ~ g, as the GSL needs
    assert soil.macroscopic_cohesion_ratio(MOON) == pytest.approx(ratio)
    # not the linear k_c ~ g of before, which leaves c ~ g^(5/3) (0.30 of similar on the Moon)
    linear = dataclasses.replace(soil, cohesion_gravity_exponent=1.0)
    assert linear.cohesion_at(MOON) / soil.cohesion_energy_density == pytest.approx(ratio)
    assert linear.macroscopic_cohesion_ratio(MOON) / ratio == pytest.approx(ratio ** (2 / 3))
    assert linear.macroscopic_cohesion_ratio(MOON) / ratio == pytest.approx(0.30, abs=0.005)


def test_with_stiffness_scaled_like_g_the_contacts_are_similar_and_k_c_goes_like_g(soil):
    ratio = MOON / EARTH
    assert soil.cohesion_at(MOON, youngs_ratio=ratio) / soil.cohesion_energy_density == pytest.approx(ratio)
    fixed = dataclasses.replace(soil, cohesion_scales_with_gravity=False)
    assert fixed.cohesion_at(MOON, youngs_ratio=ratio) == pytest.approx(soil.cohesion_energy_density)


def test_fixed_cohesion_raises_k_c_where_contacts_are_smaller(soil):
    fixed = dataclasses.replace(soil, cohesion_scales_with_gravity=False)
    assert fixed.macroscopic_cohesion_ratio(MOON) == pytest.approx(1.0)
    assert fixed.cohesion_at(MOON) / soil.cohesion_energy_density == pytest.approx((EARTH / MOON) ** (2 / 3))
    # the target's k_c, fixed over scaled, is the gravity ratio (6) whatever the stiffness
    assert fixed.cohesion_at(MOON) / soil.cohesion_at(MOON) == pytest.approx(EARTH / MOON)


def test_the_decks_and_the_run_keys_use_the_law(soil):
    tiny = get_fidelity("tiny")
    ctx = decks.contact_context(soil, tiny.youngs_modulus, MOON)
    assert ctx["cohesion"][0][0] == pytest.approx(soil.cohesion_at(MOON))
    # without a reference E in the file, k_c holds at each preset's own E
    own_e = dataclasses.replace(soil, cohesion_reference_youngs_modulus=None)
    scaled_e = dataclasses.replace(tiny, stiffness_scales_with_gravity=True)
    assert scaled_e.youngs_ratio(MOON, own_e) == pytest.approx(MOON / EARTH)
    assert tiny.youngs_ratio(MOON, own_e) == 1.0


def test_a_preset_of_another_stiffness_gets_the_k_c_that_keeps_c(soil):
    """k_c holds at the calibration's E (1e7 Pa); c ~ k_c E^(-2/3) at any grain size."""
    assert soil.cohesion_reference_youngs_modulus == 1e7
    standard, stiff, tiny = (get_fidelity(n) for n in ("standard", "paper", "tiny"))  # E 1e7, 2e7, 5e6 Pa
    assert standard.youngs_ratio(EARTH, soil) == 1.0
    assert soil.cohesion_at(EARTH, standard.youngs_ratio(EARTH, soil)) == soil.cohesion_energy_density
    stiffer = stiff.youngs_ratio(EARTH, soil)
    assert stiffer == pytest.approx(stiff.youngs_modulus / 1e7) and stiffer != 1.0
    assert soil.cohesion_at(EARTH, stiffer) / soil.cohesion_energy_density == pytest.approx(stiffer ** (2 / 3))
    assert soil.macroscopic_cohesion_ratio(EARTH, stiffer) == pytest.approx(1.0)
    softer = tiny.youngs_ratio(EARTH, soil)
    assert soil.cohesion_at(EARTH, softer) < soil.cohesion_energy_density
    # the gravity law rides on top: similar soil at the Moon keeps c ~ g on the stiffer preset
    assert soil.macroscopic_cohesion_ratio(MOON, stiff.youngs_ratio(MOON, soil)) == pytest.approx(MOON / EARTH)
    # and with E ~ g the standard preset's lunar k_c goes like g, as before
    scaled_e = dataclasses.replace(standard, stiffness_scales_with_gravity=True)
    assert soil.cohesion_at(MOON, scaled_e.youngs_ratio(MOON, soil)) / soil.cohesion_energy_density == pytest.approx(
        MOON / EARTH
    )


def test_the_reference_stiffness_is_read_written_keyed_and_checked(tmp_path, soil):
    assert "cohesion_reference_youngs_modulus" in soil.physics()
    own_e = dataclasses.replace(soil, cohesion_reference_youngs_modulus=None)
    assert "cohesion_reference_youngs_modulus" not in own_e.physics()  # files without it keep their keys
    assert soil.as_poured().cohesion_reference_youngs_modulus is None  # one pour for every variant
    copy = tmp_path / "copy.yaml"
    dump_material(soil, copy)
    again = load_material(copy)
    assert again.cohesion_reference_youngs_modulus == 1e7
    assert "standard preset" in again.sources["cohesion.reference_youngs_modulus"]
    bad = tmp_path / "bad.yaml"
    bad.write_text(FJS1.read_text().replace("    value: 1.0e+7\n    unit: Pa", "    value: 10\n    unit: Pa"))
    with pytest.raises(ConfigError, match=r"cohesion\.reference_youngs_modulus"):
        load_material(bad)


def test_a_prescribed_exponent_is_read_written_and_keyed(tmp_path, soil):
    text = shipped_without_measured_text().replace(
        "  scales_with_gravity: true\n",
        "  scales_with_gravity: true\n  gravity_exponent:\n    value: 1.0\n"
        "    source: 'the linear law of gslrun before 2026-12-21 (to reproduce its runs)'\n",
    )
    path = tmp_path / "linear.yaml"
    path.write_text(text)
    linear = load_material(path)
    assert linear.cohesion_gravity_exponent == 1.0
    assert "gslrun before" in linear.sources["cohesion.gravity_exponent"]
    assert linear.physics() != soil.physics()  # its lunar runs are other runs
    assert "cohesion_gravity_exponent" not in soil.physics()  # the derived law: keys as before
    copy = tmp_path / "copy.yaml"
    dump_material(linear, copy)
    assert load_material(copy).cohesion_gravity_exponent == 1.0
    # a prescribed law with fixed cohesion is a contradiction: refused, naming the field
    bad = tmp_path / "bad.yaml"
    bad.write_text(text.replace("scales_with_gravity: true", "scales_with_gravity: false"))
    with pytest.raises(ConfigError, match="cohesion.gravity_exponent"):
        load_material(bad)
    out_of_range = tmp_path / "range.yaml"
    out_of_range.write_text(text.replace("value: 1.0\n    source: 'the linear", "value: 9.0\n    source: 'the linear"))
    with pytest.raises(ConfigError, match=r"cohesion\.gravity_exponent\.value"):
        load_material(out_of_range)


def test_run_keys_carry_the_acting_k_c(tmp_path):
    from gslrun.plan.study import load_study

    study = load_study(ROOT / "studies" / "quick.yaml", tmp_path / "q")
    case = study.cases[0]
    inputs = sweep.run_inputs(study, case.target, "fp")
    mat = study.material
    expected = mat.cohesion_at(case.target.gravity, study.fidelity.youngs_ratio(case.target.gravity, mat))
    assert inputs["cohesion"]["cohesion_energy_density_at_g"] == pytest.approx(expected)


def test_a_study_may_fix_the_cohesion_and_shares_its_earth_tests(tmp_path):
    from gslrun.plan.study import load_study

    # the fixed-cohesion study is the light-wheel one's variant (both at the 3 kg wheel)
    paper = load_study(ROOT / "studies" / "omura2025-light-wheel.yaml", tmp_path / "a")
    fixed = load_study(ROOT / "studies" / "omura2025-fixed-cohesion.yaml", tmp_path / "b")
    assert paper.material.cohesion_scales_with_gravity and not fixed.material.cohesion_scales_with_gravity
    for a, b in zip(paper.cases, fixed.cases):
        assert sweep.run_key(paper, a.tests["gsl"], "fp") == sweep.run_key(fixed, b.tests["gsl"], "fp")
        assert sweep.run_key(paper, a.target, "fp") != sweep.run_key(fixed, b.target, "fp")
    # a prescribed k_c ~ g^n cannot be fixed by a study
    linear = tmp_path / "linear.yaml"
    linear.write_text(
        shipped_without_measured_text().replace(
            "  scales_with_gravity: true\n",
            "  scales_with_gravity: true\n  gravity_exponent: {value: 1.0, source: 'the old law'}\n",
        )
    )
    study = tmp_path / "s.yaml"
    study.write_text(
        (ROOT / "studies" / "omura2025-fixed-cohesion.yaml").read_text().replace("materials/fjs1.yaml", str(linear))
    )
    with pytest.raises(ConfigError, match="cohesion.scales_with_gravity"):
        load_study(study, tmp_path / "c")


# the shipped entry (studies/materials/fjs1.yaml): k_c 3.0e5 J/m3 for a fixed
# cohesion on the Moon, on the standard grain
SHIPPED_KC = 3.0e5


def _without_measurements(soil):
    return dataclasses.replace(soil, cohesion_measurements=())


def test_a_measured_k_c_replaces_the_law_at_its_gravity_grain_stiffness_and_kind(soil):
    """Where the contact-area law fails (a strong bond under a weak load sets
    its own contact area), a k_c measured at that gravity takes its place."""
    standard = get_fidelity("standard")
    here = soil.for_fidelity(standard)
    fixed = dataclasses.replace(here, cohesion_scales_with_gravity=False)
    assert fixed.cohesion_at(MOON) == pytest.approx(SHIPPED_KC)
    assert fixed.macroscopic_cohesion_ratio(MOON) == 1.0  # measured: c is the Earth soil's
    assert fixed.cohesion_at(EARTH) == soil.cohesion_energy_density  # Earth tests keep their k_c
    # not for the other kind of cohesion, another gravity, the E ~ g soil, or an unpicked material
    law = dataclasses.replace(_without_measurements(soil), cohesion_scales_with_gravity=False)
    assert here.cohesion_at(MOON) == pytest.approx(soil.cohesion_at(MOON))
    assert fixed.cohesion_at(3.71) == pytest.approx(law.cohesion_at(3.71))
    assert fixed.cohesion_at(MOON, youngs_ratio=MOON / EARTH) == pytest.approx(
        law.cohesion_at(MOON, youngs_ratio=MOON / EARTH)
    )
    unpicked = dataclasses.replace(soil, cohesion_scales_with_gravity=False)
    assert unpicked.cohesion_at(MOON) == pytest.approx(law.cohesion_at(MOON))
    # nor on another grain: the 7 mm grain's own entry, or a grain without one
    for radius in (0.0035, 0.0025):
        grain = dataclasses.replace(standard, particle_radius=radius)
        other = dataclasses.replace(soil.for_fidelity(grain), cohesion_scales_with_gravity=False)
        assert other.cohesion_measured_here == ()
        assert other.cohesion_at(MOON) != pytest.approx(SHIPPED_KC)


def test_a_measured_k_c_is_keyed_only_where_it_acts_and_survives_a_write(tmp_path, soil):
    standard = get_fidelity("standard")
    plain = _without_measurements(soil).for_fidelity(standard)
    here = soil.for_fidelity(standard)
    assert here.physics_besides_cohesion() == plain.physics_besides_cohesion()
    assert "cohesion_measured_here" not in plain.physics()
    assert here.as_poured().physics() == plain.as_poured().physics()  # one bed for both
    fixed, law = (dataclasses.replace(m, cohesion_scales_with_gravity=False) for m in (here, plain))
    assert fixed.cohesion_acting_at(EARTH) == law.cohesion_acting_at(EARTH)
    assert fixed.cohesion_acting_at(MOON) != law.cohesion_acting_at(MOON)
    copy = tmp_path / "copy.yaml"
    dump_material(soil, copy)
    again = load_material(copy)
    assert again.cohesion_measurements == soil.cohesion_measurements
    assert "lunar direct shear" in again.cohesion_measurements[0].sources["energy_density"]


ENTRY = "      scales_with_gravity: false\n      energy_density:\n        value: 3.0e+5\n"


def _shipped_with(tmp_path, old, new, name="changed.yaml"):
    text = FJS1.read_text()
    assert text.count(old) == 1, old
    path = tmp_path / name
    path.write_text(text.replace(old, new))
    return path


def _entry_block():
    text = FJS1.read_text()
    return text[text.index("    - gravity:\n        value: 1.635") : text.index("\n  after_pour:") + 1]


def _softened(block: str, k_c: str) -> str:
    """The shipped entry, as if measured on the grain softened to E / 6 with k_c."""
    return block.replace(
        "      scales_with_gravity: false\n",
        "      scales_with_gravity: false\n      stiffness_scales_with_gravity: true\n",
    ).replace("value: 3.0e+5", f"value: {k_c}")


def test_a_k_c_measured_on_the_softened_grain_acts_only_on_the_e_g_scene(tmp_path, soil):
    """An entry measured with E ~ g acted at E x g / g_ref: it sets k_c on the
    scene that softens its grains with gravity, and the fixed-E entry beside it
    keeps the fixed-E scene's."""
    block = _entry_block()
    both = load_material(_shipped_with(tmp_path, block, block + _softened(block, "4.5e+5"), "both.yaml"))
    standard = get_fidelity("standard")
    soft = dataclasses.replace(standard, stiffness_scales_with_gravity=True)
    fixed = dataclasses.replace(both.for_fidelity(standard), cohesion_scales_with_gravity=False)
    assert len(fixed.cohesion_measured_here) == 2  # one grain, two stiffness kinds
    ratio_moon = soft.youngs_ratio(MOON, fixed)
    assert ratio_moon == pytest.approx(MOON / EARTH)
    assert fixed.cohesion_at(MOON, ratio_moon) == pytest.approx(4.5e5)
    assert fixed.cohesion_at(MOON, standard.youngs_ratio(MOON, fixed)) == pytest.approx(SHIPPED_KC)
    assert fixed.measured_cohesion(MOON, ratio_moon).acting_youngs_modulus(EARTH) == pytest.approx(1e7 * MOON / EARTH)
    # the key of a fixed-E entry is as before the option; the E ~ g one's says so
    entries = fixed.physics()["cohesion_measured_here"]
    assert [("stiffness_scales_with_gravity" in e) for e in entries] == [False, True]
    dump_material(both, tmp_path / "copy.yaml")
    assert load_material(tmp_path / "copy.yaml").cohesion_measurements == both.cohesion_measurements
    # the same stiffness kind twice is refused; the two kinds side by side are not
    with pytest.raises(ConfigError, match=r"measured_at\[2\]: a second entry"):
        load_material(_shipped_with(tmp_path, block, block + _softened(block, "4.5e+5") * 2, "twice.yaml"))


@pytest.mark.parametrize(
    "change, field",
    [
        (
            ("        value: 1.635\n        unit: m/s2", "        value: 9.81\n        unit: m/s2"),
            r"measured_at\[0\]\.gravity: the reference gravity",
        ),
        (
            ("        value: 1.635\n        unit: m/s2", "        value: 1.635\n        unit: kg"),
            r"measured_at\[0\]\.gravity\.unit",
        ),
        ((ENTRY, ENTRY.replace("3.0e+5", "-1")), r"measured_at\[0\]\.energy_density\.value"),
        ((ENTRY, ENTRY.replace("      scales_with_gravity: false\n", "")), r"measured_at\.0\.scales_with_gravity"),
    ],
)
def test_a_bad_measured_k_c_is_refused_naming_its_field(tmp_path, change, field):
    with pytest.raises(ConfigError, match=field):
        load_material(_shipped_with(tmp_path, *change))


def test_a_measured_k_c_given_twice_or_beside_a_prescribed_law_is_refused(tmp_path):
    block = _entry_block()  # the one entry
    twice = _shipped_with(tmp_path, block, block + block, "twice.yaml")
    with pytest.raises(ConfigError, match=r"measured_at\[1\]: a second entry"):
        load_material(twice)
    law = (
        "  scales_with_gravity: true\n",
        "  scales_with_gravity: true\n  gravity_exponent: {value: 1.0, source: 'the old law'}\n",
    )
    with pytest.raises(ConfigError, match=r"cohesion\.measured_at: a prescribed cohesion\.gravity_exponent"):
        load_material(_shipped_with(tmp_path, *law, "both.yaml"))
