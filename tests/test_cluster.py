"""Cluster settings and the Slurm dry run: checked input, the jobs a sweep would submit.

No Slurm is needed here (tests/test_slurm.py submits to a real one).
"""

import shutil
from pathlib import Path

import pytest
import yaml
from typer.testing import CliRunner

from gslrun.batch.cluster import load_settings, time_minutes, time_text
from gslrun.cli import app
from gslrun.errors import ConfigError
from gslrun.run import engine

runner = CliRunner()


@pytest.mark.parametrize(
    "text, minutes",
    [
        (90, 90),
        ("90", 90),
        ("30:30", 31),
        ("1:00:00", 60),
        ("04:00:00", 240),
        ("1-00", 1440),
        ("1-12:30", 2190),
        ("2-00:00:01", 2881),
    ],
)
def test_time_limits_in_sbatch_forms(text, minutes):
    assert time_minutes(text) == minutes


@pytest.mark.parametrize("text", ["", "abc", "1:2:3:4", "0", True, 1.5, "-5"])
def test_bad_time_limits_are_refused(text):
    with pytest.raises(ValueError):
        time_minutes(text)


def test_a_profile_with_command_line_options_over_it(tmp_path):
    profile = tmp_path / "site.yaml"
    profile.write_text(
        yaml.safe_dump(
            {
                "partition": "compute",
                "account": "rover",
                "time": "12:00:00",
                "ranks": 8,
                "cpus_per_rank": 2,
                "sbatch": ["--qos=long", "--exclusive"],
                "setup": ["module load openmpi"],
            }
        )
    )
    settings = load_settings(profile, ranks=4, partition="debug")
    options = settings.sbatch_options()
    assert options == {
        "partition": "debug",
        "account": "rover",
        "time": "12:00:00",
        "nodes": "1",
        "ntasks": "4",
        "cpus-per-task": "2",
        "qos": "long",
        "exclusive": True,
    }
    assert settings.setup == ("module load openmpi",)


@pytest.mark.parametrize(
    "content, named",
    [
        ({"partion": "x"}, "partion: unknown key"),
        ({"ranks": 0}, "ranks:"),
        ({"ranks": "4"}, "ranks:"),
        ({"time": "soon"}, "time: 'soon' is not a Slurm time limit"),
        ({"sbatch": ["qos=long"]}, "sbatch.0: 'qos=long' is not an sbatch option"),
        ({"sbatch": ["--ntasks=3"]}, "--ntasks is set by gslrun"),
        ({"mem": "lots"}, "mem: 'lots' is not an sbatch memory size"),
        ({"launcher": "aprun"}, "launcher:"),
        ({"poll_s": 0}, "poll_s:"),
    ],
)
def test_a_bad_profile_names_the_file_and_the_field(tmp_path, content, named):
    profile = tmp_path / "site.yaml"
    profile.write_text(yaml.safe_dump(content))
    with pytest.raises(ConfigError) as err:
        load_settings(profile)
    assert str(profile) in str(err.value) and named in str(err.value)


def test_ranks_must_fill_the_nodes_evenly():
    with pytest.raises(ConfigError, match=r"ranks \(6\) must be a multiple of nodes \(4\)"):
        load_settings(None, ranks=6, nodes=4)


def test_bad_cluster_options_are_named(write_study):
    study = write_study()
    result = runner.invoke(app, ["sweep", str(study), "--executor", "slurm", "--time", "later", "--dry-run"])
    assert result.exit_code == 2 and "--time: 'later' is not a Slurm time limit" in result.output
    result = runner.invoke(app, ["sweep", str(study), "--partition", "compute", "--dry-run"])
    assert result.exit_code == 2 and "--partition: only with --executor slurm" in result.output
    result = runner.invoke(app, ["sweep", str(study), "--executor", "pbs", "--dry-run"])
    assert result.exit_code == 2 and "--executor: unknown executor 'pbs'" in result.output
    result = runner.invoke(app, ["sweep", str(study), "--executor", "slurm", "-j", "2", "--dry-run"])
    assert result.exit_code == 2 and "Slurm decides" in result.output


def test_the_dry_run_lists_the_jobs_and_their_sbatch_options(write_study, tmp_path, monkeypatch):
    monkeypatch.setenv("GSLRUN_BED_CACHE", str(tmp_path / "beds"))
    study = write_study()  # 2 conditions x (target, GSL test): 4 runs on 2 beds (lunar, Earth gravity)
    profile = tmp_path / "site.yaml"
    profile.write_text(yaml.safe_dump({"partition": "compute", "ranks": 4, "time": "02:00:00"}))
    result = runner.invoke(
        app,
        [
            "sweep",
            str(study),
            "--executor",
            "slurm",
            "--cluster",
            str(profile),
            "--account",
            "rover",
            "--sbatch=--qos=short",
            "--dry-run",
            "--output",
            str(tmp_path / "out"),
        ],
    )
    assert result.exit_code == 0, result.output
    text = " ".join(result.output.split())
    assert "6 Slurm jobs" in text
    assert (
        "sbatch options of every job: --partition=compute --account=rover --time=02:00:00 --nodes=1 "
        "--ntasks=4 --cpus-per-task=1 --qos=short"
    ) in text
    assert "in each job: mpirun -np 4 liggghts" in text
    assert text.count("settles the bed of 2 run(s)") == 2
    assert text.count("--dependency=afterok:<t.bed.") == 4 and text.count("--kill-on-invalid-dep=yes") == 4
    assert not (tmp_path / "out" / "slurm").exists(), "a dry run submits nothing"


