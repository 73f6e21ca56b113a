"""Find and launch the LIGGGHTS binary as a process.

Three separate steps, as in ASE's calculators: the caller writes the deck,
:func:`run_deck` executes it, a reader parses the files it left. The command
line is built from a :class:`LaunchProfile`, never through a shell.
"""

from __future__ import annotations

import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

from ..errors import Interrupted, LaunchError, SolverError, SolverTimeout

LOG_NAME = "log.liggghts"
STDOUT_NAME = "stdout.txt"
TAIL_LINES = 25

# LIGGGHTS prints "ERROR: ..." (or "ERROR on proc N: ...") before it aborts.
_ERROR_LINE = re.compile(r"^ERROR(?: on proc \d+)?:.*$", re.MULTILINE)


@dataclass(frozen=True)
class LaunchProfile:
    """How to start the solver: binary, MPI ranks and their launcher, wall-time limit.

    ``launcher`` starts the ranks when there are several: ``mpirun``
    (OpenMPI's; inside a Slurm allocation it takes the allocation's hosts),
    or ``srun`` (Slurm's, inside an allocation only; the site's MPI plugin,
    e.g. ``--mpi=pmix``, goes in ``launcher_args``).
    """

    ranks: int = 1
    timeout_s: float | None = None
    binary: str = "liggghts"
    mpirun: str = "mpirun"
    launcher: str = "mpirun"
    launcher_args: tuple[str, ...] = ()

    def command(self, deck: Path) -> list[str]:
        binary = find_executable(self.binary, "LIGGGHTS")
        # Line-buffered stdout: the binary prints its ERROR line with buffered
        # stdio and then calls MPI_Abort, which would lose it.
        cmd = [find_executable("stdbuf", "stdbuf (coreutils)"), "-oL"]
        if self.ranks > 1 and self.launcher == "srun":
            cmd += [
                find_executable("srun", "srun (Slurm)"),
                "--ntasks",
                str(self.ranks),
                "--kill-on-bad-exit=1",
                *self.launcher_args,
            ]
        elif self.ranks > 1:
            cmd += [
                find_executable(self.mpirun, "mpirun (OpenMPI)"),
                "--allow-run-as-root",
                "--oversubscribe",
                "-np",
                str(self.ranks),
                *self.launcher_args,
            ]
        cmd += [binary, "-in", str(deck), "-log", LOG_NAME]
        return cmd


@dataclass(frozen=True)
class SolverRun:
    wall_time_s: float
    log_path: Path
    stdout_path: Path


def find_executable(name: str, what: str) -> str:
    path = shutil.which(name)
    if path is None:
        raise LaunchError(
            f"{what} not found on PATH (looked for {name!r}). "
            "Run `make install` (it installs Debian's liggghts and openmpi-bin), "
            "then `gslrun doctor`."
        )
    return path


def tail(path: Path, lines: int = TAIL_LINES) -> str:
    try:
        text = Path(path).read_text(errors="replace")
    except FileNotFoundError:
        return ""
    return "\n".join(text.splitlines()[-lines:])


def solver_error_line(text: str) -> str | None:
    match = _ERROR_LINE.search(text)
    return match.group(0) if match else None


def run_deck(deck: Path, cwd: Path, profile: LaunchProfile = LaunchProfile()) -> SolverRun:
    """Run one deck in ``cwd``; return timings or raise :class:`SolverError`.

    The solver runs in its own process group so that a Ctrl-C or a timeout
    takes MPI ranks down with it, and dies with gslrun if gslrun is killed
    outright (see :func:`die_with_parent`). A run stopped by
    :func:`terminate_all` raises :class:`Interrupted`, not a solver error.
    """
    cwd = Path(cwd).resolve()
    deck = Path(deck).resolve()  # the solver runs in cwd: a relative path would miss
    cmd = profile.command(deck)
    stdout_path = cwd / STDOUT_NAME
    log_path = cwd / LOG_NAME
    start = time.perf_counter()
    with open(stdout_path, "wb") as out:
        try:
            proc = subprocess.Popen(
                cmd,
                cwd=cwd,
                stdout=out,
                stderr=subprocess.STDOUT,
                stdin=subprocess.DEVNULL,
                start_new_session=True,
                preexec_fn=die_with_parent(),
                env={**os.environ, "OMPI_MCA_btl_vader_single_copy_mechanism": "none"},
            )
        except OSError as err:
            raise LaunchError(f"could not start {cmd[0]}: {err}") from err
        if not _register(proc):  # gslrun is stopping: this one must not run
            _kill_group(proc)
            _unregister(proc)
            raise Interrupted("LIGGGHTS was not started because gslrun is stopping", folder=cwd)
        try:
            returncode = proc.wait(timeout=profile.timeout_s)
        except subprocess.TimeoutExpired as err:
            _kill_group(proc)
            raise SolverTimeout(
                f"LIGGGHTS exceeded its time limit of {profile.timeout_s:.0f} s",
                folder=cwd,
                log_tail=tail(stdout_path),
            ) from err
        except BaseException:
            _kill_group(proc)
            raise
        finally:
            stopped = _unregister(proc)
    wall = time.perf_counter() - start
    if stopped:
        raise Interrupted("LIGGGHTS was stopped because gslrun was interrupted", folder=cwd)
    output = stdout_path.read_text(errors="replace")
    error_line = solver_error_line(output)
    if returncode != 0 or error_line:
        raise SolverError(
            error_line or _exit_message(returncode),
            folder=cwd,
            returncode=returncode,
            log_tail=tail(stdout_path),
        )
    return SolverRun(wall_time_s=wall, log_path=log_path, stdout_path=stdout_path)


