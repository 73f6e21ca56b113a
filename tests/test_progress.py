"""Progress inside a run and on bed settles, on stderr, with --quiet and --verbose (issue 38, item 10).

Before: nothing was shown within a run, a bed settle was not announced, the
sweep's progress went to stdout among its tables while wheel-run used
stderr, and there was no --quiet or --verbose. The solver's stdout.txt is
written by a stand-in here, as LIGGGHTS writes it.
"""

import logging
import time

import pandas as pd
from typer.testing import CliRunner

from gslrun.batch import progress, sweep
from gslrun.cli import app
from gslrun.plan.study import load_study

HEAD = "LIGGGHTS (Version LIGGGHTS-PUBLIC 3.8.0)\nGSLRUN_RAYLEIGH t_R=0.0008 dt=0.0002 fraction=0.25\n"
SINK = "GSLRUN_PHASE sink step=1000\n    Step    Atoms   ke_soil\n    1000     1094   0.1\n    1500     1094   0.1\nLoop time of 0.1 on 1 procs\n"
DRIVE = "GSLRUN_PHASE drive step=2000\n    Step    Atoms   ke_soil\n    2000     1094   0.1\n    2500     1094   0.1\n"


def test_a_run_s_simulated_time_is_read_from_its_output_as_it_grows(tmp_path):
    log = tmp_path / "stdout.txt"
    log.write_text(HEAD)
    follow = progress.LogFollower(log)
    assert progress.run_line(follow.update(), 0.4, 1.5) is None  # the bed is being read
    with open(log, "a") as handle:
        handle.write(SINK + "    16")  # a line not written whole yet is left for the next look
    line = progress.run_line(follow.update(), 0.4, 1.5)
    assert line == "sinking in, 0.1 s of at most 1.9 s simulated (5 %)"
    with open(log, "a") as handle:
        handle.write("00     1094   0.1\n" + DRIVE)
    line = progress.run_line(follow.update(), 0.4, 1.5)
    # sunk 0.2 s, driven 0.1 of 1.5 s: 0.3 of 1.7 s
    assert line == "driving, 0.1 of 1.5 s driven; 0.3 of 1.7 s simulated (18 %)"


def test_a_bed_settle_s_time_out_of_the_most_it_may_take(tmp_path):
    log = tmp_path / "stdout.txt"
    log.write_text(HEAD + "    Step    Atoms   ke_soil\n       0     5000   1.0\n     500     5000   0.5\n")
    state = progress.LogFollower(log).update()
    assert progress.bed_line(state, 5000) == "pouring and settling, 0.1 s of at most 1 s simulated (10 %)"
    assert progress.bed_line(progress.LogState(), 5000) == "placing its grains"


def test_the_watcher_says_where_each_run_and_bed_is_once_per_change(write_study, tmp_path):
    study = load_study(write_study(), output_dir=tmp_path / "out")
    states = sweep.plan(study)
    run = states[0]
    run.status = sweep.Status.RUNNING
    run.folder.mkdir(parents=True)
    (run.folder / "stdout.txt").write_text(HEAD + SINK)
    cache = tmp_path / "beds"
    settle = cache / ".bed-abc123.999.ff.tmp"
    settle.mkdir(parents=True)
    (settle / "stdout.txt").write_text(HEAD)
    said = []
    watcher = progress.Watcher(
        states, said.append, 60, cache, {"abc123": ("bed abc123 (g = 1.635 m/s2, seed 1)", 5000)}
    )
    lines = watcher.look()
    assert lines == [
        f"{run.label}: sinking in, 0.1 s of at most {run.spec.sink_time + run.spec.drive_time:.3g} s simulated (14 %)",
        "settling bed abc123 (g = 1.635 m/s2, seed 1): placing its grains",
    ]
    assert watcher.look() == []  # nothing moved: nothing said
    assert all(line[2] == ":" for line in said)  # each with its time


