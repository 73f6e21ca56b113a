"""Malformed inputs for `gslrun`, generated from a valid base by one mutation each.

Three families, as in issue 12: study files, material files and command-line
arguments. Each case writes its files into an empty folder and gives the
command to run there (``sweep <study> --dry-run`` for the files). Its
expectation is written down here, independently of the code under test:

- ``refuse``: a non-zero exit, a message naming the file (for file cases)
  and each of ``words`` (the field), no traceback, nothing written;
- ``valid``: a clean dry run (exit 0, no traceback, nothing written).

:func:`judge` says which of those held; ``tests/test_fuzz_inputs.py`` asserts
it for each case and ``scripts/fuzz_report.py`` prints the counts.
"""

from __future__ import annotations

import copy
import os
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

ROOT = Path(__file__).resolve().parent.parent
FJS1 = ROOT / "studies" / "materials" / "fjs1.yaml"
STUDY = "study.yaml"
MATERIAL = "materials/fjs1.yaml"

BASE_STUDY: dict[str, Any] = {
    "name": "fuzz",
    "material": MATERIAL,
    "wheel": {
        "diameter": 0.15,
        "width": 0.08,
        "n_grousers": 24,
        "grouser_height": 0.0085,
        "grouser_thickness": 0.002,
        "mass": 3.0,
    },
    "target": {"gravity": "moon"},
    "conditions": {"grid": {"omega": ["pi", "2 pi"], "theta_deg": [0, 10]}},
    "durations": {"sink": 0.2, "drive": 0.5, "output_interval": 0.01},
    "fidelity": "tiny",
    "seeds": [1],
    "methods": {"gsl": {"alpha": 6, "beta": 1, "gamma": 1}, "reduced_weight": {}, "equal_mass": {}},
}
NAN, INF = float("nan"), float("inf")
DROP = object()  # a mutation value: remove the key


@dataclass(frozen=True)
class Case:
    id: str
    family: str  # study, material, cli
    expect: str  # refuse, valid
    words: tuple[str, ...]  # what a refusal must name besides the file
    write: Callable[[Path], list[str]]  # writes the case's files into a folder, returns the argv
    names_file: str | None = None  # the file a refusal must name (relative to the folder)
    no_solver: bool = False  # run with an empty PATH: a wrong acceptance cannot start LIGGGHTS


# ---- writing files -----------------------------------------------------------------


def _set(data: dict, dotted: str, value: Any) -> dict:
    data = copy.deepcopy(data)
    *parents, last = dotted.split(".")
    node = data
    for part in parents:
        node = node.setdefault(part, {}) if isinstance(node, dict) else node[int(part)]
    if value is DROP:
        node.pop(last)
    elif isinstance(node, list):
        node[int(last)] = value
    else:
        node[last] = value
    return data


def _write_material(folder: Path, text: bytes | None = None) -> None:
    (folder / "materials").mkdir(parents=True, exist_ok=True)
    (folder / MATERIAL).write_bytes(text if text is not None else FJS1.read_bytes())


def _dump(data: dict) -> bytes:
    return yaml.safe_dump(data, sort_keys=False, allow_unicode=True).encode()


def _sweep(folder: Path, *extra: str) -> list[str]:
    return ["sweep", str(folder / STUDY), "--dry-run", *extra]


def study_case(
    id: str, expect: str, words: tuple[str, ...], data: dict | None = None, text: Callable[[bytes], bytes] | None = None
) -> Case:
    def write(folder: Path) -> list[str]:
        _write_material(folder)
        body = _dump(data if data is not None else BASE_STUDY)
        (folder / STUDY).write_bytes(text(body) if text else body)
        return _sweep(folder)

    return Case(id, "study", expect, words, write, STUDY)


def material_case(
    id: str, expect: str, words: tuple[str, ...], data: dict | None = None, text: Callable[[bytes], bytes] | None = None
) -> Case:
    def write(folder: Path) -> list[str]:
        body = _dump(data) if data is not None else FJS1.read_bytes()
        _write_material(folder, text(body) if text else body)
        (folder / STUDY).write_bytes(_dump(BASE_STUDY))
        return _sweep(folder)

    return Case(id, "material", expect, words, write, MATERIAL)


