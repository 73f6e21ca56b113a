"""Issue 36 item 2: every number of every input is read by one set of rules (gslrun/io/numbers.py,
docs/reference/numbers.md): each rule for each kind of input, as a person would write it (the
YAML text as typed, not as a dumper would quote it). No solver.
"""

from __future__ import annotations

import math
import operator
import shutil
from pathlib import Path

import pytest
import yaml
from cli_checks import assert_refused, invoke
from conftest import FJS1

from gslrun.batch import sweep
from gslrun.batch.cluster import load_settings
from gslrun.batch.estimate import load_measured
from gslrun.errors import ConfigError
from gslrun.io import numbers
from gslrun.io.measured import parse_measured
from gslrun.io.yamlio import load_yaml, parse_scalar
from gslrun.model.materials import load_material
from gslrun.plan import benchplan
from gslrun.plan.study import load_study

ROOT = Path(__file__).resolve().parent.parent

# ---- the grammar -------------------------------------------------------------------


@pytest.mark.parametrize(
    "text, value",
    [
        ("3", 3),
        ("+3", 3),
        ("-2", -2),
        ("0", 0),
        ("0.5", 0.5),
        (".5", 0.5),
        ("5.", 5.0),
        ("-.5", -0.5),
        ("1e3", 1000.0),
        ("1E3", 1000.0),
        ("1.0e+3", 1000.0),
        ("2.5e-4", 2.5e-4),
        (" 7 ", 7),
        ("0e-400", 0.0),
        ("99999999999999999999999", 99999999999999999999999),
    ],
)
def test_a_number_is_read_one_way(text, value):
    got = numbers.parse_number(text)
    assert got == value and type(got) is type(value)


@pytest.mark.parametrize("text", ["-0", "-0.0", "-0e0", "-.0"])
def test_negative_zero_is_zero(text):
    got = numbers.parse_number(text)
    assert got == 0 and math.copysign(1.0, got) == 1.0


@pytest.mark.parametrize(
    "text, words",
    [
        ("017", ["leading zero", "octal (15)", "write 17"]),
        ("-017", ["octal (-15)", "write -17"]),
        ("08", ["leading zero", "write 8"]),
        ("01.5", ["leading zero", "write 1.5"]),
        ("0x10", ["hexadecimal"]),
        ("0o17", ["octal"]),
        ("0b101", ["binary"]),
        ("1_000", ["'_'", "write 1000"]),
        ("1 000", ["blanks", "write 1000"]),
        ("1,5", ["decimal comma", "1.5 or 15"]),
        ("1,000", ["1.000 or 1000"]),
        ("1,000,000", ["write 1000000"]),
        ("1:30", ["base 60 (90)"]),
        ("4:00:00", ["base 60 (14400)"]),
        ("nan", ["not a finite number"]),
        (".nan", ["not a finite number"]),
        ("inf", ["not a finite number"]),
        ("+.inf", ["not a finite number"]),
        ("-Infinity", ["not a finite number"]),
        ("1e400", ["beyond the largest number a float holds"]),
        ("-1e400", ["beyond the largest"]),
        ("1.5e-400", ["below the smallest number a float holds", "read as 0"]),
        ("\u0663", ["ASCII digits"]),
        ("\uff13", ["ASCII digits"]),
        ("0.4 s", ["a unit ('s')", "in the field's unit"]),
        ("3m", ["a unit ('m')"]),
        ("2 pi", ["multiple of pi"]),
        ("1e", ["exponent"]),
        ("", ["empty"]),
        ("   ", ["empty"]),
        ("1" * 101, ["more than 100 characters"]),
        ("yes", ["is not a number"]),
        (".", ["is not a number"]),
        ("1.2.3", ["is not a number"]),
    ],
)
def test_a_spelling_read_two_ways_is_refused_with_its_reason(text, words):
    with pytest.raises(numbers.NumberError) as err:
        numbers.parse_number(text)
    for word in words:
        assert word in str(err.value), str(err.value)


@pytest.mark.parametrize(
    "value, words",
    [
        (True, ["a boolean", "true"]),
        (False, ["a boolean", "false"]),
        ("3", ["the text '3'", "without quotes"]),
        ("1,5", ["the text '1,5'", "decimal comma"]),
        (None, ["null"]),
        ([1], ["a list"]),
        (float("nan"), ["finite"]),
        (float("inf"), ["finite"]),
        (2**53 + 1, ["more digits than a float holds", "9007199254740992"]),
        (10**400, ["beyond the largest number a float holds"]),
    ],
)
def test_a_typed_value_that_is_not_a_real_number_is_refused(value, words):
    with pytest.raises(numbers.NumberError) as err:
        numbers.real_value(value)
    for word in words:
        assert word in str(err.value), str(err.value)


