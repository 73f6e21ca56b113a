"""Progress inside the solver's work: how far a run or a bed settle is, read from LIGGGHTS' own output.

A wheel deck prints its time step (``GSLRUN_RAYLEIGH ... dt=``), the step
each phase starts at (``GSLRUN_PHASE sink step=``, ``GSLRUN_PHASE drive
step=``) and a thermo line per chunk (0.05 s) whose first number is the
step; a bed's settle deck prints its time step and thermo lines too. So
the simulated time a run has reached, out of its total, is read from its
``stdout.txt`` as the solver writes it (:class:`LogFollower` reads only
what was added since the last look). :class:`Watcher` is a thread that
says, every ``every_s``, where each running run and each bed being
settled is; it reads files only, so it works for the runs of a batch
system as well, on a shared filesystem.
"""

from __future__ import annotations

import math
import os
import re
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from ..errors import ConfigError
from ..io import numbers
from ..run.engine import STDOUT_NAME

_DT = re.compile(r"GSLRUN_RAYLEIGH .*\bdt=(\S+)")
_PHASE = re.compile(r"^GSLRUN_PHASE (sink|drive) step=(\d+)")
_THERMO = re.compile(r"^\s*(\d+)\s+\d+\s+\S")
#: Seconds between two progress lines (GSLRUN_PROGRESS_S sets another).
EVERY_S = 30.0


def every_s(verbose: bool) -> float:
    """Seconds between two progress lines of a run under way: GSLRUN_PROGRESS_S, else 10 (--verbose) or 30."""
    text = os.environ.get("GSLRUN_PROGRESS_S", "").strip()
    try:  # by the rules of every number gslrun reads (docs/reference/numbers.md)
        value = numbers.real_value(numbers.parse_number(text)) if text else (10.0 if verbose else EVERY_S)
    except numbers.NumberError as err:
        raise ConfigError(f"GSLRUN_PROGRESS_S: not a number of seconds: {err}") from None
    if not (math.isfinite(value) and value > 0):
        raise ConfigError(f"GSLRUN_PROGRESS_S: {text!r} must be a positive number of seconds")
    return value


@dataclass
class LogState:
    dt: float | None = None
    sink_step: int | None = None
    drive_step: int | None = None
    first_step: int | None = None
    last_step: int | None = None


class LogFollower:
    """The solver's stdout.txt, read as it grows: time step, phase starts, the last thermo step."""

    def __init__(self, path: Path) -> None:
        self.path = Path(path)
        self.offset = 0
        self.state = LogState()
        self._in_thermo = False

    def update(self) -> LogState:
        try:
            with open(self.path, "rb") as handle:
                handle.seek(self.offset)
                data = handle.read()
        except OSError:
            return self.state
        end = data.rfind(b"\n")
        if end < 0:
            return self.state
        self.offset += end + 1
        for line in data[: end + 1].decode(errors="replace").splitlines():
            self._read(line)
        return self.state

    def _read(self, line: str) -> None:
        s = self.state
        stripped = line.strip()
        if stripped.startswith("Step"):
            self._in_thermo = True
            return
        if stripped.startswith("Loop time"):
            self._in_thermo = False
            return
        if self._in_thermo:
            match = _THERMO.match(line)
            if match:
                step = int(match.group(1))
                s.first_step = step if s.first_step is None else s.first_step
                s.last_step = step
            return
        if s.dt is None and (match := _DT.search(line)):
            try:
                s.dt = float(match.group(1))
            except ValueError:
                pass
        elif match := _PHASE.match(line):
            if match.group(1) == "sink":
                s.sink_step = int(match.group(2))
            else:
                s.drive_step = int(match.group(2))


def run_line(state: LogState, sink_time: float, drive_time: float) -> str | None:
    """Where a wheel run is, in simulated seconds out of its total; None before its sink-in starts."""
    if state.dt is None or state.sink_step is None or state.last_step is None:
        return None
    dt = state.dt
    now = max(0.0, (state.last_step - state.sink_step) * dt)
    if state.drive_step is None:
        total = sink_time + drive_time
        return f"sinking in, {now:.3g} s of at most {total:.3g} s simulated ({100 * now / total:.0f} %)"
    sunk = (state.drive_step - state.sink_step) * dt
    total = sunk + drive_time
    driven = max(0.0, (state.last_step - state.drive_step) * dt)
    return (
        f"driving, {driven:.3g} of {drive_time:.3g} s driven; {now:.3g} of {total:.3g} s simulated "
        f"({100 * min(now / total, 1.0):.0f} %)"
    )


