"""gslrun installed like any Python CLI: a built wheel, a fresh venv outside the
checkout, and the commands run from a folder that is neither.

The wheel is built from a copy of the checkout (as `pip install <checkout>`
would, without a stale build/ of the checkout's own), offline: no build
isolation (the project's venv has setuptools) and no dependencies (the fresh
venv sees the project venv's packages through a .pth file, after gslrun
itself is installed, so pip cannot mistake the editable install for it).
"""

import ast
import email
import os
import shutil
import subprocess
import sys
import sysconfig
import tomllib
import zipfile
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parent.parent
NOT_SOURCE = shutil.ignore_patterns(
    ".git", ".venv", "runs", "build", "dist", "*.egg-info", "__pycache__", ".pytest_cache", "tests"
)
#: the one place the version is written (pyproject.toml reads it)
VERSION = ast.literal_eval(
    next(
        line.split("=", 1)[1].strip()
        for line in (ROOT / "gslrun" / "__init__.py").read_text().splitlines()
        if line.startswith("__version__")
    )
)


@pytest.fixture(scope="module")
def wheel(tmp_path_factory) -> Path:
    work = tmp_path_factory.mktemp("wheel")
    source = work / "source"
    shutil.copytree(ROOT, source, ignore=NOT_SOURCE)
    subprocess.run(
        [
            sys.executable,
            "-m",
            "pip",
            "wheel",
            "--no-deps",
            "--no-build-isolation",
            "--no-index",
            "-q",
            "-w",
            str(work / "dist"),
            str(source),
        ],
        check=True,
        capture_output=True,
        text=True,
        timeout=300,
    )
    (found,) = (work / "dist").glob("gslrun-*.whl")
    return found


def test_the_wheel_carries_every_module_template_study_and_material(wheel):
    names = set(zipfile.ZipFile(wheel).namelist())
    expected = {f"gslrun/{p.relative_to(ROOT / 'gslrun')}" for p in (ROOT / "gslrun").rglob("*.py")}
    expected |= {f"gslrun/templates/{p.name}" for p in (ROOT / "templates").glob("*.j2")}
    expected |= {
        f"gslrun/studies/{p.relative_to(ROOT / 'studies')}"
        for pattern in ("*.yaml", "*.csv")
        for p in (ROOT / "studies").rglob(pattern)
    }
    assert {
        "gslrun/templates/doctor_probe.j2",
        "gslrun/studies/materials/fjs1.yaml",
        "gslrun/studies/quick.yaml",
        "gslrun/studies/examples/predict-example-earth.csv",
    } <= expected
    # every tracked page (a checkout may also hold ignored, generated reports under docs/)
    tracked = subprocess.run(["git", "ls-files", "docs/*.md"], cwd=ROOT, capture_output=True, text=True, check=True)
    expected |= {f"gslrun/{name}" for name in tracked.stdout.split()}
    assert {
        "gslrun/studies/slurm/site.yaml",
        "gslrun/docs/how-to/run-on-slurm.md",
        "gslrun/docs/reference/material-file.md",
    } <= expected
    assert expected <= names, sorted(expected - names)
    assert not any(n.startswith(("templates/", "studies/", "tests/", "docs/")) for n in names)
    assert not any(n.startswith("gslrun/docs/") and not n.endswith(".md") for n in names)  # no figures, no data


def test_the_wheel_declares_its_licence_and_the_one_version(wheel):
    with zipfile.ZipFile(wheel) as z:
        info = f"gslrun-{VERSION}.dist-info"
        metadata = email.message_from_bytes(z.read(f"{info}/METADATA"))
        licence = z.read(f"{info}/licenses/LICENSE").decode()
    assert wheel.name.startswith(f"gslrun-{VERSION}-")
    assert metadata["Version"] == VERSION
    assert metadata["License-Expression"] == "MIT" and metadata["License-File"] == "LICENSE"
    assert licence == (ROOT / "LICENSE").read_text() and "MIT License" in licence
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    assert "version" not in project and "version" in project["dynamic"]  # not written twice


