"""The command line: a thin Typer layer over the library.

Commands parse options, call one library function, and print. Only here is
:class:`GslrunError` caught: its message goes to stderr and its exit code is
used, without a traceback.
"""

from __future__ import annotations

import errno
import functools
import json
import math
import os
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Optional

import typer
from rich.console import Console
from rich.markup import escape
from rich.table import Table

from .. import __version__, engine, gsl, procs, provenance, shipped
from ..errors import ConfigError, GslrunError
from ..geometry import WheelGeometry
from ..options import integer, positive_seconds, real
from ..schema_types import SEED_MAX
from ..store import StoreError

app = typer.Typer(
    name="gslrun",
    help=(
        "Granular-scaling-law studies of a rover wheel on loose soil, run in LIGGGHTS.\n\n"
        "calibrate the soil, sweep a study's cases, compare Earth tests with low-gravity runs.\n\n"
        "Start with `gslrun init my-study`. The documentation ships with gslrun: `gslrun docs` lists its "
        "pages, and a page a message names (docs/how-to/run-on-slurm.md) prints with "
        "`gslrun docs how-to/run-on-slurm`."
    ),
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
)
#: Most runs (or MPI ranks) at once a command accepts.
MAX_JOBS = 256
# Pipes and CI logs get wide lines rather than wrapped tables.
out = Console(width=None if sys.stdout.isatty() else 160)
err = Console(stderr=True, width=None if sys.stderr.isatty() else 160)


def reports_errors(func: Callable) -> Callable:
    """Turn the project's errors into a message and an exit code."""

    @functools.wraps(func)
    def wrapper(*args, **kwargs):
        try:
            return func(*args, **kwargs)
        except GslrunError as exc:
            # the message is text, not markup: a unit such as 'h [mm]' must print as written
            err.print(f"[bold red]error:[/] {escape(str(exc))}", markup=True, highlight=False, soft_wrap=True)
            raise typer.Exit(exc.exit_code) from None
        except KeyboardInterrupt:
            err.print("interrupted; finished cases are kept and a rerun resumes")
            raise typer.Exit(130) from None
        except OSError as exc:  # the file system refused (a full disk, a name too long, a folder gone)
            store_error = StoreError(os_error_text(exc), disk_full=exc.errno in (errno.ENOSPC, errno.EDQUOT))
            err.print(f"[bold red]error:[/] {escape(str(store_error))}", markup=True, highlight=False, soft_wrap=True)
            raise typer.Exit(store_error.exit_code if store_error.disk_full else 1) from None

    return wrapper


def os_error_text(exc: OSError) -> str:
    """An OSError as one line naming the path (and the second path of a rename)."""
    where = " -> ".join(str(name) for name in (exc.filename, exc.filename2) if name)
    reason = "the disk is full" if exc.errno in (errno.ENOSPC, errno.EDQUOT) else (exc.strerror or str(exc))
    return f"{where}: {reason}" if where else reason


def command(*args, **kwargs):
    """``app.command`` with the error handling every command shares."""

    def decorate(func):
        return app.command(*args, **kwargs)(reports_errors(func))

    return decorate


def _version(value: bool) -> None:
    if value:
        out.print(f"gslrun {__version__}")
        raise typer.Exit()


@app.callback()
def main(
    version: bool = typer.Option(
        False, "--version", callback=_version, is_eager=True, help="Print the version and exit."
    ),
) -> None:
    """Granular-scaling-law studies of a rover wheel on loose soil, run in LIGGGHTS."""


@command("scale")
def scale(
    gravity: str = typer.Option("moon", help="Target gravity: moon, earth, mars, or m/s2."),
    mass: float = real(WheelGeometry().mass, help="Wheel mass M, kg."),
    diameter: float = real(WheelGeometry().diameter, help="Rim diameter D, m."),
    width: float = real(WheelGeometry().width, help="Wheel width B, m."),
    omega: str = typer.Option("pi", help="Angular velocity omega, rad/s or a multiple of pi ('2 pi'), as predict."),
    theta: float = real(0.0, help="Slope, degrees (positive climbs)."),
    alpha: Optional[float] = real(None, help="Gravity factor; default: an Earth-gravity test."),
    beta: float = real(1.0, help="Mass factor."),
    gamma: float = real(1.0, help="Length factor."),
    as_json: bool = typer.Option(False, "--json", help="Print JSON for scripts."),
) -> None:
    """Print the test condition that predicts a target, by the scaling law (Eq. 4)."""
    from ..study import check_condition_options

    g = _gravity_option(gravity, "--gravity")
    omega_value = _omega_option(omega)
    check_condition_options(  # the study file's rules, each option named
        gravity=g,
        mass=mass,
        diameter=diameter,
        width=width,
        omega=omega_value,
        theta=theta,
        alpha=alpha,
        beta=beta,
        gamma=gamma,
    )
    if alpha is None:  # an Earth test: its alpha follows from --gravity, and is a factor like any other
        alpha = _factor("--gravity (an Earth test's alpha = 9.81 m/s2 / g)", gsl.EARTH_GRAVITY / g)
    target = gsl.WheelCondition(g, mass, diameter, width, omega_value, math.radians(theta))
    factors = gsl.ScalingFactors(alpha, beta, gamma)
    test = gsl.predicting_test(target, factors).condition
    rows = [
        ("gravity g", "m/s2", target.gravity, test.gravity),
        ("mass M", "kg", target.mass, test.mass),
        ("diameter D", "m", target.diameter, test.diameter),
        ("width B", "m", target.width, test.width),
        ("omega", "rad/s", target.omega, test.omega),
        ("theta", "deg", target.theta_deg, test.theta_deg),
    ]
    back = {name: gsl.output_factor(name, factors) for name in ("t", "V", "s", "h", "P", "Fx", "T")}
    if as_json:
        print(
            json.dumps(
                {
                    "factors": {"alpha": factors.alpha, "beta": factors.beta, "gamma": factors.gamma},
                    "target": {r[0].split()[0]: r[2] for r in rows},
                    "test": {r[0].split()[0]: r[3] for r in rows},
                    "target_over_test": back,
                },
                indent=2,
            )
        )
        return
    table = Table(
        title=f"Test predicting the target (alpha={factors.alpha:.4g}, "
        f"beta={factors.beta:.4g}, gamma={factors.gamma:.4g})"
    )
    for col in ("input", "unit", "target", "test"):
        table.add_column(col, justify="right" if col in ("target", "test") else "left")
    for name, unit, a, b in rows:
        table.add_row(name, unit, f"{a:.6g}", f"{b:.6g}")
    out.print(table)
    outputs = Table(title="Target output = factor x test output")
    outputs.add_column("output")
    outputs.add_column("factor", justify="right")
    for name, factor in back.items():
        outputs.add_row(name, f"{factor:.6g}")
    out.print(outputs)


