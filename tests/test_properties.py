"""Issue 36, item 7: the input suite grows itself (Hypothesis).

Study files, Slurm profiles, measured CSVs and material files are generated
from a valid base by mutating one field with values drawn from everything a
person (or an adversary) might write. For each, one property: the input is
refused with a ConfigError that names the field, or it is taken and the plan
holds exactly what the input says. No solver. The last three properties type a
number's spelling into the file, the CSV cell or the option as a person would
(not as a YAML dumper would quote it) and hold gslrun to the grammar of
docs/reference/numbers.md, written here apart from gslrun/io/numbers.py.

Examples per property: ``HYPOTHESIS_PROFILE=test`` (the default, for `make
test`) or ``reliability`` (`make reliability`, a larger budget). A failure
Hypothesis finds is kept below as an ``@example``: a regular test from then on.
"""

from __future__ import annotations

import csv
import json
import math
import operator
import os
import re
import shutil
import tempfile
from pathlib import Path

import pytest
import yaml

hypothesis = pytest.importorskip("hypothesis")
from cli_checks import invoke  # noqa: E402
from conftest import FJS1  # noqa: E402
from hypothesis import HealthCheck, example, given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

from gslrun.batch.cluster import load_settings, time_minutes  # noqa: E402
from gslrun.errors import ConfigError  # noqa: E402
from gslrun.io import units  # noqa: E402
from gslrun.io.measured import parse_measured, read_measured  # noqa: E402
from gslrun.io.yamlio import load_yaml  # noqa: E402
from gslrun.model.materials import load_material  # noqa: E402
from gslrun.plan.study import load_study  # noqa: E402

settings.register_profile(
    "test", max_examples=40, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow]
)
settings.register_profile("reliability", max_examples=400, deadline=None, suppress_health_check=[HealthCheck.too_slow])
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "test"))

# ---- values a person might write for a number -----------------------------------

NUMBERS = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.floats(min_value=-10, max_value=10),
    st.floats(min_value=0, max_value=1),
    st.integers(min_value=-(10**30), max_value=10**30),
    st.integers(min_value=-5, max_value=5),
    st.booleans(),
    st.none(),
    st.sampled_from(
        ["3", "1e3", "0x10", "1_000", "nan", ".inf", "", " ", "1,5", "2e7", "pi", "3 m"]
        + ["017", "1:30", "-0.0", ".5", "1e400", "1e-400", "0b101", "yes", "on", "\u0663", "1 000", "0.4 s"]
    ),
    st.just(-0.0),
    st.text(max_size=8),
    st.lists(st.floats(min_value=0, max_value=1), max_size=2),
)


def _is_number(value) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def _workdir() -> Path:
    folder = Path(tempfile.mkdtemp(prefix="gslrun-prop-"))
    (folder / "materials").mkdir()
    shutil.copy(FJS1, folder / "materials" / "fjs1.yaml")
    return folder


BASE_STUDY = {
    "name": "t",
    "material": "materials/fjs1.yaml",
    "target": {"gravity": "moon"},
    "conditions": {"cases": [{"omega": "pi", "theta_deg": 0}]},
    "durations": {"sink": 0.2, "drive": 0.5},
    "fidelity": "tiny",
    "methods": {"gsl": {}},
}

#: study field -> the RunSpec attribute (dotted) of the target that must carry it when taken
STUDY_NUMBERS = {
    "wheel.mass": "wheel.mass",
    "wheel.diameter": "wheel.diameter",
    "wheel.width": "wheel.width",
    "wheel.grouser_height": "wheel.grouser_height",
    "wheel.grouser_thickness": "wheel.grouser_thickness",
    "wheel.n_grousers": "wheel.n_grousers",
    "durations.sink": "sink_time",
    "durations.drive": "drive_time",
    "durations.output_interval": "output_interval",
    "target.gravity": "gravity",
    "conditions.cases.0.theta_deg": "theta_deg",
    "conditions.cases.0.omega": "omega",
    "launch.slip": "launch_slip",
}