def test_a_bed_in_the_cache_needs_no_job(write_study, tmp_path, monkeypatch):
    from gslrun.batch import sweep
    from gslrun.batch.slurm_sweep import SlurmExecutor
    from gslrun.plan.study import load_study

    monkeypatch.setenv("GSLRUN_BED_CACHE", str(tmp_path / "beds"))
    study = load_study(write_study(), output_dir=tmp_path / "out")
    executor = SlurmExecutor(load_settings(None))
    states = sweep.plan(study)
    assert [j.kind for j in executor.plan_jobs(study, states)] == ["bed", "bed", "run", "run", "run", "run"]
    states[0].status = sweep.Status.REUSED  # a finished run is not submitted
    runs = [j for j in executor.plan_jobs(study, states) if j.kind == "run"]
    assert [j.runs[0].label for j in runs] == [s.label for s in states[1:]]


@pytest.mark.skipif(not shutil.which("srun"), reason="srun not installed")
def test_srun_launches_the_ranks_inside_an_allocation(solver_looks_installed):
    profile = engine.LaunchProfile(ranks=4, launcher="srun", launcher_args=("--mpi=pmix",))
    cmd = profile.command(Path("deck.in"))
    assert cmd[2].endswith("srun") and cmd[3:7] == ["--ntasks", "4", "--kill-on-bad-exit=1", "--mpi=pmix"]
    assert "mpirun" not in " ".join(cmd)
    assert engine.LaunchProfile(ranks=1, launcher="srun").command(Path("deck.in"))[2].endswith("liggghts")


def test_the_profile_in_the_slurm_how_to_is_valid(tmp_path):
    text = (Path(__file__).resolve().parent.parent / "docs" / "how-to" / "run-on-slurm.md").read_text()
    block = text.split("```yaml\n", 1)[1].split("```", 1)[0]
    profile = tmp_path / "site.yaml"
    profile.write_text(block)
    settings = load_settings(profile)
    assert settings.ranks == 4 and settings.time_min == 240 and settings.partition == "compute"
    assert settings.sbatch_options()["constraint"] == "skylake"
    # the profile `gslrun init --slurm-profile` writes is this one, under a header of comments
    from gslrun.io import shipped

    written = shipped.slurm_profile_path().read_text()
    header, body = written.split("partition: compute ", 1)
    assert "partition: compute " + body == block and all(line.startswith("#") for line in header.splitlines())
    assert load_settings(shipped.slurm_profile_path()) == settings


@pytest.mark.parametrize(
    "hours, minutes", [(0.0, 30), (0.1, 30), (1 / 6, 30), (0.2, 45), (0.3, 60), (0.7313, 135), (2.0, 360), (46.8, 8430)]
)
def test_a_time_limit_from_an_estimate_is_three_times_it_rounded_up_with_a_floor(hours, minutes):
    from gslrun.batch.cluster import time_for_estimate

    assert time_for_estimate(hours) == minutes


@pytest.mark.parametrize("hours", [-1.0, float("nan"), float("inf")])
def test_a_time_limit_needs_a_sensible_estimate(hours):
    from gslrun.batch.cluster import time_for_estimate

    with pytest.raises(ValueError):
        time_for_estimate(hours)


def test_with_no_time_given_each_job_asks_for_its_estimate_with_a_margin(write_study, tmp_path, monkeypatch):
    from gslrun.batch import estimate, sweep
    from gslrun.batch.cluster import TIME_SAFETY, TIME_STEP_MIN
    from gslrun.batch.slurm_sweep import SlurmExecutor
    from gslrun.plan.study import load_study

    monkeypatch.setenv("GSLRUN_BED_CACHE", str(tmp_path / "beds"))
    # the paper scene (3.1 M grains): at 64 ranks a lunar run is estimated at about 0.7 h
    study = load_study(
        write_study({"fidelity": "paper", "durations": {"sink": 0.4, "drive": 1.5}}), output_dir=tmp_path / "out"
    )
    states = sweep.plan(study)
    jobs = SlurmExecutor(load_settings(None, ranks=64)).plan_jobs(study, states)
    costs = {
        s.key: c for s, c in zip(states, estimate.estimate_runs(study, [(s.label, s.spec) for s in states], ranks=64))
    }
    for job in jobs:
        wall_min = 60 * (
            costs[job.key].wall_hours if job.kind == "run" else costs[job.runs[0].key].bed.core_hours_max / 64
        )
        assert TIME_SAFETY * wall_min <= job.time_min < TIME_SAFETY * wall_min + TIME_STEP_MIN, job.name
    lunar = [j for j in jobs if j.kind == "run" and j.runs[0].spec.gravity < 2]
    assert lunar and all(j.time_min > 60 for j in lunar), "a lunar run of the paper scene outgrows the old fixed hour"
    bed = next(j for j in jobs if j.kind == "bed" and j.bed_spec.gravity < 2)
    run = next(j for j in jobs if j.kind == "run" and j.bed is bed)
    assert bed.time_min > run.time_min, "a bed of the most settling chunks takes longer than a run on it"
    assert SlurmExecutor(load_settings(None, ranks=64)).sbatch_options(run)["time"] == time_text(run.time_min)
    # a limit given is every job's
    given = SlurmExecutor(load_settings(None, ranks=64, time="04:00:00"))
    assert {j.time_min for j in given.plan_jobs(study, states)} == {240}


