"""Provenance: every run and bed record and every report says who made it, with which LIGGGHTS build;
the build decides reuse without entering any key (issue 38, must 2).

The solver is replaced by stand-ins here (the build by a monkeypatched
``provenance.solver_build``); one test asks the real binary for its banner.
"""

import json
import math
import shutil

import numpy as np
import pandas as pd
import pytest
from conftest import tiny_wheel_spec
from typer.testing import CliRunner

from gslrun import __version__
from gslrun.analysis import compare
from gslrun.batch import bedcache, run_study, sweep
from gslrun.cli import app
from gslrun.plan.study import load_study
from gslrun.run.bed import DATA, META, RESTART, SURFACE
from gslrun.run.wheel_run import bed_spec_for
from gslrun.store import provenance

HERE = {"version": "LIGGGHTS (Version LIGGGHTS-PUBLIC 3.8.0, compiled 2022-01-26 by buildd)", "package": None}
OTHER = {"version": "LIGGGHTS (Version LIGGGHTS-PUBLIC 3.7.0, compiled 2019-05-01 by me)", "package": None}


def fake_execute(calls):
    def execute(study, state, profile, write_vtk=False):
        calls.append(state.label)
        state.folder.mkdir(parents=True, exist_ok=True)
        t = np.linspace(0.0, state.spec.drive_time, 50)
        frame = {"t": t, "V": 0.1 + 0 * t, "s": 0.2 + 0 * t, "h": 0.01 + 0 * t, "P": 1.0 + 0 * t}
        pd.DataFrame(frame).to_csv(state.folder / "series.csv", index=False)
        (state.folder / "meta.json").write_text(json.dumps({"sink": {"settled": True, "end_time": 0.2}}))
        return {"solver_wall_s": 0.0}

    return execute


@pytest.fixture
def build(monkeypatch):
    """The build 'here': HERE until a test sets another."""
    current = {"build": dict(HERE, binary="/usr/bin/liggghts")}
    monkeypatch.setattr(provenance, "solver_build", lambda binary="liggghts": current["build"])
    monkeypatch.delenv(provenance.ACCEPT_ENV, raising=False)
    return current


def done_records(study):
    return [json.loads(p.read_text()) for p in sorted((study.output_dir / "runs").glob("*/done.json"))]


def test_a_run_record_carries_version_build_host_command_and_time(write_study, tmp_path, monkeypatch, build):
    monkeypatch.setattr(sweep, "execute_run", fake_execute([]))
    monkeypatch.setattr("sys.argv", ["gslrun", "sweep", "study.yaml", "-j", "2"])
    study = load_study(write_study(), output_dir=tmp_path / "out")
    sweep.sweep(study, jobs=2)
    for record in done_records(study):
        prov = record["provenance"]
        assert prov["gslrun"] == __version__
        assert prov["liggghts"]["version"] == HERE["version"]
        assert prov["host"] and prov["time"].endswith("Z")
        assert prov["command"] == "gslrun sweep study.yaml -j 2"


def test_reuse_is_refused_for_another_build_naming_both_and_what_to_do(write_study, tmp_path, monkeypatch, build):
    calls = []
    monkeypatch.setattr(sweep, "execute_run", fake_execute(calls))
    study = load_study(write_study(), output_dir=tmp_path / "out")
    keys_before = sorted(s.key for s in sweep.plan(study))
    run_study.run_study(study, jobs=1)
    assert len(calls) == 4
    build["build"] = dict(OTHER, binary="/opt/liggghts/bin/liggghts")
    # the build is not in the key: the same folders, now refused
    assert sorted(s.key for s in sweep.plan(study)) == keys_before
    with pytest.raises(provenance.OtherBuild) as refused:
        run_study.run_study(study, jobs=1)
    text = str(refused.value)
    assert HERE["version"] in text and OTHER["version"] in text
    assert "4 finished run(s)" in text and "--accept-build" in text and "--output" in text
    assert refused.value.exit_code == 8 and len(calls) == 4
    # accepted: reused as they are
    done = run_study.run_study(study, jobs=1, accept_build=True)
    assert done.summary.count(sweep.Status.REUSED) == 4 and len(calls) == 4
    # the CLI: the same refusal, exit code 8; with --accept-build, nothing runs
    runner = CliRunner()
    result = runner.invoke(app, ["sweep", str(study.path), "--output", str(study.output_dir)])
    assert result.exit_code == 8 and "another LIGGGHTS build" in result.output
    dry = runner.invoke(app, ["sweep", str(study.path), "--output", str(study.output_dir), "--dry-run"])
    assert dry.exit_code == 0 and "the sweep would refuse to start" in dry.output


def test_a_record_from_before_the_build_was_kept_is_reused_with_one_note(write_study, tmp_path, monkeypatch, build):
    calls = []
    monkeypatch.setattr(sweep, "execute_run", fake_execute(calls))
    study = load_study(write_study(), output_dir=tmp_path / "out")
    run_study.run_study(study, jobs=1)
    for path in sorted((study.output_dir / "runs").glob("*/done.json")):
        record = json.loads(path.read_text())
        del record["provenance"]  # as an older gslrun wrote it (done.json is not in its own manifest)
        path.write_text(json.dumps(record))
    build["build"] = dict(OTHER, binary="/opt/liggghts")
    notes = []
    done = run_study.run_study(study, jobs=1, on_note=notes.append)
    assert done.summary.count(sweep.Status.REUSED) == 4 and len(calls) == 4
    assert len(notes) == 1 and "4 finished run(s)" in notes[0] and "reused as they are" in notes[0]


