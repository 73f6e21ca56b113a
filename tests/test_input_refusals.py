"""Issue 12, inputs: each defect found by hand, as a test.

Every bad input is refused before any solver starts, naming the file, the
field and what is wrong, with no traceback and nothing written; inputs that
are valid (a study without ``target:``) run clean.
"""

import time
from pathlib import Path

import pytest
import yaml
from cli_checks import assert_clean_dry_run, assert_refused, invoke
from conftest import FJS1

from gslrun.errors import ConfigError
from gslrun.model.materials import load_material
from gslrun.plan.study import load_study


@pytest.fixture
def out(tmp_path):
    return tmp_path / "out"


def dry(path, out, *extra):
    return invoke(["sweep", path, "--dry-run", "--output", out, *extra], out)


# ---- tracebacks at dry-run ----------------------------------------------------


@pytest.mark.parametrize(
    "conditions, field",
    [
        ({"grid": {"omega": ["pi/0"]}}, "conditions.grid.omega.0"),
        ({"cases": [{"omega": "pi/0"}]}, "conditions.cases.0.omega"),
        ({"grid": {"omega": ["1e999 pi"]}}, "conditions.grid.omega.0"),
        ({"cases": [{"omega": "1e999 pi"}]}, "conditions.cases.0.omega"),
    ],
)
def test_omega_that_divides_by_zero_or_overflows_is_named(write_study, out, conditions, field):
    path = write_study({"conditions": conditions})
    assert_refused(dry(path, out), str(path), field)


def test_nan_fidelity_field_is_named(write_study, out):
    path = write_study({"fidelity": {"preset": "tiny", "youngs_modulus": float("nan")}})
    assert_refused(dry(path, out), str(path), "fidelity.youngs_modulus", "finite")


def test_latin1_study_and_material_are_named(write_study, tmp_path, out):
    path = write_study()
    path.write_bytes(path.read_bytes() + "# caf\u00e9\n".encode("latin-1"))
    assert_refused(dry(path, out), str(path), "UTF-8", "line")
    material = tmp_path / "materials" / "fjs1.yaml"
    material.write_bytes(material.read_bytes().replace(b"FJS-1", "FJS-1 caf\u00e9".encode("latin-1"), 1))
    assert_refused(dry(write_study(), out), "fjs1.yaml", "UTF-8")


def test_study_without_target_is_lunar(write_study, out):
    path = write_study(drop=("target",))
    assert_clean_dry_run(dry(path, out))
    assert load_study(path).target_gravity == pytest.approx(9.81 / 6)


# ---- failures that came at run time are refused while the study loads ---------


@pytest.mark.parametrize(
    "seeds, words",
    [
        ([-1], "greater than or equal to 0"),
        ([True], "valid integer"),
        ([1e30], "valid integer"),
        ([10**30], "less than or equal to"),
        ([1.5], "valid integer"),
    ],
)
def test_seeds_are_bounded_integers(write_study, out, seeds, words):
    path = write_study({"seeds": seeds})
    start = time.perf_counter()
    assert_refused(dry(path, out), str(path), "seeds.0", words)
    assert time.perf_counter() - start < 10  # 1e30 hung in seed_primes


def test_zero_length_quantum_is_named(write_study, out):
    path = write_study({"fidelity": {"preset": "tiny", "length_quantum": 0}})
    assert_refused(dry(path, out), str(path), "fidelity.length_quantum")


@pytest.mark.parametrize("name", ["x" * 300, "..", ".", "a/b", "../up", "/abs", ".hidden", "a\\b", ""])
def test_names_that_escape_or_break_the_output_folder_are_refused(write_study, tmp_path, name, monkeypatch):
    monkeypatch.chdir(tmp_path)  # the default output is runs/<name> here
    path = write_study({"name": name})
    before = sorted(p.name for p in tmp_path.iterdir())
    assert_refused(invoke(["sweep", path, "--dry-run"]), str(path), "name")
    assert sorted(p.name for p in tmp_path.iterdir()) == before