def test_a_real_number_is_a_float_exactly_as_written():
    assert numbers.real_value(3) == 3.0 and type(numbers.real_value(3)) is float
    assert math.copysign(1.0, numbers.real_value(-0.0)) == 1.0
    assert numbers.real_value(2**53) == 2.0**53


@pytest.mark.parametrize(
    "value, words",
    [
        (3.0, ["valid integer", "without a point or exponent (3)"]),
        (1e30, ["valid integer"]),
        (2.5, ["valid integer"]),
        (True, ["a boolean"]),
        ("3", ["without quotes"]),
    ],
)
def test_a_count_is_an_integer_written_as_one(value, words):
    with pytest.raises(numbers.NumberError) as err:
        numbers.count_value(value)
    for word in words:
        assert word in str(err.value), str(err.value)
    assert numbers.count_value(3) == 3


# ---- YAML --------------------------------------------------------------------------


@pytest.mark.parametrize(
    "text, value",
    [
        ("1e3", 1000.0),
        ("2e7", 2e7),
        ("1.5e3", 1500.0),
        ("-.5", -0.5),
        ("3", 3),
        ("-0.0", 0.0),
        ("!!float 3", 3.0),
        ("true", True),
        ("yes", numbers.RefusedFlag("yes")),
        ("~", None),
        ("2026-12-15", __import__("datetime").date(2026, 12, 15)),
        ("'017'", "017"),
        ("08", "08"),
        ("1,5", "1,5"),
        ("04:00:00", "04:00:00"),
    ],
)
def test_yaml_values_are_read_by_the_rules(text, value):
    got = parse_scalar(text)
    assert got == value and type(got) is type(value), (text, got)


@pytest.mark.parametrize(
    "text, yaml11, reason",
    [
        ("017", 15, "octal (15)"),
        ("0777", 511, "octal (511)"),
        ("0x10", 16, "hexadecimal"),
        ("0b101", 5, "binary"),
        ("1_000", 1000, "'_'"),
        ("1:30", 90, "base 60 (90)"),
        ("4:00:00", 14400, "base 60 (14400)"),
        (".inf", math.inf, "finite"),
        (".nan", None, "finite"),
        ("1e400", None, "beyond the largest"),
        ("1.5e-400", None, "below the smallest"),
        ("!!int 017", 15, "octal"),
        ("!!int 3.5", None, "!!int"),
    ],
)
def test_a_yaml_1_1_number_the_rules_refuse_is_text_with_its_reason(text, yaml11, reason):
    """PyYAML alone would read these as numbers (017 as 15); here they are what was written, marked."""
    if yaml11 is not None:
        assert yaml.safe_load(text) == yaml11
    got = parse_scalar(text)
    assert isinstance(got, numbers.RefusedNumber) and reason in got.reason, got
    assert str(got) == text.removeprefix("!!int ")


def test_a_text_field_keeps_what_was_written(tmp_path):
    """YAML 1.1 made these numbers (octal 15, 83, 90), refused as text; they are the text as typed."""
    profile = tmp_path / "site.yaml"
    profile.write_text("partition: 017\naccount: 0123\n")
    settings = load_settings(profile)
    assert settings.sbatch_options()["partition"] == "017" and settings.account == "0123"
    material = tmp_path / "m.yaml"
    material.write_text(FJS1.read_text().replace("name: ", "name: 0o17 #", 1))
    assert load_material(material).name == "0o17"


# ---- study files, as typed -----------------------------------------------------------

STUDY = """\
name: t
material: materials/fjs1.yaml
target:
  gravity: {gravity}
wheel:
  mass: {mass}
  n_grousers: {n_grousers}
conditions:
  cases:
    - omega: {omega}
      theta_deg: {theta}
durations:
  sink: {sink}
  drive: 0.5
fidelity: tiny
seeds: {seeds}
methods:
  gsl: {{}}
"""
DEFAULTS = {"gravity": "moon", "mass": "3", "n_grousers": "24", "omega": "pi", "theta": "0", "sink": "0.2"}


@pytest.fixture
def study_text(tmp_path):
    (tmp_path / "materials").mkdir()
    shutil.copy(FJS1, tmp_path / "materials" / "fjs1.yaml")

    def write(name: str = "study.yaml", **values: str) -> Path:
        path = tmp_path / name
        path.write_text(STUDY.format(**{**DEFAULTS, "seeds": "[1]", **values}))
        return path

    return write