def _exit_message(returncode: int) -> str:
    if returncode < 0:
        try:
            name = signal.Signals(-returncode).name
        except ValueError:
            name = f"signal {-returncode}"
        what = {
            "SIGSEGV": " (a segmentation fault: the solver crashed)",
            "SIGKILL": " (killed from outside, or out of memory)",
            "SIGABRT": " (aborted)",
            "SIGBUS": " (a bus error: the solver crashed)",
        }.get(name, "")
        return f"LIGGGHTS was killed by {name}{what}"
    return f"LIGGGHTS exited with code {returncode}"


# ---- a solver never outlives gslrun ---------------------------------------
_PR_SET_PDEATHSIG = 1


def _load_prctl():
    if not sys.platform.startswith("linux"):
        return None
    try:
        import ctypes

        libc = ctypes.CDLL(None, use_errno=True)
        prctl = libc.prctl
        prctl.argtypes = [ctypes.c_int, ctypes.c_ulong, ctypes.c_ulong, ctypes.c_ulong, ctypes.c_ulong]
        prctl.restype = ctypes.c_int
        return prctl
    except (OSError, AttributeError):
        return None


_PRCTL = _load_prctl()  # looked up once, so the forked child only makes the call


def die_with_parent():
    """A ``preexec_fn`` tying the child to this process: SIGKILL when it dies.

    The solver runs in its own session (so a stop can kill its whole group),
    which also cuts it off from the terminal's signals: without this tie a
    SIGKILL of gslrun left LIGGGHTS running. ``PR_SET_PDEATHSIG`` fires when
    the *thread* that forked the child ends; :func:`run_deck` is called from
    the thread that then waits for the child, so that thread outlives it.
    None where the call does not exist (not Linux).
    """
    if _PRCTL is None:
        return None
    parent = os.getpid()
    prctl = _PRCTL

    def tie() -> None:
        prctl(_PR_SET_PDEATHSIG, signal.SIGKILL, 0, 0, 0)
        if os.getppid() != parent:  # the parent died before the tie was made
            os._exit(1)

    return tie