#: fields the GSL test scales (so a value may be refused for the test it makes)
SCALED = {
    "wheel.mass",
    "wheel.diameter",
    "wheel.width",
    "durations.sink",
    "durations.drive",
    "durations.output_interval",
    "target.gravity",
    "conditions.cases.0.omega",
}
#: fields whose null means "the default" (the fidelity's output interval)
NULL_IS_DEFAULT = {"durations.output_interval"}


def _set(data: dict, field: str, value) -> dict:
    data = yaml.safe_load(yaml.safe_dump(data))  # a deep copy
    node = data
    parts = field.split(".")
    for part in parts[:-1]:
        node = node[int(part)] if part.isdigit() else node.setdefault(part, {})
    node[int(parts[-1]) if parts[-1].isdigit() else parts[-1]] = value
    return data


def _get(data: dict, field: str):
    for part in field.split("."):
        data = data[int(part)] if part.isdigit() else data[part]
    return data


def _load_study(data: dict, field: str | None = None):
    """The study ``data`` plans, and the value of ``field`` as the written file says it
    (PyYAML writes the string '1e3' unquoted, which gslrun's reader takes for a number)."""
    folder = _workdir()
    try:
        path = folder / "study.yaml"
        path.write_text(yaml.safe_dump(data))
        written = _get(load_yaml(path), field) if field else None
        return load_study(path), written
    finally:
        shutil.rmtree(folder)


@given(field=st.sampled_from(sorted(STUDY_NUMBERS)), value=NUMBERS)
@example(field="wheel.mass", value=True)
@example(field="durations.sink", value="3")
@example(field="conditions.cases.0.omega", value=1e308)
@example(field="durations.output_interval", value=None)
@example(field="conditions.cases.0.omega", value="3")
@example(field="conditions.cases.0.omega", value="3_1")
@example(field="conditions.cases.0.omega", value="\u0663")
@example(field="wheel.mass", value="1e3")
@example(field="conditions.cases.0.omega", value=409)
@example(field="target.gravity", value=2.225073858507e-311)  # found by Hypothesis: the Earth test's alpha was inf
@example(field="target.gravity", value=0.001953125)  # found by Hypothesis: the test's interval below a step
def test_a_study_number_is_refused_by_name_or_planned_as_written(field, value):
    try:
        study, value = _load_study(_set(BASE_STUDY, field, value), field)
    except ConfigError as err:
        named = [field, field.rsplit(".", 1)[0]]
        if field in SCALED:  # a value the GSL test scales beyond the scene: the method is named
            named.append("methods.gsl: the test's")
        assert any(n in str(err) for n in named), str(err)
        return
    target = study.cases[0].target
    if value is None and field in NULL_IS_DEFAULT:
        assert target.output_interval == study.fidelity.output_interval
        return
    if field.endswith("omega") and isinstance(value, str):  # text is a multiple of pi ("2 pi"), never a number
        assert value.isascii() and "_" not in value and "pi" in value, f"omega {value!r} taken"
        return
    assert _is_number(value), f"{field}: {value!r} is not a number, yet it was taken"
    got = operator.attrgetter(STUDY_NUMBERS[field])(target)
    assert got == value
    assert math.copysign(1.0, got) == 1.0 or value != 0  # -0.0 is 0.0
    for spec in (target, *study.cases[0].tests.values()):  # and nothing downstream overflowed
        numbers = [*vars(spec).values(), *vars(spec.wheel).values()]
        assert all(math.isfinite(v) for v in numbers if _is_number(v))


# ---- omega spellings and drive maps ----------------------------------------------