@pytest.mark.parametrize(
    "field, text, words",
    [
        ("mass", "017", ["wheel.mass", "octal (15)", "write 17"]),
        ("mass", "0x3", ["wheel.mass", "hexadecimal"]),
        ("mass", "1_0", ["wheel.mass", "write 10"]),
        ("mass", "'3'", ["wheel.mass", "without quotes"]),
        ("mass", "3 kg", ["wheel.mass", "a unit ('kg')"]),
        ("mass", "1,5", ["wheel.mass", "1.5 or 15"]),
        ("mass", "yes", ["wheel.mass", "a boolean"]),
        ("mass", "on", ["wheel.mass", "a boolean"]),
        ("mass", ".inf", ["wheel.mass", "finite"]),
        ("mass", ".nan", ["wheel.mass", "finite"]),
        ("mass", "1e400", ["wheel.mass", "beyond the largest"]),
        ("mass", "1e-400", ["wheel.mass", "below the smallest"]),
        ("mass", "\u0663", ["wheel.mass", "ASCII"]),
        ("sink", "1:30", ["durations.sink", "base 60"]),
        ("sink", "0.2 s", ["durations.sink", "a unit ('s')"]),
        ("n_grousers", "24.0", ["wheel.n_grousers", "(24)"]),
        ("n_grousers", "2.4e1", ["wheel.n_grousers", "valid integer"]),
        ("n_grousers", "030", ["wheel.n_grousers", "octal (24)"]),
        ("seeds", "[1.0]", ["seeds.0", "(1)"]),
        ("seeds", "[01]", ["seeds.0", "leading zero"]),
        ("seeds", "3.0", ["seeds", "(3)"]),
        ("seeds", "0x3", ["seeds", "hexadecimal"]),
        ("theta", "'5'", ["theta_deg", "without quotes"]),
        ("theta", "5 deg", ["theta_deg", "a unit ('deg')"]),
        ("omega", "'3'", ["omega", "without quotes"]),
        ("omega", "02 pi", ["omega", "leading zero"]),
        ("omega", "3_1 pi", ["omega", "'_'"]),
        ("omega", "1e999 pi", ["omega", "beyond the largest"]),
        ("omega", "\u0663 pi", ["omega", "ASCII"]),
        ("omega", "0x3", ["omega", "hexadecimal"]),
        ("gravity", "'1.62'", ["target.gravity", "without quotes"]),
        ("gravity", "1_0", ["target.gravity", "'_'"]),
        ("gravity", "pluto", ["target.gravity", "moon"]),
    ],
)
def test_a_study_number_written_two_ways_is_refused_naming_its_field(study_text, tmp_path, field, text, words):
    path = study_text(**{field: text})
    out = tmp_path / "out"
    assert_refused(invoke(["sweep", path, "--dry-run", "--output", out], out), str(path), *words)


@pytest.mark.parametrize(
    "field, text, attribute, value",
    [
        ("mass", "3e0", "wheel.mass", 3.0),
        ("mass", ".3e1", "wheel.mass", 3.0),
        ("mass", "+3.", "wheel.mass", 3.0),
        ("sink", "2e-1", "sink_time", 0.2),
        ("theta", "-0.0", "theta_deg", 0.0),
        ("omega", "2pi", "omega", 2 * math.pi),
        ("omega", "1.5 * pi / 3", "omega", 0.5 * math.pi),
        ("omega", "6.5", "omega", 6.5),
        ("gravity", "Moon", "gravity", 9.81 / 6),
        ("gravity", "1.62", "gravity", 1.62),
    ],
)
def test_a_study_number_written_one_way_is_planned_as_written(study_text, field, text, attribute, value):
    target = load_study(study_text(**{field: text})).cases[0].target
    assert operator.attrgetter(attribute)(target) == pytest.approx(value, rel=1e-15)


def test_negative_zero_is_the_run_of_zero(study_text):
    zero = load_study(study_text("a.yaml", theta="0"))
    negative = load_study(study_text("b.yaml", theta="-0.0"))
    keys = [[sweep.run_key(s, spec) for _, spec in s.runs()] for s in (zero, negative)]
    assert keys[0] == keys[1]
    assert all(math.copysign(1.0, c.target.theta_deg) == 1.0 for c in negative.cases)