def _kill_group(proc: subprocess.Popen) -> None:
    try:
        os.killpg(proc.pid, signal.SIGTERM)
        proc.wait(timeout=5)
    except (ProcessLookupError, subprocess.TimeoutExpired):
        try:
            os.killpg(proc.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
        proc.wait()


def versions() -> dict[str, str | None]:
    """Versions of the external tools, or None where one is missing."""
    found: dict[str, str | None] = {}
    liggghts = shutil.which("liggghts")
    found["liggghts"] = _liggghts_version(liggghts) if liggghts else None
    mpirun = shutil.which("mpirun")
    found["mpirun"] = _first_line([mpirun, "--version"]) if mpirun else None
    stdbuf = shutil.which("stdbuf")
    found["stdbuf"] = _first_line([stdbuf, "--version"]) if stdbuf else None
    return found


def _first_line(cmd: list[str]) -> str:
    try:
        out = subprocess.run(cmd, capture_output=True, text=True, timeout=30)
    except (OSError, subprocess.TimeoutExpired) as err:
        return f"found, but `{' '.join(cmd)}` failed: {err}"
    text = (out.stdout or out.stderr).strip()
    return text.splitlines()[0] if text else "found (no version printed)"


def _liggghts_version(binary: str) -> str:
    # `liggghts -h` prints "LIGGGHTS (Version LIGGGHTS-PUBLIC 3.8.0, ...)".
    try:
        # in a scratch folder: LIGGGHTS writes log.liggghts into its working folder, even for -h
        with tempfile.TemporaryDirectory(prefix="gslrun-doctor-") as scratch:
            out = subprocess.run(
                [binary, "-h"], capture_output=True, text=True, timeout=60, stdin=subprocess.DEVNULL, cwd=scratch
            )
    except (OSError, subprocess.TimeoutExpired) as err:
        return f"found, but `liggghts -h` failed: {err}"
    match = re.search(r"LIGGGHTS[^\n]*Version[^\n]*", out.stdout)
    if match:
        return match.group(0).strip()
    dpkg = _first_line(["dpkg-query", "-W", "-f=${Version}", "liggghts"])
    return f"Debian package {dpkg}"


# ---- processes alive now, so that a stopped sweep stops its solvers too ----
_LIVE: set[subprocess.Popen] = set()
_STOPPED: set[subprocess.Popen] = set()  # stopped by terminate_all, not by themselves
_LIVE_LOCK = __import__("threading").Lock()
_REFUSING = [False]  # set by terminate_all(refuse_new=True) until allow_launches()


def _register(proc: subprocess.Popen) -> bool:
    """Track ``proc``; False (and it must be killed) when launches are refused."""
    with _LIVE_LOCK:
        if _REFUSING[0]:
            _STOPPED.add(proc)
        _LIVE.add(proc)
        return not _REFUSING[0]


def _unregister(proc: subprocess.Popen) -> bool:
    """Forget ``proc``; True when :func:`terminate_all` stopped it."""
    with _LIVE_LOCK:
        _LIVE.discard(proc)
        stopped = proc in _STOPPED
        _STOPPED.discard(proc)
    return stopped


def terminate_all(refuse_new: bool = False) -> int:
    """Kill every solver this process started that still runs; return how many.

    With ``refuse_new``, solvers launched from now on (a run that was waiting
    for a bed another run settled) are killed as they start, until
    :func:`allow_launches`.
    """
    with _LIVE_LOCK:
        _REFUSING[0] = _REFUSING[0] or refuse_new
        procs = list(_LIVE)
        _STOPPED.update(p for p in procs if p.poll() is None)
    for proc in procs:
        if proc.poll() is None:
            _kill_group(proc)
    return len(procs)


def allow_launches() -> None:
    """Undo ``terminate_all(refuse_new=True)``: solvers may start again."""
    with _LIVE_LOCK:
        _REFUSING[0] = False


def solver_processes(folder: str | Path):
    """(pid, /proc/<pid>) of each ``liggghts`` process whose working folder is ``folder``."""
    folder = str(Path(folder).resolve())
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            if os.readlink(entry / "cwd") != folder or "liggghts" not in (entry / "comm").read_text():
                continue
        except OSError:
            continue
        yield int(entry.name), entry


class SolverSampler:
    """A thread that reads /proc for each ``liggghts`` process working in ``folder``.

    The launcher does not report the child's rusage and cases may run in
    threads of one process (so RUSAGE_CHILDREN would mix them), so the
    figures of a case's solver come from /proc, once per ``interval`` and
    once more at the end.  Subclasses say what to read (:meth:`_read`) and
    keep it per pid in ``seen``.  Nothing is sampled where /proc is missing.
    """

    def __init__(self, folder: Path, interval: float = 1.0) -> None:
        import threading

        self.folder = str(Path(folder).resolve())
        self.interval = interval
        self.seen: dict[int, float] = {}
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._loop, daemon=True)

    def __enter__(self):
        if Path("/proc").is_dir():
            self._thread.start()
        return self

    def __exit__(self, *exc) -> None:
        self._stop.set()
        if self._thread.is_alive():
            self._thread.join(timeout=5)

    def _loop(self) -> None:
        while True:
            self._sample()
            if self._stop.wait(self.interval):
                self._sample()
                return

    def _sample(self) -> None:
        for pid, proc in solver_processes(self.folder):
            try:
                value = self._read(proc)
            except OSError:
                continue  # it ended between the listing and the read
            if value is not None:
                self.seen[pid] = value if pid not in self.seen else self._merge(self.seen[pid], value)

    def _read(self, proc: Path) -> float | None:
        raise NotImplementedError

    def _merge(self, old: float, new: float) -> float:
        return new  # the latest reading


class CpuSampler(SolverSampler):
    """CPU time (utime + stime, s) of the LIGGGHTS processes running in ``folder``.

    Error: at most one sampling interval of CPU per process.  ``cpu_s`` is
    None where /proc is missing.
    """

    def __init__(self, folder: Path, interval: float = 1.0) -> None:
        super().__init__(folder, interval)
        self._tick = os.sysconf("SC_CLK_TCK") if hasattr(os, "sysconf") else 100

    @property
    def cpu_s(self) -> float | None:
        return sum(self.seen.values()) if self.seen else None

    def _read(self, proc: Path) -> float:
        stat = (proc / "stat").read_text()
        fields = stat[stat.rindex(")") + 2 :].split()
        return (int(fields[11]) + int(fields[12])) / self._tick


class PeakRssSampler(SolverSampler):
    """Peak resident memory (VmHWM, MB) of each LIGGGHTS process working in ``folder``."""

    def _read(self, proc: Path) -> float | None:
        found = re.search(r"VmHWM:\s+(\d+) kB", (proc / "status").read_text())
        return int(found.group(1)) / 1024 if found else None

    def _merge(self, old: float, new: float) -> float:
        return max(old, new)


def check_installed(ranks: int = 1) -> None:
    """Refuse, naming what is missing, when the solver (or MPI for ``ranks`` > 1, or stdbuf) is not installed."""
    LaunchProfile(ranks=ranks).command(Path("deck.in"))
