import math
import shutil
import sys
from pathlib import Path

import pytest

from gslrun.batch import bedcache
from gslrun.law import gsl
from gslrun.model.geometry import WheelGeometry
from gslrun.model.run_spec import RunSpec
from gslrun.run import wheel_run
from gslrun.run.engine import LaunchProfile

ROOT = Path(__file__).resolve().parent.parent
# scripts/ holds the input fuzz suite (fuzz_inputs.py) and the in-process command checks the
# refusal tests share (cli_checks.py): tests import them by name
sys.path.insert(0, str(ROOT / "scripts"))
STUDIES = ROOT / "studies"
FJS1 = STUDIES / "materials" / "fjs1.yaml"


def earth_test_of_moon(omega: float = math.pi, wheel: WheelGeometry = WheelGeometry(), **times: float):
    """The Earth-gravity test (gslrun.law.gsl, alpha = 6) that predicts a lunar run at ``omega``."""
    target = gsl.WheelCondition(gsl.GRAVITY_BY_NAME["moon"], wheel.mass, wheel.diameter, wheel.width, omega)
    return gsl.predicting_test(target, gsl.ScalingFactors.earth_test(target.gravity), times=times)


#: The paper's slow lunar case (omega = pi), GSL-scaled to Earth: pi sqrt(6) rad/s.
EARTH_OMEGA = earth_test_of_moon().condition.omega


def tiny_drive_context(
    fidelity, omega: float, sink_time: float, drive_time: float = 0.2, material=None, gravity: float = 9.81
) -> dict:
    """The wheel deck's context on a stand-in tiny bed (no solver): for tests of what the deck says."""
    import numpy as np
    import pandas as pd

    from gslrun.model.materials import load_material
    from gslrun.run import wheel_run
    from gslrun.run.bed import Bed

    run = RunSpec(
        gravity=gravity,
        theta_deg=0.0,
        omega=omega,
        wheel=WheelGeometry(),
        sink_time=sink_time,
        drive_time=drive_time,
        output_interval=fidelity.output_interval,
    )
    spec = wheel_run.WheelRunSpec(run, material or load_material(FJS1), fidelity)
    meta = {
        "inputs": {"dims": {"depth": 0.045, "length": 0.45, "width": 0.132}},
        "box": {"xlo": -0.0075, "xhi": 0.4575, "ylo": -0.0735, "yhi": 0.0735, "zlo": -0.0075, "zhi": 0.33},
        "hub_park": {"diameter": 0.00585, "x": 0.225, "y": 0.0, "z": 0.3157},
        "n_grains": 1093,
    }
    bed = Bed(Path("bed"), "key", Path("bed/bed.restart"), pd.DataFrame(), meta, True)
    surface = pd.DataFrame({"x": np.linspace(0, 0.45, 10), "z": np.full(10, 0.045)})
    return wheel_run.drive_context(spec, bed, surface)


def tiny_wheel_spec(theta_deg: float = 0.0, seed: int = 1):
    """A lunar wheel run at the tiny preset (no solver): for tests of keys, beds and stores."""
    from gslrun.model.materials import load_material
    from gslrun.model.presets import get_fidelity
    from gslrun.run.wheel_run import WheelRunSpec

    run = RunSpec(
        gravity=1.62,
        theta_deg=theta_deg,
        omega=math.pi,
        wheel=WheelGeometry(),
        sink_time=0.1,
        drive_time=0.2,
        output_interval=0.01,
        seed=seed,
    )
    return WheelRunSpec(run, load_material(FJS1), get_fidelity("tiny"))


SLURM_START = ROOT / "tests" / "slurm" / "start.sh"
SLURM_STOP = ROOT / "tests" / "slurm" / "stop.sh"
#: lines for the end of the session's report (what was left running, and why)
_SESSION_NOTES: list[str] = []


def pytest_collection_modifyitems(config, items):
    missing = []
    if not shutil.which("liggghts"):
        missing.append(("solver", "LIGGGHTS not installed: run `make install`"))
    if not (shutil.which("slurmctld") and shutil.which("slurmd") and shutil.which("munged")):
        missing.append(("slurm", "Slurm not installed: run `make install` (Debian slurmctld slurmd munge)"))
    if not shutil.which("chromium"):
        missing.append(("browser", "Chromium not installed: run `make install` (Debian chromium)"))
    for marker, reason in missing:
        skip = pytest.mark.skip(reason=reason)
        for item in items:
            if marker in item.keywords:
                item.add_marker(skip)


def _pid_file_alive(path: Path) -> bool:
    import os

    try:
        os.kill(int(path.read_text().strip()), 0)
        return True
    except (OSError, ValueError):
        return False


def _munge_answers() -> bool:
    import subprocess

    return (
        bool(shutil.which("munge")) and subprocess.run(["munge", "-n"], capture_output=True, timeout=30).returncode == 0
    )