def cli_case(
    id: str, expect: str, words: tuple[str, ...], argv: Callable[[Path], list[str]], no_solver: bool = False
) -> Case:
    def write(folder: Path) -> list[str]:
        _write_material(folder)
        (folder / STUDY).write_bytes(_dump(BASE_STUDY))
        (folder / "taken.txt").write_text("a file, not a folder\n")
        return argv(folder)

    return Case(id, "cli", expect, words, write, no_solver=no_solver)


# ---- study files ---------------------------------------------------------------------

#: Values no positive, finite number field may take.
NOT_POSITIVE = {
    "nan": NAN,
    "inf": INF,
    "neg": -1.0,
    "zero": 0,
    "true": True,
    "text": "abc",
    "list": [1.0],
    "null": None,
}
POSITIVE_FIELDS = (
    "wheel.diameter",
    "wheel.width",
    "wheel.mass",
    "wheel.grouser_thickness",
    "durations.sink",
    "durations.drive",
    "durations.output_interval",
    "methods.gsl.alpha",
    "methods.gsl.beta",
    "methods.gsl.gamma",
    "target.gravity",
)
#: Fields where null is allowed: an Earth test, the fidelity's output interval.
NULL_ALLOWED = {"methods.gsl.alpha", "durations.output_interval"}


