"""What compare and export say besides the tables (issue 38, items 6 and 8).

6: runs that began driving before the wheel settled (sink.settled false in
   meta.json) were in errors.csv's columns only; the console and errors.md
   said nothing.
8: the default output folder is relative to the current folder, and from
   another folder the runs were "not run yet", with no path to see why.
"""

import json

import numpy as np
import pandas as pd
from typer.testing import CliRunner

from gslrun.analysis import compare
from gslrun.batch import run_study, sweep
from gslrun.cli import app
from gslrun.plan.study import load_study

runner = CliRunner()


def fake_execute(study, state, profile, write_vtk=False):
    """Every Earth test stops its sink-in at the cap, unsettled; the targets settle."""
    state.folder.mkdir(parents=True, exist_ok=True)
    t = np.linspace(0.0, state.spec.drive_time, 50)
    frame = {"t": t, "V": 0.1 + 0 * t, "s": 0.2 + 0 * t, "h": 0.01 + 0 * t, "P": 1.0 + 0 * t}
    pd.DataFrame(frame).to_csv(state.folder / "series.csv", index=False)
    sink = {"settled": state.label.startswith("target"), "end_time": state.spec.sink_time}
    (state.folder / "meta.json").write_text(json.dumps({"sink": sink}))
    return {"solver_wall_s": 0.0}


def test_runs_driving_before_the_wheel_settled_are_named(write_study, tmp_path, monkeypatch):
    monkeypatch.setattr(sweep, "execute_run", fake_execute)
    study = load_study(write_study(), output_dir=tmp_path / "out")
    run_study.run_study(study, jobs=1)
    report = compare.compare_study(study, plots=False)
    assert report.unsettled == ["gsl w=1pi th=+0 s1", "gsl w=1pi th=+10 s1"]
    text = (report.folder / "errors.md").read_text()
    assert "2 run(s) began driving before the wheel settled" in text and "`gsl w=1pi th=+10 s1`" in text
    result = runner.invoke(app, ["compare", str(study.path), "--output", str(study.output_dir), "--no-plots"])
    assert result.exit_code == 0, result.output
    assert "warning: 2 run(s) began driving before the wheel settled" in " ".join(result.output.split())


def test_all_settled_says_nothing(write_study, tmp_path, monkeypatch):
    def settled(study, state, profile, write_vtk=False):
        fake_execute(study, state, profile)
        (state.folder / "meta.json").write_text(json.dumps({"sink": {"settled": True, "end_time": 0.1}}))
        return {"solver_wall_s": 0.0}

    monkeypatch.setattr(sweep, "execute_run", settled)
    study = load_study(write_study(), output_dir=tmp_path / "out")
    run_study.run_study(study, jobs=1)
    report = compare.compare_study(study, plots=False)
    assert report.unsettled == [] and "before the wheel settled" not in (report.folder / "errors.md").read_text()


def test_from_another_folder_the_messages_give_absolute_paths(
    write_study, tmp_path, monkeypatch, solver_looks_installed
):
    """`cd .. && gslrun compare work/my-study/study.yaml`: the runs are in work/runs/t, not ./runs/t."""
    monkeypatch.setattr(sweep, "execute_run", fake_execute)
    work = tmp_path  # the study and its runs: the sweep ran in work/
    study_file = write_study()
    monkeypatch.chdir(work)
    assert runner.invoke(app, ["sweep", str(study_file), "-j", "1"]).exit_code == 0
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    monkeypatch.chdir(elsewhere)
    result = runner.invoke(app, ["compare", str(study_file), "--no-plots"])
    text = " ".join(result.output.split())
    assert result.exit_code == 2
    assert f"no finished runs under {elsewhere / 'runs' / 't'}" in text
    assert f"taken from the current folder, {elsewhere}" in text and "--output" in text
    assert f"not run yet: no folder {elsewhere / 'runs' / 't' / 'runs'}/" in text
    result = runner.invoke(app, ["export", str(study_file), "--run", "gsl w=1pi th=+0 s1"])
    text = " ".join(result.output.split())
    assert result.exit_code == 2 and f"no folder {elsewhere / 'runs' / 't' / 'runs'}/" in text
    # given the folder, it finds them
    result = runner.invoke(app, ["compare", str(study_file), "--output", str(work / "runs" / "t"), "--no-plots"])
    assert result.exit_code == 0, result.output


def test_the_sweep_names_its_output_folder_absolute(write_study, tmp_path, monkeypatch, solver_looks_installed):
    monkeypatch.setattr(sweep, "execute_run", fake_execute)
    monkeypatch.chdir(tmp_path)
    result = runner.invoke(app, ["sweep", str(write_study()), "-j", "1"])
    assert f"output: {tmp_path / 'runs' / 't'}" in result.output
    dry = runner.invoke(app, ["sweep", str(write_study()), "--dry-run"])
    assert f"output: {tmp_path / 'runs' / 't'}" in dry.output
