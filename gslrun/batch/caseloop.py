"""gslrun's one run loop: the pending cases of a case store, run at once, each the store's way.

:func:`execute` runs cases of any kind (a sweep's wheel runs, the
benchmark's points, the calibration's tests): a :class:`CaseKind` says what
one case is; the rest is the same for every kind. Each case is run by
:func:`run_one`, which a batch job (:mod:`gslrun.batch.slurm_jobs`) calls too:
the store's ``begin`` (``spec.json``), the run, the store's ``finish``
(``done.json`` with the checksums, last).

One failure rule: a case that fails (a LIGGGHTS error, with the tail of its
log; a blow-up; a reader that refuses its output) is recorded as failed in
its folder and named in the log, and the other cases go on; Ctrl-C or
SIGTERM stops the solvers and records the cases under way as interrupted;
a full disk stops the loop, since every case after would fail the same way.
"""

from __future__ import annotations

import enum
import errno
import logging
import signal
import threading
import time
from collections.abc import Callable
from concurrent.futures import FIRST_COMPLETED, Future, ThreadPoolExecutor, wait
from dataclasses import dataclass, field
from pathlib import Path

from ..errors import GslrunError, Interrupted
from ..io import procs
from ..model.run_spec import RunSpec
from ..run import engine
from ..store import provenance
from ..store.cases import CaseState, CaseStore, Check, StoreError
from . import bedcache

log = logging.getLogger(__name__)


class Status(str, enum.Enum):
    PENDING = "pending"
    QUEUED = "queued"  # submitted to a batch system, waiting there
    RUNNING = "running"
    DONE = "done"
    REUSED = "reused"
    FAILED = "failed"
    INTERRUPTED = "interrupted"


@dataclass
class RunState:
    key: str
    label: str
    spec: RunSpec | None  # a wheel run's own numbers (its material and fidelity are its kind's)
    folder: Path
    fingerprint: str = ""
    status: Status = Status.PENDING
    started: float | None = None
    wall_s: float | None = None
    error: str | None = None
    found: Check = field(default_factory=lambda: Check(CaseState.MISSING))  # what the store held
    job: str | None = None  # the batch job that runs it (an executor other than the local one)
    exception: BaseException | None = None  # why it failed, for a caller that raises it again

    @property
    def warning(self) -> str | None:
        """A line worth printing before the run: it is run again for a reason."""
        if self.status != Status.PENDING or self.found.state in (CaseState.MISSING, CaseState.DONE):
            return None
        return f"{self.label} [{self.key}]: {self.found.describe()}; running it again"

    @property
    def simulated_time(self) -> float:
        return self.spec.sink_time + self.spec.drive_time if self.spec is not None else 0.0


@dataclass
class SweepSummary:
    runs: list[RunState]
    wall_s: float
    solver_s: float = 0.0
    overhead_s: float = 0.0
    stopped: str | None = None  # why the sweep stopped early (a full disk)

    def count(self, status: Status) -> int:
        return sum(1 for r in self.runs if r.status == status)

    @property
    def ok(self) -> bool:
        return self.count(Status.FAILED) == 0 and self.stopped is None

    @property
    def overhead_fraction(self) -> float | None:
        """Non-solver share of the finished runs' time (None: no run finished)."""
        ran = sum(r.wall_s or 0.0 for r in self.runs if r.status == Status.DONE)
        return self.overhead_s / ran if ran > 0 else None


Listener = Callable[[RunState, list[RunState]], None]


@dataclass(frozen=True)
class CaseKind:
    """What :func:`execute` needs to know about one kind of case."""

    #: what the case's spec.json records (its key's inputs and a label)
    inputs: Callable[[RunState], dict]
    #: runs the case into ``state.folder`` (made by the store); returns its
    #: metadata, with the solver's share of the time as ``solver_wall_s``
    run: Callable[[RunState, engine.LaunchProfile], dict]
    #: the result files done.json vouches for (those of them the run wrote)
    results: tuple[str, ...] = ()
    #: where the runs settle their beds (stale settle folders there are removed first)
    bed_cache: Path | None = None
    #: work of a case, to start the costliest first (default: its simulated time)
    cost: Callable[[RunState], float] | None = None
    #: what a case needs that another may be making (a wheel run's bed): cases sharing
    #: one start after the first of each has begun, so no job waits on another's settle
    shares: Callable[[RunState], object] | None = None
    #: the result files of one case, where they differ by case (else ``results``)
    results_of: Callable[[RunState], tuple[str, ...]] | None = None
    #: what the case's done.json records besides its label, wall time and provenance
    record: Callable[[RunState], dict] | None = None