def study_cases() -> list[Case]:
    cases = []
    for field in POSITIVE_FIELDS:
        for tag, value in NOT_POSITIVE.items():
            if tag == "null" and field in NULL_ALLOWED:
                cases.append(study_case(f"{field}={tag}", "valid", (), _set(BASE_STUDY, field, value)))
            else:
                cases.append(study_case(f"{field}={tag}", "refuse", (field,), _set(BASE_STUDY, field, value)))
    refuse = [  # (id, field set, value, words)
        ("grouser_height=nan", "wheel.grouser_height", NAN, ("wheel.grouser_height",)),
        ("grouser_height=-1", "wheel.grouser_height", -0.001, ("wheel.grouser_height",)),
        ("grouser_height=taller than D", "wheel.grouser_height", 0.5, ("wheel.grouser_height",)),
        ("grouser_height=0 with grousers", "wheel.grouser_height", 0.0, ("grouser_height",)),
        ("n_grousers=300", "wheel.n_grousers", 300, ("wheel.n_grousers",)),
        ("n_grousers=-1", "wheel.n_grousers", -1, ("wheel.n_grousers",)),
        ("n_grousers=2.5", "wheel.n_grousers", 2.5, ("wheel.n_grousers",)),
        ("n_grousers=true", "wheel.n_grousers", True, ("wheel.n_grousers",)),
        ("n_grousers=1e30", "wheel.n_grousers", 1e30, ("wheel.n_grousers",)),
        ("mass=1e300", "wheel.mass", 1e300, ("wheel.mass",)),
        ("wheel=5", "wheel", 5, ("wheel",)),
        ("wheel.colour", "wheel.colour", "red", ("wheel.colour", "unknown key")),
        ("seed=-1", "seeds", [-1], ("seeds.0",)),
        ("seed=true", "seeds", [True], ("seeds.0",)),
        ("seed=1e30", "seeds", [1e30], ("seeds.0",)),
        ("seed=10**30", "seeds", [10**30], ("seeds.0",)),
        ("seed=2.5", "seeds", [2.5], ("seeds.0",)),
        ("seed='1'", "seeds", ["1"], ("seeds.0",)),
        ("seeds=[]", "seeds", [], ("seeds",)),
        ("seeds=[1,1]", "seeds", [1, 1], ("seeds",)),
        ("seeds=0", "seeds", 0, ("seeds",)),
        ("seeds=true", "seeds", True, ("seeds",)),
        ("seeds=2.5", "seeds", 2.5, ("seeds",)),
        ("seeds.precision=-1", "seeds", {"precision": -1, "max": 4}, ("seeds.precision",)),
        ("seeds.precision=nan", "seeds", {"precision": NAN, "max": 4}, ("seeds.precision",)),
        ("seeds.precision='0.01'", "seeds", {"precision": "0.01", "max": 4}, ("seeds.precision",)),
        ("seeds.max missing", "seeds", {"precision": 0.01}, ("seeds.max",)),
        ("seeds.max=2.5", "seeds", {"precision": 0.01, "max": 2.5}, ("seeds.max",)),
        ("seeds.max=1e30", "seeds", {"precision": 0.01, "max": 1e30}, ("seeds.max",)),
        ("seeds.min > max", "seeds", {"precision": 0.01, "max": 2, "min": 3}, ("seeds.min",)),
        ("seeds.colour", "seeds", {"precision": 0.01, "max": 2, "colour": 1}, ("seeds.colour", "unknown key")),
        ("name=..", "name", "..", ("name",)),
        ("name=.", "name", ".", ("name",)),
        ("name=a/b", "name", "a/b", ("name",)),
        ("name=../escape", "name", "../escape", ("name",)),
        ("name=/abs", "name", "/tmp/abs", ("name",)),
        ("name=300 chars", "name", "x" * 300, ("name",)),
        ("name=empty", "name", "", ("name",)),
        ("name=5", "name", 5, ("name",)),
        ("name missing", "name", DROP, ("name",)),
        ("omega=pi/0", "conditions.grid.omega", ["pi/0"], ("conditions.grid.omega.0",)),
        ("omega=1e999 pi", "conditions.grid.omega", ["1e999 pi"], ("conditions.grid.omega.0",)),
        ("omega=-pi", "conditions.grid.omega", ["-pi"], ("conditions.grid.omega.0",)),
        ("omega=0", "conditions.grid.omega", [0], ("conditions.grid.omega.0",)),
        ("omega=fast", "conditions.grid.omega", ["fast"], ("conditions.grid.omega.0",)),
        ("omega=true", "conditions.grid.omega", [True], ("conditions.grid.omega.0",)),
        ("omega=nan", "conditions.grid.omega", [NAN], ("conditions.grid.omega.0",)),
        ("omega=[]", "conditions.grid.omega", [], ("conditions.grid.omega",)),
        ("omega=[pi, pi]", "conditions.grid.omega", ["pi", "pi"], ("conditions",)),
        ("case omega=pi/0", "conditions", {"cases": [{"omega": "pi/0"}]}, ("conditions.cases.0.omega",)),
        ("case omega=1e999 pi", "conditions", {"cases": [{"omega": "1e999 pi"}]}, ("conditions.cases.0.omega",)),
        ("theta=90", "conditions.grid.theta_deg", [0, 90], ("conditions.grid.theta_deg.1",)),
        ("theta=70", "conditions.grid.theta_deg", [0, 70], ("conditions.grid.theta_deg.1",)),
        ("theta=-90", "conditions.grid.theta_deg", [-90], ("conditions.grid.theta_deg.0",)),
        ("theta=nan", "conditions.grid.theta_deg", [NAN], ("conditions.grid.theta_deg.0",)),
        ("theta=flat", "conditions.grid.theta_deg", ["flat"], ("conditions.grid.theta_deg.0",)),
        ("theta=true", "conditions.grid.theta_deg", [True], ("conditions.grid.theta_deg.0",)),
        ("conditions={}", "conditions", {}, ("conditions",)),
        ("conditions missing", "conditions", DROP, ("conditions",)),
        ("output_interval > drive", "durations.output_interval", 1.0, ("durations.output_interval",)),
        ("drive < fidelity interval", "durations", {"sink": 0.2, "drive": 0.005}, ("durations.drive",)),
        ("drive=1e6 s", "durations.drive", 1e6, ("durations.drive",)),
        ("gamma=10 (test wheel too big)", "methods.gsl.gamma", 10, ("methods.gsl",)),
        ("methods={}", "methods", {}, ("methods",)),
        ("methods.magic", "methods", {"magic": {}}, ("methods.magic",)),
        ("methods.gsl=5", "methods", {"gsl": 5}, ("methods.gsl",)),
        ("fidelity=ultra", "fidelity", "ultra", ("fidelity",)),
        ("fidelity=5", "fidelity", 5, ("fidelity",)),
        (
            "fidelity youngs_modulus=nan",
            "fidelity",
            {"preset": "tiny", "youngs_modulus": NAN},
            ("fidelity.youngs_modulus",),
        ),
        (
            "fidelity length_quantum=0",
            "fidelity",
            {"preset": "tiny", "length_quantum": 0},
            ("fidelity.length_quantum",),
        ),
        (
            "fidelity particle_radius=-1",
            "fidelity",
            {"preset": "tiny", "particle_radius": -1},
            ("fidelity.particle_radius",),
        ),
        (
            "fidelity particle_radius=1e-5",
            "fidelity",
            {"preset": "tiny", "particle_radius": 1e-5},
            ("particle_radius",),
        ),
        (
            "fidelity rayleigh_fraction=6",
            "fidelity",
            {"preset": "tiny", "rayleigh_fraction": 6},
            ("fidelity.rayleigh_fraction",),
        ),
        ("fidelity radius (unknown)", "fidelity", {"preset": "tiny", "radius": 0.01}, ("fidelity.radius",)),
        (
            "fidelity stiffness flag=1",
            "fidelity",
            {"preset": "tiny", "stiffness_scales_with_gravity": 1},
            ("fidelity.stiffness_scales_with_gravity",),
        ),
        ("fidelity max_bed_length=0.1", "fidelity", {"preset": "tiny", "max_bed_length": 0.1}, ("fidelity",)),
        ("material missing file", "material", "materials/none.yaml", ("material",)),
        ("material is a folder", "material", "materials", ("material",)),
        ("material=5", "material", 5, ("material",)),
        ("target=null", "target", None, ("target",)),
        ("target.gravity=pluto", "target.gravity", "pluto", ("target.gravity",)),
        ("unknown top key", "colour", "red", ("colour", "unknown key")),
        ("output=existing file", "output", "taken.txt", ("output",)),
    ]
    for id, field, value, words in refuse:
        data = _set(BASE_STUDY, field, value)
        case = study_case(id, "refuse", words, data)
        if id == "output=existing file":
            case = _with_file(case, "taken.txt")
        cases.append(case)
    text = [  # (id, transform of the valid file's bytes, words)
        ("duplicate top key", lambda b: b + b"name: other\n", ("duplicate key 'name'",)),
        (
            "duplicate nested key",
            lambda b: b.replace(b"  mass: 3.0\n", b"  mass: 3.0\n  mass: 30.0\n"),
            ("duplicate key 'mass'",),
        ),
        ("duplicate flow key", lambda b: b + b"extra: {a: 1, a: 2}\n", ("duplicate key 'a'",)),
        ("latin-1", lambda b: b + "# vitesse de la roue: \u00e9lev\u00e9e\n".encode("latin-1"), ("UTF-8",)),
        ("utf-16", lambda b: b.decode().encode("utf-16"), ("UTF-8",)),
        ("empty file", lambda b: b"", ("mapping",)),
        ("top-level list", lambda b: b"- a\n- b\n", ("mapping",)),
        ("top-level scalar", lambda b: b"just words\n", ("mapping",)),
        ("unclosed bracket", lambda b: b + b"seeds: [1, 2\n", ("not valid YAML",)),
        ("tab indentation", lambda b: b.replace(b"  mass: 3.0", b"\tmass: 3.0"), ("not valid YAML",)),
        ("impossible date", lambda b: b.replace(b"  sink: 0.2", b"  sink: 2001-02-30"), ("not valid YAML",)),
        ("python tag", lambda b: b + b"x: !!python/object/apply:os.system [ls]\n", ("not valid YAML",)),
        ("nested 5000 deep", lambda b: b + b"x: " + b"[" * 5000 + b"]" * 5000 + b"\n", ("nested more than",)),
        ("recursive alias", lambda b: b.replace(b"seeds:\n- 1\n", b"seeds: &s [*s]\n"), ("seeds",)),
        ("NUL bytes", lambda b: b + b"\x00\x00\n", (STUDY,)),
    ]
    cases += [study_case(id, "refuse", words, text=fn) for id, fn, words in text]
    valid = [  # mutations that leave a valid study
        ("no target (moon)", "target", DROP),
        ("target.gravity=1.62", "target.gravity", 1.62),
        ("target.gravity=Mars", "target.gravity", "Mars"),
        ("omega=2*pi", "conditions.grid.omega", ["2*pi"]),
        ("omega=3.0", "conditions.grid.omega", [3.0]),
        ("theta=45 (beyond repose: a warning)", "conditions.grid.theta_deg", [45]),
        ("seeds=[1,2,3]", "seeds", [1, 2, 3]),
        ("seeds=5 (seeds 1 .. 5)", "seeds", 5),
        ("seeds={precision, max}", "seeds", {"precision": 0.01, "max": 6}),
        ("n_grousers=0", "wheel", {"n_grousers": 0, "grouser_height": 0.0}),
        ("fidelity mapping", "fidelity", {"preset": "tiny", "freeze_beyond": None}),
        ("no output_interval", "durations.output_interval", DROP),
        ("methods.gsl={}", "methods", {"gsl": {}}),
    ]
    cases += [study_case(id, "valid", (), _set(BASE_STUDY, field, value)) for id, field, value in valid]
    cases += [
        study_case("CRLF line ends", "valid", (), text=lambda b: b.replace(b"\n", b"\r\n")),
        study_case("UTF-8 BOM", "valid", (), text=lambda b: b"\xef\xbb\xbf" + b),
    ]
    return cases


