"""No solver outlives gslrun; an interrupted run is recorded as interrupted.

Issue 12: LIGGGHTS runs in its own session, so a SIGKILL of gslrun left a
solver burning a core in 6 of 8 kills; stale beds/.bed-*.tmp folders stayed
behind; an interrupted run was recorded as failed ("settle log has no
GSLRUN_SETTLED line"). These tests start a real sweep of a tiny study as a
process, kill it while LIGGGHTS settles its beds, and look in /proc.
"""

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from gslrun.batch import bedcache, sweep
from gslrun.plan.study import load_study
from gslrun.store.cases import CaseState

pytestmark = pytest.mark.solver


def solvers_under(root: Path) -> list[int]:
    """Pids of LIGGGHTS (or mpirun) processes working in a folder under ``root``."""
    found = []
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            comm = (entry / "comm").read_text().strip()
            cwd = os.readlink(entry / "cwd")
        except OSError:
            continue  # gone, or a zombie
        if ("liggghts" in comm or "mpirun" in comm) and cwd.startswith(str(root)):
            found.append(int(entry.name))
    return found


def start_sweep(tmp_path, study, jobs=2, ranks=1):
    env = {**os.environ, "GSLRUN_BED_CACHE": str(tmp_path / "beds")}
    return subprocess.Popen(
        [
            sys.executable,
            "-m",
            "gslrun.cli",
            "sweep",
            str(study),
            "--output",
            str(tmp_path / "out"),
            "--jobs",
            str(jobs),
            "--ranks",
            str(ranks),
        ],
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
        # a sweep started from a background job would inherit SIGINT ignored
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )


def wait_for_solvers(tmp_path, proc, at_least=1, timeout=60.0) -> list[int]:
    deadline = time.time() + timeout
    while time.time() < deadline:
        pids = solvers_under(tmp_path)
        if len(pids) >= at_least:
            return pids
        if proc.poll() is not None:
            break
        time.sleep(0.05)
    proc.kill()
    raise AssertionError(f"no solver started: {proc.communicate()[0]}")


def gone(tmp_path, timeout=10.0) -> bool:
    deadline = time.time() + timeout
    while time.time() < deadline:
        if not solvers_under(tmp_path):
            return True
        time.sleep(0.1)
    return False


@pytest.fixture
def one_condition(write_study):
    # the quick preset: its beds take far longer to settle than the seconds
    # these tests wait, so a solver that ends did not just finish
    return write_study({"conditions": {"cases": [{"omega": "pi", "theta_deg": 0}]}, "fidelity": "quick"})


@pytest.mark.parametrize("ranks", [1, 2])
def test_sigkill_of_a_sweep_ends_its_solvers(one_condition, tmp_path, ranks):
    proc = start_sweep(tmp_path, one_condition, jobs=2, ranks=ranks)
    pids = wait_for_solvers(tmp_path, proc, at_least=2 * ranks)
    time.sleep(0.5)
    proc.send_signal(signal.SIGKILL)
    proc.communicate(timeout=30)
    try:
        assert gone(tmp_path, timeout=3.0), f"solvers {solvers_under(tmp_path)} outlived the sweep (were {pids})"
    finally:
        for pid in solvers_under(tmp_path):
            os.kill(pid, signal.SIGKILL)
    # the settles' temp folders stay behind (nobody could clean up) ...
    stale = list((tmp_path / "beds").glob(".bed-*.tmp"))
    assert stale
    # ... and the next sweep's start removes them: their owner is gone
    assert sorted(bedcache.remove_stale_temps(tmp_path / "beds")) == sorted(stale)
    # and the runs that were under way rerun
    study = load_study(one_condition, output_dir=tmp_path / "out")
    states = sweep.plan(study)
    assert all(s.status == sweep.Status.PENDING for s in states)
    assert {s.found.state for s in states} <= {CaseState.STARTED, CaseState.MISSING}


@pytest.mark.parametrize("signum", [signal.SIGTERM, signal.SIGINT])
def test_a_signalled_sweep_records_its_runs_as_interrupted(one_condition, tmp_path, signum):
    proc = start_sweep(tmp_path, one_condition, jobs=2)
    wait_for_solvers(tmp_path, proc, at_least=2)
    time.sleep(0.5)
    proc.send_signal(signum)
    output, _ = proc.communicate(timeout=60)
    assert proc.returncode == 130, output
    assert "interrupted" in output and "Traceback" not in output
    assert gone(tmp_path, timeout=2.0)
    assert not list((tmp_path / "beds").glob(".bed-*.tmp")), "an interrupted settle cleans up after itself"
    study = load_study(one_condition, output_dir=tmp_path / "out")
    states = sweep.plan(study)
    assert len(states) == 2
    for state in states:
        assert state.status == sweep.Status.PENDING
        assert state.found.state == CaseState.INTERRUPTED, state.found
        assert not (state.folder / "failed.json").exists()
        assert "interrupted" in state.warning
        record = json.loads((state.folder / "interrupted.json").read_text())
        assert record["key"] == state.key