def _gravity_option(text: str, flag: str) -> float:
    """A gravity option (a name or m/s2) as a number, or a ConfigError naming ``flag``."""
    try:
        return gsl.parse_gravity(text)
    except (ValueError, gsl.ScalingError) as exc:
        raise ConfigError(f"{flag}: {exc}") from None


def _factor(name: str, value: float) -> float:
    try:
        return gsl.check_factor(name, value)
    except gsl.ScalingError as exc:
        raise ConfigError(str(exc)) from None


def _omega_option(text: str, flag: str = "--omega") -> float:
    """An angular velocity option as predict and the study files read it: rad/s or a multiple of pi."""
    from ..study import parse_angular_velocity

    try:
        return parse_angular_velocity(text, text=True)
    except ValueError as exc:
        raise ConfigError(f"{flag}: {exc}") from None


@command("doctor")
def doctor() -> None:
    """Check that LIGGGHTS, MPI and stdbuf are installed, with their versions."""
    from .. import doctor as checks

    found = checks.diagnose()
    table = Table(title="gslrun doctor")
    table.add_column("tool")
    table.add_column("status")
    for tool, version in found.versions.items():
        table.add_row(tool, version if version is not None else f"[red]missing[/]: {checks.HINTS[tool]}")
    table.add_row("python", found.python)
    for name, (ok, text) in found.smoke.items():
        table.add_row(name, text if ok else f"[red]failed[/]: {text}")
    out.print(table)
    if found.missing:
        err.print(f"missing: {', '.join(found.missing)}. Install them as shown, then run `gslrun doctor` again.")
        raise typer.Exit(3)


@command("presets")
def presets_cmd(
    markdown: bool = typer.Option(False, "--markdown", help="Print a Markdown table (docs/reference/presets.md)."),
    sinkage: Optional[float] = real(
        None,
        help="Sinkage h for the contact patch, m; default: 13.3 mm, measured on a 7 mm scene "
        "(docs/reference/presets.md).",
    ),
) -> None:
    """List the fidelity presets: grain DIAMETER, stiffness, time step, bed, and how fine each is
    against the paper's wheel (grouser height and width in grains, grains under the contact patch)."""
    from ..resolution import PATCH_SINKAGE, markdown_lines, patch_note, preset_table

    h = PATCH_SINKAGE if sinkage is None else sinkage
    table = preset_table(sinkage=h)
    lines = markdown_lines(table)
    if markdown:
        print("\n".join(lines))
    else:
        view = Table(title="Fidelity presets (gslrun/fidelity.py, gslrun/paper_scene.py)")
        header = [c.strip() for c in lines[0].strip("|").split("|")]
        for col in header:
            view.add_column(col, justify="left" if col in ("preset", "use") else "right")
        for line in lines[2:]:
            view.add_row(*[c.strip() for c in line.strip("|").split("|")])
        out.print(view)
    out.print(patch_note(sinkage=h), highlight=False, markup=False, soft_wrap=True)


@command("init")
def init_cmd(
    folder: Optional[Path] = typer.Argument(
        None, help="Folder for the new study (made if missing); not needed with --list or --slurm-profile alone."
    ),
    example: str = typer.Option(
        shipped.DEFAULT_EXAMPLE,
        "--from",
        help="The example to start from: " + ", ".join(e.name for e in shipped.USER_EXAMPLES) + " (--list says "
        "what each is).",
    ),
    name: Optional[str] = typer.Option(
        None, help="The study's name (its output folder is runs/<name>); default: the folder's name."
    ),
    slurm_profile: Optional[Path] = typer.Option(
        None,
        "--slurm-profile",
        metavar="FILE.yaml",
        help="Write the example Slurm profile to FILE.yaml, for sweep --executor slurm --cluster FILE.yaml "
        "(docs/how-to/run-on-slurm.md); with or without a study.",
    ),
    list_examples: bool = typer.Option(False, "--list", help="List the examples to start from, and exit."),
) -> None:
    """Start a study of your own: a shipped example's study file, a short copy of its material (the values,
    pointing to the shipped file for where they came from) and any file it needs, in FOLDER.

    Existing files are never overwritten. Edit FOLDER/study.yaml, then sweep it.
    """
    from ..starter import init_study, write_slurm_profile
    from ..study_checks import check_output_dir

    if list_examples:
        table = Table(title="Examples to start from (gslrun init FOLDER --from NAME)")
        table.add_column("name")
        table.add_column("what")
        for e in shipped.USER_EXAMPLES:
            table.add_row(e.name + (" (default)" if e.name == shipped.DEFAULT_EXAMPLE else ""), e.about)
        out.print(table)
        return
    if folder is None and slurm_profile is None:
        raise ConfigError("give a FOLDER for the new study (or --slurm-profile FILE.yaml, or --list)")
    lines = []
    if folder is not None:
        check_output_dir(folder, "FOLDER")
        started = init_study(folder, example, name, profile=slurm_profile)
        lines += [f"study: {started.study}", f"material: {started.material}"]
        lines += [f"file: {p}" for p in started.files]
        if started.profile is not None:
            lines.append(f"Slurm profile: {started.profile}")
        lines.append(f"next: gslrun sweep {started.study} --dry-run")
        if started.then:
            lines.append(f"then: {started.then}")
    else:
        profile = write_slurm_profile(slurm_profile)
        lines += [
            f"Slurm profile: {profile}",
            f"next: edit it for your site, then gslrun sweep STUDY --executor slurm --cluster {profile} --dry-run",
        ]
    out.print("\n".join(lines), highlight=False, markup=False, soft_wrap=True)


