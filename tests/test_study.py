"""Study files: schema errors name the field; expansion into cases and runs."""

import math

import pytest

from gslrun.errors import ConfigError
from gslrun.plan.study import load_study, parse_angular_velocity


def test_grid_expands_to_every_omega_theta_pair(write_study):
    study = load_study(write_study({"conditions": {"grid": {"omega": ["pi", "2 pi"], "theta_deg": [-10, 0, 10]}}}))
    assert len(study.cases) == 6
    assert {(c.condition.omega, c.condition.theta_deg) for c in study.cases} == {
        (w, th) for w in (math.pi, 2 * math.pi) for th in (-10, 0, 10)
    }
    assert len(study.runs()) == 12  # a target and a gsl test each


def test_explicit_cases_and_seeds_multiply(write_study):
    study = load_study(write_study({"conditions": {"cases": [{"omega": 3.0, "theta_deg": 5}]}, "seeds": [1, 2, 3]}))
    assert len(study.cases) == 3
    assert sorted(c.seed for c in study.cases) == [1, 2, 3]


def test_gsl_test_follows_the_scaling_law_and_times_scale(write_study):
    study = load_study(write_study())
    case = study.cases[0]
    test = case.tests["gsl"]
    assert test.gravity == pytest.approx(9.81)
    assert test.omega == pytest.approx(math.sqrt(6) * case.target.omega)
    assert test.drive_time == pytest.approx(case.target.drive_time / math.sqrt(6))
    assert test.sink_time == pytest.approx(case.target.sink_time / math.sqrt(6))
    assert test.output_interval == pytest.approx(case.target.output_interval / math.sqrt(6))


def test_baselines_keep_omega_and_time(write_study):
    study = load_study(write_study({"methods": {"gsl": {}, "reduced_weight": {}, "equal_mass": {}}}))
    case = study.cases[0]
    rw, em = case.tests["reduced_weight"], case.tests["equal_mass"]
    assert rw.gravity == em.gravity == pytest.approx(9.81)
    assert rw.wheel.mass == pytest.approx(case.target.wheel.mass / 6)
    assert em.wheel == case.target.wheel
    assert rw.omega == em.omega == case.target.omega
    assert rw.drive_time == em.drive_time == case.target.drive_time


def test_pi_expressions():
    assert parse_angular_velocity("pi") == pytest.approx(math.pi)
    assert parse_angular_velocity("2 pi") == pytest.approx(2 * math.pi)
    assert parse_angular_velocity("2*pi") == pytest.approx(2 * math.pi)
    assert parse_angular_velocity("pi/2") == pytest.approx(math.pi / 2)
    assert parse_angular_velocity(1.5) == 1.5
    with pytest.raises(ValueError):
        parse_angular_velocity("fast")


@pytest.mark.parametrize(
    "overrides, field, words",
    [
        ({"colour": "red"}, "colour", "unknown key"),
        ({"wheel": {"mass": -1}}, "wheel.mass", "greater than 0"),
        ({"wheel": {"mass": "heavy"}}, "wheel.mass", "number"),
        ({"conditions": {"grid": {"omega": [], "theta_deg": [0]}}}, "conditions.grid.omega", "at least 1"),
        ({"conditions": {}}, "conditions", "grid"),
        ({"target": {"gravity": "pluto"}}, "target.gravity", "pluto"),
        ({"durations": {"drive": 0}}, "durations.drive", "greater than 0"),
        ({"methods": {"gsl": {"alpha": -6}}}, "methods.gsl.alpha", "greater than or equal to 0.001"),
        ({"methods": {"magic": {}}}, "methods.magic", "unknown key"),
    ],
)
def test_schema_errors_name_the_field(write_study, overrides, field, words):
    path = write_study(overrides)
    with pytest.raises(ConfigError) as info:
        load_study(path)
    message = str(info.value)
    assert str(path) in message
    assert field in message
    assert words in message


def test_missing_material_file_is_named(write_study):
    path = write_study({"material": "materials/nope.yaml"})
    with pytest.raises(ConfigError, match=r"material: file not found: .*nope\.yaml"):
        load_study(path)


def test_unknown_fidelity_lists_the_presets(write_study):
    with pytest.raises(ConfigError, match=r"fidelity: unknown preset 'ultra'.*tiny"):
        load_study(write_study({"fidelity": "ultra"}))


def test_fidelity_mapping_changes_named_fields_of_a_preset(write_study):
    study = load_study(write_study({"fidelity": {"preset": "tiny", "freeze_beyond": 0.8, "youngs_modulus": 6e6}}))
    assert study.fidelity.name == "tiny"
    assert study.fidelity.freeze_beyond == 0.8 and study.fidelity.youngs_modulus == 6e6
    assert (
        load_study(write_study({"fidelity": {"preset": "tiny", "freeze_beyond": None}})).fidelity.freeze_beyond is None
    )