def bed_line(state: LogState, max_steps: int | None) -> str:
    """Where a bed settle is: its simulated time out of the most it may take."""
    if state.dt is None or state.first_step is None or state.last_step is None:
        return "placing its grains"
    now = (state.last_step - state.first_step) * state.dt
    if not max_steps:
        return f"pouring and settling, {now:.3g} s simulated"
    most = max_steps * state.dt
    return f"pouring and settling, {now:.3g} s of at most {most:.3g} s simulated ({100 * min(now / most, 1.0):.0f} %)"


class Watcher:
    """A thread that says where the running runs of ``states`` and the beds being settled in ``bed_cache`` are.

    ``beds`` maps a bed key to (what it is, in words; its most settling steps) for the beds the
    pending runs need. Lines go to ``say``; one every ``every_s`` per run or bed that moved.
    """

    def __init__(
        self,
        states: list,
        say: Callable[[str], None],
        every_s: float = EVERY_S,
        bed_cache: Path | None = None,
        beds: dict[str, tuple[str, int | None]] | None = None,
    ) -> None:
        self.states = states
        self.say = say
        self.every_s = every_s
        self.bed_cache = Path(bed_cache) if bed_cache is not None else None
        self.beds = beds or {}
        self._runs: dict[str, LogFollower] = {}
        self._settles: dict[Path, LogFollower] = {}
        self._last: dict[object, str] = {}
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._loop, name="progress", daemon=True)

    def __enter__(self) -> Watcher:
        self._thread.start()
        return self

    def __exit__(self, *exc) -> None:
        self._stop.set()
        self._thread.join(timeout=10)

    def _loop(self) -> None:
        while not self._stop.wait(self.every_s):
            try:
                self.look()
            except Exception:  # noqa: BLE001 - progress must never stop a sweep
                pass

    def look(self) -> list[str]:
        """One look at every run under way and every bed being settled; the lines said."""
        said = []
        for state in list(self.states):
            if getattr(state.status, "value", state.status) != "running":
                self._runs.pop(state.key, None)
                continue
            follower = self._runs.setdefault(state.key, LogFollower(Path(state.folder) / STDOUT_NAME))
            line = run_line(follower.update(), state.spec.sink_time, state.spec.drive_time)
            if line is not None:
                said += self._tell(state.key, f"{state.label}: {line}")
        if self.bed_cache is not None and self.bed_cache.is_dir():
            live = set()
            for folder in sorted(self.bed_cache.glob(".bed-*.tmp")):
                key = folder.name[len(".bed-") :].split(".")[0]
                what, most = self.beds.get(key, (f"bed {key}", None))
                live.add(folder)
                follower = self._settles.setdefault(folder, LogFollower(folder / STDOUT_NAME))
                said += self._tell(folder, f"settling {what}: {bed_line(follower.update(), most)}")
            for gone in set(self._settles) - live:
                del self._settles[gone]
        return said

    def _tell(self, what: object, line: str) -> list[str]:
        if self._last.get(what) == line:
            return []
        self._last[what] = line
        self.say(f"{time.strftime('%H:%M:%S')} {line}")
        return [line]


def beds_of(study, states: list) -> dict[str, tuple[str, int | None]]:
    """For the pending runs of ``states``: each bed key, in words, with its most settling steps."""
    from ..run.bed import settle_context
    from ..run.wheel_run import bed_spec_for
    from .sweep import Status, wheel_spec

    found: dict[str, tuple[str, int | None]] = {}
    for state in states:
        if state.status != Status.PENDING:
            continue
        spec = bed_spec_for(wheel_spec(study, state))
        key = spec.key()
        if key not in found:
            ctx = settle_context(spec)
            most = ctx["pour_steps"] + ctx["max_chunks"] * ctx["chunk_steps"]
            found[key] = (f"bed {key} (g = {spec.gravity:.4g} m/s2, seed {spec.seed})", most)
    return found