@command("docs")
def docs_cmd(
    page: Optional[str] = typer.Argument(
        None,
        help="The page: as messages name it (docs/how-to/run-on-slurm.md), its path under docs/ "
        "(how-to/run-on-slurm) or its name alone (run-on-slurm). Default: list the pages.",
    ),
    path: bool = typer.Option(False, "--path", help="Print where the page's file is instead of its text."),
) -> None:
    """Print a page of the documentation (Markdown), shipped with gslrun; without PAGE, list them."""
    from .. import doc_pages

    if page is None:
        if path:
            print(doc_pages.shipped_dir())
            return
        table = Table(title=f"Documentation pages (in {doc_pages.shipped_dir()}; gslrun docs PAGE prints one)")
        table.add_column("page")
        table.add_column("title")
        for topic, file in doc_pages.pages().items():
            table.add_row(topic, doc_pages.title(file))
        out.print(table)
        return
    found = doc_pages.find(page)
    print(found if path else found.read_text(encoding="utf-8"), end="\n" if path else "")


def _load_study_or_folder(path: Path, output: Path | None = None):
    from ..study import load_study

    if path.is_dir():
        saved = path / "study.yaml"
        if not saved.is_file():
            raise ConfigError(f"{path}: not a study output folder (no study.yaml inside)")
        study = load_study(saved, output_dir=output or path)
    else:
        study = load_study(path, output_dir=output)
    _warn(study)
    return study


def _warn(study) -> None:
    for warning in study.warnings:
        err.print(f"[yellow]warning:[/] {warning}", highlight=False, soft_wrap=True)


def _check_solver(ranks: int) -> None:
    """Refuse once, before any run starts, when the solver (or MPI, or stdbuf) is missing."""
    engine.LaunchProfile(ranks=ranks).command(Path("deck.in"))


def _status_table(states, jobs: int | None, estimates=None) -> Table:
    """The runs and their states; with ``estimates`` (gslrun.estimate), their cost instead of wall times."""
    from ..sweep import Status

    colours = {
        Status.PENDING: "dim",
        Status.QUEUED: "blue",
        Status.RUNNING: "yellow",
        Status.DONE: "green",
        Status.REUSED: "cyan",
        Status.FAILED: "bold red",
        Status.INTERRUPTED: "magenta",
    }
    now = time.perf_counter()
    table = Table(expand=False)
    batch = any(s.job for s in states)  # a batch executor: each run's job id
    cost = ("grains", "steps", "MB/rank", "core-h") if estimates else ("wall s",)
    for col in (
        "run",
        "g m/s2",
        "M kg",
        "omega rad/s",
        "theta deg",
        "sink s",
        "drive s",
        "status",
        *(("job",) if batch else ()),
        *cost,
    ):
        table.add_column(col, justify="left" if col in ("run", "status") else "right", no_wrap=col == "run")
    for i, s in enumerate(states):
        wall = s.wall_s if s.wall_s is not None else (now - s.started if s.started else None)
        if estimates:
            e = estimates[i]
            cells = (f"{e.grains:,}", f"{e.steps:,}", f"{e.memory_mb_per_rank:,.0f}", f"{e.core_hours:.3g}")
        else:
            cells = ("" if wall is None else f"{wall:.0f}",)
        table.add_row(
            s.label,
            f"{s.spec.gravity:.4g}",
            f"{s.spec.wheel.mass:.4g}",
            f"{s.spec.omega:.4g}",
            f"{s.spec.theta_deg:+g}",
            f"{s.spec.sink_time:.3g}",
            f"{s.spec.drive_time:.3g}",
            f"[{colours[s.status]}]{s.status.value}[/]",
            *((s.job or "",) if batch else ()),
            *cells,
        )
    table.caption = _status_caption(states, jobs, dry_run=estimates is not None)
    return table


def _status_caption(states, jobs: int | None, dry_run: bool = False) -> str:
    """The table's last line: what is done and what is left, as it is (a dry run runs nothing)."""
    from ..sweep import Status, eta_seconds

    count = {status: sum(s.status == status for s in states) for status in Status}
    if dry_run:
        return (
            f"dry run, nothing is run: {count[Status.PENDING]} to run, {count[Status.REUSED]} done already "
            "(their cost below)"
        )
    finished = count[Status.DONE] + count[Status.REUSED] + count[Status.FAILED]
    left = count[Status.PENDING] + count[Status.QUEUED] + count[Status.RUNNING]
    head = f"{finished}/{len(states)} finished"
    if not left:
        parts = [f"{count[Status.DONE]} run", f"{count[Status.REUSED]} reused"]
        parts += [f"{count[Status.FAILED]} failed"] * bool(count[Status.FAILED])
        parts += [f"{count[Status.INTERRUPTED]} interrupted"] * bool(count[Status.INTERRUPTED])
        return f"{head} ({', '.join(parts)}); nothing left to run"
    eta = eta_seconds(states, _at_once(states, jobs))
    return f"{head}, {left} left; " + (
        f"about {eta / 60:.1f} min left" if eta is not None else "time left estimated once a run has finished"
    )


def _estimate_summary(states, costs, ranks: int, measured) -> str:
    """Total cost of the runs still to do, and of settling their beds, at ``ranks`` ranks per run."""
    from ..estimate import source_line

    todo = [c for s, c in zip(states, costs) if s.status.value != "reused"]
    beds = {c.bed.key: c.bed for c in todo}
    run_h = sum(c.core_hours for c in todo)
    lo, hi = sum(b.core_hours_min for b in beds.values()), sum(b.core_hours_max for b in beds.values())

    def h(x: float) -> str:
        return f"{x:,.0f}" if x >= 100 else f"{x:.3g}"

    lines = [
        f"estimate at {ranks} rank(s) per run: {len(todo)} runs to do, {h(run_h)} core-hours "
        f"({h(run_h / ranks)} h of wall time one after another on {ranks} rank(s) each); "
        f"{len(beds)} beds to settle if not cached ({h(lo)}-{h(hi)} core-hours):"
    ]
    for b in beds.values():
        lines.append(
            f"  bed {b.dims.length:g} x {b.dims.width:g} x {b.dims.depth:g} m, g = {b.gravity:.4g}, "
            f"seed {b.seed}: {b.grains:,} grains, {b.steps_min:,}-{b.steps_max:,} steps, "
            f"{h(b.core_hours_min)}-{h(b.core_hours_max)} core-hours"
        )
    lines.append(source_line(measured))
    return "\n".join(lines)


