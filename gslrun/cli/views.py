"""What the commands print: rich tables and lines on stdout, progress and warnings on stderr.

The library returns data; these turn it into the text a person reads. Pipes
and CI logs get wide lines rather than wrapped tables.
"""

from __future__ import annotations

import math
import sys
import time
from pathlib import Path

from rich.console import Console
from rich.table import Table

from ..io import procs
from ..store import provenance

out = Console(width=None if sys.stdout.isatty() else 160)
err = Console(stderr=True, width=None if sys.stderr.isatty() else 160)


def say(line: str) -> None:
    """A plain line on stderr (progress, a note): no markup, no highlighting."""
    err.print(line, highlight=False, markup=False, soft_wrap=True)


def warn(study) -> None:
    """The study's warnings (a steep slope, a field that will be ignored), on stderr."""
    for warning in study.warnings:
        err.print(f"[yellow]warning:[/] {warning}", highlight=False, soft_wrap=True)


# ---- a sweep's runs ---------------------------------------------------------------
def status_table(states, jobs: int | None, estimates=None) -> Table:
    """The runs and their states; with ``estimates`` (gslrun.batch.estimate), their cost instead of wall times."""
    from ..batch.sweep import Status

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
    table.caption = status_caption(states, jobs, dry_run=estimates is not None)
    return table


def status_caption(states, jobs: int | None, dry_run: bool = False) -> str:
    """The table's last line: what is done and what is left, as it is (a dry run runs nothing)."""
    from ..batch.sweep import Status, eta_seconds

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
    eta = eta_seconds(states, at_once(states, jobs))
    return f"{head}, {left} left; " + (
        f"about {eta / 60:.1f} min left" if eta is not None else "time left estimated once a run has finished"
    )


def estimate_summary(states, costs, ranks: int, measured) -> str:
    """Total cost of the runs still to do, and of settling their beds, at ``ranks`` ranks per run."""
    from ..batch.estimate import source_line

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
        block = (
            f"a block of {b.block_grains:,} grains, {b.block_steps_min:,}-{b.block_steps_max:,} steps, tiled to "
            if b.block_grains
            else ""
        )
        lines.append(
            f"  bed {b.dims.length:g} x {b.dims.width:g} x {b.dims.depth:g} m, g = {b.gravity:.4g}, "
            f"seed {b.seed}: {block}{b.grains:,} grains, {b.steps_min:,}-{b.steps_max:,} steps, "
            f"{h(b.core_hours_min)}-{h(b.core_hours_max)} core-hours"
        )
    lines.append(source_line(measured))
    return "\n".join(lines)


def progress_line(state, states, jobs: int) -> str:
    from ..batch.sweep import eta_seconds

    finished = sum(s.status.value in ("done", "reused", "failed") for s in states)
    eta = eta_seconds(states, at_once(states, jobs))
    wall = f" in {state.wall_s:.0f} s" if state.wall_s is not None else ""
    job = f" (job {state.job})" if state.job else ""
    left = f"; about {eta / 60:.1f} min left" if eta is not None else ""
    return (
        f"{time.strftime('%H:%M:%S')} [{finished}/{len(states)}] {state.status.value:<7} {state.label}{job}{wall}{left}"
    )


def at_once(states, jobs: int | None) -> int:
    """Runs at once: ``jobs``, or (None: a batch system decides) as many as run now."""
    if jobs:
        return jobs
    return max(1, sum(s.status.value == "running" for s in states))


def print_preview(study, preview, jobs, ranks: int) -> None:
    """A dry run: the runs' table, their warnings, the seed rule, the estimate."""
    states = preview.states
    out.print(status_table(states, jobs, preview.costs))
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
        estimate_summary(states, preview.costs, ranks, preview.measured), highlight=False, markup=False, soft_wrap=True
    )


def print_vtk(rendered) -> None:
    """With --vtk: the reused runs whose snapshots were rendered now, and those that were not, with why."""
    if not rendered:
        return
    made = [s for s, why in rendered if why is None]
    if made:
        out.print(f"VTK snapshots rendered for {len(made)} reused run(s) (post/ in their folders)", highlight=False)
    for state, why in rendered:
        if why is not None:
            err.print(f"warning: {state.label}: no VTK snapshots: {why}", highlight=False, markup=False, soft_wrap=True)


def print_round(number: int, statuses, extra: dict) -> None:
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


def print_seeds(precise) -> None:
    """The seeds each condition got and whether its precision was reached."""
    from ..batch.seeding import several_tests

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
            number(c.mean),
            number(c.ci_half_width, signed=False),
            reached,
        )
    out.print(table)


def number(value: float, signed: bool = True) -> str:
    return (f"{value:+.3g}" if signed else f"{value:.3g}") if math.isfinite(value) else "-"


def print_jobs(executor, study, states) -> None:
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
        from ..batch.cluster import TIME_FLOOR_MIN, TIME_SAFETY, TIME_STEP_MIN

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
        from ..batch.slurm_sweep import limits_message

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


def sweep_watcher(study, jobs: int | None, quiet: bool, every: float | None):
    """How a sweep's round shows: progress on stderr (a live table on a terminal; in a log, one line per
    change) and where each run and bed settle is every so often; the table at the end on stdout. --quiet: none."""
    from rich.live import Live

    from ..batch import progress
    from ..batch.study_runs import bed_cache_dir

    def watch(states, run):
        if quiet:
            summary = run(None)
            out.print(status_table(states, jobs))
            return summary
        beds = progress.beds_of(study, states)
        with progress.Watcher(states, say, every, bed_cache_dir(study), beds):
            if err.is_terminal:
                with Live(status_table(states, jobs), console=err, refresh_per_second=1, transient=True) as live:
                    summary = run(lambda state, all_states: live.update(status_table(all_states, jobs)))
            else:
                summary = run(lambda state, all_states: say(progress_line(state, all_states, jobs)))
        out.print(status_table(states, jobs))
        return summary

    return watch


