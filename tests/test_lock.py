"""One sweep per output folder (issue 12: two sweeps of one study into one
folder both ran everything, deleted each other's run folders and one ended
in a FileNotFoundError traceback)."""

import json
import os
import socket
import subprocess
import sys
import textwrap
import time

import pandas as pd
import pytest
from typer.testing import CliRunner

from gslrun.batch import sweep
from gslrun.cli import app
from gslrun.io import procs
from gslrun.plan.study import load_study
from gslrun.store import folderlock

runner = CliRunner()

FIRST = textwrap.dedent("""
    import sys, time
    import pandas as pd
    from gslrun.batch import sweep
    from gslrun.plan.study import load_study

    def slow(study, state, profile, write_vtk=False):
        time.sleep(float(sys.argv[3]))
        pd.DataFrame({"t": [0.0, 1.0], "s": [0.1, 0.1], "h": [0.0, 0.0], "P": [1.0, 1.0],
                      "V": [0.1, 0.1]}).to_csv(state.folder / "series.csv", index=False)
        return {"solver_wall_s": 0.0}

    sweep.execute_run = slow
    summary = sweep.sweep(load_study(sys.argv[1], output_dir=sys.argv[2]), jobs=1)
    print("first:", summary.count(sweep.Status.DONE), "done", flush=True)
""")


def start_first(tmp_path, study, out, seconds_per_run):
    script = tmp_path / "first.py"
    script.write_text(FIRST)
    proc = subprocess.Popen(
        [sys.executable, str(script), str(study), str(out), str(seconds_per_run)], stdout=subprocess.PIPE, text=True
    )
    deadline = time.time() + 30
    while time.time() < deadline:
        holder = folderlock.holder(out)
        if holder and holder.get("pid") == proc.pid:
            return proc
        time.sleep(0.05)
    proc.kill()
    raise AssertionError("the first sweep never took the lock")


def recording_execute(calls):
    def execute(study, state, profile, write_vtk=False):
        calls.append(state.label)
        pd.DataFrame({"t": [0.0, 1.0], "s": [0.1, 0.1], "h": [0.0, 0.0], "P": [1.0, 1.0], "V": [0.1, 0.1]}).to_csv(
            state.folder / "series.csv", index=False
        )
        return {"solver_wall_s": 0.0}

    return execute


def test_a_second_sweep_says_who_holds_the_folder_and_touches_nothing(
    write_study, tmp_path, monkeypatch, solver_looks_installed
):
    study, out = write_study(), tmp_path / "out"
    first = start_first(tmp_path, study, out, 0.4)
    calls = []
    monkeypatch.setattr(sweep, "execute_run", recording_execute(calls))
    try:
        second = runner.invoke(app, ["sweep", str(study), "--output", str(out)])
    finally:
        stdout, _ = first.communicate(timeout=60)
    assert second.exit_code == 6, second.output
    text = " ".join(second.output.split())
    assert f"pid {first.pid} on {socket.gethostname()}" in text and "started" in text
    assert "--wait" in text and "Traceback" not in text
    assert calls == []
    # the first sweep finished all its runs, none deleted under it
    assert first.returncode == 0 and "first: 4 done" in stdout
    states = sweep.plan(load_study(study, output_dir=out))
    assert all(s.status == sweep.Status.REUSED for s in states)


def test_the_library_sweep_refuses_too(write_study, tmp_path):
    study, out = write_study(), tmp_path / "out"
    first = start_first(tmp_path, study, out, 0.4)
    try:
        with pytest.raises(folderlock.FolderBusy, match=f"pid {first.pid}"):
            sweep.sweep(load_study(study, output_dir=out), jobs=1)
    finally:
        first.communicate(timeout=60)
    assert first.returncode == 0


def test_wait_starts_when_the_first_sweep_ends_and_reuses_its_runs(
    write_study, tmp_path, monkeypatch, solver_looks_installed
):
    study, out = write_study(), tmp_path / "out"
    first = start_first(tmp_path, study, out, 0.3)
    calls = []
    monkeypatch.setattr(sweep, "execute_run", recording_execute(calls))
    try:
        second = runner.invoke(app, ["sweep", str(study), "--output", str(out), "--wait"])
    finally:
        first.communicate(timeout=60)
    assert second.exit_code == 0, second.output
    assert "waiting:" in second.output and f"pid {first.pid}" in second.output
    assert calls == [] and "0 run, 4 reused" in second.output


def test_a_lock_left_by_a_dead_process_is_taken_over(tmp_path, caplog):
    dead = subprocess.Popen([sys.executable, "-c", "pass"])
    dead.wait()
    (tmp_path / folderlock.LOCK_NAME).write_text(
        json.dumps({"pid": dead.pid, "host": socket.gethostname(), "started": "yesterday"})
    )
    import logging

    with caplog.at_level(logging.INFO, logger="gslrun"):
        with folderlock.hold(tmp_path):
            assert folderlock.holder(tmp_path)["pid"] == os.getpid()
    assert any("gone" in r.getMessage() for r in caplog.records)


def test_a_lock_held_by_an_orphan_of_a_dead_holder_is_taken_over(tmp_path):
    """The holder died but a child inherited the locked file: the kernel still
    sees the lock held, the recorded holder is gone."""
    code = textwrap.dedent(f"""
        import fcntl, json, os, socket, subprocess
        fd = os.open({str(tmp_path / folderlock.LOCK_NAME)!r}, os.O_RDWR | os.O_CREAT)
        fcntl.flock(fd, fcntl.LOCK_EX)
        os.write(fd, json.dumps({{"pid": os.getpid(), "host": socket.gethostname()}}).encode())
        child = subprocess.Popen(["sleep", "60"], pass_fds=(fd,), start_new_session=True,
                                 stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        print(child.pid, flush=True)
    """)
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    orphan = int(out.stdout.strip())
    try:
        assert not procs.alive(folderlock.holder(tmp_path))
        with folderlock.hold(tmp_path):
            assert folderlock.holder(tmp_path)["pid"] == os.getpid()
    finally:
        os.kill(orphan, 9)


def test_the_lock_is_reentrant_within_a_process_and_released_after(tmp_path):
    with folderlock.hold(tmp_path):
        with folderlock.hold(tmp_path):
            pass
        # still ours: another process cannot take it
        code = (
            "import sys; from gslrun.store import folderlock\n"
            "try:\n    folderlock.hold(sys.argv[1]).__enter__()\nexcept folderlock.FolderBusy:\n"
            "    sys.exit(6)\n"
        )
        assert subprocess.run([sys.executable, "-c", code, str(tmp_path)]).returncode == 6
    assert subprocess.run([sys.executable, "-c", code, str(tmp_path)]).returncode == 0