def _progress_line(state, states, jobs: int) -> str:
    from ..sweep import eta_seconds

    finished = sum(s.status.value in ("done", "reused", "failed") for s in states)
    eta = eta_seconds(states, _at_once(states, jobs))
    wall = f" in {state.wall_s:.0f} s" if state.wall_s is not None else ""
    job = f" (job {state.job})" if state.job else ""
    left = f"; about {eta / 60:.1f} min left" if eta is not None else ""
    return (
        f"{time.strftime('%H:%M:%S')} [{finished}/{len(states)}] {state.status.value:<7} {state.label}{job}{wall}{left}"
    )


def _at_once(states, jobs: int | None) -> int:
    """Runs at once: ``jobs``, or (None: a batch system decides) as many as run now."""
    if jobs:
        return jobs
    return max(1, sum(s.status.value == "running" for s in states))


@command("sweep")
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
    from rich.live import Live

    from .. import progress, run_study, sweep
    from ..study import load_study
    from ..sweep import Status

    if quiet and verbose:
        raise ConfigError("--quiet and --verbose: give one of them")
    verbosity = -1 if quiet else (1 if verbose else 0)
    every = None if quiet else _progress_every(verbose)  # a bad GSLRUN_PROGRESS_S, before any folder is made
    _log_warnings(verbosity)
    if accept_build:  # the bed cache, and the Slurm jobs, read it too
        os.environ[provenance.ACCEPT_ENV] = "1"
    batch = _batch_executor(
        executor,
        cluster,
        timeout,
        ranks=ranks,
        partition=partition,
        account=account,
        time=time_limit,
        cpus_per_rank=cpus_per_rank,
        sbatch=sbatch_args or None,
    )
    ranks = ranks or 1
    if accept_limits and not batch:
        raise ConfigError("--accept-limits: only with --executor slurm")
    if batch:
        batch.accept_limits = accept_limits
    if batch and jobs:
        raise ConfigError("--jobs: with --executor slurm, Slurm decides how many runs go at once")
    study = load_study(study_file, output_dir=output)
    _warn(study)
    jobs = None if batch else (jobs or procs.default_jobs(ranks))
    if dry_run:
        ranks = batch.settings.ranks if batch else ranks  # a profile's ranks per job count too
        preview = run_study.preview(study, ranks)
        _print_preview(study, preview, jobs, ranks)
        if batch:
            _print_jobs(batch, study, preview.states)
        return
    if batch is None and run_study.has_pending(study):
        _check_solver(ranks)  # once, before any folder is made

    def say(line: str) -> None:
        err.print(line, highlight=False, markup=False, soft_wrap=True)

    def watch(states, run):
        """Progress on stderr (a live table on a terminal; in a log, one line per change), and where
        each run and bed settle is every so often; the table at the end on stdout. --quiet: none."""
        if quiet:
            summary = run(None)
            out.print(_status_table(states, jobs))
            return summary
        beds = progress.beds_of(study, states)
        with progress.Watcher(states, say, every, sweep.bed_cache_dir(study), beds):
            if err.is_terminal:
                with Live(_status_table(states, jobs), console=err, refresh_per_second=1, transient=True) as live:
                    summary = run(lambda state, all_states: live.update(_status_table(all_states, jobs)))
            else:
                summary = run(lambda state, all_states: say(_progress_line(state, all_states, jobs)))
        out.print(_status_table(states, jobs))
        return summary

    done = run_study.run_study(
        study,
        jobs=jobs,
        ranks=ranks,
        timeout_s=timeout,
        write_vtk=vtk,
        executor=batch,
        wait=wait,
        on_wait=lambda holder: err.print(
            f"waiting: {Path(study.output_dir).resolve()} is in use by another sweep ({procs.describe(holder)})",
            highlight=False,
            markup=False,
        ),
        watch=watch,
        on_round=_print_round,
        on_adopted=lambda taken, where: out.print(
            f"{len(taken)} runs adopted, finished by studies beside {where}", highlight=False, markup=False
        ),
        accept_build=accept_build,
        on_note=lambda note: err.print(note, highlight=False, markup=False, soft_wrap=True),
        on_vtk=None if quiet else say,
    )
    summary, precise = done.summary, done.precise
    if precise is not None:
        _print_seeds(precise)
    for s in summary.runs:
        if s.status.value == "failed":
            err.print(f"[bold red]failed:[/] {s.label}\n{s.error}", highlight=False)
    fraction = summary.overhead_fraction
    out.print(
        f"runs: {summary.count(Status.DONE)} run, {summary.count(Status.REUSED)} reused, "
        f"{summary.count(Status.FAILED)} failed; wall {summary.wall_s:.1f} s"
        + (
            f"; non-solver overhead {summary.overhead_s:.1f} s ({100 * fraction:.1f}% of the finished runs' time)"
            if fraction is not None
            else ""
        )
        + f"\noutput: {Path(study.output_dir).resolve()}"
    )
    _print_vtk(done.vtk)
    if summary.stopped:
        err.print(f"[bold red]error:[/] {summary.stopped}", highlight=False)
        raise typer.Exit(7)
    if not summary.ok:
        raise typer.Exit(4)


def _progress_every(verbose: bool) -> float:
    """Seconds between two progress lines of a run under way: GSLRUN_PROGRESS_S, else 10 (--verbose) or 30."""
    from .. import numbers
    from ..progress import EVERY_S

    text = os.environ.get("GSLRUN_PROGRESS_S", "").strip()
    try:  # by the rules of every number gslrun reads (docs/reference/numbers.md)
        value = numbers.real_value(numbers.parse_number(text)) if text else (10.0 if verbose else EVERY_S)
    except numbers.NumberError as err:
        raise ConfigError(f"GSLRUN_PROGRESS_S: not a number of seconds: {err}") from None
    if not (math.isfinite(value) and value > 0):
        raise ConfigError(f"GSLRUN_PROGRESS_S: {text!r} must be a positive number of seconds")
    return value


