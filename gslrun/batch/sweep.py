"""Run every run of a study once, in parallel, resumably.

Each run lives in the study's case store (:mod:`gslrun.store.cases`), in
``<output>/runs/<key>/`` where ``key`` hashes all that determines its result
(the run's inputs, the material's physics, the fidelity preset, the scene's
templates and its version: :mod:`gslrun.store.keys`). A run is reused only when its ``done.json``,
written last, verifies against the files it lists; any other run (never
started, failed, interrupted, killed mid-way or damaged) runs again, and a
damaged one is named. One sweep at a time writes to an output folder.

Where a study's runs are and what the store holds for each is
:mod:`gslrun.batch.study_runs` (which the reports read through, not this module).
The runs go through gslrun's one run loop (:mod:`gslrun.batch.caseloop`) as one
kind of case (:func:`wheel_cases`), on this machine (:class:`LocalExecutor`)
or a batch system's (:class:`Executor`), into the same store.
"""

from __future__ import annotations

import logging
import time
from dataclasses import dataclass
from typing import Protocol

from ..errors import GslrunError, SolverError  # noqa: F401 (re-exported)
from ..model.run_spec import RunSpec  # noqa: F401 (re-exported)
from ..plan.study import Study
from ..run import engine
from ..store.cases import DONE, FAILED, INTERRUPTED, SPEC, CaseState, CaseStore, Check, StoreError  # noqa: F401 (re-exported)
from . import bedcache
from .caseloop import (  # noqa: F401 (the loop's names, re-exported for the sweep's callers)
    CaseKind,
    Listener,
    RunState,
    Status,
    SweepSummary,
    eta_seconds,
    execute,
    first_of_each_share,
)
from .study_runs import (  # noqa: F401 (where a study's runs are: re-exported for the sweep's callers)
    RESULT_FILES,
    bed_cache_dir,
    finished_meta,
    locate,
    plan,
    run_inputs,
    run_key,
    scene_fingerprint,
    shared_inputs,
    store_of,
    wheel_spec,
    wheel_spec_of,
)

log = logging.getLogger(__name__)


def execute_run(study: Study, state: RunState, profile: engine.LaunchProfile, write_vtk: bool = False) -> dict:
    """Run one wheel case into its folder (made by the store); return its metadata."""
    from ..run import wheel_run

    spec = wheel_spec(study, state, write_vtk)
    bed, waited = bedcache.bed_of_run(spec, bed_cache_dir(study), profile)
    result = wheel_run.run_wheel(spec, state.folder.resolve(), bed, profile, bed_wall_s=waited)
    metadata = result.metadata
    walls = metadata.get("wall_time_s", {})
    # time in LIGGGHTS (and waiting for a bed another run settles): the rest is ours
    solver = float(walls.get("bed", 0.0)) + float(walls.get("wheel_deck", 0.0))
    return {**metadata, "solver_wall_s": solver}


def wheel_cases(study: Study, write_vtk: bool = False, settles_beds: bool = True) -> CaseKind:
    """A study's wheel runs as a kind of case.

    ``settles_beds=False``: a run whose bed the cache does not hold fails rather than
    settle it (a batch job, whose bed another job settles first).
    """

    def run(state: RunState, profile: engine.LaunchProfile) -> dict:
        if not settles_beds:
            cache, key = bed_cache_dir(study), bed_of(state)
            problem = bedcache.check(cache / f"bed-{key}", key)
            if problem is not None:
                raise SolverError(
                    f"the bed this run needs is not in the bed cache {cache} ({problem}); "
                    "the sweep's bed job should have settled it: run the sweep again"
                )
        meta = execute_run(study, state, profile, write_vtk)  # looked up here: tests stand in for it
        if not (state.folder / "series.csv").is_file():
            raise StoreError(f"{state.folder}: the run left no series.csv")
        return meta

    def bed_of(state: RunState) -> str:
        from ..run.wheel_run import bed_spec_for

        return bed_spec_for(wheel_spec(study, state)).key()

    return CaseKind(
        inputs=lambda state: {"label": state.label, **run_inputs(study, state.spec, state.fingerprint)},
        run=run,
        results=RESULT_FILES,
        bed_cache=bed_cache_dir(study),
        shares=bed_of,
    )


class Executor(Protocol):
    """Where and how the pending runs of a sweep run: this machine, or a batch system.

    ``run`` runs the PENDING ``states``, sets each one's status (and wall
    time, error) as it goes, calls ``on_change`` on every change, and
    returns the summary. Results go into ``store`` (the study's case store)
    whoever runs them, so a later sweep resumes whatever executor made them.
    """

    def run(
        self,
        study: Study,
        store: CaseStore,
        states: list[RunState],
        on_change: Listener | None,
        write_vtk: bool,
        start: float,
    ) -> SweepSummary: ...


@dataclass(frozen=True)
class LocalExecutor:
    """Runs on this machine: ``jobs`` runs at once, each LIGGGHTS on ``ranks`` MPI ranks (the default)."""

    jobs: int | None = None
    ranks: int = 1
    timeout_s: float | None = None

    def run(self, study, store, states, on_change, write_vtk, start) -> SweepSummary:
        return execute(
            store, states, wheel_cases(study, write_vtk), self.jobs, self.ranks, self.timeout_s, on_change, start=start
        )


def sweep(
    study: Study,
    jobs: int | None = None,
    ranks: int = 1,
    timeout_s: float | None = None,
    on_change: Listener | None = None,
    write_vtk: bool = False,
    states: list[RunState] | None = None,
    wait_for_lock: bool = False,
    executor: Executor | None = None,
) -> SweepSummary:
    """Run every run of ``study`` not done yet; failures are recorded, others go on.

    Holds the output folder's lock throughout (:class:`gslrun.store.folderlock.FolderBusy`
    if another sweep has it, unless ``wait_for_lock``). Ctrl-C or SIGTERM stops
    the solvers, records the runs under way as interrupted and re-raises
    KeyboardInterrupt; a full disk stops the sweep with ``summary.stopped`` set.
    ``executor`` runs the runs (default: :class:`LocalExecutor` with ``jobs``,
    ``ranks`` and ``timeout_s``).
    """
    start = time.perf_counter()
    store = store_of(study)
    executor = executor or LocalExecutor(jobs, ranks, timeout_s)
    with store.lock(wait=wait_for_lock):
        states = states if states is not None else plan(study)
        return executor.run(study, store, states, on_change, write_vtk, start)