@pytest.mark.parametrize(
    "drive, words",
    [
        ("{0x3: 1.0}", ["durations.drive", "hexadecimal"]),
        ("{'6.0': 1.0}", ["durations.drive", "without quotes"]),
        ("{pi: 1_0}", ["durations.drive", "'_'"]),
        ("{pi: 0.5, 3.14159265359: 1.0}", ["durations.drive", "same omega"]),
    ],
)
def test_a_drive_map_reads_its_omegas_and_times_by_the_rules(study_text, tmp_path, drive, words):
    path = study_text()
    path.write_text(path.read_text().replace("  drive: 0.5", f"  drive: {drive}"))
    out = tmp_path / "out"
    assert_refused(invoke(["sweep", path, "--dry-run", "--output", out], out), str(path), *words)


# ---- material files ------------------------------------------------------------------


def _material(tmp_path, old: str, new: str) -> Path:
    text = FJS1.read_text()
    assert old in text, old
    path = tmp_path / "m.yaml"
    path.write_text(text.replace(old, new, 1))
    return path


@pytest.mark.parametrize(
    "value, words",
    [
        ("2_890", ["grain_density.value", "'_'"]),
        ("'2890'", ["grain_density.value", "without quotes"]),
        ("2890 kg/m3", ["grain_density.value", "a unit"]),
        ("02890", ["grain_density.value", "leading zero"]),
        (".inf", ["grain_density.value", "finite"]),
        ("1e400", ["grain_density.value", "beyond the largest"]),
        ("true", ["grain_density.value", "a boolean"]),
    ],
)
def test_a_material_number_is_read_by_the_rules(tmp_path, value, words):
    raw = load_yaml(FJS1)["grain_density"]["value"]
    path = _material(tmp_path, f"value: {raw}", f"value: {value}")
    with pytest.raises(ConfigError) as err:
        load_material(path)
    for word in words:
        assert word in str(err.value), str(err.value)


def test_a_material_number_that_overflows_in_si_is_refused(tmp_path):
    raw = load_yaml(FJS1)["grain_density"]
    path = _material(tmp_path, f"value: {raw['value']}\n  unit: {raw['unit']}", "value: 1e306\n  unit: t/m3")
    with pytest.raises(ConfigError, match=r"grain_density\.value: must lie in"):
        load_material(path)


# ---- Slurm profiles ------------------------------------------------------------------


@pytest.mark.parametrize(
    "text, words",
    [
        ("ranks: 4.0", ["ranks", "(4)"]),
        ("ranks: 0x4", ["ranks", "hexadecimal"]),
        ("nodes: '1'", ["nodes", "without quotes"]),
        ("poll_s: .inf", ["poll_s", "finite"]),
        ("poll_s: 1_5", ["poll_s", "'_'"]),
        ("time: 1:30", ["time", "base 60 to YAML 1.1 (90)", 'time: "1:30"']),
        ("time: 4:00:00", ["time", "(14400)"]),
        ("time: 1.5", ["time", "valid integer"]),
        ("time: 017", ["time", "octal (15)"]),
        ("sbatch: ['--qos=a', '--qos=b']", ["sbatch", "--qos is given twice"]),
    ],
)
def test_a_slurm_profile_number_is_read_by_the_rules(tmp_path, text, words):
    profile = tmp_path / "site.yaml"
    profile.write_text(text + "\n")
    with pytest.raises(ConfigError) as err:
        load_settings(profile)
    for word in words:
        assert word in str(err.value), str(err.value)


@pytest.mark.parametrize(
    "text, minutes",
    [('time: "1:30"', 2), ("time: 04:00:00", 240), ("time: 90", 90), ("time: 090", 90), ("time: '017'", 17)],
)
def test_a_slurm_time_is_read_as_sbatch_reads_it(tmp_path, text, minutes):
    profile = tmp_path / "site.yaml"
    profile.write_text(text + "\n")
    assert load_settings(profile).time_min == minutes


# ---- measured CSVs -------------------------------------------------------------------


@pytest.mark.parametrize(
    "cell, words",
    [
        ('"1,5"', ["'1,5'", "decimal comma"]),
        ("1_0", ["write 10"]),
        ("nan", ["'nan' is not a finite number"]),
        ("-inf", ["not a finite number"]),
        ("1e400", ["beyond the largest"]),
        ("1e-400", ["below the smallest"]),
        ("0.5 mm", ["a unit ('mm')"]),
        ("017", ["leading zero"]),
        ("0x1", ["hexadecimal"]),
        ("\u0663", ["ASCII"]),
        ("", ["empty cell"]),
    ],
)
def test_a_measured_cell_is_read_by_the_rules(cell, words):
    text = f"t [s],h [mm]\n0,1\n0.1,{cell}\n0.2,3\n"
    with pytest.raises(ConfigError) as err:
        parse_measured(text, "test.csv")
    assert "test.csv: line 3, column 2 (h [mm])" in str(err.value), str(err.value)
    for word in words:
        assert word in str(err.value), str(err.value)