def _print_vtk(rendered) -> None:
    """With --vtk: the reused runs whose snapshots were rendered now, and those that were not, with why."""
    if not rendered:
        return
    made = [s for s, why in rendered if why is None]
    if made:
        out.print(f"VTK snapshots rendered for {len(made)} reused run(s) (post/ in their folders)", highlight=False)
    for state, why in rendered:
        if why is not None:
            err.print(f"warning: {state.label}: no VTK snapshots: {why}", highlight=False, markup=False, soft_wrap=True)


def _print_round(number: int, statuses, extra: dict) -> None:
    """After a round of a precision sweep: how many conditions reached it, and what runs next."""
    line = f"round {number} done"
    if statuses:
        reached = sum(c.reached for c in statuses)
        capped = sum(c.capped and not c.reached for c in statuses)
        line += f": {reached} of {len(statuses)} conditions at 95 % half-width <= {statuses[0].precision:g}"
        if capped:
            line += f", {capped} at the seed cap"
    if extra:
        line += "; next round: " + ", ".join(f"{c.label} +{len(s)}" for c, s in extra.items())
    out.print(line, highlight=False, markup=False)


def _print_seeds(precise) -> None:
    """The seeds each condition got and whether its precision was reached."""
    from ..seeding import several_tests

    policy = precise.study.seed_precision
    table = Table(
        title="seeds per condition: 95 % t half-width of the steady GSL slip difference, "
        f"target {policy.precision:g} "
        f"({precise.rounds} round(s))"
    )
    several = several_tests(precise.conditions)
    for col in ("condition",) + (("test",) if several else ()) + ("seeds", "pairs", "s diff", "95 % +-", "reached"):
        table.add_column(col, justify="left" if col in ("condition", "test") else "right")
    for c in precise.conditions:
        reached = "yes" if c.reached else ("no: max seeds" if c.capped else "no")
        table.add_row(
            c.condition.label,
            *((c.method,) if several else ()),
            str(len(c.seeds)),
            str(c.n),
            _number(c.mean),
            _number(c.ci_half_width, signed=False),
            reached,
        )
    out.print(table)


def _number(value: float, signed: bool = True) -> str:
    return (f"{value:+.3g}" if signed else f"{value:.3g}") if math.isfinite(value) else "-"


def _batch_executor(name: str, profile: Optional[Path], timeout: Optional[float], **options):
    """The executor named by --executor (None: the local one), with its settings checked."""
    given = sorted(f"--{k.replace('_', '-')}" for k, v in options.items() if v is not None and k != "ranks")
    if name == "local":
        if profile is not None or given:
            raise ConfigError(f"{', '.join(['--cluster'] * (profile is not None) + given)}: only with --executor slurm")
        return None
    if name != "slurm":
        raise ConfigError(f"--executor: unknown executor {name!r}; choose local or slurm")
    from ..cluster import load_settings
    from ..slurm_sweep import SlurmExecutor

    return SlurmExecutor(load_settings(profile, **options), timeout_s=timeout)


def _print_jobs(executor, study, states) -> None:
    """The Slurm jobs a sweep would submit, with their sbatch options."""
    jobs = executor.plan_jobs(study, states)
    if not jobs:
        out.print("no Slurm job to submit: every run is done")
        return
    common = executor.settings.sbatch_options()
    table = Table(title=f"{len(jobs)} Slurm jobs", expand=False)
    for col in ("job name", "does", "sbatch options of its own"):
        table.add_column(col, no_wrap=col == "job name")
    for job in jobs:
        what = f"settles the bed of {len(job.runs)} run(s)" if job.kind == "bed" else job.runs[0].label
        own = {k: v for k, v in executor.sbatch_options(job).items() if k not in common and k != "job-name"}
        table.add_row(job.name, what, " ".join(_flag(k, v) for k, v in own.items()))
    out.print(table)
    out.print(
        "sbatch options of every job: " + " ".join(_flag(k, v) for k, v in common.items()),
        highlight=False,
        markup=False,
        soft_wrap=True,
    )
    if executor.settings.time_min is None:
        from ..cluster import TIME_FLOOR_MIN, TIME_SAFETY, TIME_STEP_MIN

        out.print(
            f"time limits (no --time given): {TIME_SAFETY:g} x each job's estimated wall time at "
            f"{executor.settings.ranks} rank(s), rounded up to {TIME_STEP_MIN} min, at least "
            f"{TIME_FLOOR_MIN} min (a bed's: its most settling chunks)",
            highlight=False,
            markup=False,
            soft_wrap=True,
        )
    out.print(
        f"in each job: {executor.solver_command()}; job files in {executor.job_folder(study)}",
        highlight=False,
        markup=False,
        soft_wrap=True,
    )
    problems = executor.limit_problems(jobs)
    if problems:
        from ..slurm_sweep import limits_message

        accepted = executor.accept_limits
        text = limits_message(problems, accepted=accepted).replace("Submitted anyway", "They would be submitted anyway")
        err.print(
            "warning: " + ("" if accepted else "the sweep would submit nothing: ") + text,
            highlight=False,
            markup=False,
            soft_wrap=True,
        )


def _flag(name: str, value) -> str:
    return f"--{name}" if value is True else f"--{name}={value}"


#: Loggers whose INFO records are progress a person wants by default (a bed settle begins and ends).
PROGRESS_LOGGERS = ("gslrun.bedcache",)


def _log_warnings(verbosity: int = 0) -> None:
    """The library's warnings (a damaged bed settled again, a lock taken over) as lines on stderr.

    ``verbosity`` -1 (--quiet): warnings only; 0: and the progress loggers' INFO (a bed settle
    begins and ends); 1 (--verbose): and every INFO record of gslrun.
    """
    import logging

    root = logging.getLogger("gslrun")
    handler = next((h for h in root.handlers if isinstance(h, _StderrLines)), None)
    if handler is None:
        handler = _StderrLines()
        root.addHandler(handler)
    handler.verbosity = verbosity
    if verbosity >= 0 and root.getEffectiveLevel() > logging.INFO:
        root.setLevel(logging.INFO)


