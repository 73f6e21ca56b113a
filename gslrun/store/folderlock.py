"""gslrun's one lock: an ``fcntl.flock`` on ``<folder>/.gslrun.lock`` (one writer per
output folder) or on another lock file there (one settle per bed: ``.bed-<key>.lock``).

The kernel holds the lock for the open file and drops it when the holder
exits, however it dies (SIGKILL included), so a lock is never left behind
by a dead sweep. The file also records who holds it (pid, host, start
time), so a second sweep can say whom it waits for. One case the kernel
cannot see through: a child that inherited the locked file outlives its
parent. When the recorded holder is dead but the lock is still held, the
file is unlinked and a fresh one taken (the stale lock is taken over).

A folder's lock is re-entrant within one process: the CLI takes it before
it plans a sweep, and the sweep it calls finds it already held. A case's
lock (``per_thread``) also keeps the threads of one process apart: two runs
of one sweep that need one bed settle it once. Where the filesystem has no
flock (Lustre mounted without it), ``optional`` goes on without the lock.
"""

from __future__ import annotations

import contextlib
import errno
import fcntl
import json
import logging
import os
import stat
import threading
import time
from collections.abc import Callable, Iterator
from pathlib import Path

from ..errors import ConfigError, GslrunError
from ..io import procs

log = logging.getLogger(__name__)

LOCK_NAME = ".gslrun.lock"


class FolderBusy(GslrunError):
    """Another process holds the output folder's lock."""

    exit_code = 6

    def __init__(self, folder: Path, holder: dict, what: str = "sweep") -> None:
        self.folder = Path(folder)
        self.holder = holder
        hint = ", or pass --wait to start when it does" if what == "sweep" else ""
        super().__init__(
            f"{self.folder} is in use by another {what} ({procs.describe(holder)}). "
            f"Its finished runs are kept; wait for it to end{hint}."
        )


_HELD: dict[Path, list] = {}  # lock path -> [fd (None: no flock there), depth]
_GATES: dict[Path, threading.Lock] = {}  # lock path -> taking it, one thread at a time
_HELD_LOCK = threading.Lock()
_THREADS: dict[Path, threading.RLock] = {}  # lock path -> the thread holding it (per_thread locks)
#: flock's errors on a filesystem without it
_NO_FLOCK = (errno.ENOSYS, errno.EOPNOTSUPP, errno.ENOLCK, errno.EINVAL)


def holder(folder: Path, name: str = LOCK_NAME) -> dict | None:
    """The recorded holder of ``folder``'s lock (it may be gone), or None."""
    path = Path(folder) / name
    try:
        if not stat.S_ISREG(os.lstat(path).st_mode):
            return None  # a FIFO would block the read; _open refuses what is not a file
        text = path.read_text()
        return json.loads(text) if text.strip() else None
    except (OSError, ValueError):
        return None


@contextlib.contextmanager
def hold(
    folder: Path,
    wait: bool = False,
    on_wait: Callable[[dict], None] | None = None,
    poll_s: float = 0.5,
    what: str = "sweep",
    name: str = LOCK_NAME,
    per_thread: bool = False,
    optional: bool = False,
) -> Iterator[None]:
    """Hold the lock file ``name`` of ``folder`` for the block; raise :class:`FolderBusy` or wait.

    ``what`` names the kind of writer (a sweep, a benchmark, a calibration) in the message.
    ``per_thread``: one thread of this process at a time, too (re-entrant in that thread).
    ``optional``: a filesystem without flock gets no lock rather than an error.
    """
    folder = Path(folder)
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as err:
        raise GslrunError(f"{folder}: cannot be used as an output folder: {err.strerror or err}") from None
    path = folder.resolve() / name  # not the lock resolved: a symlink there is refused (_open)
    if not per_thread:
        with _process_lock(path, wait, on_wait, poll_s, what, optional):
            yield
        return
    with _HELD_LOCK:
        mine = _THREADS.setdefault(path, threading.RLock())
    if not mine.acquire(blocking=False):
        if not wait:
            raise FolderBusy(path.parent, holder(path.parent, name) or {}, what)
        if on_wait is not None:
            on_wait(holder(path.parent, name) or {})
        mine.acquire()
    try:
        with _process_lock(path, wait, on_wait, poll_s, what, optional):
            yield
    finally:
        mine.release()


