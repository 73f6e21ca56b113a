"""A whole study's sweep, as ``gslrun sweep`` runs it: one call for the CLI.

Under the output folder's lock: the study as run is recorded
(``study.yaml``, its material path absolute), the finished runs of sibling
studies are adopted (:mod:`gslrun.batch.sibling_runs`), then the runs go, in one
round or, with ``seeds: {precision: ...}``, in rounds of seeds
(:mod:`gslrun.batch.seeding`). How progress is shown is the caller's: ``watch``
wraps each round (a live table, or a log line per change).
"""

from __future__ import annotations

import dataclasses
import json
import os
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import yaml

from ..errors import ConfigError
from ..io import procs
from ..io.workspace import atomic_write_text
from ..plan.study import Study
from ..run import engine
from ..store import provenance
from . import estimate, seeding, sibling_runs, sweep, vtk_render

#: ``watch(states, run)`` runs a round by calling ``run(on_change)`` and returns its summary.
RoundWatcher = Callable[[list, Callable[[sweep.Listener | None], sweep.SweepSummary]], sweep.SweepSummary]


@dataclass
class StudyRun:
    summary: sweep.SweepSummary
    precise: seeding.PrecisionSweep | None = None  # the rounds of seeds, with a precision
    #: with write_vtk: the reused runs whose snapshots were rendered (None: rendered) or not (why)
    vtk: list = dataclasses.field(default_factory=list)


@dataclass
class Preview:
    """What a dry run shows: the runs, their estimated cost, and what the estimate stands on."""

    states: list
    costs: list
    measured: estimate.Measured
    builds: Builds | None = None


def resolved_text(study: Study) -> str:
    """The study as run, with its material path made absolute (the output folder's study.yaml)."""
    raw = dict(study.raw)
    raw["material"] = str(study.material_path)
    raw.pop("output", None)
    return yaml.safe_dump(raw, sort_keys=False)


def preview(study: Study, ranks: int = 1) -> Preview:
    """The runs a sweep of ``study`` would plan (seeds realised) and their cost at ``ranks`` ranks."""
    states = sweep.plan(seeding.realised(study))
    measured = estimate.learned(sweep.finished_meta(study, states))
    runs = [(s.label, s.spec) for s in states if s.spec is not None]  # (a wheel run's state has its spec)
    costs = estimate.estimate_runs(study, runs, ranks=ranks, measured=measured)
    return Preview(states, costs, measured, builds(study, states))


@dataclass
class Builds:
    """The LIGGGHTS builds stored results were made with, against the one here (:mod:`gslrun.store.provenance`)."""

    current: dict | None
    runs: dict[str, list]  # another build's id -> the finished runs (RunState) it made
    beds: dict[str, list]  # another build's id -> the bed folders it settled that pending runs need
    described: dict[str, str]  # build id -> the build in words
    unrecorded_runs: int = 0  # finished runs recorded before gslrun kept the build
    unrecorded_beds: int = 0

    @property
    def other(self) -> bool:
        return bool(self.runs or self.beds)

    def note(self) -> str | None:
        """One line for the results recorded before the build was kept (reused as they are)."""
        if not (self.unrecorded_runs or self.unrecorded_beds):
            return None
        return (
            f"note: {self.unrecorded_runs} finished run(s) and {self.unrecorded_beds} bed(s) were recorded "
            "before gslrun kept the LIGGGHTS build; reused as they are"
        )

    def message(self, study: Study) -> str:
        """What was made by which other build, the build here, and what to do."""
        lines = []
        for build, states in self.runs.items():
            names = ", ".join(f"{s.label} [{s.key}]" for s in states[:3]) + (" ..." if len(states) > 3 else "")
            lines.append(f"  {len(states)} finished run(s) made with {self.described[build]}: {names}")
        for build, folders in self.beds.items():
            names = ", ".join(str(f) for f in folders[:2]) + (" ..." if len(folders) > 2 else "")
            lines.append(f"  {len(folders)} cached bed(s) settled with {self.described[build]}: {names}")
        return "\n".join(
            [
                f"stored results of {study.name} were made with another LIGGGHTS build than the one here, "
                f"{provenance.describe(self.current)}:",
                *lines,
                "They are not reused. Either run the study again under this build into a new folder "
                f"(--output NEW_FOLDER, and GSLRUN_BED_CACHE=NEW_CACHE for the beds; {study.output_dir.resolve()} "
                "is kept as it is), or reuse them as they are with --accept-build (runs made from now on "
                "record this build).",
            ]
        )