def test_output_that_is_a_file_is_refused(write_study, tmp_path):
    taken = tmp_path / "taken.txt"
    taken.write_text("mine\n")
    outcome = invoke(["sweep", write_study(), "--dry-run", "--output", taken])
    assert outcome.exit_code != 0 and not outcome.traceback, outcome.describe()
    assert "--output" in outcome.output and "not a folder" in outcome.output
    under = invoke(["sweep", write_study(), "--dry-run", "--output", taken / "sub"])
    assert under.exit_code != 0 and not under.traceback and "--output" in under.output, under.describe()
    assert taken.read_text() == "mine\n"


@pytest.mark.parametrize(
    "wheel, field",
    [
        ({"n_grousers": 300}, "wheel.n_grousers"),
        ({"grouser_height": 0.5}, "wheel.grouser_height"),
        ({"n_grousers": 24.0}, "wheel.n_grousers"),
    ],
)
def test_geometry_is_checked_while_the_study_loads(write_study, out, wheel, field):
    path = write_study({"wheel": wheel})
    assert_refused(dry(path, out), str(path), field)


def test_geometry_raises_config_error():
    from gslrun.model.geometry import WheelGeometry

    with pytest.raises(ConfigError, match="n_grousers"):
        WheelGeometry(n_grousers=300)


# ---- accepted when it should be refused ----------------------------------------


def test_duplicate_keys_are_refused(write_study, out):
    path = write_study()
    path.write_text(path.read_text() + "name: other\n")
    assert_refused(dry(path, out), str(path), "duplicate key 'name'")


def test_duplicate_keys_in_a_flow_mapping_are_refused(write_study, out):
    path = write_study()
    path.write_text(path.read_text() + "wheel: {mass: 3.0, mass: 30.0}\n")
    assert_refused(dry(path, out), str(path), "duplicate key 'mass'")


@pytest.mark.parametrize(
    "where, value",
    [
        ("wheel.mass", True),
        ("durations.drive", True),
        ("target.gravity", True),
        ("methods.gsl.alpha", True),
        ("wheel.mass", "3.0"),
    ],
)
def test_booleans_and_quoted_numbers_are_not_numbers(write_study, out, where, value):
    data = {"wheel": {}, "durations": {"sink": 0.2, "drive": 0.5}, "target": {}, "methods": {"gsl": {}}}
    section, key, *rest = where.split(".")
    node = data[section]
    if rest:
        node = node.setdefault(key, {})
        key = rest[0]
    node[key] = value
    path = write_study(data)
    assert_refused(dry(path, out), str(path), where)


@pytest.mark.parametrize("theta", [70, 90, -90, 1e9])
def test_impossible_slopes_are_refused(write_study, out, theta):
    path = write_study({"conditions": {"grid": {"omega": ["pi"], "theta_deg": [0, theta]}}})
    assert_refused(dry(path, out), str(path), "conditions.grid.theta_deg.1")


def test_slope_beyond_repose_is_a_warning(write_study, out):
    path = write_study({"conditions": {"cases": [{"omega": "pi", "theta_deg": 45}]}})
    outcome = dry(path, out)
    assert_clean_dry_run(outcome)
    assert "warning" in outcome.output and "repose" in outcome.output and "+45" in outcome.output
    assert load_study(path).warnings


@pytest.mark.parametrize(
    "durations, field",
    [
        ({"sink": 0.2, "drive": 0.5, "output_interval": 1.0}, "durations.output_interval"),
        ({"sink": 0.2, "drive": 0.005}, "durations.drive"),  # tiny's interval is 0.01 s
    ],
)
def test_output_interval_longer_than_the_drive_is_refused(write_study, out, durations, field):
    path = write_study({"durations": durations})
    assert_refused(dry(path, out), str(path), field)


@pytest.mark.parametrize(
    "option",
    [
        ["--jobs", "-1"],
        ["--ranks", "0"],
        ["--ranks", "-3"],
        ["--timeout", "0"],
        ["--timeout", "-5"],
        ["--timeout", "nan"],
        ["--timeout", "inf"],
        ["--jobs", "1e9"],
    ],
)
def test_bad_numeric_options_are_refused(write_study, out, option):
    assert_refused(dry(write_study(), out, *option), option[0])


