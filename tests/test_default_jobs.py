"""`-j 0` (the default): the CPUs this process may use, divided by the ranks of each run (issue 38, item 4).

It was os.cpu_count(): every core of the machine whatever the affinity
(taskset, a cgroup cpuset, a Slurm allocation), and ignoring --ranks.
"""

import os

from typer.testing import CliRunner

from gslrun.batch import run_study, sweep
from gslrun.cli import app
from gslrun.io import procs


def test_the_default_is_the_affinity_over_the_ranks(monkeypatch):
    monkeypatch.setattr(os, "sched_getaffinity", lambda pid: {0, 1, 2, 3, 4, 5, 6, 7})
    monkeypatch.setattr(os, "cpu_count", lambda: 64)
    assert procs.usable_cpus() == 8
    assert [procs.default_jobs(r) for r in (1, 2, 3, 8, 16)] == [8, 4, 2, 1, 1]


def test_the_real_affinity_is_what_this_process_may_use():
    assert procs.usable_cpus() == len(os.sched_getaffinity(0))


def test_sweep_without_j_runs_affinity_over_ranks_at_once(write_study, tmp_path, monkeypatch):
    monkeypatch.setattr(os, "sched_getaffinity", lambda pid: set(range(6)))
    seen = {}

    def fake_run_study(study, **options):
        seen.update(options)
        raise SystemExit(0)

    monkeypatch.setattr(run_study, "run_study", fake_run_study)
    monkeypatch.setattr(run_study, "has_pending", lambda study: False)
    runner = CliRunner()
    runner.invoke(app, ["sweep", str(write_study()), "--ranks", "2", "--output", str(tmp_path / "out")])
    assert seen["jobs"] == 3 and seen["ranks"] == 2
    runner.invoke(app, ["sweep", str(write_study()), "--output", str(tmp_path / "out")])
    assert seen["jobs"] == 6


def test_the_run_loop_takes_the_same_default(write_study, tmp_path, monkeypatch):
    from gslrun.batch import caseloop
    from gslrun.plan.study import load_study

    monkeypatch.setattr(os, "sched_getaffinity", lambda pid: set(range(4)))
    pools = []
    real = caseloop.ThreadPoolExecutor

    def pool(max_workers, **kw):
        pools.append(max_workers)
        return real(max_workers=max_workers, **kw)

    def fails(study, state, profile, write_vtk=False):  # what runs does not matter here, only how many at once
        raise sweep.StoreError("stand-in")

    monkeypatch.setattr(caseloop, "ThreadPoolExecutor", pool)
    monkeypatch.setattr(sweep, "execute_run", fails)
    sweep.sweep(load_study(write_study(), output_dir=tmp_path / "out"), ranks=2)
    assert pools == [2]
