"""What a Slurm job of a sweep runs, on its compute node: settle one bed, or run one case.

submitit pickles these functions with their arguments and calls them in
the job. Each one writes its outcome where the sweep (or any later sweep)
reads it, so the outcome survives the sweep that submitted the job:

- a run writes its case folder through the case store (``spec.json`` first,
  then ``done.json``, ``failed.json`` with the error and the log tail, or
  ``interrupted.json`` when Slurm signalled it), exactly as a local run;
- a bed goes into the bed cache as :mod:`gslrun.batch.bedcache` lays it out,
  settled in a temp folder and moved into place.

Any failure is also written to ``<job folder>/<job id>_gslrun_error.txt``
and raised again, so Slurm records the job as FAILED.

No file lock is relied on across nodes: the sweep submits one job per bed
and one per run, and a run's job starts only after its bed's job succeeded
(``--dependency=afterok``); a run that finds its bed missing fails rather
than settle it itself. (A bed job still takes the bed cache's flock where
the filesystem has one, for a local sweep that shares the cache.)
"""

from __future__ import annotations

import os
import signal
import time
from pathlib import Path

from ..errors import GslrunError, Interrupted
from ..run import engine
from ..run.bed import BedSpec
from ..store.cases import StoreError
from . import bedcache, caseloop


class JobSignalled(Interrupted):
    """Slurm signalled the job: scancel, the time limit, or preemption."""


def settle_bed(spec: BedSpec, cache: Path, profile: engine.LaunchProfile) -> dict:
    """Settle the bed of ``spec`` into ``cache`` unless a verified one is there; return its record."""
    _signals_as_errors()
    start = time.perf_counter()
    try:
        # the bed's lock where the filesystem has flock (nothing relies on it across
        # nodes: this job is the bed's only writer), for a local sweep sharing the cache
        found, reused = bedcache.settle_once(spec, bedcache.store_of(cache), profile, optional_lock=True)
        if reused:
            return {"bed": spec.key(), "settled": False}
        return {"bed": spec.key(), "settled": True, "wall_s": time.perf_counter() - start}
    except BaseException as exc:
        _write_error(exc)
        raise


def run_case(study, state, profile: engine.LaunchProfile, write_vtk: bool = False) -> dict:
    """Run one case of ``study`` into its folder of the case store; return its done record.

    The case is run as the local loop runs it (:func:`gslrun.batch.caseloop.run_one`); a run
    whose bed the cache does not hold fails (its bed job settles it first).
    """
    from . import sweep

    _signals_as_errors()
    store = sweep.store_of(study)
    job = os.environ.get("SLURM_JOB_ID", "?")
    state.started = time.perf_counter()
    kind = sweep.wheel_cases(study, write_vtk, settles_beds=False)
    try:
        _meta, done = caseloop.run_one(store, state, kind, profile, {"executor": "slurm", "slurm_job": job})
        return done
    except (KeyboardInterrupt, Interrupted) as exc:
        _record(
            store.interrupt,
            state.key,
            f"Slurm job {job} was signalled before the run finished (scancel, its time limit or preemption): {exc}",
        )
        _write_error(exc)
        raise
    except BaseException as exc:
        _record(
            store.fail,
            state.key,
            f"{exc}" if isinstance(exc, GslrunError) else f"{type(exc).__name__}: {exc} (in Slurm job {job})",
        )
        _write_error(exc)
        raise


def error_file(folder: Path, job_id: str) -> Path:
    """Where a job of the submitit folder ``folder`` leaves the text of its failure."""
    return Path(folder) / f"{job_id}_gslrun_error.txt"


def _record(what, *args) -> None:
    try:
        what(*args)
    except StoreError:
        pass  # the disk is full or gone: the sweep sees a case without a marker and says so


def _write_error(exc: BaseException) -> None:
    folder, job = os.environ.get("SUBMITIT_FOLDER"), os.environ.get("SLURM_JOB_ID")
    if not folder or not job:
        return
    text = str(exc) or type(exc).__name__
    try:
        error_file(Path(folder), job).write_text(text + "\n")
    except OSError:
        pass


def _signals_as_errors() -> None:
    """SIGTERM (scancel, the time limit) stops the run as an interruption.

    submitit ignores SIGTERM in its jobs (it waits for its own warning
    signal, SIGUSR2); Slurm's SIGTERM must stop LIGGGHTS and leave an
    ``interrupted.json`` before the SIGKILL that follows.
    """

    def handler(signum, frame):
        raise JobSignalled(f"got {signal.Signals(signum).name}")

    signal.signal(signal.SIGTERM, handler)
