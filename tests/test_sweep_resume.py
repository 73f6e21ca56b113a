"""Sweep bookkeeping: run once, resume after a kill, rerun only what changed.

The solver is replaced here by a stand-in that writes a series: these tests
check the hash-and-marker logic, not physics (tests/test_end_to_end.py runs
the real binary).
"""

import json
import signal
import subprocess
import sys
import textwrap
import time

import pandas as pd

from gslrun.batch import sweep
from gslrun.errors import SolverError
from gslrun.io.workspace import code_only
from gslrun.model.materials import dump_material, load_material
from gslrun.plan.study import load_study


def fake_execute(calls):
    def execute(study, state, profile, write_vtk=False):
        calls.append(state.label)
        state.folder.mkdir(parents=True, exist_ok=True)
        pd.DataFrame({"t": [0.0, 1.0], "s": [0.1, 0.2], "h": [0.01, 0.01], "P": [1.0, 1.0], "V": [0.1, 0.1]}).to_csv(
            state.folder / "series.csv", index=False
        )
        return {"solver_wall_s": 0.0}

    return execute


def test_second_sweep_reruns_nothing(write_study, tmp_path, monkeypatch):
    calls = []
    monkeypatch.setattr(sweep, "execute_run", fake_execute(calls))
    study = load_study(write_study(), output_dir=tmp_path / "out")
    first = sweep.sweep(study, jobs=2)
    assert first.count(sweep.Status.DONE) == 4 and len(calls) == 4
    second = sweep.sweep(study, jobs=2)
    assert second.count(sweep.Status.REUSED) == 4 and len(calls) == 4


def test_changed_parameter_reruns_only_what_it_touches(write_study, tmp_path, monkeypatch):
    calls = []
    monkeypatch.setattr(sweep, "execute_run", fake_execute(calls))
    out = tmp_path / "out"
    sweep.sweep(load_study(write_study(), output_dir=out), jobs=1)
    calls.clear()
    # one more slope: only its two runs are new
    grid = {"grid": {"omega": ["pi"], "theta_deg": [0, 10, 5]}}
    summary = sweep.sweep(load_study(write_study({"conditions": grid}), output_dir=out), jobs=1)
    assert summary.count(sweep.Status.REUSED) == 4
    assert sorted(calls) == sorted(["target w=1pi th=+5 s1", "gsl w=1pi th=+5 s1"])


def test_material_change_reruns_everything(write_study, tmp_path, monkeypatch):
    calls = []
    monkeypatch.setattr(sweep, "execute_run", fake_execute(calls))
    path = write_study()
    out = tmp_path / "out"
    sweep.sweep(load_study(path, output_dir=out), jobs=1)
    material = path.parent / "materials" / "fjs1.yaml"
    soil = load_material(material)  # the shipped soil, whatever its values today
    material.unlink()
    dump_material(soil.with_contact(rolling_friction=soil.soil_soil.rolling_friction + 0.01), material)
    summary = sweep.sweep(load_study(path, output_dir=out), jobs=1)
    assert summary.count(sweep.Status.DONE) == 4


def test_failed_run_is_recorded_and_others_go_on(write_study, tmp_path, monkeypatch):
    ok = fake_execute([])

    def sometimes_fails(study, state, profile, write_vtk=False):
        if "th=+10" in state.label and state.label.startswith("target"):
            state.folder.mkdir(parents=True, exist_ok=True)
            raise SolverError("ERROR: boom", folder=state.folder, returncode=1, log_tail="last line")
        return ok(study, state, profile)

    monkeypatch.setattr(sweep, "execute_run", sometimes_fails)
    study = load_study(write_study(), output_dir=tmp_path / "out")
    summary = sweep.sweep(study, jobs=2)
    assert summary.count(sweep.Status.FAILED) == 1 and summary.count(sweep.Status.DONE) == 3
    assert not summary.ok
    failed = [s for s in summary.runs if s.status == sweep.Status.FAILED][0]
    assert "boom" in failed.error and "last line" in failed.error
    assert json.loads((failed.folder / sweep.FAILED).read_text())["key"] == failed.key
    # the failed run is retried next time, the others are kept
    monkeypatch.setattr(sweep, "execute_run", ok)
    again = sweep.sweep(study, jobs=2)
    assert again.count(sweep.Status.DONE) == 1 and again.count(sweep.Status.REUSED) == 3


def test_folder_without_marker_is_not_taken_for_a_result(write_study, tmp_path, monkeypatch):
    calls = []
    monkeypatch.setattr(sweep, "execute_run", fake_execute(calls))
    study = load_study(write_study(), output_dir=tmp_path / "out")
    states = sweep.plan(study)
    half = states[0].folder
    half.mkdir(parents=True)
    (half / "series.csv").write_text("t,s\n0,0.1\n")  # half-written, no done.json
    assert all(s.status == sweep.Status.PENDING for s in sweep.plan(study))
    sweep.sweep(study, jobs=1)
    assert len(calls) == 4