def _with_file(case: Case, name: str) -> Case:
    def write(folder: Path) -> list[str]:
        (folder / name).write_text("a file, not a folder\n")
        return case.write(folder)

    return Case(case.id, case.family, case.expect, case.words, write, case.names_file)


# ---- material files ---------------------------------------------------------------


def material_cases() -> list[Case]:
    base = yaml.safe_load(FJS1.read_text())
    refuse = [  # (id, field, value, words)
        ("grain_density=nan", "grain_density.value", NAN),
        ("grain_density=inf", "grain_density.value", INF),
        ("grain_density=-1", "grain_density.value", -1.0),
        ("grain_density=0", "grain_density.value", 0),
        ("grain_density=true", "grain_density.value", True),
        ("grain_density=text", "grain_density.value", "dense"),
        ("grain_density=2.89 read as kg/m3", "grain_density.value", 2.89),
        ("grain_density unit=furlongs", "grain_density.unit", "furlongs"),
        ("grain_density 2890 g/cm3", "grain_density.unit", "g/cm3"),
        ("poisson_ratio=0.5", "poisson_ratio.value", 0.5),
        ("poisson_ratio=-0.1", "poisson_ratio.value", -0.1),
        ("poisson_ratio unit=kg/m3", "poisson_ratio.unit", "kg/m3"),
        ("restitution=0", "soil_soil.restitution.value", 0),
        ("restitution=1.5", "soil_soil.restitution.value", 1.5),
        ("sliding_friction=-0.1", "soil_soil.sliding_friction.value", -0.1),
        ("wall sliding_friction=1e9", "soil_wall.sliding_friction.value", 1e9),
        ("wall rolling_friction=nan", "soil_wall.rolling_friction.value", NAN),
        ("cohesion=-1", "cohesion.energy_density.value", -1),
        ("cohesion=inf", "cohesion.energy_density.value", INF),
        ("wall cohesion=-5", "cohesion.wall_energy_density.value", -5),
        ("cohesion unit=psi", "cohesion.energy_density.unit", "psi"),
        ("reference_gravity=0", "cohesion.reference_gravity.value", 0),
        ("reference_gravity=true", "cohesion.reference_gravity.value", True),
        ("scales_with_gravity=yes", "cohesion.scales_with_gravity", "yes"),
        ("rolling_model=magic", "rolling_model.value", "magic"),
        ("source empty", "grain_density.source", ""),
        ("source missing", "poisson_ratio.source", DROP),
        ("unknown key", "colour", "red"),
        ("name missing", "name", DROP),
        ("target friction_angle=95", "targets.friction_angle.value", 95),
        ("target cohesion unit=psi", "targets.cohesion.unit", "psi"),
        ("unknown target", "targets.angle_of_repose", {"value": 35, "source": "lab"}),
        ("min_bulk_density above grain", "targets.min_bulk_density.value", 3000),
        ("search_bounds reversed", "search_bounds.sliding_friction", [1.0, 0.2]),
        ("search_bounds nan", "search_bounds.rolling_friction", [0.0, NAN]),
        ("search_bounds unknown", "search_bounds.youngs_modulus", [1e6, 1e7]),
    ]
    named = {"grain_density 2890 g/cm3": "grain_density.value"}  # converted, then out of range
    cases = [
        material_case(id, "refuse", (named.get(id, field),), _set(base, field, value)) for id, field, value in refuse
    ]
    text = [
        (
            "material latin-1",
            lambda b: b.replace(b"FJS-1", "FJS-1 (simulant \u00e9tudi\u00e9)".encode("latin-1"), 1),
            ("UTF-8",),
        ),
        ("material duplicate key", lambda b: b + b"name: other\n", ("duplicate key 'name'",)),
        ("material empty", lambda b: b"", ("mapping",)),
    ]
    cases += [material_case(id, "refuse", words, text=fn) for id, fn, words in text]
    valid = [
        ("grain_density 2.89 g/cm3", "grain_density", {"value": 2.89, "unit": "g/cm3", "source": "lab"}),
        ("target cohesion 1 kPa", "targets.cohesion", {"value": 1.0, "unit": "kPa", "source": "lab"}),
        ("unit kg/m^3", "grain_density.unit", "kg/m^3"),
        ("no unit (SI)", "grain_density.unit", DROP),
    ]
    cases += [material_case(id, "valid", (), _set(base, field, value)) for id, field, value in valid]
    return cases