@pytest.fixture(scope="session")
def slurm():
    """The single-node Slurm of tests/slurm/start.sh, started if it is not up; yields SLURM_CONF.

    Installed but failing to start is a failure, not a skip: `make test`
    installs it, so a cluster that does not come up is a bug to see.
    What this session started it stops at its end (tests/slurm/stop.sh); a
    cluster that was up before is someone's and is left running, as the
    session's last lines say.
    """
    import os
    import subprocess

    state = Path(os.environ.get("GSLRUN_SLURM_DIR", "/var/tmp/gslrun-slurm"))
    was_up = all(_pid_file_alive(state / f"{d}.pid") for d in ("slurmctld", "slurmd"))
    munge_was_up = _munge_answers()
    done = subprocess.run(["bash", str(SLURM_START)], capture_output=True, text=True, timeout=180)
    if done.returncode != 0:
        pytest.fail(f"tests/slurm/start.sh failed:\n{done.stdout}{done.stderr}")
    conf = done.stdout.strip().splitlines()[-1].removeprefix("export SLURM_CONF=")
    before = os.environ.get("SLURM_CONF")
    os.environ["SLURM_CONF"] = conf
    try:
        yield conf
    finally:
        if before is None:
            os.environ.pop("SLURM_CONF", None)
        else:
            os.environ["SLURM_CONF"] = before
        if was_up:
            _SESSION_NOTES.append(f"Slurm test cluster ({state}) left running: it was up before this session")
        else:
            stop = subprocess.run(
                ["bash", str(SLURM_STOP), *([] if munge_was_up else ["--munge"])],
                capture_output=True,
                text=True,
                timeout=120,
            )
            _SESSION_NOTES.append(
                f"Slurm test cluster stopped (this session started it): "
                f"{' '.join(stop.stderr.split()) or 'nothing was running'}"
            )


def pytest_terminal_summary(terminalreporter):
    for note in _SESSION_NOTES:
        terminalreporter.write_line(note)


@pytest.fixture
def write_study(tmp_path):
    """Write a study YAML next to a copy of the FJS-1 material; return its path."""
    import yaml

    (tmp_path / "materials").mkdir(exist_ok=True)
    shutil.copy(FJS1, tmp_path / "materials" / "fjs1.yaml")

    def write(overrides: dict | None = None, drop: tuple[str, ...] = (), name: str = "study.yaml") -> Path:
        data = {
            "name": "t",
            "material": "materials/fjs1.yaml",
            "target": {"gravity": "moon"},
            "conditions": {"grid": {"omega": ["pi"], "theta_deg": [0, 10]}},
            "durations": {"sink": 0.2, "drive": 0.5},
            "fidelity": "tiny",
            "methods": {"gsl": {}},
        }
        for key, value in (overrides or {}).items():
            data[key] = value
        for key in drop:
            data.pop(key)
        path = tmp_path / name
        path.write_text(yaml.safe_dump(data))
        return path

    return write


@pytest.fixture
def no_solver(monkeypatch):
    """Fail the test if anything tries to start LIGGGHTS (a wheel deck, a bed settle, any deck)."""
    from gslrun.run import engine

    def refuse(*args, **kwargs):
        raise AssertionError("a solver was started")

    monkeypatch.setattr(engine, "run_deck", refuse)
    monkeypatch.setattr("gslrun.run.wheel_run.run_deck", refuse)
    monkeypatch.setattr("gslrun.run.bed.run_deck", refuse)


#: Where :func:`solver_looks_installed` says LIGGGHTS is: no such file, so a deck that did get started fails at once.
STAND_IN_LIGGGHTS = "/nonexistent/gslrun-tests/liggghts"


def stand_in_for_the_install_check(patch: pytest.MonkeyPatch) -> None:
    """Have the lookup of the LIGGGHTS binary answer :data:`STAND_IN_LIGGGHTS`, found or not (the other tools' stays).

    The sweep, ``gslrun bench`` and ``gslrun calibrate`` refuse before any run
    when the solver is missing; a test whose runs are stand-ins (orchestration,
    no physics) must pass that check without the solver installed.
    """
    from gslrun.run import engine

    real = engine.find_executable

    def find(name: str, what: str) -> str:
        return STAND_IN_LIGGGHTS if name == "liggghts" else real(name, what)

    patch.setattr(engine, "find_executable", find)


@pytest.fixture
def solver_looks_installed(monkeypatch):
    """For tests of stand-in runs only: the install check passes whether or not LIGGGHTS is on PATH."""
    stand_in_for_the_install_check(monkeypatch)


def run_on_cached_bed(spec, case_dir, bed_cache, profile=LaunchProfile()):
    """A wheel run on its bed from ``bed_cache`` (settled there if missing), as the sweep runs one."""
    bed, waited = bedcache.bed_of_run(spec, bed_cache, profile)
    return wheel_run.run_wheel(spec, case_dir, bed, profile, bed_wall_s=waited)