def test_a_measured_cell_written_one_way_is_read_as_written():
    test = parse_measured("t [s],h [mm]\n0,.5\n1e-1,5e-1\n0.2,-0.0\n", "test.csv")
    assert test.series["t"].tolist() == [0.0, 0.1, 0.2]
    assert test.series["h"].tolist() == [0.0005, 0.0005, 0.0]


# ---- benchmark plans and the machine file ---------------------------------------------


def _plan(tmp_path, old: str, new: str) -> Path:
    text = benchplan.plan_path("quick").read_text()
    assert old in text, old
    path = tmp_path / "plan.yaml"
    path.write_text(text.replace(old, new, 1))
    return path


def test_a_plan_number_is_read_by_the_rules(tmp_path):
    data = yaml.safe_load(benchplan.plan_path("quick").read_text())
    for section, text, words in [
        ("durations", "{sink: 1_0, drive: 1.5}", ["durations.sink", "'_'"]),
        ("spread", "{replicas: 2.0}", ["spread.replicas", "(2)"]),
        ("frozen", "{windows: [.nan]}", ["frozen.windows.0", "finite"]),
    ]:
        path = tmp_path / f"{section}.yaml"
        path.write_text(yaml.safe_dump({k: v for k, v in data.items() if k != section}) + f"{section}: {text}\n")
        with pytest.raises(ConfigError) as err:
            benchplan.load_plan(path)
        for word in words:
            assert word in str(err.value), str(err.value)


def test_a_plan_knob_value_is_read_by_the_rules(tmp_path):
    data = yaml.safe_load(benchplan.plan_path("quick").read_text())
    data["knobs"] = {"rayleigh_fraction": ["RAW"]}
    path = tmp_path / "plan.yaml"
    path.write_text(yaml.safe_dump(data).replace("RAW", "0x1"))
    with pytest.raises(ConfigError, match=r"knobs\.rayleigh_fraction: .*hexadecimal"):
        benchplan.load_plan(path)


def test_one_plan_condition_under_two_names_is_refused(tmp_path):
    data = yaml.safe_load(benchplan.plan_path("quick").read_text())
    first = dict(data["conditions"][0])
    data["conditions"].append({**first, "name": "again", "gravity": first["gravity"], "omega": first["omega"]})
    path = tmp_path / "plan.yaml"
    path.write_text(yaml.safe_dump(data))
    with pytest.raises(ConfigError, match=r"conditions\[\d+\]: 'again' is the condition"):
        benchplan.load_plan(path)


def test_the_machine_file_is_read_by_the_rules(tmp_path):
    shipped = ROOT / "studies" / "machines" / "reference.yaml"
    path = tmp_path / "machine.yaml"
    path.write_text(shipped.read_text().replace("psteps_per_cpu_s: 2.29e6", "psteps_per_cpu_s: 2_290_000"))
    with pytest.raises(ConfigError, match=r"psteps_per_cpu_s: .*write 2290000"):
        load_measured(path)


# ---- the command line ------------------------------------------------------------------


@pytest.mark.parametrize(
    "argv, words",
    [
        (["scale", "--omega", "nan"], ["--omega", "not a finite number"]),
        (["scale", "--alpha", "inf"], ["--alpha", "not a finite number"]),
        (["scale", "--mass", "1_000"], ["--mass", "write 1000"]),
        (["scale", "--diameter", "\u0663"], ["--diameter", "ASCII"]),
        (["scale", "--beta", "1,5"], ["--beta", "decimal comma"]),
        (["scale", "--theta", "5 deg"], ["--theta", "a unit"]),
        (["scale", "--gamma", "1e400"], ["--gamma", "beyond the largest"]),
        (["scale", "--gravity", "1_0"], ["gravity", "'_'"]),
        (["presets", "--sinkage", "nan"], ["--sinkage", "finite"]),
        (["sweep", "x.yaml", "--jobs", "1_0"], ["--jobs", "write 10"]),
        (["sweep", "x.yaml", "--jobs", "2.0"], ["--jobs", "whole number"]),
        (["sweep", "x.yaml", "--ranks", "1e0"], ["--ranks", "whole number"]),
        (["sweep", "x.yaml", "--timeout", "-inf"], ["--timeout", "finite"]),
        (["sweep", "x.yaml", "--cpus-per-rank", "0x2"], ["--cpus-per-rank", "hexadecimal"]),
        (["bench", "--jobs", "\uff12"], ["--jobs", "ASCII"]),
        (["golden", "--output", "g", "--jobs", "nan"], ["--jobs", "finite"]),
    ],
)
def test_a_numeric_option_is_read_by_the_rules(tmp_path, argv, words):
    assert_refused(invoke(argv), *words)