def sweep_callbacks(study, quiet: bool) -> dict:
    """What a sweep says while it goes: waiting for the folder's lock, runs adopted, notes, VTK renders."""
    return {
        "on_wait": lambda holder: err.print(
            f"waiting: {Path(study.output_dir).resolve()} is in use by another sweep ({procs.describe(holder)})",
            highlight=False,
            markup=False,
        ),
        "on_round": print_round,
        "on_adopted": lambda taken, where: out.print(
            f"{len(taken)} runs adopted, finished by studies beside {where}", highlight=False, markup=False
        ),
        "on_note": say,
        "on_vtk": None if quiet else say,
    }


def print_sweep_result(study, done) -> None:
    """After a sweep: the seeds per condition, each failure, the counts and where the output is."""
    from ..batch.caseloop import Status

    summary = done.summary
    if done.precise is not None:
        print_seeds(done.precise)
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
    print_vtk(done.vtk)
    if summary.stopped:
        err.print(f"[bold red]error:[/] {summary.stopped}", highlight=False)


# ---- reports ------------------------------------------------------------------------


def print_compare(study, report) -> None:
    """compare's console report: the RMSE table, the steady slip differences, what was left out, the verdict."""
    from ..analysis.compare import bias_summary, rmse_summary

    summary = rmse_summary(report.table)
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
                number(row["steady_diff"]),
                number(row["steady_diff_ci95"], signed=False),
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
    print_verdict(report)
    out.print(f"report: {report.folder / 'errors.md'}")
    if report.page is not None:
        out.print(f"page: {report.page}")
    for fig in report.figures:
        out.print(f"figure: {fig}")


def print_verdict(report) -> None:
    """The report's one-paragraph verdict (gslrun.analysis.verdict), as errors.md and index.html open with it."""
    if report.verdict:
        out.print(report.verdict, highlight=False, markup=False, soft_wrap=True)


def print_prediction(measured_file: Path, report, with_errors: bool) -> None:
    """predict's console report: left-out columns, the condition predicted, the steady table, the files."""
    setup = report.setup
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


# ---- tools ---------------------------------------------------------------------------


def print_scale(scaled) -> None:
    """scale's two tables: the target and its test, and the factor each output maps back with."""
    factors = scaled.factors
    table = Table(
        title=f"Test predicting the target (alpha={factors.alpha:.4g}, "
        f"beta={factors.beta:.4g}, gamma={factors.gamma:.4g})"
    )
    for col in ("input", "unit", "target", "test"):
        table.add_column(col, justify="right" if col in ("target", "test") else "left")
    for name, unit, a, b in scaled.rows:
        table.add_row(name, unit, f"{a:.6g}", f"{b:.6g}")
    out.print(table)
    outputs = Table(title="Target output = factor x test output")
    outputs.add_column("output")
    outputs.add_column("factor", justify="right")
    for name, factor in scaled.back.items():
        outputs.add_row(name, f"{factor:.6g}")
    out.print(outputs)


def print_doctor(found, hints: dict) -> None:
    """doctor's table: each tool's version (or how to install it), python, the solver's smoke tests."""
    table = Table(title="gslrun doctor")
    table.add_column("tool")
    table.add_column("status")
    for tool, version in found.versions.items():
        table.add_row(tool, version if version is not None else f"[red]missing[/]: {hints[tool]}")
    table.add_row("python", found.python)
    for name, (ok, text) in found.smoke.items():
        table.add_row(name, text if ok else f"[red]failed[/]: {text}")
    out.print(table)


def print_presets(lines: list[str]) -> None:
    """The presets' Markdown table (gslrun.scene.resolution) as a rich table."""
    view = Table(title="Fidelity presets (gslrun/model/fidelity.py, gslrun/model/paper_scene.py)")
    header = [c.strip() for c in lines[0].strip("|").split("|")]
    for col in header:
        view.add_column(col, justify="left" if col in ("preset", "use") else "right")
    for line in lines[2:]:
        view.add_row(*[c.strip() for c in line.strip("|").split("|")])
    out.print(view)


def print_examples(examples, default: str) -> None:
    table = Table(title="Examples to start from (gslrun init FOLDER --from NAME)")
    table.add_column("name")
    table.add_column("what")
    for e in examples:
        table.add_row(e.name + (" (default)" if e.name == default else ""), e.about)
    out.print(table)


def init_lines(started) -> list[str]:
    """What init made, and the commands to go on with."""
    lines = [f"study: {started.study}", f"material: {started.material}"]
    lines += [f"file: {p}" for p in started.files]
    if started.profile is not None:
        lines.append(f"Slurm profile: {started.profile}")
    lines.append(f"next: gslrun sweep {started.study} --dry-run")
    if started.then:
        lines.append(f"then: {started.then}")
    return lines


def print_doc_pages(folder: Path, pages: dict, title) -> None:
    table = Table(title=f"Documentation pages (in {folder}; gslrun docs PAGE prints one)")
    table.add_column("page")
    table.add_column("title")
    for topic, file in pages.items():
        table.add_row(topic, title(file))
    out.print(table)