# ---- command-line arguments --------------------------------------------------------


def cli_cases() -> list[Case]:
    def sweep(*extra: str):
        return lambda folder: _sweep(folder, *extra)

    refuse = [
        ("--jobs -1", sweep("--jobs", "-1"), ("--jobs",)),
        ("--jobs 1e9", sweep("--jobs", "1e9"), ("--jobs",)),
        ("--jobs 100000", sweep("--jobs", "100000"), ("--jobs",)),
        ("--jobs many", sweep("--jobs", "many"), ("--jobs",)),
        ("--ranks 0", sweep("--ranks", "0"), ("--ranks",)),
        ("--ranks -3", sweep("--ranks", "-3"), ("--ranks",)),
        ("--ranks 1.5", sweep("--ranks", "1.5"), ("--ranks",)),
        ("--timeout 0", sweep("--timeout", "0"), ("--timeout",)),
        ("--timeout -5", sweep("--timeout", "-5"), ("--timeout",)),
        ("--timeout nan", sweep("--timeout", "nan"), ("--timeout",)),
        ("--timeout inf", sweep("--timeout", "inf"), ("--timeout",)),
        ("--timeout soon", sweep("--timeout", "soon"), ("--timeout",)),
        ("--output existing file", lambda f: _sweep(f, "--output", str(f / "taken.txt")), ("--output",)),
        ("--output under a file", lambda f: _sweep(f, "--output", str(f / "taken.txt" / "sub")), ("--output",)),
        ("--frobnicate", sweep("--frobnicate"), ("--frobnicate",)),
        ("study file missing", lambda f: ["sweep", str(f / "none.yaml"), "--dry-run"], ("none.yaml",)),
        ("study file is a folder", lambda f: ["sweep", str(f / "materials"), "--dry-run"], ("materials",)),
        ("sweep without a study", lambda f: ["sweep"], ("STUDY_FILE",)),
        ("scale --mass -2", lambda f: ["scale", "--mass", "-2"], ("mass",)),
        ("scale --omega nan", lambda f: ["scale", "--omega", "nan"], ("omega",)),
        ("scale --theta 90", lambda f: ["scale", "--theta", "90"], ("theta",)),
        ("scale --gravity pluto", lambda f: ["scale", "--gravity", "pluto"], ("gravity",)),
        ("scale --alpha 0", lambda f: ["scale", "--alpha", "0"], ("alpha",)),
        ("scale --gamma inf", lambda f: ["scale", "--gamma", "inf"], ("gamma",)),
        ("scale --diameter 0", lambda f: ["scale", "--diameter", "0"], ("diameter",)),
        (
            "compare --output existing file",
            lambda f: ["compare", str(f / STUDY), "--output", str(f / "taken.txt")],
            ("--output",),
        ),
        ("compare missing study", lambda f: ["compare", str(f / "none.yaml")], ("none.yaml",)),
        ("bench --jobs 0", lambda f: ["bench", "--jobs", "0"], ("--jobs",)),
        ("unknown command", lambda f: ["frobnicate"], ("frobnicate",)),
    ]
    cases = [cli_case(id, "refuse", words, argv) for id, argv, words in refuse]

    def calibrate(*extra: str):  # run without a solver on PATH: these must stop before one starts
        return lambda f: [
            "calibrate",
            "--material",
            str(f / MATERIAL),
            "--fidelity",
            "tiny",
            "--out",
            str(f / "cal"),
            *extra,
        ]

    cases += [
        cli_case(id, "refuse", words, argv, no_solver=True)
        for id, argv, words in [
            ("calibrate --timeout 0", calibrate("--timeout", "0"), ("--timeout",)),
            ("calibrate --timeout nan", calibrate("--timeout", "nan"), ("--timeout",)),
            ("calibrate --stresses nan,5,10", calibrate("--stresses", "nan,5,10"), ("--stresses",)),
            ("calibrate --stresses 2,5", calibrate("--stresses", "2,5"), ("normal stresses",)),
            ("calibrate --jobs 0", calibrate("--jobs", "0"), ("--jobs",)),
            ("calibrate --budget 2", calibrate("--budget", "2"), ("--budget",)),
            (
                "calibrate --out existing file",
                lambda f: calibrate()(f)[:-2] + ["--out", str(f / "taken.txt")],
                ("--out",),
            ),
        ]
    ]
    valid = [
        ("--jobs 0 (one per core)", sweep("--jobs", "0")),
        ("--jobs 2 --ranks 2", sweep("--jobs", "2", "--ranks", "2")),
        ("--timeout 60", sweep("--timeout", "60")),
        ("--output a new folder", lambda f: _sweep(f, "--output", str(f / "new" / "out"))),
    ]
    cases += [cli_case(id, "valid", (), argv) for id, argv in valid]
    return cases


