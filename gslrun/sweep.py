"""Run every run of a study once, in parallel, resumably.

Each run lives in ``<output>/runs/<key>/`` where ``key`` hashes all that
determines its result (the run's inputs, the material's physics, the
fidelity preset and the scene's templates). A run counts as done only when
its ``done.json`` exists; that file is written last and atomically, so an
interrupted sweep resumes by rerunning exactly the runs without one.
"""
from __future__ import annotations

import dataclasses
import enum
import functools
import logging
import os
import shutil
import signal
import threading
import time
from concurrent.futures import FIRST_COMPLETED, Future, ThreadPoolExecutor, wait
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

from . import engine
from .decks import templates_dir
from .errors import GslrunError
from .study import RunSpec, Study
from .workspace import atomic_write_json, read_json, stable_hash

log = logging.getLogger(__name__)

DONE = "done.json"
FAILED = "failed.json"
SPEC = "spec.json"
#: Templates and modules whose text is part of every wheel run's key: an
#: edit to the deck, the mesh or the parsing reruns what it may change.
SCENE_TEMPLATES = ("contact_model.j2", "bed_*.j2", "wheel_*.j2")
SCENE_MODULES = ("geometry.py", "bed.py", "wheel_run.py", "series.py", "fidelity.py")
#: Bump when Python code changes a run's result without a template changing.
SCENE_VERSION = 1


class Status(str, enum.Enum):
    PENDING = "pending"
    RUNNING = "running"
    DONE = "done"
    REUSED = "reused"
    FAILED = "failed"


@dataclass
class RunState:
    key: str
    label: str
    spec: RunSpec
    folder: Path
    fingerprint: str = ""
    status: Status = Status.PENDING
    started: float | None = None
    wall_s: float | None = None
    error: str | None = None

    @property
    def simulated_time(self) -> float:
        return self.spec.sink_time + self.spec.drive_time


@dataclass
class SweepSummary:
    runs: list[RunState]
    wall_s: float
    solver_s: float = 0.0
    overhead_s: float = 0.0

    def count(self, status: Status) -> int:
        return sum(1 for r in self.runs if r.status == status)

    @property
    def ok(self) -> bool:
        return self.count(Status.FAILED) == 0


_FINGERPRINT_LOCK = threading.Lock()


def scene_fingerprint() -> str:
    """Hash of the templates and modules that make a wheel run (computed once)."""
    # Once per process, under a lock: the files do not change under a running
    # sweep, and CPython 3.11's ast module is not safe to use from threads.
    with _FINGERPRINT_LOCK:
        return _scene_fingerprint()


@functools.lru_cache(maxsize=1)
def _scene_fingerprint() -> str:
    root = templates_dir()
    texts = {}
    for pattern in SCENE_TEMPLATES:
        for path in sorted(root.glob(pattern)):
            texts[path.name] = path.read_text()
    package = Path(__file__).resolve().parent
    for name in SCENE_MODULES:
        texts[name] = _code_only((package / name).read_text())
    return stable_hash({"templates": texts, "version": SCENE_VERSION})


def _code_only(source: str) -> str:
    """A module's code without comments, docstrings or layout: what it does."""
    import ast

    tree = ast.parse(source)
    for node in ast.walk(tree):
        body = getattr(node, "body", None)
        if (isinstance(body, list) and body and isinstance(body[0], ast.Expr)
                and isinstance(getattr(body[0], "value", None), ast.Constant)
                and isinstance(body[0].value.value, str)):
            node.body = body[1:] or [ast.Pass()]
    return ast.dump(tree, annotate_fields=False)


def run_inputs(study: Study, spec: RunSpec, fingerprint: str) -> dict:
    """Everything a run's result depends on, as plain data."""
    return {
        "run": dataclasses.asdict(spec),
        "material": study.material.physics(),
        "fidelity": study.fidelity.to_dict(),
        "scene": fingerprint,
    }


def run_key(study: Study, spec: RunSpec, fingerprint: str | None = None) -> str:
    return stable_hash(run_inputs(study, spec, fingerprint or scene_fingerprint()))


def plan(study: Study) -> list[RunState]:
    """The runs of a study with their folders and whether each is done already."""
    fingerprint = scene_fingerprint()
    states = []
    for label, spec in study.runs().items():
        key = run_key(study, spec, fingerprint)
        folder = study.output_dir / "runs" / key
        state = RunState(key, label, spec, folder, fingerprint)
        if is_done(folder, key):
            state.status = Status.REUSED
        states.append(state)
    return states


def is_done(folder: Path, key: str) -> bool:
    marker = folder / DONE
    if not marker.is_file():
        return False
    try:
        return read_json(marker).get("key") == key
    except (OSError, ValueError):
        return False


def bed_cache_dir(study: Study) -> Path:
    env = os.environ.get("GSLRUN_BED_CACHE")
    return (Path(env) if env else study.output_dir.parent / "beds").resolve()


