"""The study commands: sweep a study, compare its runs, predict from a test, export a run, the golden guard,
and the store's rekey. Each parses its options, makes one library call and prints (:mod:`.views`)."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Optional

import typer

from ..errors import ConfigError
from ..model.geometry import WheelGeometry
from . import views
from .logs import log_warnings
from .options import MAX_JOBS, integer, positive_seconds, real
from .views import out


def _study(path: Path, output: Path | None = None):
    """The study of a file or a sweep's output folder, its warnings printed."""
    from ..plan.study import load_study_or_folder

    study = load_study_or_folder(path, output)
    views.warn(study)
    return study


def sweep_cmd(
    study_file: Path = typer.Argument(..., help="Study YAML (see studies/)."),
    jobs: int = integer(
        0,
        "--jobs",
        "-j",
        ge=0,
        le=MAX_JOBS,
        help="Runs at once; 0: the CPUs this process may use (its affinity) divided by --ranks.",
    ),
    ranks: Optional[int] = integer(
        None, ge=1, le=MAX_JOBS, help="MPI ranks per run (default 1, or the cluster profile's)."
    ),
    dry_run: bool = typer.Option(
        False,
        "--dry-run",
        help="List the runs (with --executor slurm: the jobs and their sbatch options) and exit; run nothing.",
    ),
    timeout: Optional[float] = real(None, callback=positive_seconds, help="Wall-time limit per solver call, s."),
    vtk: bool = typer.Option(
        False,
        "--vtk",
        help="Also write particle and wheel VTK files for ParaView (post/ of each run folder); finished runs "
        "made without them are run again on their beds, one at a time, to write them (results kept).",
    ),
    output: Optional[Path] = typer.Option(None, help="Output folder; default runs/<study name>."),
    wait: bool = typer.Option(
        False,
        "--wait",
        help="If another sweep is writing to the output folder, wait for it to end "
        "(default: say who holds it and exit with code 6).",
    ),
    executor: str = typer.Option(
        "local",
        "--executor",
        metavar="local|slurm",
        help="local: run on this machine (default). slurm: one Slurm job per run "
        "and per bed to settle (docs/how-to/run-on-slurm.md).",
    ),
    cluster: Optional[Path] = typer.Option(
        None,
        "--cluster",
        metavar="PROFILE.yaml",
        help="Slurm settings from a profile file (docs/how-to/run-on-slurm.md); the options below override it.",
    ),
    partition: Optional[str] = typer.Option(None, help="Slurm partition of every job."),
    account: Optional[str] = typer.Option(None, help="Slurm account charged for the jobs."),
    time_limit: Optional[str] = typer.Option(
        None,
        "--time",
        metavar="LIMIT",
        help="Slurm time limit of each job: minutes or [D-]HH:MM:SS "
        "(default: 3 x the job's estimated wall time, rounded up "
        "to 15 min, at least 30 min; --dry-run shows it).",
    ),
    cpus_per_rank: Optional[int] = integer(
        None, ge=1, le=1024, help="CPUs per MPI rank (sbatch --cpus-per-task; default 1)."
    ),
    sbatch_args: list[str] = typer.Option(
        None,
        "--sbatch",
        metavar="--NAME=VALUE",
        help="Another sbatch option for every job (repeatable), e.g. --sbatch=--qos=short.",
    ),
    accept_limits: bool = typer.Option(
        False,
        "--accept-limits",
        help="With --executor slurm: submit even when a job's time limit or memory is below its estimate "
        "(default: refuse, naming the jobs and the numbers).",
    ),
    accept_build: bool = typer.Option(
        False,
        "--accept-build",
        help="Reuse finished runs and cached beds made with another LIGGGHTS build than the one here "
        "(default: refuse them, naming both builds; also GSLRUN_ACCEPT_BUILD=1).",
    ),
    quiet: bool = typer.Option(
        False, "--quiet", "-q", help="No progress on stderr: only warnings, errors and the summary."
    ),
    verbose: bool = typer.Option(
        False,
        "--verbose",
        "-v",
        help="More progress on stderr: every step gslrun logs, and where each run is every 10 s "
        "(default: every 30 s; GSLRUN_PROGRESS_S sets another).",
    ),
) -> None:
    """Run every case of a study: direct target runs and one test per method.

    Finished runs are kept, keyed by a hash of their inputs and checked
    against their recorded checksums: a rerun resumes, a changed parameter
    reruns only what it touches, and a damaged result is named and rerun.
    One sweep at a time writes to an output folder. With --executor slurm
    each run and each bed to settle is a Slurm job; the results land in
    the same folders, so either executor resumes the other's sweep.
    """
    from ..batch import run_study
    from ..batch.progress import every_s
    from ..plan.study import load_study

    if quiet and verbose:
        raise ConfigError("--quiet and --verbose: give one of them")
    every = None if quiet else every_s(verbose)  # a bad GSLRUN_PROGRESS_S, before any folder is made
    log_warnings(-1 if quiet else (1 if verbose else 0))
    setup = run_study.sweep_setup(
        executor,
        cluster,
        timeout,
        jobs=jobs,
        ranks=ranks,
        accept_limits=accept_limits,
        accept_build=accept_build,
        partition=partition,
        account=account,
        time=time_limit,
        cpus_per_rank=cpus_per_rank,
        sbatch=sbatch_args or None,
    )
    study = load_study(study_file, output_dir=output)
    views.warn(study)
    if dry_run:
        preview = run_study.preview(study, run_study.dry_run_ranks(setup))
        views.print_preview(study, preview, setup.jobs, run_study.dry_run_ranks(setup))
        if setup.executor is not None:
            views.print_jobs(setup.executor, study, preview.states)
        return
    run_study.check_solver(study, setup)  # once, before any folder is made
    done = run_study.run_study(
        study,
        jobs=setup.jobs,
        ranks=setup.ranks,
        timeout_s=timeout,
        write_vtk=vtk,
        executor=setup.executor,
        wait=wait,
        watch=views.sweep_watcher(study, setup.jobs, quiet, every),
        accept_build=accept_build,
        **views.sweep_callbacks(study, quiet),
    )
    views.print_sweep_result(study, done)
    if done.summary.stopped:
        raise typer.Exit(7)
    if not done.summary.ok:
        raise typer.Exit(4)