def test_the_dry_run_shows_the_time_limits_from_the_estimate(write_study, tmp_path, monkeypatch):
    monkeypatch.setenv("GSLRUN_BED_CACHE", str(tmp_path / "beds"))
    study = write_study({"fidelity": "paper", "durations": {"sink": 0.4, "drive": 1.5}})
    result = runner.invoke(
        app,
        ["sweep", str(study), "--executor", "slurm", "--ranks", "64", "--dry-run", "--output", str(tmp_path / "out")],
        env={"COLUMNS": "250"},
    )
    assert result.exit_code == 0, result.output
    text = " ".join(result.output.split())
    assert "time limits (no --time given): 3 x each job's estimated wall time at 64 rank(s)" in text
    common = text.split("sbatch options of every job:")[1].split("time limits")[0]
    assert "--time" not in common
    # the lunar target run of the paper scene, its far field parked: 26.4 core-hours at 64 ranks
    # -> 0.41 h -> 3 x, up to 15 min
    assert text.count("--time=01:15:00") == 2, text


def _paper_study(write_study, tmp_path, monkeypatch):
    monkeypatch.setenv("GSLRUN_BED_CACHE", str(tmp_path / "beds"))
    return write_study({"fidelity": "paper", "durations": {"sink": 0.4, "drive": 1.5}})


def test_limits_below_the_estimate_are_named_in_the_dry_run_and_refused_at_submission(
    write_study, tmp_path, monkeypatch
):
    """Issue 38 item 3: the Slurm how-to's profile (4 ranks, 04:00:00) on the paper preset: beds of 15-37 h, runs over 1G."""
    study = _paper_study(write_study, tmp_path, monkeypatch)
    profile = tmp_path / "site.yaml"
    profile.write_text(yaml.safe_dump({"partition": "compute", "ranks": 4, "time": "04:00:00", "mem": "1G"}))
    where = ["--executor", "slurm", "--cluster", str(profile), "--output", str(tmp_path / "out")]
    dry = runner.invoke(app, ["sweep", str(study), *where, "--dry-run"])
    assert dry.exit_code == 0, dry.output
    text = " ".join(dry.output.split())
    assert "the sweep would submit nothing" in text
    assert (
        "t.bed.g=1.635_s1_" in text and "time limit 04:00:00 (4 h) is below its estimated wall time of 36.8 h" in text
    )
    # a run, its far field parked, fits the time (26.4 core-hours at 64 ranks, 1.8 h at 4) but
    # not the memory: it reads the whole bed before it parks the far field
    assert "t.run.target_w=1pi_th=+0_s1: time limit" not in text
    assert (
        "t.run.target_w=1pi_th=+0_s1: --mem=1G (1,024 MB per node) is below its 4 rank(s) per node x 1,053 MB per rank = 4,213 MB"
        in text
    )
    # submitting: refused before anything reaches sbatch
    result = runner.invoke(app, ["sweep", str(study), *where])
    assert result.exit_code == 2 and "nothing submitted: 8 job limit(s) below the estimate" in " ".join(
        result.output.split()
    )
    assert "--accept-limits" in result.output
    assert not (tmp_path / "out" / "slurm").exists()
    assert runner.invoke(app, ["sweep", str(study), "--accept-limits", "--dry-run"]).exit_code == 2  # slurm only


def test_limits_at_or_above_the_estimate_pass(write_study, tmp_path, monkeypatch):
    from gslrun.batch import sweep
    from gslrun.batch.slurm_sweep import SlurmExecutor, mem_megabytes
    from gslrun.plan.study import load_study

    study = load_study(_paper_study(write_study, tmp_path, monkeypatch), output_dir=tmp_path / "out")
    states = sweep.plan(study)
    # no --time: 3 x each estimate; memory for 64 ranks of about 104 MB on 4 nodes
    executor = SlurmExecutor(load_settings(None, ranks=64, nodes=4, mem="2G"))
    jobs = executor.plan_jobs(study, states)
    assert executor.limit_problems(jobs) == []
    short = SlurmExecutor(load_settings(None, ranks=64, mem="1G"))  # 64 ranks on one node
    lines = short.limit_problems(short.plan_jobs(study, states))
    assert len(lines) == len(jobs) and all("64 rank(s) per node x 1" in line for line in lines)
    assert mem_megabytes("8G") == 8192 and mem_megabytes("512M") == 512 and mem_megabytes("4000") == 4000
    assert mem_megabytes("2048K") == 2