def builds(study: Study, states: list, binary: str = "liggghts") -> Builds:
    """Which build made each finished run of ``states`` and each cached bed a pending run needs."""
    from ..run.bed import META
    from ..run.wheel_run import bed_spec_for

    found = Builds(provenance.solver_build(binary), {}, {}, {})
    cache = sweep.bed_cache_dir(study)
    beds: dict[str, dict | None] = {}
    for state in states:
        if state.status == sweep.Status.REUSED:
            kept, build = provenance.recorded_build(state.found.record)
            if not kept:
                found.unrecorded_runs += 1
            elif provenance.differs(build, found.current):
                name = str(provenance.build_id(build))
                found.runs.setdefault(name, []).append(state)
                found.described[name] = provenance.describe(build)
        elif state.status == sweep.Status.PENDING:
            key = bed_spec_for(sweep.wheel_spec(study, state)).key()
            if key in beds:
                continue
            try:
                beds[key] = json.loads((cache / f"bed-{key}" / META).read_text())
            except (OSError, ValueError):
                beds[key] = None  # not cached (or damaged: settled again)
                continue
            kept, build = provenance.recorded_build(beds[key])
            if not kept:
                found.unrecorded_beds += 1
            elif provenance.differs(build, found.current):
                name = str(provenance.build_id(build))
                found.beds.setdefault(name, []).append(cache / f"bed-{key}")
                found.described[name] = provenance.describe(build)
    return found


def has_pending(study: Study) -> bool:
    return any(s.status == sweep.Status.PENDING for s in sweep.plan(seeding.realised(study)))


def run_study(
    study: Study,
    *,
    jobs: int | None = None,
    ranks: int = 1,
    timeout_s: float | None = None,
    write_vtk: bool = False,
    executor: sweep.Executor | None = None,
    wait: bool = False,
    on_wait: Callable | None = None,
    watch: RoundWatcher | None = None,
    on_adopted: Callable[[list, object], None] | None = None,
    on_round: seeding.RoundReport | None = None,
    accept_build: bool = False,
    on_note: Callable[[str], None] | None = None,
    on_vtk: Callable[[str], None] | None = None,
) -> StudyRun:
    """Run every run of ``study`` not done yet (see the module's notes); failures are in the summary.

    With ``write_vtk``, reused runs made without snapshots get them (:mod:`gslrun.batch.vtk_render`;
    with a batch ``executor``, they are listed instead). Finished runs and cached beds made
    with another LIGGGHTS build are refused
    (:class:`gslrun.store.provenance.OtherBuild`) unless ``accept_build``; those recorded
    before the build was kept are reused, with one ``on_note``.
    """
    store = sweep.store_of(study)
    noted: list[str] = []
    vtk: list = []
    watch = watch or (lambda states, run: run(None))

    def one_round(round_study: Study, states: list) -> sweep.SweepSummary:
        summary = run_round(round_study, states)
        lacking = vtk_render.missing(states) if write_vtk else []
        if lacking and executor is not None:  # a batch system's jobs ran elsewhere: say what to run
            vtk.extend(
                (s, "made without snapshots; render them on this machine with `gslrun sweep --vtk` (local executor)")
                for s in lacking
            )
        elif lacking:
            vtk.extend(vtk_render.render(round_study, lacking, ranks, timeout_s, on_vtk))
        return summary

    def run_round(round_study: Study, states: list) -> sweep.SweepSummary:
        return watch(
            states,
            lambda on_change: sweep.sweep(
                round_study,
                jobs=jobs,
                ranks=ranks,
                timeout_s=timeout_s,
                write_vtk=write_vtk,
                states=states,
                executor=executor,
                on_change=on_change,
            ),
        )

    def planned(round_study: Study) -> list:
        """The runs, planned under the lock (what another sweep finished counts), siblings' adopted."""
        states = sweep.plan(round_study)
        taken = sibling_runs.adopt(store, states, sibling_runs.sibling_stores(round_study.output_dir))
        if taken and on_adopted is not None:
            on_adopted(taken, round_study.output_dir)
        found = builds(round_study, states)
        if found.other and not (accept_build or provenance.accepting_other_builds()):
            raise provenance.OtherBuild(found.message(round_study))
        note = found.note()
        if note and not noted and on_note is not None:
            noted.append(note)
            on_note(note)
        return states

    with store.lock(wait=wait, on_wait=on_wait):
        atomic_write_text(study.output_dir / "study.yaml", resolved_text(study))
        if study.seed_precision is None:
            return StudyRun(one_round(study, planned(study)), vtk=vtk)
        precise = seeding.sweep_to_precision(study, lambda s: one_round(s, planned(s)), on_round)
        return StudyRun(precise.summary, precise, vtk)