def test_predict_reads_its_text_options_by_the_rules(tmp_path):
    measured = tmp_path / "test.csv"
    measured.write_text("t,s\n0,0.1\n1,0.1\n2,0.1\n")
    out = tmp_path / "report"
    for options, words in [
        (["--omega", "1_0"], ["--omega", "'_'"]),
        (["--omega", "02 pi"], ["--omega", "leading zero"]),
        (["--omega", "pi", "--gravity", "0x9"], ["gravity", "hexadecimal"]),
        (["--omega", "pi", "--target", "nan"], ["gravity", "finite"]),
        (["--omega", "pi", "--grousers", "24.0"], ["--grousers", "whole number"]),
    ]:
        assert_refused(invoke(["predict", measured, "--out", out, "--no-plots", *options], out), *words)
    assert not out.exists()
    done = invoke(["predict", measured, "--out", out, "--no-plots", "--omega", "6.5", "--gravity", "9.81"])
    assert done.exit_code == 0, done.describe()


@pytest.mark.parametrize(
    "stresses, words",
    [("1_0,5,10", ["--stresses", "write 10"]), ("2,5,1e306", ["--stresses", "overflows"]), ("2,5,nan", ["finite"])],
)
def test_calibrate_stresses_are_read_by_the_rules(tmp_path, stresses, words):
    out = tmp_path / "cal"
    outcome = invoke(["calibrate", "--fidelity", "tiny", "--stresses", stresses, "--out", out], out, env={"PATH": ""})
    assert_refused(outcome, *words)


@pytest.mark.parametrize(
    "setting, words",
    [("youngs_modulus=1_000", ["--set", "youngs_modulus", "'_'"]), ("settle_time=.nan", ["settle_time", "finite"])],
)
def test_set_values_are_read_by_the_rules(tmp_path, setting, words):
    out = tmp_path / "cal"
    outcome = invoke(["calibrate", "--fidelity", "tiny", "--set", setting, "--out", out], out, env={"PATH": ""})
    assert_refused(outcome, *words)


# ---- finite as written, overflowing downstream ---------------------------------------------


def test_a_gravity_whose_settle_time_overflows_the_deck_is_refused(study_text, tmp_path):
    path = study_text(gravity="1e-300")
    path.write_text(path.read_text().replace("  gsl: {}", "  reduced_weight: {}"))
    out = tmp_path / "out"
    assert_refused(
        invoke(["sweep", path, "--dry-run", "--output", out], out),
        str(path),
        "the bed deck's",
        "beyond LIGGGHTS' integers",
        "settle time",
        "g = 1e-300",
    )


def test_a_time_step_that_makes_the_steps_overflow_is_refused(study_text, tmp_path):
    path = study_text()
    path.write_text(path.read_text().replace("fidelity: tiny", "fidelity: {preset: tiny, rayleigh_fraction: 1e-300}"))
    out = tmp_path / "out"
    assert_refused(
        invoke(["sweep", path, "--dry-run", "--output", out], out),
        str(path),
        "beyond LIGGGHTS' integers",
        "fidelity.rayleigh_fraction",
    )


@pytest.fixture
def weak_reference_material(tmp_path):
    """A material whose k_c, carried from a reference gravity of 1e-306 m/s2 to the Moon, is infinite."""
    source = ROOT / "studies" / "materials" / "fjs1-search-epsd2.yaml"
    text = source.read_text()
    old = "reference_gravity: {value: 9.81, unit: m/s2,"
    assert old in text
    path = tmp_path / "materials" / "weak.yaml"
    path.parent.mkdir(exist_ok=True)
    path.write_text(
        text.replace(old, "gravity_exponent: {value: 1, source: x}\n  reference_gravity: {value: 1e-306, unit: m/s2,")
    )
    return path


def test_a_cohesion_that_overflows_at_the_run_gravity_is_refused(study_text, tmp_path, weak_reference_material):
    path = study_text()
    path.write_text(path.read_text().replace("materials/fjs1.yaml", "materials/weak.yaml"))
    out = tmp_path / "out"
    assert_refused(
        invoke(["sweep", path, "--dry-run", "--output", out], out),
        str(path),
        "contact.cohesion",
        "not a finite number",
        "reference_gravity",
    )