def _material(tmp_path, change) -> "Path":
    data = yaml.safe_load(FJS1.read_text())
    change(data)
    path = tmp_path / "mat.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def test_material_units_are_converted_or_refused(tmp_path):
    def grams(d):
        d["grain_density"] = {"value": 2.89, "unit": "g/cm3", "source": "lab"}

    assert load_material(_material(tmp_path, grams)).grain_density == pytest.approx(2890)

    def furlongs(d):
        d["grain_density"]["unit"] = "furlongs"

    with pytest.raises(ConfigError, match=r"grain_density\.unit: unit 'furlongs'"):
        load_material(_material(tmp_path, furlongs))

    def wrong_quantity(d):
        d["soil_soil"]["sliding_friction"]["unit"] = "kg/m3"

    with pytest.raises(ConfigError, match=r"soil_soil\.sliding_friction\.unit"):
        load_material(_material(tmp_path, wrong_quantity))

    def kilopascal(d):
        d["targets"]["cohesion"] = {"value": 1.0, "unit": "kPa", "source": "lab"}

    assert load_material(_material(tmp_path, kilopascal)).targets["cohesion"].value == pytest.approx(1000)


@pytest.mark.parametrize(
    "change, field",
    [
        (lambda d: d["cohesion"]["wall_energy_density"].update(value=-5), "cohesion.wall_energy_density.value"),
        (lambda d: d["soil_wall"]["sliding_friction"].update(value=1e9), "soil_wall.sliding_friction.value"),
        (lambda d: d["grain_density"].update(value=2.89), "grain_density.value"),  # g/cm3 written as kg/m3
        (lambda d: d["targets"]["friction_angle"].update(value=95), "targets.friction_angle.value"),
        (lambda d: d["cohesion"].update(scales_with_gravity="yes"), "cohesion.scales_with_gravity"),
        (lambda d: d["grain_density"].update(value=True), "grain_density.value"),
        (lambda d: d["search_bounds"].update(sliding_friction=[0.2, float("nan")]), "search_bounds.sliding_friction"),
    ],
)
def test_every_material_number_is_range_checked(tmp_path, change, field):
    with pytest.raises(ConfigError, match=field.replace(".", r"\.")):
        load_material(_material(tmp_path, change))


# ---- the solver, the compare command ---------------------------------------------


def test_missing_solver_is_reported_once_before_any_run(write_study, out, monkeypatch, tmp_path):
    empty = tmp_path / "bin"
    empty.mkdir()
    monkeypatch.setenv("PATH", str(empty))
    outcome = invoke(["sweep", write_study(), "--output", out, "--jobs", "2"], out)
    assert outcome.exit_code == 3, outcome.describe()
    assert outcome.output.count("not found on PATH") == 1, outcome.describe()
    assert not outcome.traceback and not outcome.wrote


def test_compare_takes_the_sweeps_output_folder(write_study, tmp_path):
    elsewhere = tmp_path / "elsewhere"
    outcome = invoke(["compare", write_study(), "--output", elsewhere])
    assert outcome.exit_code == 2 and not outcome.traceback, outcome.describe()
    assert f"no finished runs under {elsewhere}" in outcome.output, outcome.describe()


@pytest.mark.parametrize(
    "command",
    [
        lambda out: ["calibrate", "--material", FJS1, "--fidelity", "tiny", "--out", out],
        lambda out: ["bench", "--quick", "--out", out],
    ],
    ids=["calibrate", "bench"],
)
def test_missing_solver_stops_calibrate_and_bench_before_anything(command, out, monkeypatch, tmp_path):
    empty = tmp_path / "bin"
    empty.mkdir()
    monkeypatch.setenv("PATH", str(empty))
    outcome = invoke(command(out), out)
    assert outcome.exit_code == 3, outcome.describe()
    assert outcome.output.count("not found on PATH") == 1 and not outcome.traceback
    assert not out.exists()


def test_calibrate_refuses_more_than_one_rank_and_says_why(tmp_path):
    out = tmp_path / "cal"
    result = invoke(["calibrate", "--material", FJS1, "--fidelity", "tiny", "--ranks", "2", "--out", out], out)
    assert_refused(result, "--ranks 2", "insert/pack", "--jobs")
    assert not out.exists()