KILLABLE = textwrap.dedent("""
    import subprocess, sys, time
    import pandas as pd
    from gslrun.run import engine
    from gslrun.batch import sweep
    from gslrun.errors import SolverError
    from gslrun.plan.study import load_study

    def slow(study, state, profile, write_vtk=False):
        # a child process standing in for the solver, registered like one
        state.folder.mkdir(parents=True, exist_ok=True)
        # only the first run is quick: the sweep starts the first run of each bed
        # first, so the second (the Earth test, on its own bed) is under way when killed
        proc = subprocess.Popen(["sleep", "0.5" if state.label.startswith("target w=1pi th=+0") else "60"],
                                start_new_session=True)
        engine._register(proc)
        code = proc.wait()
        engine._unregister(proc)
        if code != 0:
            raise SolverError("killed", folder=state.folder, returncode=code)
        pd.DataFrame({"t": [0.0], "s": [0.1], "h": [0.0], "P": [1.0], "V": [0.1]}).to_csv(
            state.folder / "series.csv", index=False)
        return {"solver_wall_s": 0.0}

    sweep.execute_run = slow
    study = load_study(sys.argv[1], output_dir=sys.argv[2])
    sweep.sweep(study, jobs=1)
""")


def test_sweep_killed_midway_resumes_where_it_stopped(write_study, tmp_path, monkeypatch):
    path = write_study()
    out = tmp_path / "out"
    script = tmp_path / "killable.py"
    script.write_text(KILLABLE)
    proc = subprocess.Popen([sys.executable, str(script), str(path), str(out)])
    deadline = time.time() + 60
    while time.time() < deadline and not list(out.glob("runs/*/done.json")):
        time.sleep(0.1)
    time.sleep(0.5)  # the slow run is now under way
    proc.send_signal(signal.SIGTERM)
    assert proc.wait(timeout=30) != 0
    study = load_study(path, output_dir=out)
    states = sweep.plan(study)
    reused = [s.label for s in states if s.status == sweep.Status.REUSED]
    assert reused == ["target w=1pi th=+0 s1"]
    started = [s for s in states if s.folder.exists() and s.status == sweep.Status.PENDING]
    assert len(started) == 1, "the killed run left a folder, which is not taken for a result"
    calls = []
    monkeypatch.setattr(sweep, "execute_run", fake_execute(calls))
    summary = sweep.sweep(study, jobs=1, states=states)
    assert len(calls) == 3 and summary.count(sweep.Status.REUSED) == 1
    assert "target w=1pi th=+0 s1" not in calls


def test_fingerprint_ignores_comments_and_docstrings_but_not_code():
    code = 'def f(x):\n    """Doc."""\n    return x + 1  # a comment\n'
    same = '# header\ndef f(x):\n    """Other doc."""\n\n    return x + 1\n'
    other = 'def f(x):\n    """Doc."""\n    return x + 2\n'
    assert code_only(code) == code_only(same)
    assert code_only(code) != code_only(other)


def test_the_latest_marker_of_a_case_is_the_one_that_counts(tmp_path):
    # a batch job records an interruption; its sweep then calls it a failure
    from gslrun.store.cases import CaseState, CaseStore

    store = CaseStore(tmp_path)
    store.begin("k", {})
    store.interrupt("k", "signalled")
    store.fail("k", "Slurm job 7 reached its time limit")
    check = store.check("k")
    assert check.state is CaseState.FAILED and "time limit" in check.detail
    assert not (store.folder("k") / "interrupted.json").exists()


def test_the_first_run_of_each_bed_goes_first_so_no_job_waits_on_another_s_settle(write_study, tmp_path, monkeypatch):
    """Two seeds x two slopes x (target, test): four beds. With one job the
    order is the start order, and the first four runs need four beds."""
    calls = []
    monkeypatch.setattr(sweep, "execute_run", fake_execute(calls))
    study = load_study(write_study({"seeds": [1, 2]}), output_dir=tmp_path / "out")
    kind = sweep.wheel_cases(study)
    sweep.sweep(study, jobs=1)
    by_label = {s.label: s for s in sweep.plan(study)}
    beds = [kind.shares(by_label[label]) for label in calls]
    assert len(calls) == 8 and len(set(beds)) == 4
    assert len(set(beds[:4])) == 4  # every bed's first run before any bed's second


def test_first_of_each_share_keeps_both_parts_in_order():
    assert sweep.first_of_each_share(list("abcdef"), lambda c: c in "abc") == list("adbcef")
    assert sweep.first_of_each_share([], str) == []