@st.composite
def omega_spelling(draw):
    """(text or number, the omega it denotes)."""
    k = draw(st.integers(min_value=1, max_value=9))
    d = draw(st.integers(min_value=1, max_value=4))
    form = draw(st.sampled_from(["{k}pi", "{k} pi", "{k}*pi", "{k} * pi / {d}", "pi/{d}", "number"]))
    if form == "number":
        return k * math.pi / d, k * math.pi / d
    text = form.format(k=k, d=d)
    value = (k if "{k}" in form else 1) * math.pi / (d if "{d}" in form else 1)
    return text, value


@given(a=omega_spelling(), b=omega_spelling())
@example(a=("pi", math.pi), b=(math.pi, math.pi))
@example(a=("2pi", 2 * math.pi), b=("2*pi", 2 * math.pi))
def test_a_drive_map_holds_one_time_per_omega_or_is_refused(a, b):
    (key_a, omega_a), (key_b, omega_b) = a, b
    omegas = sorted({omega_a, omega_b})
    data = _set(BASE_STUDY, "conditions", {"grid": {"omega": [key_a, key_b], "theta_deg": [0]}})
    data["durations"]["drive"] = {key_a: 0.5, key_b: 1.0} if key_a != key_b else {key_a: 0.5}
    try:
        study, _ = _load_study(data)
    except ConfigError as err:
        # refused only when the two are one omega, and then by name
        assert math.isclose(omega_a, omega_b, rel_tol=1e-9), str(err)
        assert "durations.drive" in str(err) or "conditions" in str(err), str(err)
        return
    assert not math.isclose(omega_a, omega_b, rel_tol=1e-9)
    planned = {round(c.target.omega, 9): c.target.drive_time for c in study.cases}
    assert planned == {round(omega_a, 9): 0.5, round(omega_b, 9): 1.0}
    assert len(omegas) == 2


# ---- Slurm profiles ---------------------------------------------------------------

SLURM_NAME = re.compile(r"[A-Za-z0-9_][A-Za-z0-9_.-]*")


@given(
    field=st.sampled_from(["partition", "account"]),
    value=st.one_of(st.text(max_size=12), st.from_regex(SLURM_NAME, fullmatch=True), NUMBERS),
)
@example(field="partition", value="a\n#SBATCH --account=x")
@example(field="account", value="")
@example(field="account", value=None)
@example(field="partition", value=float("inf"))  # found by Hypothesis: `.inf` was taken as the partition ".inf"
@example(field="account", value=float("nan"))
def test_a_slurm_name_is_refused_by_name_or_reaches_sbatch_unchanged(tmp_path_factory, field, value):
    profile = tmp_path_factory.mktemp("p") / "site.yaml"
    profile.write_text(yaml.safe_dump({field: value}))
    try:
        settings_ = load_settings(profile)
    except ConfigError as err:
        assert f"{field}:" in str(err), str(err)
        return
    if value is None:  # null: not given, left to the site
        assert field not in settings_.sbatch_options()
        return
    assert isinstance(value, str), f"{field}: {value!r} taken"
    names = value.split(",") if field == "partition" else [value]
    assert all(SLURM_NAME.fullmatch(n) for n in names), f"{field}: {value!r} taken"
    assert settings_.sbatch_options()[field] == value