@contextlib.contextmanager
def _process_lock(path: Path, wait: bool, on_wait, poll_s: float, what: str, optional: bool) -> Iterator[None]:
    """The flock on ``path`` for this process: re-entrant (a depth count), from any of its
    threads; the last one out releases it."""
    with _HELD_LOCK:
        gate = _GATES.setdefault(path, threading.Lock())
    with gate:  # one thread of this process takes (or joins) the flock at a time
        with _HELD_LOCK:
            held = _HELD.get(path)
            if held is not None:
                held[1] += 1
        if held is None:
            fd = _acquire(path, wait, on_wait, poll_s, what, optional)  # None: no flock here
            with _HELD_LOCK:
                _HELD[path] = [fd, 1]
    try:
        yield
    finally:
        with _HELD_LOCK:
            held = _HELD[path]
            held[1] -= 1
            last = held[1] == 0
            if last:
                del _HELD[path]
        if last and held[0] is not None:
            with contextlib.suppress(OSError):
                os.ftruncate(held[0], 0)  # nobody holds it now
            os.close(held[0])  # releases the flock


def _acquire(path: Path, wait: bool, on_wait, poll_s: float, what: str, optional: bool = False) -> int | None:
    told = False
    suspect = None  # a dead holder seen once; taken over if seen again
    while True:
        fd = _open(path)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            current = _read(fd)
            stale = current is not None and not procs.alive(current) and _same_file(fd, path)
            if stale and suspect != current:
                # seen once: a new holder may have the lock and not yet have
                # written its name over the dead one's; look again shortly
                suspect = current
                os.close(fd)
                time.sleep(min(poll_s, 0.2))
                continue
            if stale:
                # the holder is dead, yet the lock is held: a child of it
                # inherited the file. Take a fresh lock file over.
                log.warning("taking over the lock of %s from %s, which is gone", path.parent, procs.describe(current))
                with contextlib.suppress(FileNotFoundError):
                    os.unlink(path)
                os.close(fd)
                continue
            os.close(fd)
            if not wait:
                raise FolderBusy(path.parent, current or {}, what) from None
            if not told and on_wait is not None:
                on_wait(current or {})
                told = True
            time.sleep(poll_s)
            continue
        except OSError as err:
            os.close(fd)
            if optional and err.errno in _NO_FLOCK:
                log.debug("%s: no flock on this filesystem; going on without the lock", path)
                return None
            raise
        if not _same_file(fd, path):  # unlinked by a takeover while we waited
            os.close(fd)
            continue
        previous = _read(fd)
        if previous and previous.get("pid") and not procs.alive(previous):
            log.info("previous holder of %s (%s) is gone; lock taken over", path.parent, procs.describe(previous))
        _write(fd, procs.me())
        return fd


def _open(path: Path) -> int:
    """The lock file, opened for writing: a regular file, never followed through a symlink
    (the lock is truncated on release: a link to another file would empty that file)."""
    try:
        fd = os.open(path, os.O_RDWR | os.O_CREAT | os.O_CLOEXEC | os.O_NOFOLLOW | os.O_NONBLOCK, 0o666)
    except OSError as err:
        why = "it is a symbolic link" if err.errno == errno.ELOOP else err.strerror or str(err)
        raise ConfigError(
            f"{path}: cannot open the output folder's lock file ({why}); remove it or choose another output folder"
        ) from None
    if not stat.S_ISREG(os.fstat(fd).st_mode):
        os.close(fd)
        raise ConfigError(
            f"{path}: the output folder's lock file is not a regular file; remove it or choose another output folder"
        )
    return fd


def _same_file(fd: int, path: Path) -> bool:
    try:
        a, b = os.fstat(fd), os.stat(path)
    except FileNotFoundError:
        return False
    return (a.st_dev, a.st_ino) == (b.st_dev, b.st_ino)


def _read(fd: int) -> dict | None:
    try:
        os.lseek(fd, 0, os.SEEK_SET)
        data = b""
        while chunk := os.read(fd, 65536):
            data += chunk
        return json.loads(data) if data.strip() else None
    except (OSError, ValueError):
        return None


def _write(fd: int, record: dict) -> None:
    data = (json.dumps(record, sort_keys=True) + "\n").encode()
    os.ftruncate(fd, 0)
    os.pwrite(fd, data, 0)
    os.fsync(fd)