def run_one(
    store: CaseStore, state: RunState, kind: CaseKind, profile: engine.LaunchProfile, record: dict | None = None
) -> tuple[dict, dict]:
    """Run one case the store's way: ``spec.json`` first, then the case, then ``done.json``, last.

    Returns the case's metadata and its done record (with ``record`` in it).
    Raises what the case raised; the caller records it (:meth:`CaseStore.fail`,
    :meth:`CaseStore.interrupt`), as :func:`execute` does.
    """
    if state.started is None:
        state.started = time.perf_counter()
    store.begin(state.key, kind.inputs(state))
    meta = kind.run(state, profile)
    state.wall_s = time.perf_counter() - state.started
    results = kind.results_of(state) if kind.results_of is not None else kind.results
    extra = kind.record(state) if kind.record is not None else {}
    done = store.finish(
        state.key,
        results,
        {
            "label": state.label,
            "wall_s": state.wall_s,
            # the solver's share of it (LIGGGHTS, and waiting for a bed): the rest is gslrun's
            "solver_wall_s": float(meta.get("solver_wall_s", state.wall_s)),
            "provenance": provenance.record(profile.binary),
            **extra,
            **(record or {}),
        },
    )
    return meta, done


def execute(
    store: CaseStore,
    states: list[RunState],
    kind: CaseKind,
    jobs: int | None = None,
    ranks: int = 1,
    timeout_s: float | None = None,
    on_change: Listener | None = None,
    wait_for_lock: bool = False,
    start: float | None = None,
    profile: engine.LaunchProfile | None = None,
) -> SweepSummary:
    """Run the pending ``states`` of ``store``, ``jobs`` at a time, under the store's lock.

    What each case is comes from ``kind``; the rest (the store's markers, the
    retry rule, Ctrl-C and SIGTERM, a full disk) is the same for every kind,
    as the module's notes say. ``jobs``: cases at once (default: as many as
    the machine's cores take at ``ranks`` each). ``profile``: how to launch
    the solver (default: on ``ranks`` ranks, stopped after ``timeout_s``).
    """
    start = time.perf_counter() if start is None else start
    with store.lock(wait=wait_for_lock):
        if kind.bed_cache is not None:
            bedcache.remove_stale_temps(kind.bed_cache)
        profile = profile or engine.LaunchProfile(ranks=ranks, timeout_s=timeout_s)
        return _run_all(store, states, kind, jobs, profile, on_change, start)