def compare_cmd(
    target: Path = typer.Argument(..., help="A study YAML, or the output folder of a sweep."),
    plots: bool = typer.Option(True, "--plots/--no-plots", help="Write figures too."),
    output: Optional[Path] = typer.Option(
        None, help="The sweep's output folder, as given to `sweep --output`; default: the study's."
    ),
) -> None:
    """Map each test to the target by its method and tabulate the errors.

    RMSE of s, h, P and V per condition and method over the whole driving
    time, raw and averaged over one grouser pitch, and steady-state
    differences; figures of the time series and the RMSE. A one-paragraph
    verdict opens errors.md and ends the console's report; report/index.html
    holds the verdict, the tables and the figures on one page.
    """
    from ..analysis.compare import compare_study

    study = _study(target, output)
    views.print_compare(study, compare_study(study, plots=plots))


def predict_cmd(
    measured_file: Path = typer.Argument(..., metavar="MEASURED", help="CSV of the measured test (format above)."),
    target: Optional[str] = typer.Option(None, help="Target gravity: moon, mars, earth or m/s2; default: moon."),
    gravity: Optional[str] = typer.Option(
        None, help="The test's gravity (name or m/s2); default: earth; alpha x target with --alpha only."
    ),
    alpha: Optional[float] = real(None, help="Gravity factor: the test's gravity over the target's."),
    beta: Optional[float] = real(None, help="Mass factor: the test's mass over the target's; default: 1."),
    gamma: Optional[float] = real(None, help="Length factor: the test's wheel size over the target's; default: 1."),
    omega: Optional[str] = typer.Option(
        None,
        help="The test's angular velocity, rad/s or a multiple of pi "
        "('2 pi'). Needed unless MEASURED's header states it (gslrun export writes it) or --study has one "
        "condition; one that contradicts the header is refused.",
    ),
    theta: Optional[float] = real(None, help="Slope of the test (and the target), degrees, > 0 climbs; default: 0."),
    mass: Optional[float] = real(None, help=f"The test's wheel mass, kg; default: {WheelGeometry().mass:g}."),
    diameter: Optional[float] = real(None, help=f"The test's rim diameter, m; default: {WheelGeometry().diameter:g}."),
    width: Optional[float] = real(None, help=f"The test's wheel width, m; default: {WheelGeometry().width:g}."),
    grousers: Optional[int] = integer(None, ge=0, le=1000, help="Number of grousers; default: 24."),
    study_file: Optional[Path] = typer.Option(
        None,
        "--study",
        help="Take the factors, the target gravity and the wheel from this study's gsl method "
        "(then give none of --target, --gravity, --alpha, --beta, --gamma and the wheel).",
    ),
    against: Optional[Path] = typer.Option(
        None, help="A direct run at the target, in the same format, to compare the prediction with."
    ),
    folder: Optional[Path] = typer.Option(
        None, "--out", help="Report folder; default: runs/predict/<MEASURED's name>."
    ),
    plots: bool = typer.Option(True, "--plots/--no-plots", help="Write figures too."),
) -> None:
    """Predict a low-gravity run from a measured test by the GSL (Eq. 4); report it as compare does.

    MEASURED is a CSV file: a header line naming the columns, then one sample
    per line, cells separated by commas; blank lines and lines starting with #
    are skipped. A unit may follow a name in square brackets, 'h \\[mm]';
    without one a column is in its SI unit. Columns (t is required, then any
    of the others; t is time, T torque):

    t or time: time since the wheel started driving, s (or ms), increasing;
    V or speed: travel speed, m/s (or cm/s, mm/s);
    s or slip: slip ratio, - (or 1, %);
    h or sinkage: sinkage, m (or cm, mm);
    P or power: driving power, W (or mW, kW);
    T or torque: driving torque, N m (or Nm, N*m, N.m, mN m).

    Other columns are left out, and named. A bad file (no header, no time or
    output column, a second column of one name, a unit of another quantity,
    a cell that is not a finite number, a short row, time that does not
    increase) is refused with its line and column, and nothing is written.

    Writes prediction.csv (the predicted series, same format), errors.csv,
    errors.md and timeseries_gsl_omega<k>pi.png; with --against also the
    errors against the direct run and rmse_gsl.png.
    """
    from ..analysis.predict import predict_from_options

    report = predict_from_options(
        measured_file,
        folder,
        study_file=study_file,
        target=target,
        gravity=gravity,
        alpha=alpha,
        beta=beta,
        gamma=gamma,
        mass=mass,
        diameter=diameter,
        width=width,
        grousers=grousers,
        omega=omega,
        theta=theta,
        against=against,
        plots=plots,
        on_study=views.warn,
    )
    views.print_prediction(measured_file, report, with_errors=against is not None)


