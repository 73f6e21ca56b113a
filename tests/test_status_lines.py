"""The sweep's status lines say what is so (issue 38, item 9).

Before: a dry run ended its table with "0/6 finished; estimating time left
after the first run", and a sweep that reused every run with "6/6 finished;
estimating time left ..." above "0 run, 6 reused".
"""

import pandas as pd
from typer.testing import CliRunner

from gslrun.batch import sweep
from gslrun.cli import app
from gslrun.cli.views import status_caption
from gslrun.plan.study import load_study

runner = CliRunner()


def fake_execute(study, state, profile, write_vtk=False):
    state.folder.mkdir(parents=True, exist_ok=True)
    frame = {"t": [0.0, 1.0], "s": [0.1, 0.2], "h": [0.01, 0.01], "P": [1.0, 1.0], "V": [0.1, 0.1]}
    pd.DataFrame(frame).to_csv(state.folder / "series.csv", index=False)
    return {"solver_wall_s": 0.0}


def words(result) -> str:
    return " ".join(result.output.split())


def test_a_dry_run_says_it_runs_nothing(write_study, tmp_path):
    result = runner.invoke(app, ["sweep", str(write_study()), "--dry-run", "--output", str(tmp_path / "out")])
    text = words(result)
    assert result.exit_code == 0, text
    assert "dry run, nothing is run: 4 to run, 0 done already" in text
    assert "estimating" not in text and "finished" not in text


def test_a_fully_reused_sweep_has_nothing_left(write_study, tmp_path, monkeypatch, solver_looks_installed):
    monkeypatch.setattr(sweep, "execute_run", fake_execute)
    args = ["sweep", str(write_study()), "-j", "1", "--output", str(tmp_path / "out")]
    first = words(runner.invoke(app, args))
    assert "4/4 finished (4 run, 0 reused); nothing left to run" in first
    again = words(runner.invoke(app, args))
    assert "4/4 finished (0 run, 4 reused); nothing left to run" in again and "0 run, 4 reused, 0 failed" in again
    assert "estimating" not in again and "min left" not in again
    dry = words(runner.invoke(app, [*args, "--dry-run"]))
    assert "dry run, nothing is run: 0 to run, 4 done already" in dry


def test_under_way_it_says_what_is_left(write_study, tmp_path):
    states = sweep.plan(load_study(write_study(), output_dir=tmp_path / "out"))
    states[0].status = sweep.Status.RUNNING
    assert status_caption(states, 2) == "0/4 finished, 4 left; time left estimated once a run has finished"
    states[0].status, states[0].wall_s = sweep.Status.DONE, 10.0
    assert status_caption(states, 1).startswith("1/4 finished, 3 left; about ")
    for s in states:
        s.status = sweep.Status.FAILED
    assert status_caption(states, 1) == "4/4 finished (0 run, 0 reused, 4 failed); nothing left to run"
