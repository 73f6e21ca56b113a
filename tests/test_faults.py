"""Injected faults: a solver that segfaults, a disk that fills, a run that fails.

Each ends in a clear message and an exit code, never a traceback, and loses
nothing already computed (issue 12).
"""

import errno
import os
import stat
import time

import pandas as pd
import pytest
from typer.testing import CliRunner

from gslrun.batch import bedcache, sweep
from gslrun.cli import app
from gslrun.errors import SolverError
from gslrun.io import workspace
from gslrun.plan.study import load_study
from gslrun.run import engine
from gslrun.scene import decks
from gslrun.store.cases import CaseState

runner = CliRunner()

SEGFAULTING = """#!/bin/sh
# stands in for liggghts: settles beds for real, crashes on the wheel deck
case "$2" in
  *wheel_drive.in) echo "LIGGGHTS (Version LIGGGHTS-PUBLIC 3.8.0)"; kill -SEGV $$ ;;
esac
exec {real} "$@"
"""


@pytest.fixture
def segfaulting_liggghts(tmp_path, monkeypatch):
    import shutil

    # the wheel deck never reaches the real binary: only the bed settles of the solver test (skipped without it) do
    real = shutil.which("liggghts") or "false"
    bin_dir = tmp_path / "bin"
    bin_dir.mkdir()
    wrapper = bin_dir / "liggghts"
    wrapper.write_text(SEGFAULTING.format(real=real))
    wrapper.chmod(wrapper.stat().st_mode | stat.S_IEXEC)
    monkeypatch.setenv("PATH", f"{bin_dir}{os.pathsep}{os.environ['PATH']}")
    return wrapper


def test_a_segfault_is_named_as_one(segfaulting_liggghts, tmp_path):
    deck = decks.render("doctor_probe.j2", tmp_path / "wheel_drive.in", {"steps": 10, "timestep": 1e-5, "atom_type": 1})
    with pytest.raises(SolverError) as info:
        engine.run_deck(deck, tmp_path)
    assert info.value.returncode == -11
    assert "SIGSEGV" in str(info.value) and "segmentation fault" in str(info.value)
    assert str(tmp_path) in str(info.value)


@pytest.mark.solver
def test_a_sweep_whose_solver_segfaults_fails_cleanly_and_keeps_its_beds(
    segfaulting_liggghts, write_study, tmp_path, monkeypatch
):
    monkeypatch.setenv("GSLRUN_BED_CACHE", str(tmp_path / "beds"))
    study = write_study({"conditions": {"cases": [{"omega": "pi", "theta_deg": 0}]}})
    out = tmp_path / "out"
    result = runner.invoke(app, ["sweep", str(study), "--output", str(out), "--jobs", "2"])
    assert result.exit_code == 4, result.output
    text = result.output
    assert "Traceback" not in text
    assert text.count("SIGSEGV") >= 2 and "0 run, 0 reused, 2 failed" in text
    assert "overhead" not in text, "no run finished: there is no overhead to speak of"
    states = sweep.plan(load_study(study, output_dir=out))
    assert all(s.found.state == CaseState.FAILED for s in states)
    # what was computed is kept: both beds settled, verified, reused next time
    beds = sorted((tmp_path / "beds").glob("bed-*"))
    assert len(beds) == 2
    assert all(bedcache.check(b, b.name[len("bed-") :]) is None for b in beds)


def fake_execute(sleep_s=0.0, fail=()):
    def execute(study, state, profile, write_vtk=False):
        time.sleep(sleep_s)
        if any(state.label.startswith(f) for f in fail):
            raise SolverError("ERROR: deliberately broken", folder=state.folder, returncode=1)
        pd.DataFrame({"t": [0.0, 1.0], "s": [0.1, 0.1], "h": [0.0, 0.0], "P": [1.0, 1.0], "V": [0.1, 0.1]}).to_csv(
            state.folder / "series.csv", index=False
        )
        return {"solver_wall_s": sleep_s}

    return execute


def test_the_overhead_counts_finished_runs_only(write_study, tmp_path, monkeypatch):
    """It read 97.5 % when a run failed: the failed run's wall time was counted
    as ours because a failed run reports no solver time."""
    monkeypatch.setattr(sweep, "execute_run", fake_execute(sleep_s=0.3, fail=("gsl w=1pi th=+10",)))
    study = load_study(write_study(), output_dir=tmp_path / "out")
    summary = sweep.sweep(study, jobs=1)
    assert summary.count(sweep.Status.FAILED) == 1 and summary.count(sweep.Status.DONE) == 3
    assert summary.overhead_fraction is not None and summary.overhead_fraction < 0.25


def test_a_full_disk_stops_the_sweep_with_a_message_and_keeps_what_is_done(
    write_study, tmp_path, monkeypatch, solver_looks_installed
):
    monkeypatch.setattr(sweep, "execute_run", fake_execute())
    real_write = workspace.atomic_write_bytes
    written = []

    def filling(path, data):
        if path.name == "done.json":
            if len(written) >= 2:  # the disk is full from the third result on
                raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC), str(path))
            written.append(path)
        return real_write(path, data)

    monkeypatch.setattr(workspace, "atomic_write_bytes", filling)
    study_path = write_study()
    out = tmp_path / "out"
    result = runner.invoke(app, ["sweep", str(study_path), "--output", str(out), "--jobs", "1"])
    assert result.exit_code == 7, result.output
    assert "Traceback" not in result.output
    text = " ".join(result.output.split())
    assert "the disk is full" in text and "runs finished before are kept" in text
    # the two runs finished before the disk filled are intact and reused
    monkeypatch.setattr(workspace, "atomic_write_bytes", real_write)
    states = sweep.plan(load_study(study_path, output_dir=out))
    done = [s for s in states if s.status == sweep.Status.REUSED]
    assert len(done) == 2 and {s.folder / "done.json" for s in done} == set(written)
    again = runner.invoke(app, ["sweep", str(study_path), "--output", str(out), "--jobs", "1"])
    assert again.exit_code == 0 and "2 run, 2 reused, 0 failed" in again.output


def test_a_full_disk_while_the_run_writes_its_series_is_a_message(
    write_study, tmp_path, monkeypatch, solver_looks_installed
):
    def execute(study, state, profile, write_vtk=False):
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC), str(state.folder / "series.csv"))

    monkeypatch.setattr(sweep, "execute_run", execute)
    result = runner.invoke(app, ["sweep", str(write_study()), "--output", str(tmp_path / "out"), "-j", "1"])
    assert result.exit_code == 7 and "Traceback" not in result.output
    assert "the disk is full" in " ".join(result.output.split())


def test_no_solver_starts_while_a_sweep_stops(tmp_path):
    """A run that waited for a bed another run settled must not start LIGGGHTS
    after Ctrl-C: the sweep refuses new launches until it has stopped."""
    from gslrun.errors import Interrupted

    deck = tmp_path / "x.in"
    deck.write_text("")
    stand_in = engine.LaunchProfile(binary="true")  # exits at once, whatever its arguments
    engine.terminate_all(refuse_new=True)
    try:
        with pytest.raises(Interrupted, match="not started"):
            engine.run_deck(deck, tmp_path, stand_in)
    finally:
        engine.allow_launches()
    assert engine.run_deck(deck, tmp_path, stand_in).wall_time_s >= 0
