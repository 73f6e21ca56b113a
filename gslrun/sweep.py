"""Run every run of a study once, in parallel, resumably.

Each run lives in the study's case store (:mod:`gslrun.store`), in
``<output>/runs/<key>/`` where ``key`` hashes all that determines its result
(the run's inputs, the material's physics, the fidelity preset, the scene's
templates and its version: :mod:`gslrun.keys`). A run is reused only when its ``done.json``,
written last, verifies against the files it lists; any other run (never
started, failed, interrupted, killed mid-way or damaged) runs again, and a
damaged one is named. One sweep at a time writes to an output folder.

The runs go through gslrun's one run loop (:mod:`gslrun.caseloop`) as one
kind of case (:func:`wheel_cases`), on this machine (:class:`LocalExecutor`)
or a batch system's (:class:`Executor`), into the same store.
"""

from __future__ import annotations

import json
import logging
import os
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Protocol

from . import bedcache, engine, keys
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
from .errors import GslrunError, SolverError
from .run_spec import RunSpec
from .store import DONE, FAILED, INTERRUPTED, SPEC, CaseState, CaseStore, Check, StoreError  # noqa: F401 (re-exported)
from .study import Study

log = logging.getLogger(__name__)

#: The files of a finished run whose checksums done.json records.
RESULT_FILES = ("series.csv", "meta.json", "surface.csv", SPEC)


def scene_fingerprint() -> str:
    """What every wheel run's key shares: the scene's templates and version (:func:`gslrun.keys.wheel_scene`)."""
    return keys.wheel_scene()


def shared_inputs(study: Study, fingerprint: str) -> dict:
    """The inputs every run of ``study`` shares (canonical: computed once per plan)."""
    return keys.shared_wheel_inputs(study.material, study.fidelity, fingerprint)


def run_inputs(study: Study, spec: RunSpec, fingerprint: str, shared: dict | None = None) -> dict:
    """Everything a run's result depends on, as plain data: what its key hashes (:mod:`gslrun.keys`)."""
    shared = shared if shared is not None else shared_inputs(study, fingerprint)
    return keys.wheel_run_inputs(wheel_spec_of(study, spec), fingerprint, shared)


def run_key(study: Study, spec: RunSpec, fingerprint: str | None = None, shared: dict | None = None) -> str:
    """The store's key of a run (compare and the CLI ask :func:`locate`)."""
    fingerprint = fingerprint or scene_fingerprint()
    return keys.wheel_run_key(run_inputs(study, spec, fingerprint, shared))


def store_of(study: Study) -> CaseStore:
    return CaseStore(study.output_dir)


def locate(study: Study) -> dict[RunSpec, RunState]:
    """Every run of ``study`` by spec, with its key, folder and what the store holds.

    Runs are told apart by their key (the hash of everything that fixes
    their result), never by their label; two specs with one key are one run.
    """
    fingerprint = scene_fingerprint()
    store = store_of(study)
    shared = shared_inputs(study, fingerprint)
    by_key: dict[str, RunState] = {}
    found: dict[RunSpec, RunState] = {}
    for label, spec in study.runs():
        key = run_key(study, spec, fingerprint, shared)
        state = by_key.get(key)
        if state is None:
            state = RunState(key, label, spec, store.folder(key), fingerprint)
            state.found = store.check(key)
            if state.found.reusable:
                state.status = Status.REUSED
            by_key[key] = state
        found[spec] = state
    return found


def plan(study: Study) -> list[RunState]:
    """The runs of a study with their folders and whether each is done already."""
    unique: dict[str, RunState] = {}
    for state in locate(study).values():
        unique.setdefault(state.key, state)
    return list(unique.values())


def finished_meta(study: Study, states: list[RunState]) -> list[dict]:
    """The ``meta.json`` of every finished run among ``states``, each verified by the store."""
    store = store_of(study)
    found = []
    for state in states:
        if state.status == Status.REUSED:
            try:
                found.append(json.loads(store.read(state.key, "meta.json")))
            except (GslrunError, OSError, ValueError) as err:  # a damaged one teaches nothing
                log.warning("%s: %s", state.label, err)
    return found


def bed_cache_dir(study: Study) -> Path:
    env = os.environ.get("GSLRUN_BED_CACHE")
    return (Path(env) if env else study.output_dir.parent / "beds").resolve()


def wheel_spec(study: Study, state: RunState, write_vtk: bool = False):
    """The :class:`gslrun.wheel_run.WheelRunSpec` of one run of ``study``."""
    return wheel_spec_of(study, state.spec, write_vtk)


def wheel_spec_of(study: Study, s: RunSpec, write_vtk: bool = False):
    """The :class:`gslrun.wheel_run.WheelRunSpec` of the run ``s`` of ``study``: on its material at its fidelity."""
    from .wheel_run import WheelRunSpec

    return WheelRunSpec(s, study.material, study.fidelity, write_vtk=write_vtk)


def execute_run(study: Study, state: RunState, profile: engine.LaunchProfile, write_vtk: bool = False) -> dict:
    """Run one wheel case into its folder (made by the store); return its metadata."""
    from . import wheel_run

    spec = wheel_spec(study, state, write_vtk)
    result = wheel_run.run_wheel(spec, state.folder.resolve(), bed_cache_dir(study), profile)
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
        from .wheel_run import bed_spec_for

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

    Holds the output folder's lock throughout (:class:`gslrun.folderlock.FolderBusy`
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