class _StderrLines(__import__("logging").Handler):
    """``warning: message`` lines on whatever sys.stderr is when a record comes (INFO as :func:`_log_warnings` says).

    Not errors: a failed run is reported by the command itself, once.
    """

    def __init__(self) -> None:
        import logging

        super().__init__(logging.INFO)
        self.verbosity = 0

    def emit(self, record) -> None:
        import logging

        if record.levelno >= logging.ERROR:
            return  # errors reach the user through the command's own report
        if record.levelno < logging.WARNING:
            wanted = self.verbosity >= 1 or (self.verbosity == 0 and record.name in PROGRESS_LOGGERS)
            if not wanted:
                return
        try:
            prefix = f"{record.levelname.lower()}: " if record.levelno >= logging.WARNING else ""
            sys.stderr.write(f"{prefix}{record.getMessage()}\n")
            sys.stderr.flush()
        except Exception:  # noqa: BLE001 - logging must not break a sweep
            self.handleError(record)


def _print_preview(study, preview, jobs, ranks: int) -> None:
    """A dry run: the runs' table, their warnings, the seed rule, the estimate."""
    states = preview.states
    out.print(_status_table(states, jobs, preview.costs))
    for s in states:
        if s.warning:
            err.print(f"warning: {s.warning}", highlight=False, markup=False, soft_wrap=True)
    found = preview.builds
    if found is not None and found.other and not provenance.accepting_other_builds():
        err.print(
            "warning: the sweep would refuse to start: " + found.message(study),
            highlight=False,
            markup=False,
            soft_wrap=True,
        )
    elif found is not None and found.note():
        err.print(found.note(), highlight=False, markup=False, soft_wrap=True)
    out.print(
        f"{len(states)} runs ({sum(s.status.value == 'reused' for s in states)} done already); "
        f"output: {Path(study.output_dir).resolve()}"
    )
    if study.seed_precision is not None:
        policy = study.seed_precision
        out.print(
            f"seeds are added per condition, up to {policy.max}, until the 95 % t half-width of the "
            f"steady GSL slip difference is at most {policy.precision:g}",
            highlight=False,
        )
    out.print(
        _estimate_summary(states, preview.costs, ranks, preview.measured), highlight=False, markup=False, soft_wrap=True
    )


@command("compare")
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
    from ..compare import bias_summary, compare_study

    study = _load_study_or_folder(target, output)
    report = compare_study(study, plots=plots)
    summary = report.table.groupby(["method", "metric"])[["rmse_raw", "rmse_pitch_avg"]].agg(["mean", "max"])
    table = Table(title=f"{study.name}: RMSE over conditions, in target units (s: -, h: m, P: W, V: m/s)")
    for col in ("method", "metric", "raw mean", "raw max", "pitch-avg mean", "pitch-avg max"):
        table.add_column(col, justify="left" if col in ("method", "metric") else "right")
    for (method, metric), row in summary.iterrows():
        table.add_row(method, metric, *(f"{v:.3g}" for v in row.to_numpy()))
    out.print(table)
    steady = report.steady
    if steady is not None and not steady.empty:
        slip = steady[steady["metric"] == "s"]
        table = Table(
            title=f"{study.name}: steady slip difference (prediction - target) with its 95 % t "
            "interval (n - 1 dof), next to the pitch-averaged RMSE"
        )
        for col in ("method", "omega rad/s", "theta deg", "seeds", "RMSE", "s diff", "95 % +-", "steady runs"):
            table.add_column(col, justify="left" if col == "method" else "right")
        for _, row in slip.iterrows():
            table.add_row(
                row["method"],
                f"{row['omega']:.4g}",
                f"{row['theta_deg']:+g}",
                str(row["seeds"]),
                f"{row['rmse_pitch_avg']:.3g}",
                _number(row["steady_diff"]),
                _number(row["steady_diff_ci95"], signed=False),
                f"{row['targets_steady'] + row['predictions_steady']}/{2 * row['seeds']}",
            )
        out.print(table)
    line = bias_summary(report.bias)
    if line:
        out.print(line, highlight=False, markup=False, soft_wrap=True)
    if report.seeds:
        reached = sum(c.reached for c in report.seeds)
        out.print(
            f"seeds: {reached} of {len(report.seeds)} conditions reached the precision "
            f"{study.seed_precision.precision:g}; n per condition: "
            + ", ".join(f"{c.condition.label}: {len(c.seeds)}" for c in report.seeds),
            highlight=False,
        )
    if report.missing:
        for line in report.missing:
            err.print(f"left out: {line}", highlight=False, markup=False, soft_wrap=True)
        err.print(f"{len(report.missing)} run(s) without a usable result were left out; run `gslrun sweep` again.")
    if report.unsettled:
        listed = ", ".join(report.unsettled[:6]) + (" ..." if len(report.unsettled) > 6 else "")
        err.print(
            f"warning: {len(report.unsettled)} run(s) began driving before the wheel settled (the sink-in "
            f"reached its cap; errors.csv target_settled/predicted_settled): {listed}",
            highlight=False,
            markup=False,
            soft_wrap=True,
        )
    by_build = (report.provenance or {}).get("runs_by_build") or {}
    if len(by_build) > 1:
        err.print(
            "warning: the runs compared were made with more than one LIGGGHTS build: "
            + "; ".join(f"{n} with {build}" for build, n in by_build.items()),
            highlight=False,
            markup=False,
            soft_wrap=True,
        )
    _print_verdict(report)
    out.print(f"report: {report.folder / 'errors.md'}")
    if report.page is not None:
        out.print(f"page: {report.page}")
    for fig in report.figures:
        out.print(f"figure: {fig}")


def _print_verdict(report) -> None:
    """The report's one-paragraph verdict (gslrun.verdict), as errors.md and index.html open with it."""
    if report.verdict:
        out.print(report.verdict, highlight=False, markup=False, soft_wrap=True)