def slow_fake(study, state, profile, write_vtk=False):
    """Writes its stdout.txt as the solver would, in steps, then a series."""
    state.folder.mkdir(parents=True, exist_ok=True)
    log = state.folder / "stdout.txt"
    log.write_text(HEAD + SINK)
    time.sleep(0.4)
    with open(log, "a") as handle:
        handle.write(DRIVE)
    time.sleep(0.4)
    logging.getLogger("gslrun.batch.sweep").info("a step only --verbose shows")
    frame = {"t": [0.0, 1.0], "s": [0.1, 0.2], "h": [0.01, 0.01], "P": [1.0, 1.0], "V": [0.1, 0.1]}
    pd.DataFrame(frame).to_csv(state.folder / "series.csv", index=False)
    return {"solver_wall_s": 0.0}


def sweep_with(write_study, tmp_path, monkeypatch, *flags):
    monkeypatch.setattr(sweep, "execute_run", slow_fake)
    monkeypatch.setenv("GSLRUN_PROGRESS_S", "0.1")
    study = write_study({"conditions": {"grid": {"omega": ["pi"], "theta_deg": [0]}}})
    result = CliRunner().invoke(app, ["sweep", str(study), "-j", "2", "--output", str(tmp_path / "out"), *flags])
    assert result.exit_code == 0, result.output
    return result


def test_progress_goes_to_stderr_and_the_tables_to_stdout(write_study, tmp_path, monkeypatch, solver_looks_installed):
    result = sweep_with(write_study, tmp_path, monkeypatch)
    assert "sinking in, 0.1 s of at most" in result.stderr and "driving, 0.1 of" in result.stderr
    assert "[1/2] done" in result.stderr and "[1/2]" not in result.stdout
    assert "sinking in" not in result.stdout
    assert "2/2 finished (2 run, 0 reused)" in result.stdout and "runs: 2 run, 0 reused, 0 failed" in result.stdout
    assert "a step only --verbose shows" not in result.stderr


def test_quiet_says_only_the_summary(write_study, tmp_path, monkeypatch, solver_looks_installed):
    result = sweep_with(write_study, tmp_path, monkeypatch, "--quiet")
    # warnings still show (here the study's: tiny's grain is not one FJS-1 was calibrated on); progress does not
    lines = result.stderr.strip().splitlines()
    assert lines and all(line.startswith("warning:") and "was calibrated on" in line for line in lines)
    assert "runs: 2 run, 0 reused, 0 failed" in result.stdout


def test_verbose_says_every_step_logged(write_study, tmp_path, monkeypatch, solver_looks_installed):
    monkeypatch.delenv("GSLRUN_PROGRESS_S", raising=False)
    result = sweep_with(write_study, tmp_path, monkeypatch, "--verbose")
    assert "a step only --verbose shows" in result.stderr
    bad = CliRunner().invoke(app, ["sweep", str(write_study()), "-q", "-v", "--dry-run"])
    assert bad.exit_code == 2 and "give one of them" in bad.output


def test_a_bed_settle_is_announced(write_study, tmp_path, monkeypatch, solver_looks_installed):
    from gslrun.batch import bedcache
    from gslrun.run.bed import DATA, RESTART, SURFACE

    def settle(bspec, folder, profile):
        for name in (RESTART, DATA):
            (folder / name).write_text(name)
        (folder / SURFACE).write_text("x,z\n0,0.04\n1,0.04\n")
        return {"key": bspec.key(), "n_grains": 10, "settle_wall_time_s": 0.0}

    def on_bed(study, state, profile, write_vtk=False):
        from gslrun.run.wheel_run import bed_spec_for

        bedcache.get_bed(bed_spec_for(sweep.wheel_spec(study, state)), sweep.bed_cache_dir(study))
        return slow_fake(study, state, profile)

    monkeypatch.setattr(bedcache, "settle_bed", settle)
    monkeypatch.setattr(sweep, "execute_run", on_bed)
    monkeypatch.setenv("GSLRUN_BED_CACHE", str(tmp_path / "beds"))
    study = write_study({"conditions": {"grid": {"omega": ["pi"], "theta_deg": [0]}}})
    result = CliRunner().invoke(app, ["sweep", str(study), "-j", "1", "--output", str(tmp_path / "out")])
    assert result.exit_code == 0, result.output
    assert result.stderr.count("settling bed ") >= 2 and result.stderr.count(" settled in ") == 2
