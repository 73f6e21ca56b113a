"""`gslrun sweep --vtk` after a finished sweep renders the snapshots it lacks (issue 38, item 2).

write_vtk is not in a run's key, so the runs are reused; before, no post/
appeared and nothing was said. The solver is a stand-in here (it writes a
series, and post/soil_*.vtk when asked).
"""

import json

import pandas as pd
from typer.testing import CliRunner

from gslrun.batch import run_study, sweep, vtk_render
from gslrun.cli import app
from gslrun.plan.study import load_study


def fake_execute(calls):
    def execute(study, state, profile, write_vtk=False):
        calls.append((state.label, write_vtk, profile.ranks))
        state.folder.mkdir(parents=True, exist_ok=True)
        frame = {"t": [0.0, 1.0], "s": [0.1, 0.2], "h": [0.01, 0.01], "P": [1.0, 1.0], "V": [0.1, 0.1]}
        pd.DataFrame(frame).to_csv(state.folder / "series.csv", index=False)
        (state.folder / "meta.json").write_text(json.dumps({"ranks": 1}))
        if write_vtk:
            (state.folder / "post").mkdir(exist_ok=True)
            (state.folder / "post" / "soil_0.vtk").write_text("vtk")
        return {"solver_wall_s": 0.0}

    return execute


def test_vtk_after_the_runs_renders_the_reused_runs_and_keeps_their_results(write_study, tmp_path, monkeypatch):
    calls = []
    monkeypatch.setattr(sweep, "execute_run", fake_execute(calls))
    study = load_study(write_study(), output_dir=tmp_path / "out")
    run_study.run_study(study, jobs=1)
    assert len(calls) == 4 and not any(vtk for _, vtk, _ in calls)
    states = sweep.plan(study)
    before = {s.key: (s.folder / "done.json").read_bytes() for s in states}
    calls.clear()
    lines = []
    done = run_study.run_study(study, jobs=1, write_vtk=True, on_vtk=lines.append)
    assert done.summary.count(sweep.Status.REUSED) == 4
    assert sorted(calls) == sorted((s.label, True, 1) for s in states)
    assert [why for _, why in done.vtk] == [None] * 4
    for state in sweep.plan(study):
        assert state.status == sweep.Status.REUSED  # still verified: the results were not touched
        assert (state.folder / "done.json").read_bytes() == before[state.key]
        assert vtk_render.has_vtk(state.folder)
        rendered = json.loads((state.folder / "post" / vtk_render.RENDERED).read_text())
        assert rendered["series_identical"] and rendered["rendered_after_the_run"]
    assert not list((study.output_dir / "runs").glob(".*"))  # no scratch left
    assert any("made without snapshots" in line for line in lines)
    # a second --vtk has nothing to do
    calls.clear()
    assert run_study.run_study(study, jobs=1, write_vtk=True).vtk == [] and calls == []


def test_the_cli_says_what_it_rendered(write_study, tmp_path, monkeypatch, solver_looks_installed):
    monkeypatch.setattr(sweep, "execute_run", fake_execute([]))
    study = write_study()
    out = tmp_path / "out"
    runner = CliRunner()
    assert runner.invoke(app, ["sweep", str(study), "--output", str(out), "-j", "1"]).exit_code == 0
    result = runner.invoke(app, ["sweep", str(study), "--output", str(out), "-j", "1", "--vtk"])
    assert result.exit_code == 0, result.output
    assert "VTK snapshots rendered for 4 reused run(s)" in result.output


def test_with_a_batch_executor_it_says_what_to_run(write_study, tmp_path, monkeypatch):
    monkeypatch.setattr(sweep, "execute_run", fake_execute([]))
    study = load_study(write_study(), output_dir=tmp_path / "out")
    run_study.run_study(study, jobs=1)

    class Batch:  # stands in for the Slurm executor: nothing pending, so it is not asked to run
        def run(self, study, store, states, on_change, write_vtk, start):
            return sweep.SweepSummary(states, 0.0)

    done = run_study.run_study(study, write_vtk=True, executor=Batch())
    assert len(done.vtk) == 4
    assert all("gslrun sweep --vtk" in why and "local" in why for _, why in done.vtk)