@command("predict")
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
    from .. import predict

    test_options = {
        "--target": target,
        "--gravity": gravity,
        "--alpha": alpha,
        "--beta": beta,
        "--gamma": gamma,
        "--mass": mass,
        "--diameter": diameter,
        "--width": width,
        "--grousers": grousers,
    }
    from ..measured import read_measured
    from ..study import check_condition_options
    from ..study_checks import check_output_dir

    check_output_dir(folder or Path("runs/predict") / measured_file.stem, "--out")

    check_condition_options(  # the study file's rules, each option named, before the file is read
        target=None if target is None else _gravity_option(target, "--target"),
        gravity=None if gravity is None else _gravity_option(gravity, "--gravity"),
        omega=None if omega is None else _omega_option(omega),
        theta=theta,
        mass=mass,
        diameter=diameter,
        width=width,
        grousers=grousers,
        alpha=alpha,
        beta=beta,
        gamma=gamma,
    )
    # the condition an exported file states: taken where not given, and checked against what is
    stated = predict.stated_condition(read_measured(measured_file))
    if study_file is not None:
        given = [name for name, value in test_options.items() if value is not None]
        if given:
            raise ConfigError(f"{', '.join(given)}: --study {study_file} sets them; give one or the other")
        study = _load_study_or_folder(study_file)
        several = len({case.condition for case in study.cases}) > 1
        options, origin = predict.fill_from_header(
            stated if several else None, {"omega": omega, "theta_deg": theta}, str(study_file)
        )
        setup = predict.setup_from_study(study, omega=options["omega"], theta_deg=options["theta_deg"])
    else:
        options, origin = predict.fill_from_header(
            stated,
            {
                "gravity": gravity,
                "alpha": alpha,
                "mass": mass,
                "diameter": diameter,
                "width": width,
                "n_grousers": grousers,
                "omega": omega,
                "theta_deg": theta,
            },
        )
        setup = predict.setup_from_options(target=target, beta=beta, gamma=gamma, **options)
    report = predict.predict_file(
        measured_file,
        setup,
        folder or Path("runs/predict") / measured_file.stem,
        against=against,
        plots=plots,
        origin=origin,
    )
    for column in report.measured.ignored:
        err.print(
            f"warning: {measured_file}: {column} is not an output gslrun maps; left out",
            highlight=False,
            markup=False,
            soft_wrap=True,
        )
    f, tgt = setup.factors, setup.target
    out.print(
        f"GSL (alpha {f.alpha:.4g}, beta {f.beta:.4g}, gamma {f.gamma:.4g}): the test predicts "
        f"g = {tgt.gravity:.4g} m/s2, M = {tgt.mass:.4g} kg, D = {tgt.diameter:.4g} m, "
        f"omega = {tgt.omega:.4g} rad/s, theta = {tgt.theta_deg:+g} deg",
        highlight=False,
        markup=False,
    )
    table = Table()
    with_errors = against is not None
    for col in ("output", "unit", "steady predicted") + (
        ("steady direct", "rmse raw", "rmse pitch-avg") if with_errors else ()
    ):
        table.add_column(col, justify="left" if col in ("output", "unit") else "right")
    for _, row in report.table.iterrows():
        cells = [row["steady_predicted"]] + (
            [row["steady_target"], row["rmse_raw"], row["rmse_pitch_avg"]] if with_errors else []
        )
        table.add_row(row["metric"], row["unit"], *(f"{v:.4g}" for v in cells))
    out.print(table)
    out.print(
        f"prediction: {report.folder / 'prediction.csv'}\nreport: {report.folder / 'errors.md'}",
        highlight=False,
        markup=False,
    )
    for fig in report.figures:
        out.print(f"figure: {fig}", highlight=False, markup=False)


@command("export")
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
    from ..predict import export_run
    from ..study_checks import check_output_file
    from ..workspace import atomic_write_text

    if output_file is not None:
        check_output_file(output_file, "-o")
    text = export_run(_load_study_or_folder(target, output), run)
    if output_file is None:
        sys.stdout.write(text)
        return
    try:
        atomic_write_text(output_file, text)
    except OSError as exc:
        raise ConfigError(f"-o {output_file}: cannot write: {exc.strerror or exc}") from None
    out.print(f"exported: {output_file}", highlight=False, markup=False)


@command("bench")
def bench_cmd(
    quick: bool = typer.Option(
        False, "--quick", help="The shipped quick plan: tiny scenes, the pipeline in about a minute."
    ),
    plan_file: Optional[Path] = typer.Option(
        None,
        "--plan",
        help="A benchmark plan (YAML, like the shipped studies/benchmarks/plans/full.yaml). "
        "Default: the shipped full plan.",
    ),
    section: list[str] = typer.Option(
        None,
        "--section",
        "-s",
        help="Run only these sections (repeatable): knobs, presets, gsl, stability, spread, frozen. Default: all.",
    ),
    folder: Path = typer.Option(Path("runs/bench"), "--out", help="Folder for points, tables and plots."),
    material: Optional[Path] = typer.Option(
        None, help="Material file. Default: the shipped FJS-1 (studies/materials/fjs1.yaml)."
    ),
    jobs: int = integer(
        1,
        "--jobs",
        "-j",
        ge=1,
        le=MAX_JOBS,
        help="Runs at once. 1 keeps wall times comparable; more share the cores.",
    ),
    report_only: bool = typer.Option(
        False, "--report-only", help="Run nothing: rewrite the tables from the finished points."
    ),
    candidate: list[str] = typer.Option(
        None,
        "--try",
        help="A candidate scene for the spread section, as 'NAME: field=value, ...' changes to the base "
        "preset (repeatable), e.g. --try 'finer: particle_radius=0.00425'.",
    ),
) -> None:
    """Benchmark runtime against error: fidelity knobs, presets, GSL error, stability.

    Every point is a real wheel run, kept under --out (verified, reused by a
    rerun; one benchmark at a time per folder). Prints where the tables
    (Markdown and CSV) and the Pareto plot went.
    """
    from .. import bench
    from ..materials import load_material
    from ..study_checks import check_output_dir

    check_output_dir(folder, "--out")
    sections = tuple(section) if section else bench.SECTIONS
    unknown = sorted(set(sections) - set(bench.SECTIONS))
    if unknown:
        raise ConfigError(f"--section: unknown {', '.join(unknown)}; choose from {', '.join(bench.SECTIONS)}")
    if not report_only:
        _check_solver(ranks=1)
    if quick and plan_file is not None:
        raise ConfigError("--quick and --plan: give one of them")
    plan = bench.load_plan(plan_file) if plan_file is not None else (bench.quick_plan() if quick else bench.full_plan())
    if candidate:
        from ..presets import get_fidelity

        base = get_fidelity(plan.base)
        plan = bench.with_candidates(plan, [bench.parse_candidate(c, base) for c in candidate])
    mat = load_material(material or shipped.material_path())
    written = bench.run_bench(
        mat,
        folder,
        plan,
        sections,
        jobs=jobs,
        on_progress=lambda msg: out.print(msg, highlight=False, markup=False),
        run=not report_only,
    )
    for name, path in written.items():
        out.print(f"{name}: {path}", highlight=False, markup=False)