def export_cmd(
    target: Path = typer.Argument(..., help="A study YAML, or the output folder of a sweep."),
    run: str = typer.Option(..., "--run", help="The run, as the sweep names it: 'gsl w=1pi th=+0 s1'."),
    output_file: Optional[Path] = typer.Option(
        None, "-o", "--output-file", help="Write here (replaced if it exists); default: stdout."
    ),
    output: Optional[Path] = typer.Option(
        None, help="The sweep's output folder, as given to `sweep --output`; default: the study's."
    ),
) -> None:
    """Write a finished run's series as a measured test (t, V, s, h, P, T in SI), for `gslrun predict`.

    Only a run whose results verify against their checksums is written.
    """
    from ..analysis.predict import export_run
    from ..io.workspace import atomic_write_text
    from ..plan.study_checks import check_output_file

    if output_file is not None:
        check_output_file(output_file, "-o")
    text = export_run(_study(target, output), run)
    if output_file is None:
        sys.stdout.write(text)
        return
    try:
        atomic_write_text(output_file, text)
    except OSError as exc:
        raise ConfigError(f"-o {output_file}: cannot write: {exc.strerror or exc}") from None
    out.print(f"exported: {output_file}", highlight=False, markup=False)


def golden_cmd(
    output: Path = typer.Option(..., "--output", help="An empty folder for the golden study's runs."),
    record: Optional[str] = typer.Option(
        None, "--record", metavar="REASON", help="Write a new record instead of checking, with its reason."
    ),
    jobs: int = integer(2, "--jobs", "-j", ge=1, le=MAX_JOBS, help="Runs at once."),
) -> None:
    """Rerun the golden study and compare it with its record (the result regression guard)."""
    from ..batch import golden
    from ..plan.study_checks import check_output_dir

    check_output_dir(output, "--output")
    if record is not None:
        golden.record(output, record, jobs)
        out.print(f"recorded {golden.record_path()}")
        return
    figures = golden.check(output, jobs)
    same = "identical to the last digit" if figures == golden.recorded_runs() else "within the record's tolerance"
    out.print(f"golden study: {len(figures)} runs {same} ({golden.record_path()})")


def store_rekey(
    folders: list[Path] = typer.Argument(..., help="Study output folders (with runs/) or bed caches (bed-*)."),
) -> None:
    """Move verified runs and beds to the keys today's code gives them (after a change of key formula)."""
    from ..batch.rekey import rekey

    for folder in folders:
        if not folder.is_dir():
            raise ConfigError(f"{folder}: not a folder")
        report = rekey(folder)
        out.print(f"{folder}:")
        for line in report.lines():
            out.print(line, markup=False, highlight=False)