def fake_settle(bspec, folder, profile):
    for name in (RESTART, DATA):
        (folder / name).write_text(name)
    (folder / SURFACE).write_text("x,z\n0,0.04\n1,0.04\n")
    return {"key": bspec.key(), "n_grains": 10, "settle_wall_time_s": 0.0}


def test_a_bed_records_its_build_and_is_refused_under_another(tmp_path, monkeypatch, build):
    monkeypatch.setattr(bedcache, "settle_bed", fake_settle)
    spec = bed_spec_for(tiny_wheel_spec())
    cache = tmp_path / "beds"
    bed = bedcache.get_bed(spec, cache)
    meta = json.loads((bed.folder / META).read_text())
    assert meta["provenance"]["liggghts"]["version"] == HERE["version"]
    assert bedcache.get_bed(spec, cache).reused
    build["build"] = dict(OTHER, binary="/opt/liggghts")
    with pytest.raises(provenance.OtherBuild) as refused:
        bedcache.get_bed(spec, cache)
    assert str(bed.folder) in str(refused.value) and OTHER["version"] in str(refused.value)
    assert HERE["version"] in str(refused.value) and "GSLRUN_BED_CACHE" in str(refused.value)
    monkeypatch.setenv(provenance.ACCEPT_ENV, "1")
    assert bedcache.get_bed(spec, cache).reused
    monkeypatch.delenv(provenance.ACCEPT_ENV)
    del meta["provenance"]  # settled by an older gslrun: reused as it is
    (bed.folder / META).write_text(json.dumps(meta))
    assert bedcache.get_bed(spec, cache).reused


def test_a_sweep_refuses_a_cached_bed_of_another_build_before_running(write_study, tmp_path, monkeypatch, build):
    calls = []
    monkeypatch.setattr(sweep, "execute_run", fake_execute(calls))
    monkeypatch.setattr(bedcache, "settle_bed", fake_settle)
    study = load_study(write_study(), output_dir=tmp_path / "out")
    state = sweep.plan(study)[0]
    bedcache.get_bed(bed_spec_for(sweep.wheel_spec(study, state)), sweep.bed_cache_dir(study))
    build["build"] = dict(OTHER, binary="/opt/liggghts")
    with pytest.raises(provenance.OtherBuild, match=r"1 cached bed\(s\) settled with"):
        run_study.run_study(study, jobs=1)
    assert calls == []


def test_reports_carry_their_provenance(write_study, tmp_path, monkeypatch, build):
    monkeypatch.setattr(sweep, "execute_run", fake_execute([]))
    study = load_study(write_study(), output_dir=tmp_path / "out")
    run_study.run_study(study, jobs=1)
    report = compare.compare_study(study, plots=False)
    made = json.loads((report.folder / "provenance.json").read_text())
    assert made["gslrun"] == __version__ and made["liggghts"]["version"] == HERE["version"]
    assert made["runs_by_build"] == {HERE["version"] + " (/usr/bin/liggghts)": 4}
    text = (report.folder / "errors.md").read_text()
    assert "## Provenance" in text and HERE["version"] in text and made["command"] in text
    # predict's report and the exported file
    exported = tmp_path / "run.csv"
    runner = CliRunner()
    label, spec = next((label, spec) for label, spec in study.runs() if label.startswith("gsl"))
    result = runner.invoke(
        app, ["export", str(study.path), "--output", str(study.output_dir), "--run", label, "-o", str(exported)]
    )
    assert result.exit_code == 0, result.output
    head = exported.read_text()
    assert "# the run was made by gslrun" in head and HERE["version"] in head and "# exported by gslrun" in head
    out = tmp_path / "predicted"
    result = runner.invoke(
        app, ["predict", str(exported), "--omega", repr(spec.omega), "--out", str(out), "--no-plots"]
    )
    assert result.exit_code == 0, result.output
    assert "## Provenance" in (out / "errors.md").read_text()
    assert "made by gslrun" in (out / "prediction.csv").read_text()


@pytest.mark.solver
def test_the_real_binary_names_its_build():
    if shutil.which("liggghts") is None:
        pytest.skip("no liggghts")
    found = provenance.solver_build()
    assert found["version"].startswith("LIGGGHTS (Version")
    assert provenance.build_id(found) == found["version"]
    assert not math.isnan(len(found["binary"]))


@pytest.mark.solver
def test_asking_the_binary_for_its_build_leaves_no_log_in_the_current_folder(tmp_path, monkeypatch):
    """liggghts -h writes log.liggghts where it runs: a dry run left one in the user's folder."""
    if shutil.which("liggghts") is None:
        pytest.skip("no liggghts")
    monkeypatch.chdir(tmp_path)
    provenance._build_of.cache_clear()
    assert provenance.solver_build()["version"]
    assert list(tmp_path.iterdir()) == []
