"""Damaged results are named and rerun, never believed (issue 12).

A finished run whose series.csv was deleted, emptied, torn or halved used to
be reused because sweep trusted done.json alone, and compare then used the
half series (reduced-weight slip RMSE 0.52 became 0.73). The solver is a
stand-in here: these tests check the store's bookkeeping, not physics.
"""

import json

import numpy as np
import pandas as pd
import pytest
from typer.testing import CliRunner

from gslrun.analysis import compare
from gslrun.batch import sweep
from gslrun.cli import app
from gslrun.plan.study import load_study
from gslrun.store import integrity
from gslrun.store.cases import CaseState, CaseStore

runner = CliRunner()


def fake_execute(calls):
    def execute(study, state, profile, write_vtk=False):
        calls.append(state.label)
        t = np.linspace(0, 1, 200)
        pd.DataFrame({"t": t, "s": 0.2 + 0.1 * t, "h": 0.01 + 0 * t, "P": 1 + t, "V": 0.1 + 0 * t}).to_csv(
            state.folder / "series.csv", index=False
        )
        (state.folder / "meta.json").write_text(json.dumps({"label": state.label}))
        return {"solver_wall_s": 0.0}

    return execute


def damage(path, how):
    data = path.read_bytes()
    if how == "deleted":
        path.unlink()
    elif how == "emptied":
        path.write_bytes(b"")
    elif how == "halved":
        path.write_bytes(data[: len(data) // 2])
    elif how == "halved at a line":
        lines = data.splitlines(keepends=True)
        path.write_bytes(b"".join(lines[: len(lines) // 2]))
    elif how == "torn":  # same size, some bytes overwritten in the middle
        mid = len(data) // 2
        path.write_bytes(data[:mid] + b"\0" * 64 + data[mid + 64 :])
    else:
        raise AssertionError(how)


@pytest.fixture
def finished(write_study, tmp_path, monkeypatch):
    calls = []
    monkeypatch.setattr(sweep, "execute_run", fake_execute(calls))
    study = load_study(write_study({"methods": {"gsl": {}, "reduced_weight": {}}}), output_dir=tmp_path / "out")
    summary = sweep.sweep(study, jobs=1)
    assert summary.count(sweep.Status.DONE) == 6
    calls.clear()
    return study, summary, calls


def _victim(summary):
    return [s for s in summary.runs if s.label.startswith("reduced_weight")][0]


def test_done_json_records_sizes_and_checksums_of_the_results(finished):
    study, summary, _ = finished
    record = json.loads((summary.runs[0].folder / "done.json").read_text())
    assert set(record["files"]) == {"series.csv", "meta.json", "spec.json"}
    entry = record["files"]["series.csv"]
    assert entry == integrity.file_entry(summary.runs[0].folder / "series.csv")


@pytest.mark.parametrize("how", ["deleted", "emptied", "halved", "halved at a line", "torn"])
def test_a_damaged_series_is_named_and_rerun(finished, how):
    study, summary, calls = finished
    victim = _victim(summary)
    damage(victim.folder / "series.csv", how)
    states = {s.key: s for s in sweep.plan(study)}
    again = states[victim.key]
    assert again.status == sweep.Status.PENDING
    assert again.found.state == CaseState.DAMAGED
    assert "series.csv" in again.warning and victim.label in again.warning
    result = sweep.sweep(study, jobs=1)
    assert calls == [victim.label], "only the damaged run reruns"
    assert result.count(sweep.Status.REUSED) == 5 and result.count(sweep.Status.DONE) == 1
    assert CaseStore(study.output_dir).check(victim.key).state == CaseState.DONE


@pytest.mark.parametrize("how", ["deleted", "emptied", "halved at a line", "torn"])
def test_compare_never_uses_a_damaged_series(finished, how):
    study, summary, _ = finished
    victim = _victim(summary)
    intact = compare.compare_study(study, plots=False).table
    damage(victim.folder / "series.csv", how)
    report = compare.compare_study(study, plots=False)
    (line,) = report.missing
    assert victim.key in line and "damaged" in line and str(victim.folder / "series.csv") in line
    lost = (intact["method"] == "reduced_weight") & (intact["theta_deg"] == victim.spec.theta_deg)
    assert lost.sum() == 4
    # that condition's reduced-weight rows are left out, everything else is as it was
    assert report.table.equals(intact[~lost].reset_index(drop=True))


def test_store_read_checks_the_bytes_it_returns(finished):
    study, summary, _ = finished
    victim = _victim(summary)
    store = CaseStore(study.output_dir)
    assert store.read(victim.key, "series.csv") == (victim.folder / "series.csv").read_bytes()
    damage(victim.folder / "series.csv", "torn")
    with pytest.raises(integrity.DamagedFile, match="series.csv"):
        store.read(victim.key, "series.csv")


def test_a_done_json_without_checksums_is_not_believed(finished):
    study, summary, _ = finished
    victim = _victim(summary)
    (victim.folder / "done.json").write_text(json.dumps({"key": victim.key, "label": victim.label}))
    check = CaseStore(study.output_dir).check(victim.key)
    assert check.state == CaseState.DAMAGED and "no checksums" in check.detail


def test_the_sweep_command_prints_a_warning_naming_the_damaged_run(
    finished, tmp_path, monkeypatch, solver_looks_installed
):
    study, summary, calls = finished
    victim = _victim(summary)
    damage(victim.folder / "series.csv", "halved")
    result = runner.invoke(app, ["sweep", str(study.path), "--output", str(study.output_dir), "-j", "1"])
    assert result.exit_code == 0, result.output
    # the study's own warning (tiny's grain is not one FJS-1 was calibrated on) aside
    warning = [w for w in result.output.splitlines() if w.startswith("warning:") and "was calibrated on" not in w]
    assert len(warning) == 1 and victim.label in warning[0] and "series.csv" in warning[0]
    assert "1 run, 5 reused, 0 failed" in result.output
    assert "Traceback" not in result.output


def test_the_compare_command_names_the_damaged_file(finished):
    study, summary, _ = finished
    victim = _victim(summary)
    first = runner.invoke(app, ["sweep", str(study.path), "--output", str(study.output_dir)])
    assert first.exit_code == 0 and "0 run, 6 reused" in first.output  # and study.yaml is saved
    damage(victim.folder / "series.csv", "emptied")
    result = runner.invoke(app, ["compare", str(study.output_dir), "--no-plots"])
    assert result.exit_code == 0, result.output
    assert str(victim.folder / "series.csv") in result.output.replace("\n", "")
    assert "Traceback" not in result.output