def test_a_calibration_whose_cohesion_overflows_is_refused_before_its_folder(tmp_path, weak_reference_material):
    out = tmp_path / "cal"
    outcome = invoke(
        ["calibrate", "--material", weak_reference_material, "--fidelity", "tiny", "--out", out], out, env={"PATH": ""}
    )
    assert_refused(outcome, "weak.yaml", "contact.cohesion", "not a finite number")
    assert not out.exists()


def test_a_wheel_run_whose_steps_overflow_is_refused_before_a_bed_settles(tmp_path, no_solver):
    case, beds = tmp_path / "case", tmp_path / "beds"
    outcome = invoke(
        ["wheel-run", "--case", case, "--beds", beds, "--fidelity", "tiny", "--set", "rayleigh_fraction=1e-300"],
        tmp_path,
    )
    assert_refused(outcome, "wheel-run", "beyond LIGGGHTS' integers")


def test_a_benchmark_point_whose_steps_overflow_is_refused_before_its_folder(tmp_path, no_solver):
    from gslrun.analysis import bench
    from gslrun.io import shipped

    data = yaml.safe_load(benchplan.plan_path("quick").read_text())
    data["stability"]["dt_fractions"] = [1e-300]
    path = tmp_path / "plan.yaml"
    path.write_text(yaml.safe_dump(data))
    plan = benchplan.load_plan(path)
    out = tmp_path / "bench"
    with pytest.raises(ConfigError, match=r"benchmark point dt=1e-300 t_R .*beyond LIGGGHTS' integers"):
        bench.run_bench(load_material(shipped.material_path()), out, plan, sections=("stability",))
    assert not out.exists()


# ---- the shipped files ------------------------------------------------------------------


def test_every_shipped_material_plan_and_machine_file_is_read_by_the_rules():
    """(Every shipped study loads: tests/test_study.py. Their values and run keys, and these files'
    values, were compared before and after the rules came in: identical.)"""
    materials = sorted(ROOT.glob("studies/materials/*.yaml")) + sorted(ROOT.glob("docs/calibration/*/material.yaml"))
    for path in materials:
        load_material(path)
    for path in ROOT.glob("studies/benchmarks/plans/*.yaml"):
        benchplan.load_plan(path)
    load_measured(ROOT / "studies" / "machines" / "reference.yaml")
    assert len(materials) >= 3