@pytest.fixture(scope="module")
def venv(wheel, tmp_path_factory) -> Path:
    """A fresh venv with the wheel installed, the project venv's packages visible."""
    v = tmp_path_factory.mktemp("venv") / "v"
    subprocess.run([sys.executable, "-m", "venv", str(v)], check=True, timeout=300)
    subprocess.run(
        [str(v / "bin" / "pip"), "install", "-q", "--no-deps", "--no-index", str(wheel)],
        check=True,
        capture_output=True,
        text=True,
        timeout=300,
    )
    purelib = subprocess.run(
        [str(v / "bin" / "python"), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
        check=True,
        capture_output=True,
        text=True,
    ).stdout.strip()
    (Path(purelib) / "gslrun_test_deps.pth").write_text(sysconfig.get_paths()["purelib"] + "\n")
    return v


def _run(venv: Path, cwd: Path, *args: str, timeout: float = 300) -> subprocess.CompletedProcess:
    env = {k: v for k, v in os.environ.items() if k not in ("GSLRUN_TEMPLATES", "PYTHONPATH")}
    env["GSLRUN_BED_CACHE"] = str(cwd / "beds")
    return subprocess.run(
        [str(venv / "bin" / "gslrun"), *args], cwd=cwd, env=env, capture_output=True, text=True, timeout=timeout
    )


def test_the_installed_package_is_the_wheel_not_the_checkout(venv, tmp_path):
    where = subprocess.run(
        [
            str(venv / "bin" / "python"),
            "-c",
            "import gslrun, gslrun.io.shipped as s; print(gslrun.__file__); "
            "print(s.shipped_dir('templates')); print(s.material_path())",
        ],
        cwd=tmp_path,
        env={k: v for k, v in os.environ.items() if k != "PYTHONPATH"},  # as _run: the wheel, not a checkout
        check=True,
        capture_output=True,
        text=True,
    ).stdout.split()
    assert all(Path(p).is_relative_to(venv) for p in where), where


def test_the_installed_version_is_the_one_source(venv, tmp_path):
    shown = _run(venv, tmp_path, "--version")
    assert shown.returncode == 0 and shown.stdout.strip() == f"gslrun {VERSION}", shown.stdout + shown.stderr
    recorded = _python(
        venv,
        tmp_path,
        "import importlib.metadata as m, gslrun.store.provenance as p; "
        "print(m.version('gslrun')); print(p.record()['gslrun'])",
    ).split()
    assert recorded == [VERSION, VERSION]


def _python(venv: Path, cwd: Path, code: str) -> str:
    return subprocess.run(
        [str(venv / "bin" / "python"), "-c", code],
        cwd=cwd,
        env={k: v for k, v in os.environ.items() if k != "PYTHONPATH"},  # as _run: the wheel, not a checkout
        check=True,
        capture_output=True,
        text=True,
    ).stdout


def test_init_offers_the_user_examples_and_a_copy_runs_from_its_folder(venv, tmp_path):
    listed = _run(venv, tmp_path, "init", "--list")
    assert listed.returncode == 0, listed.stderr
    users = [
        "quick",
        "omura2025",
        "omura2025-light-wheel",
        "omura2025-fixed-cohesion",
        "scaled-wheel",
        "predict-example",
    ]
    assert all(n in listed.stdout for n in users)
    assert not any(n in listed.stdout for n in ("omura2025-seeds", "moonshot", "golden", "mass-12", "grain-5mm"))
    refused = _run(venv, tmp_path, "init", "b", "--from", "moonshot")
    assert refused.returncode == 2 and "not an example to start from" in refused.stderr, refused.stderr

    made = _run(venv, tmp_path, "init", "pred", "--from", "predict-example", "--slurm-profile", "site.yaml")
    assert made.returncode == 0, made.stderr
    folder = tmp_path / "pred"
    assert sorted(p.name for p in folder.iterdir()) == [
        "fjs1.yaml",
        "predict-example-earth.csv",
        "predict-example-moon.csv",
        "study.yaml",
    ]
    material = (folder / "fjs1.yaml").read_text()
    assert len(material.splitlines()) < 80
    shipped_material = next(line.strip("# ") for line in material.splitlines() if line.startswith("#   /"))
    assert Path(shipped_material).is_relative_to(venv) and Path(shipped_material).is_file()

    dry = _run(venv, tmp_path, "sweep", "pred/study.yaml", "--dry-run")
    assert dry.returncode == 0 and "2 runs (0 done already)" in dry.stdout, dry.stdout + dry.stderr
    predict = _run(
        venv,
        tmp_path,
        "predict",
        "pred/predict-example-earth.csv",
        "--study",
        "pred/study.yaml",
        "--against",
        "pred/predict-example-moon.csv",
    )
    assert predict.returncode == 0, predict.stdout + predict.stderr
    assert (tmp_path / "runs" / "predict" / "predict-example-earth" / "errors.csv").is_file()

    slurm = _run(
        venv, tmp_path, "sweep", "pred/study.yaml", "--executor", "slurm", "--cluster", "site.yaml", "--dry-run"
    )
    assert slurm.returncode == 0, slurm.stdout + slurm.stderr
    assert "--partition=compute" in slurm.stdout and "mpirun -np 4 liggghts" in slurm.stdout


def test_every_page_a_command_points_to_is_reachable_from_the_installed_package(venv, tmp_path):
    from test_doc_pointers import KNOWN_STALE, pointers

    pages = sorted({page for _, page in pointers() - KNOWN_STALE})
    found = _python(venv, tmp_path, f"import gslrun.io.doc_pages as d\nfor p in {pages!r}: print(d.find(p))").split()
    assert len(found) == len(pages) >= 25
    assert all(Path(p).is_relative_to(venv) and Path(p).is_file() for p in found), found
    printed = _run(venv, tmp_path, "docs", "docs/how-to/run-on-slurm.md")
    assert printed.returncode == 0 and printed.stdout == (ROOT / "docs" / "how-to" / "run-on-slurm.md").read_text()
    listed = _run(venv, tmp_path, "docs")
    assert listed.returncode == 0 and "reference/material-file" in listed.stdout, listed.stderr


def test_init_and_dry_run_work_from_any_folder(venv, tmp_path):
    init = _run(venv, tmp_path, "init", "my-study")
    assert init.returncode == 0, init.stderr
    dry = _run(venv, tmp_path, "sweep", "my-study/study.yaml", "--dry-run")
    assert dry.returncode == 0, dry.stderr
    assert "6 runs (0 done already)" in dry.stdout


@pytest.mark.solver
def test_doctor_and_a_tiny_sweep_from_a_fresh_venv_outside_the_checkout(venv, tmp_path):
    doctor = _run(venv, tmp_path, "doctor")
    assert doctor.returncode == 0, doctor.stdout + doctor.stderr
    assert "LIGGGHTS-PUBLIC" in doctor.stdout and "failed" not in doctor.stdout

    assert _run(venv, tmp_path, "init", "tiny").returncode == 0
    study = tmp_path / "tiny" / "study.yaml"
    raw = yaml.safe_load(study.read_text())
    raw.update(
        {
            "conditions": {"cases": [{"omega": "pi", "theta_deg": 0}]},
            "durations": {"sink": 0.2, "drive": 0.5},
            "fidelity": "tiny",
            "methods": {"gsl": {}},
        }
    )
    study.write_text(yaml.safe_dump(raw))
    sweep = _run(venv, tmp_path, "sweep", "tiny/study.yaml", "--jobs", "2")
    assert sweep.returncode == 0, sweep.stdout + sweep.stderr
    assert "2 run, 0 reused, 0 failed" in sweep.stdout
    assert len(list((tmp_path / "runs" / "tiny" / "runs").glob("*/series.csv"))) == 2

    compare = _run(venv, tmp_path, "compare", "tiny/study.yaml", "--no-plots")
    assert compare.returncode == 0, compare.stdout + compare.stderr
    assert (tmp_path / "runs" / "tiny" / "report" / "errors.csv").is_file()