def fresh_cases() -> list[Case]:
    """Issue 36's kept-back check: fresh inputs of the same classes (flags spelled as YAML 1.1
    booleans, output folders a link to nothing or a name too long, options beyond the study's
    ranges, an integer option no one means)."""
    cases = []
    for word in ("yes", "no", "on", "Off", "1"):
        cases.append(
            study_case(
                f"cohesion.scales_with_gravity: {word}",
                "refuse",
                ("cohesion.scales_with_gravity", "true or false"),
                text=lambda b, w=word: b + f"cohesion:\n  scales_with_gravity: {w}\n".encode(),
            )
        )
        cases.append(
            study_case(
                f"fidelity.park_far_field: {word}",
                "refuse",
                ("park_far_field", "true or false"),
                text=lambda b, w=word: b.replace(
                    b"fidelity: tiny", f"fidelity:\n  preset: tiny\n  park_far_field: {w}".encode()
                ),
            )
        )
        cases.append(
            material_case(
                f"material scales_with_gravity: {word}",
                "refuse",
                ("scales_with_gravity", "true or false"),
                text=lambda b, w=word: b.replace(b"scales_with_gravity: true", f"scales_with_gravity: {w}".encode(), 1),
            )
        )
    for word in ("true", "False"):
        cases.append(
            study_case(
                f"fidelity.park_far_field: {word} (valid)",
                "valid",
                (),
                text=lambda b, w=word: b.replace(
                    b"fidelity: tiny", f"fidelity:\n  preset: tiny\n  park_far_field: {w}".encode()
                ),
            )
        )

    def dangling(folder: Path) -> list[str]:
        (folder / "link").symlink_to(folder / "nowhere")
        return _sweep(folder, "--output", str(folder / "link"))

    refuse = [
        ("--output a link to nothing", dangling, ("--output", "does not exist")),
        ("--output a 300-character name", lambda f: _sweep(f, "--output", str(f / ("o" * 300))), ("--output",)),
        ("--output /dev/null", lambda f: _sweep(f, "--output", "/dev/null"), ("--output",)),
        ("scale --gamma 1e-320", lambda f: ["scale", "--gamma", "1e-320"], ("--gamma",)),
        ("scale --gravity 1e-320", lambda f: ["scale", "--gravity", "1e-320"], ("--gravity",)),
        ("scale --omega '1e300 pi'", lambda f: ["scale", "--omega", "1e300 pi"], ("--omega",)),
        ("scale --mass 1e308 --beta 100", lambda f: ["scale", "--mass", "1e308", "--beta", "100"], ("--mass",)),
        ("predict --out a file", lambda f: ["predict", str(f / STUDY), "--out", str(f / "taken.txt")], ("--out",)),
    ]
    cases += [cli_case(id, "refuse", words, argv) for id, argv, words in refuse]

    def wheel_run(*extra: str):
        return lambda f: [
            "wheel-run",
            "--case",
            str(f / "case"),
            "--beds",
            str(f / "beds"),
            "--fidelity",
            "tiny",
            *extra,
        ]

    cases += [
        cli_case(id, "refuse", words, argv, no_solver=True)
        for id, argv, words in [
            ("wheel-run --interval 1e-300", wheel_run("--interval", "1e-300"), ("--interval", "time step")),
            ("wheel-run --interval 10", wheel_run("--interval", "10"), ("--interval", "longer than the drive")),
            (
                "wheel-run --case a file",
                lambda f: wheel_run()(f)[:1] + ["--case", str(f / "taken.txt")] + wheel_run()(f)[3:],
                ("--case",),
            ),
            ("wheel-run --set park_far_field=on", wheel_run("--set", "park_far_field=on"), ("park_far_field",)),
            (
                "calibrate --budget 10**23",
                lambda f: ["calibrate", "--budget", "1" + "0" * 23, "--out", str(f / "cal")],
                ("--budget",),
            ),
        ]
    ]
    return cases