def test_a_text_written_into_a_study_by_init_stays_text(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    outcome = invoke(["init", "017"])
    assert outcome.exit_code == 0, outcome.describe()
    assert load_study(tmp_path / "017" / "study.yaml").name == "017"


def test_a_refused_number_in_a_text_field_is_written_back_and_pickled_as_its_text(study_text):
    """The output folder's study.yaml is dumped from the file as read; a Slurm job gets it pickled."""
    import pickle

    from gslrun.batch import run_study

    path = study_text()
    path.write_text(path.read_text().replace("name: t", "name: 017"))
    study = load_study(path)
    assert study.name == "017" and isinstance(study.raw["name"], numbers.RefusedNumber)
    assert "name: '017'" in run_study.resolved_text(study)
    again = pickle.loads(pickle.dumps(study.raw["name"]))
    assert again == "017" and "octal (15)" in again.reason


@pytest.mark.parametrize(
    "old, new, words",
    [
        ("g 9.81 m/s2", "g 9,81 m/s2", ["its header", "g ... m/s2", "decimal comma"]),
        ("omega 7.6953 rad/s", "omega 7.6953e400 rad/s", ["omega ... rad/s", "beyond the largest"]),
        ("; 24 grousers", "; 24.0 grousers", ["the grousers", "(24)"]),
        ("M 3 kg", "M \u0663 kg", ["M ... kg", "ASCII"]),
    ],
)
def test_a_measured_files_stated_condition_is_read_by_the_rules(tmp_path, old, new, words):
    from gslrun.analysis import predict
    from gslrun.io.measured import read_measured

    text = (ROOT / "studies" / "examples" / "predict-example-earth.csv").read_text()
    assert old in text, old
    path = tmp_path / "earth.csv"
    path.write_text(text.replace(old, new, 1))
    with pytest.raises(ConfigError) as err:
        predict.stated_condition(read_measured(path))
    for word in [str(path), *words]:
        assert word in str(err.value), str(err.value)


@pytest.mark.parametrize("text, words", [("1_0", ["'_'"]), ("nan", ["finite"]), ("-1", ["positive"])])
def test_the_progress_interval_is_read_by_the_rules(write_study, tmp_path, monkeypatch, text, words):
    monkeypatch.setenv("GSLRUN_PROGRESS_S", text)
    out = tmp_path / "out"
    assert_refused(invoke(["sweep", write_study(), "--output", out], out), "GSLRUN_PROGRESS_S", *words)


# ---- flags: true or false, nothing a reader could take two ways ------------------------------

FLAG_WORDS = ["yes", "no", "on", "off", "Yes", "NO", "On", "OFF"]


@pytest.mark.parametrize("word", FLAG_WORDS)
def test_a_yaml_1_1_boolean_word_is_text_with_its_reason(word):
    """yes/no/on/off are booleans to YAML 1.1 and text to YAML 1.2: neither reading is taken."""
    value = parse_scalar(word)
    assert isinstance(value, numbers.RefusedFlag) and value == word
    with pytest.raises(numbers.NumberError, match="YAML 1.1"):
        numbers.flag_value(value)


@pytest.mark.parametrize(
    "text, value", [("true", True), ("True", True), ("TRUE", True), ("false", False), ("FALSE", False)]
)
def test_true_and_false_are_flags_in_every_case_yaml_reads_them(text, value):
    assert numbers.flag_value(parse_scalar(text)) is value


@pytest.mark.parametrize("word", [*FLAG_WORDS, "1", "0", "'true'", "y", "null"])
def test_a_study_flag_takes_true_or_false_only(study_text, tmp_path, word):
    path = study_text()
    path.write_text(path.read_text() + f"cohesion:\n  scales_with_gravity: {word}\n")
    out = tmp_path / "out"
    assert_refused(
        invoke(["sweep", path, "--dry-run", "--output", out], out), "cohesion.scales_with_gravity", "true or false"
    )


@pytest.mark.parametrize("word", ["yes", "off"])
def test_a_material_flag_takes_true_or_false_only(tmp_path, word):
    text = FJS1.read_text()
    assert "scales_with_gravity: true" in text
    path = tmp_path / "m.yaml"
    path.write_text(text.replace("scales_with_gravity: true", f"scales_with_gravity: {word}", 1))
    with pytest.raises(ConfigError, match=r"scales_with_gravity: expected true or false: .*YAML 1\.1"):
        load_material(path)


@pytest.mark.parametrize("word", ["on", "No"])
def test_a_fidelity_flag_in_a_study_or_a_set_takes_true_or_false_only(study_text, tmp_path, no_solver, word):
    path = study_text()
    path.write_text(path.read_text().replace("fidelity: tiny", f"fidelity:\n  preset: tiny\n  park_far_field: {word}"))
    out = tmp_path / "out"
    assert_refused(invoke(["sweep", path, "--dry-run", "--output", out], out), "park_far_field", "YAML 1.1")
    case = tmp_path / "case"
    outcome = invoke(
        [
            "wheel-run",
            "--case",
            case,
            "--beds",
            tmp_path / "beds",
            "--fidelity",
            "tiny",
            "--set",
            f"park_far_field={word}",
        ],
        case,
    )
    assert_refused(outcome, "--set", "park_far_field", "YAML 1.1")


def test_a_boolean_word_in_a_text_field_is_the_text_written(tmp_path):
    """A Slurm partition named 'on' is the partition "on" (YAML 1.1 made it True, and a text field refused it)."""
    profile = tmp_path / "p.yaml"
    profile.write_text("partition: on\naccount: yes\n")
    settings = load_settings(profile)
    assert (settings.partition, settings.account) == ("on", "yes")


def test_a_boolean_word_is_written_back_and_pickled_as_its_text():
    import pickle

    value = parse_scalar("off")
    assert yaml.safe_dump({"partition": value}) == "partition: 'off'\n"
    again = pickle.loads(pickle.dumps(value))
    assert isinstance(again, numbers.RefusedFlag) and again == "off"


@pytest.mark.parametrize("text", ["!!bool yes", "!!bool off", "!!bool On"])
def test_an_explicit_bool_tag_does_not_make_a_yaml_1_1_word_a_flag(text):
    """Found by Hypothesis (test_properties): ``!!bool yes`` went to PyYAML's bool constructor."""
    value = parse_scalar(text)
    assert isinstance(value, numbers.RefusedFlag)
    with pytest.raises(numbers.NumberError, match="YAML 1.1"):
        numbers.flag_value(value)
    assert parse_scalar("!!bool true") is True and parse_scalar("!!bool FALSE") is False