@pytest.mark.parametrize(
    "section, words",
    [
        ({"preset": "tiny", "radius": 0.01}, r"fidelity\.radius: not a fidelity field"),
        ({"preset": "tiny", "youngs_modulus": "soft"}, r"fidelity\.youngs_modulus: expected a number"),
        (
            {"preset": "tiny", "stiffness_scales_with_gravity": 1},
            r"fidelity\.stiffness_scales_with_gravity: expected true or false",
        ),
        ({"preset": "tiny", "freeze_beyond": -1}, r"fidelity\.freeze_beyond: must lie in \(0, 100\], got -1"),
        ({"preset": "ultra"}, r"fidelity\.preset: unknown preset 'ultra'"),
    ],
)
def test_fidelity_mapping_errors_name_the_field(write_study, section, words):
    with pytest.raises(ConfigError, match=words):
        load_study(write_study({"fidelity": section}))


def test_missing_study_file_and_bad_yaml(tmp_path):
    with pytest.raises(ConfigError, match="file not found"):
        load_study(tmp_path / "none.yaml")
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: [unclosed\n")
    with pytest.raises(ConfigError, match="not valid YAML"):
        load_study(bad)


def test_no_method_is_refused(write_study):
    with pytest.raises(ConfigError, match="methods"):
        load_study(write_study({"methods": {}}))


def test_shipped_studies_load():
    from conftest import STUDIES

    paper = load_study(STUDIES / "omura2025.yaml")
    assert len(paper.cases) == 30 and len(paper.runs()) == 60  # 10 conditions x 3 seeds
    # the paper's study at the inferred 10 kg wheel; the light 3 kg one is kept as its own study,
    # the same in every other line (issue 35)
    light = load_study(STUDIES / "omura2025-light-wheel.yaml")
    assert paper.raw["wheel"]["mass"] == 10.0 and light.raw["wheel"]["mass"] == 3.0
    assert {k: v for k, v in paper.raw.items() if k not in ("name", "wheel", "fidelity")} == {
        k: v for k, v in light.raw.items() if k not in ("name", "wheel", "fidelity")
    }
    # the heavy wheel needs stiffer grains than standard's (issue 35 item 5): same preset, E raised
    assert paper.raw["fidelity"] == {"preset": "standard", "youngs_modulus": 2.4e8}
    assert light.raw["fidelity"] == "standard" and paper.fidelity.youngs_modulus == 2.4e8
    assert {k: v for k, v in paper.raw["wheel"].items() if k != "mass"} == {
        k: v for k, v in light.raw["wheel"].items() if k != "mass"
    }
    quick = load_study(STUDIES / "quick.yaml")
    assert quick.fidelity.name == "quick" and len(quick.runs()) >= 2
    before = load_study(STUDIES / "benchmarks" / "omura2025-before.yaml")
    assert before.fidelity.freeze_beyond is None and not before.fidelity.stiffness_scales_with_gravity
    assert sorted({c.condition for c in before.cases}, key=repr) == sorted({c.condition for c in light.cases}, key=repr)


def test_every_shipped_study_file_loads():
    # a study shipped with a typo would otherwise surface only when someone runs it
    from conftest import STUDIES

    files = [
        p for p in sorted(STUDIES.rglob("*.yaml")) if not {"materials", "plans", "machines", "slurm"} & set(p.parts)
    ]
    assert len(files) > 20
    for path in files:
        assert load_study(path).runs(), path


def test_a_drive_per_omega_sets_each_conditions_drive_and_its_tests(write_study):
    study = load_study(
        write_study(
            {
                "conditions": {"grid": {"omega": ["pi", "2 pi"], "theta_deg": [0]}},
                "durations": {"sink": 0.2, "drive": {"pi": 0.5, "2 pi": 0.8}},
            }
        )
    )
    drives = {round(c.condition.omega / math.pi): c.target.drive_time for c in study.cases}
    assert drives == {1: 0.5, 2: 0.8}
    for case in study.cases:
        assert case.tests["gsl"].drive_time == pytest.approx(case.target.drive_time / math.sqrt(6))


def test_a_single_drive_still_holds_for_every_omega(write_study):
    study = load_study(write_study({"conditions": {"grid": {"omega": ["pi", "2 pi"], "theta_deg": [0]}}}))
    assert {c.target.drive_time for c in study.cases} == {0.5}


@pytest.mark.parametrize(
    "drive, words",
    [
        ({"pi": 0.5}, ["no drive time for omega = 2 pi", "durations.drive"]),
        ({"pi": 0.5, "2 pi": 0.8, "3 pi": 1.0}, ["omega = 3 pi", "in no condition"]),
        ({"pi": 0.5, "2 pi": -1}, ["durations.drive", "greater than 0"]),
        ({"fast": 0.5, "2 pi": 0.8}, ["durations.drive", "fast"]),
    ],
)
def test_a_drive_per_omega_that_misses_or_adds_an_omega_is_refused(write_study, drive, words):
    path = write_study(
        {
            "conditions": {"grid": {"omega": ["pi", "2 pi"], "theta_deg": [0]}},
            "durations": {"sink": 0.2, "drive": drive},
        }
    )
    with pytest.raises(ConfigError) as info:
        load_study(path)
    for word in words:
        assert word in str(info.value)