@given(
    fields=st.lists(st.integers(min_value=0, max_value=120), min_size=1, max_size=3),
    days=st.one_of(st.none(), st.integers(min_value=0, max_value=30)),
)
def test_a_time_limit_is_read_as_sbatch_reads_it_or_refused(fields, days):
    text = ":".join(str(f) for f in fields)
    if days is not None:
        text = f"{days}-{text}"
    limits = [24, 60, 60] if days is not None else [None, 60, 60]
    valid = all(limit is None or f < limit for f, limit in zip(fields, limits))
    if days is None and len(fields) == 1:  # MM
        seconds = fields[0] * 60
    elif days is None and len(fields) == 2:  # MM:SS
        seconds = fields[0] * 60 + fields[1]
    elif days is None:  # HH:MM:SS
        seconds = (fields[0] * 60 + fields[1]) * 60 + fields[2]
    else:
        h, m, s = (fields + [0, 0])[:3]
        seconds = ((days * 24 + h) * 60 + m) * 60 + s
    minutes = -(-seconds // 60)
    valid = valid and 1 <= minutes <= 365 * 24 * 60
    try:
        got = time_minutes(text)
    except ValueError:
        assert not valid, text
        return
    assert valid and got == minutes, text


# ---- measured CSVs ----------------------------------------------------------------

UNITS = {"h": ["m", "cm", "mm"], "P": ["W", "mW", "kW"], "V": ["m/s", "cm/s", "mm/s"], "s": ["1", "%"]}


@given(
    column=st.sampled_from(sorted(UNITS)),
    data=st.data(),
    values=st.lists(
        st.one_of(st.floats(allow_nan=True, allow_infinity=True), st.floats(min_value=-1e3, max_value=1e3)),
        min_size=2,
        max_size=6,
    ),
)
@example(column="P", data=None, values=[1e306, 1.0])
def test_a_measured_csv_is_refused_by_line_or_read_as_written_in_si(tmp_path_factory, column, data, values):
    unit = data.draw(st.sampled_from(UNITS[column])) if data is not None else "kW"
    lines = [f"t,{column} [{unit}]"] + [f"{i * 0.1!r},{v!r}" for i, v in enumerate(values)]
    path = tmp_path_factory.mktemp("m") / "test.csv"
    path.write_text("\n".join(lines) + "\n")
    quantity = {"h": "length", "P": "power", "V": "velocity", "s": "ratio"}[column]
    factor = units.to_si(1.0, unit, quantity)[0]
    try:
        test = read_measured(path)
    except ConfigError as err:
        assert "line" in str(err) and str(path) in str(err), str(err)
        assert not all(math.isfinite(v) and math.isfinite(v * factor) for v in values), str(err)
        return
    got = test.series[column].tolist()
    assert got == pytest.approx([v * factor for v in values], rel=1e-12)
    assert all(math.isfinite(v) for v in got)


# ---- material files ---------------------------------------------------------------

MATERIAL_NUMBERS = [
    "grain_density.value",
    "poisson_ratio.value",
    "soil_soil.sliding_friction.value",
    "soil_soil.restitution.value",
    "soil_wall.sliding_friction.value",
]


@given(field=st.sampled_from(MATERIAL_NUMBERS), value=NUMBERS)
@example(field="grain_density.value", value=float("nan"))
def test_a_material_number_is_refused_by_name_or_taken_as_written(tmp_path_factory, field, value):
    data = yaml.safe_load(FJS1.read_text())
    node = data
    parts = field.split(".")
    for part in parts[:-1]:
        if part not in node:
            pytest.skip(f"the shipped material has no {field}")
        node = node[part]
    node[parts[-1]] = value
    path = tmp_path_factory.mktemp("mat") / "m.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    try:
        material = load_material(path)
    except ConfigError as err:
        assert field.rsplit(".", 1)[0] in str(err), str(err)
        return
    assert _is_number(value), f"{field}: {value!r} taken"
    obj = material
    for part in parts[:-1]:
        obj = getattr(obj, part)
    assert obj == value  # in SI: these fields are written in their SI unit in fjs1.yaml


# ---- numbers as typed: the spelling itself, not a dumper's quoting of it ---------------------

#: The documented grammar (docs/reference/numbers.md), written here apart from gslrun.io.numbers:
#: ASCII decimal, no leading zero, an optional point and exponent.
_GRAMMAR = re.compile(r"[-+]?(?:(?:0|[1-9][0-9]*)(?:\.[0-9]*)?|\.[0-9]+)(?:[eE][-+]?[0-9]+)?")

SPELLINGS = st.one_of(
    st.from_regex(r"\A[-+]?[0-9]{0,4}(\.[0-9]{0,3})?([eE][-+]?[0-9]{1,3})?\Z"),
    st.text(alphabet="0123456789+-._:,eExob", min_size=1, max_size=8),
    st.sampled_from(
        ["nan", ".nan", "inf", "-.inf", "Infinity", "1e400", "1e-400", "-0", "-0.0", "\u0663", "\uff13"]
        + ["1 000", "0.4 s", "yes", "on", "true", "~", "017", "0x10", "0o17", "1:30", "1_000", "'3'", '"2.5"']
    ),
    st.floats(allow_nan=False, allow_infinity=False).map(repr),
    st.integers(min_value=-(10**25), max_value=10**25).map(str),
)


def _as_written(text: str, real: bool = True):
    """What the grammar says ``text`` is: an int (a count), a float (a real; never -0.0), or None
    (refused). An integer where a real is expected must be exactly a float."""
    s = text.strip()
    if len(s) > 100 or not _GRAMMAR.fullmatch(s):
        return None
    if not any(c in s for c in ".eE"):
        if not real:
            return int(s)
        return float(int(s)) + 0.0 if float(int(s)) == int(s) else None
    value = float(s)
    mantissa = re.split("[eE]", s)[0]
    if math.isinf(value) or (value == 0 and re.search("[1-9]", mantissa)):
        return None
    return value + 0.0


#: study field (as typed in the file) -> (the RunSpec attribute, a count?)
TYPED_FIELDS = {
    "mass": ("wheel.mass", False),
    "sink": ("sink_time", False),
    "theta_deg": ("theta_deg", False),
    "slip": ("launch_slip", False),
    "n_grousers": ("wheel.n_grousers", True),
}
TYPED_STUDY = """\
name: t
material: materials/fjs1.yaml
wheel:
  mass: {mass}
  n_grousers: {n_grousers}
conditions:
  cases:
    - omega: pi
      theta_deg: {theta_deg}
durations:
  sink: {sink}
  drive: 0.5
launch:
  slip: {slip}
fidelity: tiny
methods:
  gsl: {{}}
"""
TYPED_DEFAULTS = {"mass": "3", "sink": "0.2", "theta_deg": "0", "slip": "1", "n_grousers": "24"}
TYPED_NAMES = {"mass": "wheel.mass", "sink": "durations.sink", "n_grousers": "wheel.n_grousers", "slip": "launch.slip"}


@given(field=st.sampled_from(sorted(TYPED_FIELDS)), text=SPELLINGS)
@example(field="mass", text="017")
@example(field="mass", text="1e-400")
@example(field="theta_deg", text="-0.0")
@example(field="n_grousers", text="24.0")
@example(field="sink", text="1:30")
def test_a_number_as_typed_is_read_as_the_grammar_says_or_refused_by_name(field, text):
    folder = _workdir()
    try:
        path = folder / "study.yaml"
        path.write_text(TYPED_STUDY.format(**{**TYPED_DEFAULTS, field: text}))
        attribute, is_count = TYPED_FIELDS[field]
        written = _as_written(text, real=not is_count)
        try:
            study = load_study(path)
        except ConfigError as err:
            message = str(err)
            if "not valid YAML" in message:  # not a scalar at all (',5', '1: 2' ...)
                return
            named = TYPED_NAMES.get(field, field)
            assert named in message or "methods.gsl: the test's" in message or "wheel" in message, message
            return
        assert written is not None, f"{field}: {text!r} taken, the grammar refuses it"
        assert not (is_count and not isinstance(written, int)), f"{field}: {text!r} taken as a count"
        got = operator.attrgetter(attribute)(study.cases[0].target)
        assert got == written and type(got) is (int if is_count else float), (text, got)
        assert math.copysign(1.0, got) == 1.0 or got != 0, (text, got)
    finally:
        shutil.rmtree(folder)


@given(cell=SPELLINGS)
@example(cell="-1E-321")  # found by Hypothesis: nonzero in mm, -0.0 once in m
@example(cell="1,5")
@example(cell="-0.0")
def test_a_measured_cell_is_read_as_the_grammar_says_or_refused_by_line(cell):
    row = f"0.1,{cell}"
    text = f"t [s],h [mm]\n0,1\n{row}\n0.2,1\n"
    try:
        cells = next(csv.reader([row]))  # CSV's own quoting ("2.5" is the cell 2.5)
    except csv.Error:
        cells = []
    written = _as_written(cells[1].strip()) if len(cells) == 2 else None
    if written is not None and written != 0 and written * 1e-3 == 0:  # nonzero as written, 0 in SI: refused
        written = None
    try:
        test = parse_measured(text, "test.csv")
    except ConfigError as err:
        assert "test.csv: line 3" in str(err), str(err)
        assert written is None, (cell, str(err))
        return
    assert written is not None, f"{cell!r} taken, the grammar refuses it"
    got = test.series["h"].iloc[1]
    assert got == written * 1e-3 and (got != 0 or math.copysign(1.0, got) == 1.0), (cell, got)


#: the study file's wheel mass range (kg), which scale's --mass follows (issue 36 item 5)
MASS_RANGE = (0.0, 1e5)


@given(text=SPELLINGS)
@example(text="nan")
@example(text="1_000")
@example(text="1000000")  # beyond the study's 1e5 kg: refused since scale takes the study's ranges
def test_a_command_line_number_is_read_as_the_grammar_says_or_refused_by_name(text):
    outcome = invoke(["scale", "--json", f"--mass={text}"])
    written = _as_written(text)
    if outcome.exit_code != 0:
        assert not outcome.traceback and "mass" in outcome.output, outcome.describe()
        assert written is None or not MASS_RANGE[0] < written <= MASS_RANGE[1], outcome.describe()
        return
    assert written is not None, f"--mass {text!r} taken, the grammar refuses it"
    assert json.loads(outcome.output)["target"]["mass"] == written


# ---- flags, job-script strings and measured lines (issue 36's kept-back check) -----------------
# The oracles are written here apart from gslrun: YAML 1.2's core booleans are the only flags;
# a character some reader takes as a line break or does not show is never let into a job script
# or a measured row; a measured file has one row per newline.

_FLAG_TRUE, _FLAG_FALSE = {"true", "True", "TRUE"}, {"false", "False", "FALSE"}
_YAML11_WORDS = ["yes", "no", "on", "off", "y", "n"]
FLAG_SPELLINGS = st.one_of(
    st.sampled_from(sorted(_FLAG_TRUE | _FLAG_FALSE)),
    st.sampled_from(_YAML11_WORDS).flatmap(lambda w: st.sampled_from([w, w.title(), w.upper()])),
    st.sampled_from(["1", "0", "~", "null", "'true'", '"false"', "tRUE", "[true]", "{}", "1.0", "!!bool yes"]),
    st.text(alphabet="tfyesnoTFYESNO", min_size=1, max_size=5),
)
FLAG_FIELDS = {
    "study": "cohesion.scales_with_gravity",
    "fidelity": "fidelity.park_far_field",
    "material": "cohesion.scales_with_gravity",
}


def _flag_taken(kind: str, folder: Path, text: str) -> bool:
    """Write the flag as typed into a study, its fidelity or its material; the value planned."""
    (folder / "materials").mkdir(exist_ok=True)
    material = FJS1.read_text()
    if kind == "material":
        assert "scales_with_gravity: true" in material
        material = material.replace("scales_with_gravity: true", f"scales_with_gravity: {text}", 1)
    (folder / "materials" / "fjs1.yaml").write_text(material)
    study = yaml.safe_dump(BASE_STUDY)
    if kind == "study":
        study += f"cohesion:\n  scales_with_gravity: {text}\n"
    if kind == "fidelity":
        study = study.replace("fidelity: tiny", f"fidelity:\n  preset: tiny\n  park_far_field: {text}")
    (folder / "study.yaml").write_text(study)
    loaded = load_study(folder / "study.yaml", folder / "out")
    if kind == "fidelity":
        return loaded.fidelity.park_far_field
    if kind == "study":
        return loaded.material.cohesion_scales_with_gravity
    return load_material(folder / "materials" / "fjs1.yaml").cohesion_scales_with_gravity


@given(kind=st.sampled_from(sorted(FLAG_FIELDS)), text=FLAG_SPELLINGS)
@example(kind="material", text="yes")
@example(kind="fidelity", text="Off")
@example(kind="study", text="on")
@example(kind="fidelity", text="!!bool yes")  # found by Hypothesis: the explicit tag took YAML 1.1's words
@example(kind="material", text="!!bool off")
def test_a_flag_is_true_or_false_as_every_yaml_reads_it_or_refused_by_name(tmp_path_factory, kind, text):
    folder = tmp_path_factory.mktemp("flag")
    try:
        taken = _flag_taken(kind, folder, text)
    except ConfigError as err:
        assert FLAG_FIELDS[kind] in str(err), str(err)
        assert text not in _FLAG_TRUE | _FLAG_FALSE, f"{text!r} refused: {err}"
        return
    if kind == "material" and text in _FLAG_FALSE:  # the material's own flag
        assert taken is False
        return
    assert text in _FLAG_TRUE | _FLAG_FALSE, f"{text!r} taken as {taken!r}"
    assert taken is (text in _FLAG_TRUE)


#: what no job-script line and no measured row may hold (unicodedata categories)
_HIDDEN_OR_BREAKING = ("Cc", "Cf", "Zl", "Zp", "Cs", "Co", "Cn")


def _bad_character(text: str, allowed: str = "") -> bool:
    import unicodedata

    return any(c not in allowed and unicodedata.category(c) in _HIDDEN_OR_BREAKING for c in text)


@given(field=st.sampled_from(["setup", "python", "job folder"]), text=st.text(min_size=1, max_size=16))
@example(field="setup", text="echo a\u2028b")
@example(field="job folder", text="a\x85b")
@example(field="python", text="python3\u202e")
def test_a_job_script_string_is_refused_by_name_or_holds_no_hidden_or_breaking_character(tmp_path_factory, field, text):
    from gslrun.batch.cluster import check_job_folder

    try:
        if field == "job folder":
            check_job_folder(Path("/tmp") / text.replace("/", "_").replace("\x00", "_"), "output")
            written = text
        else:
            profile = tmp_path_factory.mktemp("p") / "site.yaml"
            profile.write_text(yaml.safe_dump({field: [text] if field == "setup" else text}))
            taken = load_settings(profile)
            written = taken.setup[0] if field == "setup" else taken.python
            assert written == text
    except ConfigError as err:
        assert ("output" if field == "job folder" else field) in str(err), str(err)
        return
    assert not _bad_character(written.replace("/", "_").replace("\x00", "_")), f"{field}: {text!r} taken"


@given(
    char=st.characters(blacklist_characters="\n\r", blacklist_categories=("Cs",)),  # a surrogate is no UTF-8
    at=st.integers(min_value=0, max_value=7),
)
@example(char="\u2028", at=3)
@example(char="\x0c", at=3)
@example(char="\x85", at=3)
@example(char="#", at=0)  # a line that starts with '#' is a comment (the format says so): one row less
def test_a_measured_file_has_one_row_per_line_or_is_refused_by_line(tmp_path_factory, char, at):
    row = "0.5,0.2"
    path = tmp_path_factory.mktemp("m") / "m.csv"
    path.write_text("t,s\n0,0.1\n" + row[:at] + char + row[at:] + "\n1,0.3\n", encoding="utf-8")
    try:
        measured = read_measured(path)
    except ConfigError as err:
        assert "line 3" in str(err), str(err)
        return
    comment = (row[:at] + char + row[at:]).strip().startswith("#")
    assert len(measured.series) == (2 if comment else 3), f"{char!r}: {len(measured.series)} rows from 3 lines"
    assert not _bad_character(char, allowed="\t"), f"{char!r} taken in a row"