def _run_all(store, states, kind: CaseKind, jobs, profile: engine.LaunchProfile, on_change, start) -> SweepSummary:
    todo = [s for s in states if s.status == Status.PENDING]
    for state in todo:
        if state.warning:
            log.warning("%s", state.warning)
    # Longest first, so the pool drains evenly. Two runs needing the same
    # bed wait for each other in gslrun.batch.bedcache, which settles it once; so
    # the first run of each bed goes ahead of the rest, and a free job settles
    # another bed rather than wait (one seed of the paper study: 12.3 min
    # wall with 208 core-s idle before, docs/results/speed-and-cost.md).
    cost = kind.cost or (lambda s: s.simulated_time)
    todo.sort(key=lambda s: -cost(s))
    if kind.shares is not None:
        todo = first_of_each_share(todo, kind.shares)
    jobs = max(1, jobs or procs.default_jobs(profile.ranks))
    notify = on_change or (lambda state, all_states: None)
    solver_s = 0.0
    lock = threading.Lock()
    stopping = threading.Event()  # set on Ctrl-C or kill: runs under way are interrupted
    disk_full: list[str] = []

    def record(what, *args) -> None:
        try:
            what(*args)
        except StoreError as exc:  # the marker cannot be written either: the run reruns anyway
            log.error("%s", exc)

    def one(state: RunState) -> None:
        nonlocal solver_s
        if stopping.is_set() or disk_full:
            return
        state.status, state.started = Status.RUNNING, time.perf_counter()
        notify(state, states)
        try:
            meta, _done = run_one(store, state, kind, profile)
        except Interrupted as exc:
            _interrupted(state, exc)
        except (GslrunError, OSError) as exc:
            if stopping.is_set():  # it failed because we stopped it
                _interrupted(state, exc)
            else:
                exc = _as_store_error(state, exc) if isinstance(exc, OSError) else exc
                state.status, state.error, state.exception = Status.FAILED, str(exc), exc
                state.wall_s = time.perf_counter() - state.started
                if isinstance(exc, StoreError) and exc.disk_full:
                    disk_full.append(str(exc))
                record(store.fail, state.key, str(exc))
                log.error("run failed: %s\n%s", state.label, exc)
        else:
            with lock:
                solver_s += float(meta.get("solver_wall_s", state.wall_s))
            state.status = Status.DONE
        notify(state, states)

    def _interrupted(state: RunState, exc: BaseException) -> None:
        state.status, state.error, state.exception = Status.INTERRUPTED, "interrupted", exc
        record(store.interrupt, state.key, f"stopped by a signal to gslrun: {exc}")

    previous = sigterm_as_interrupt()
    refused = False  # this loop told the engine to start no solver (it was stopped)
    pool = ThreadPoolExecutor(max_workers=jobs, thread_name_prefix="run")
    futures: set[Future] = set()
    try:
        futures = {pool.submit(one, s) for s in todo}
        while futures:
            done, futures = wait(futures, timeout=1.0, return_when=FIRST_COMPLETED)
            for f in done:
                f.result()  # re-raise a bug in our own code, not a solver failure
            if disk_full:  # every run after this one would fail the same way
                for f in futures:
                    f.cancel()
    except BaseException:
        stopping.set()
        for f in futures:
            f.cancel()
        # a run waiting for a bed another run settled must not start a solver now
        engine.terminate_all(refuse_new=True)
        refused = True
        pool.shutdown(wait=True)  # the runs under way record themselves as interrupted
        raise
    finally:
        pool.shutdown(wait=True)
        if refused:  # (a loop of one evaluation among several must not undo another's stop)
            engine.allow_launches()
        if threading.current_thread() is threading.main_thread():
            signal.signal(signal.SIGTERM, previous)
    wall = time.perf_counter() - start
    summary = SweepSummary(states, wall, solver_s)
    # only finished runs have a solver time to set against their wall time
    ran = sum(s.wall_s or 0.0 for s in states if s.status == Status.DONE)
    summary.overhead_s = max(0.0, ran - solver_s)
    if disk_full:
        summary.stopped = (
            f"{disk_full[0]}. The sweep stopped; the runs finished before are kept. "
            "Free some space and run the sweep again to resume."
        )
    return summary


def first_of_each_share(todo: list, shares: Callable[[RunState], object]) -> list:
    """``todo`` with the first case of each distinct ``shares(case)`` moved ahead, both parts in their order."""
    seen: set = set()
    first, rest = [], []
    for state in todo:
        share = shares(state)
        (rest if share in seen else first).append(state)
        seen.add(share)
    return first + rest


def _as_store_error(state: RunState, exc: OSError) -> StoreError:
    full = exc.errno in (errno.ENOSPC, errno.EDQUOT)
    reason = "the disk is full" if full else (exc.strerror or str(exc))
    where = f" ({exc.filename})" if exc.filename else ""
    return StoreError(f"cannot write the results of {state.label} in {state.folder}: {reason}{where}", disk_full=full)


def sigterm_as_interrupt():
    """A `kill` stops the sweep like Ctrl-C does: solvers killed, done runs kept."""

    def handler(signum, frame):
        raise KeyboardInterrupt

    if threading.current_thread() is threading.main_thread():
        return signal.signal(signal.SIGTERM, handler)
    return signal.getsignal(signal.SIGTERM)


def eta_seconds(states: list[RunState], jobs: int) -> float | None:
    """Time left, from the wall time per simulated second of finished runs."""
    finished = [s for s in states if s.status == Status.DONE and s.wall_s]
    if not finished:
        return None
    rate = sum(s.wall_s for s in finished) / sum(s.simulated_time for s in finished)
    now = time.perf_counter()
    left = 0.0
    for s in states:
        if s.status in (Status.PENDING, Status.QUEUED):
            left += rate * s.simulated_time
        elif s.status == Status.RUNNING and s.started is not None:
            left += max(0.0, rate * s.simulated_time - (now - s.started))
    return left / max(1, jobs)