def all_cases() -> list[Case]:
    return study_cases() + material_cases() + cli_cases() + fresh_cases()


# ---- running and judging ------------------------------------------------------------

VERDICTS = ("ok", "traceback", "wrong acceptance", "wrong refusal", "field not named", "file written")


def run(case: Case, folder: Path):
    """Write the case into ``folder`` (empty), run it there; return (verdict, outcome)."""
    from cli_checks import invoke

    folder.mkdir(parents=True, exist_ok=True)
    argv = case.write(folder)
    before = _files(folder)
    cwd = os.getcwd()
    os.chdir(folder)  # the default output folder runs/<name> lands here
    env = {"PATH": str(folder / "no-solver")} if case.no_solver else None
    try:
        outcome = invoke(argv, env=env)
    finally:
        os.chdir(cwd)
    written = sorted(_files(folder) - before)
    return judge(case, outcome, folder, written), outcome, written


def judge(case: Case, outcome, folder: Path, written: list[str]) -> str:
    if outcome.traceback:
        return "traceback"
    if written:
        return "file written"
    if case.expect == "valid":
        return "ok" if outcome.exit_code == 0 and "runs (" in outcome.output else "wrong refusal"
    if outcome.exit_code == 0:
        return "wrong acceptance"
    if case.names_file:
        where = folder / case.names_file
        if str(where) not in outcome.output and str(where.resolve()) not in outcome.output:
            return "field not named"
    text = outcome.output.lower()
    return "ok" if all(word.lower() in text for word in case.words) else "field not named"


def _files(folder: Path) -> set[str]:
    return {str(p.relative_to(folder)) for p in folder.rglob("*")}


def counts(results) -> dict[str, int]:
    found = dict.fromkeys(VERDICTS, 0)
    for verdict in results:
        found[verdict] += 1
    return found