def execute_run(study: Study, state: RunState, profile: engine.LaunchProfile,
                write_vtk: bool = False) -> dict:
    """Run one wheel case into its folder; return its metadata."""
    from . import geometry, wheel_run

    if state.folder.exists():  # a half-finished earlier attempt: start clean
        shutil.rmtree(state.folder)
    state.folder.mkdir(parents=True)
    atomic_write_json(state.folder / SPEC, {"key": state.key, "label": state.label,
                                            **run_inputs(study, state.spec, state.fingerprint)})
    s = state.spec
    wheel = geometry.WheelGeometry(
        diameter=s.diameter, width=s.width, n_grousers=s.n_grousers,
        grouser_height=s.grouser_height, grouser_thickness=s.grouser_thickness, mass=s.mass)
    spec = wheel_run.WheelRunSpec(
        gravity=s.gravity, theta_deg=s.theta_deg, omega=s.omega, wheel=wheel,
        material=study.material, fidelity=study.fidelity,
        sink_time=s.sink_time, drive_time=s.drive_time, output_interval=s.output_interval,
        seed=s.seed, write_vtk=write_vtk)
    result = wheel_run.run_wheel(spec, state.folder.resolve(), bed_cache_dir(study), profile)
    walls = result.metadata.get("wall_time_s", {})
    # time in LIGGGHTS (and waiting for a bed another run settles): the rest is ours
    solver = float(walls.get("bed", 0.0)) + float(walls.get("wheel_deck", 0.0))
    return {**result.metadata, "solver_wall_s": solver}


Listener = Callable[[RunState, list[RunState]], None]


def sweep(study: Study, jobs: int | None = None, ranks: int = 1, timeout_s: float | None = None,
          on_change: Listener | None = None, write_vtk: bool = False,
          states: list[RunState] | None = None) -> SweepSummary:
    """Run every run of ``study`` not done yet; failures are recorded, others go on."""
    start = time.perf_counter()
    states = states if states is not None else plan(study)
    todo = [s for s in states if s.status == Status.PENDING]
    # Longest first, so the pool drains evenly. Two runs needing the same
    # bed wait for each other in gslrun.bed, which settles it once.
    todo.sort(key=lambda s: -s.simulated_time)
    jobs = max(1, jobs or os.cpu_count() or 1)
    profile = engine.LaunchProfile(ranks=ranks, timeout_s=timeout_s)
    notify = on_change or (lambda state, all_states: None)
    solver_s = 0.0
    lock = threading.Lock()
    stopping = threading.Event()  # set on Ctrl-C or kill: nothing more counts as done

    def one(state: RunState) -> None:
        nonlocal solver_s
        state.status, state.started = Status.RUNNING, time.perf_counter()
        notify(state, states)
        try:
            meta = execute_run(study, state, profile, write_vtk)
        except GslrunError as exc:
            state.status, state.error = Status.FAILED, str(exc)
            state.wall_s = time.perf_counter() - state.started
            atomic_write_json(state.folder / FAILED, {"key": state.key, "error": str(exc)})
            log.error("run failed: %s\n%s", state.label, exc)
        else:
            if stopping.is_set():
                return
            state.wall_s = time.perf_counter() - state.started
            with lock:
                solver_s += float(meta.get("solver_wall_s", state.wall_s))
            atomic_write_json(state.folder / DONE, {"key": state.key, "label": state.label,
                                                    "wall_s": state.wall_s})
            state.status = Status.DONE
        notify(state, states)

    previous = _sigterm_as_interrupt()
    pool = ThreadPoolExecutor(max_workers=jobs, thread_name_prefix="run")
    try:
        futures: set[Future] = {pool.submit(one, s) for s in todo}
        while futures:
            done, futures = wait(futures, timeout=1.0, return_when=FIRST_COMPLETED)
            for f in done:
                f.result()  # re-raise a bug in our own code, not a solver failure
    except BaseException:
        stopping.set()
        pool.shutdown(wait=False, cancel_futures=True)
        engine.terminate_all()
        for s in states:
            if s.status == Status.RUNNING:
                s.status = Status.PENDING
        raise
    finally:
        pool.shutdown(wait=True)
        if threading.current_thread() is threading.main_thread():
            signal.signal(signal.SIGTERM, previous)
    wall = time.perf_counter() - start
    summary = SweepSummary(states, wall, solver_s)
    ran = sum(s.wall_s or 0.0 for s in states if s.status in (Status.DONE, Status.FAILED))
    summary.overhead_s = max(0.0, ran - solver_s)
    return summary


def _sigterm_as_interrupt():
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
        if s.status == Status.PENDING:
            left += rate * s.simulated_time
        elif s.status == Status.RUNNING and s.started is not None:
            left += max(0.0, rate * s.simulated_time - (now - s.started))
    return left / max(1, jobs)