@command("wheel-run")
def wheel_run_cmd(
    case: Path = typer.Option(..., "--case", help="Folder of the run (deck, log, series.csv, meta.json)."),
    beds: Path = typer.Option(..., "--beds", help="Bed cache folder."),
    fidelity: str = typer.Option("standard", help="Fidelity preset."),
    material: Optional[Path] = typer.Option(None, help="Material file. Default: the shipped FJS-1."),
    gravity: float = real(1.635, help="m/s2"),
    theta: float = real(0.0, help="Slope, degrees (> 0 climbs)."),
    omega: str = typer.Option("pi", help="rad/s, or a multiple of pi ('2 pi')."),
    mass: Optional[float] = real(None, help="Wheel mass, kg; default: the standard wheel's."),
    sink: float = real(0.4, help="Sink-in time, s."),
    drive: float = real(1.5, help="Driving time, s."),
    interval: Optional[float] = real(None, help="Output interval, s; default: the preset's."),
    seed: int = integer(1, ge=0, le=SEED_MAX, help="Bed seed."),
    launch_slip: float = real(
        1.0, "--launch-slip", ge=0.0, le=1.0, help="Slip the drive starts at: V = (1 - s) omega D/2 (1: from rest)."
    ),
    ranks: int = integer(1, ge=1, le=MAX_JOBS, help="MPI ranks."),
    vtk: bool = typer.Option(False, "--vtk", help="Write VTK/STL frames to CASE/post."),
    assignments: list[str] = typer.Option(
        None, "--set", metavar="FIELD=VALUE", help="Override a fidelity field, e.g. freeze_beyond=1.0 (repeatable)."
    ),
) -> None:
    """One wheel run on its own, outside a study (a developer's tool; studies use `gslrun sweep`).

    Its progress goes to stderr, the summary (grains, wall times, steady
    values) to stdout as JSON.
    """
    import logging

    from ..geometry import WheelGeometry
    from ..materials import load_material
    from ..presets import get_fidelity
    from ..run_spec import RunSpec
    from ..study import check_run_options
    from ..study_checks import check_output_dir
    from ..wheel_run import WheelRunSpec, run_summary, run_wheel

    # the study file's rules, before any bed settles
    check_output_dir(case, "--case")
    check_output_dir(beds, "--beds")
    omega_value = _omega_option(omega)
    check_run_options(
        gravity=gravity, theta=theta, omega=omega_value, mass=mass, sink=sink, drive=drive, interval=interval, seed=seed
    )
    from ..options import fidelity_with_settings

    fid = fidelity_with_settings(get_fidelity(fidelity), assignments or [])
    wheel = WheelGeometry() if mass is None else WheelGeometry(mass=mass)
    run = RunSpec(
        gravity=gravity,
        theta_deg=theta,
        omega=omega_value,
        wheel=wheel,
        sink_time=sink,
        drive_time=drive,
        output_interval=interval or fid.output_interval,
        seed=seed,
        launch_slip=launch_slip,
    )
    soil = load_material(material or shipped.material_path()).for_fidelity(fid)
    spec = WheelRunSpec(run, soil, fid, write_vtk=vtk)
    from ..study_checks import check_deck_numbers

    check_deck_numbers("wheel-run", spec)  # every number of its decks LIGGGHTS can read, before a bed settles
    # progress on stderr from here on only: a refused run leaves the process's logging as it was
    logging.basicConfig(level=logging.INFO, format="%(message)s")
    result = run_wheel(spec, case, beds, engine.LaunchProfile(ranks=ranks))
    steady = result.metadata["steady_state"]
    reached = {
        m: {"steady": steady[m]["steady"], "t_steady": steady[m]["t_steady"]} for m in ("s", "h", "P") if m in steady
    }
    print(json.dumps({**run_summary(result), "steady_state": reached}, indent=1))


def _register_calibrate() -> None:
    from .calibrate import calibrate_command

    command("calibrate")(calibrate_command)


_register_calibrate()


store_app = typer.Typer(help="Work on stored results: carry them over to today's keys.", no_args_is_help=True)
app.add_typer(store_app, name="store")


@store_app.command("rekey")
@reports_errors
def store_rekey(
    folders: list[Path] = typer.Argument(..., help="Study output folders (with runs/) or bed caches (bed-*)."),
) -> None:
    """Move verified runs and beds to the keys today's code gives them (after a change of key formula)."""
    from ..rekey import rekey

    for folder in folders:
        if not folder.is_dir():
            raise ConfigError(f"{folder}: not a folder")
        report = rekey(folder)
        out.print(f"{folder}:")
        for line in report.lines():
            out.print(line, markup=False, highlight=False)


@command("golden")
def golden_cmd(
    output: Path = typer.Option(..., "--output", help="An empty folder for the golden study's runs."),
    record: Optional[str] = typer.Option(
        None, "--record", metavar="REASON", help="Write a new record instead of checking, with its reason."
    ),
    jobs: int = integer(2, "--jobs", "-j", ge=1, le=MAX_JOBS, help="Runs at once."),
) -> None:
    """Rerun the golden study and compare it with its record (the result regression guard)."""
    from .. import golden
    from ..study_checks import check_output_dir

    check_output_dir(output, "--output")
    if record is not None:
        golden.record(output, record, jobs)
        out.print(f"recorded {golden.record_path()}")
        return
    figures = golden.check(output, jobs)
    same = "identical to the last digit" if figures == golden.recorded_runs() else "within the record's tolerance"
    out.print(f"golden study: {len(figures)} runs {same} ({golden.record_path()})")