# ---- how a sweep runs: its executor, runs at once and ranks, from the command's options ----------


@dataclass
class SweepSetup:
    """Where a sweep's runs go (``executor`` None: this machine), how many at once, at how many ranks."""

    executor: sweep.Executor | None
    jobs: int | None  # None: a batch system decides
    ranks: int

    @property
    def batch(self) -> bool:
        return self.executor is not None


def batch_executor(name: str, profile: Path | None, timeout: float | None, **options):
    """The executor named by --executor (None: the local one), with its settings checked."""
    given = sorted(f"--{k.replace('_', '-')}" for k, v in options.items() if v is not None and k != "ranks")
    if name == "local":
        if profile is not None or given:
            raise ConfigError(f"{', '.join(['--cluster'] * (profile is not None) + given)}: only with --executor slurm")
        return None
    if name != "slurm":
        raise ConfigError(f"--executor: unknown executor {name!r}; choose local or slurm")
    from .cluster import load_settings
    from .slurm_sweep import SlurmExecutor

    return SlurmExecutor(load_settings(profile, **options), timeout_s=timeout)


def sweep_setup(
    executor: str,
    cluster: Path | None,
    timeout: float | None,
    *,
    jobs: int = 0,
    ranks: int | None = None,
    accept_limits: bool = False,
    accept_build: bool = False,
    **slurm_options,
) -> SweepSetup:
    """The sweep's executor, runs at once and ranks per run from ``gslrun sweep``'s options, each checked."""
    if accept_build:  # the bed cache, and the Slurm jobs, read it too
        os.environ[provenance.ACCEPT_ENV] = "1"
    batch = batch_executor(executor, cluster, timeout, ranks=ranks, **slurm_options)
    if accept_limits and not batch:
        raise ConfigError("--accept-limits: only with --executor slurm")
    if batch:
        batch.accept_limits = accept_limits
    if batch and jobs:
        raise ConfigError("--jobs: with --executor slurm, Slurm decides how many runs go at once")
    ranks = ranks or 1
    return SweepSetup(batch, None if batch else (jobs or procs.default_jobs(ranks)), ranks)


def dry_run_ranks(setup: SweepSetup) -> int:
    """Ranks per run as a dry run estimates them: a Slurm profile's ranks per job count too."""
    settings = getattr(setup.executor, "settings", None)  # a batch executor's cluster settings
    return settings.ranks if settings is not None else setup.ranks


def check_solver(study: Study, setup: SweepSetup) -> None:
    """Refuse once, before any folder is made, when runs are to go here and the solver (or MPI) is missing."""
    if setup.executor is None and has_pending(study):
        engine.check_installed(setup.ranks)
