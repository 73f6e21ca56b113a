"""Checksums of result files: recorded last, verified before a file is believed.

A manifest maps a file name (relative to its folder) to its size and
SHA-256. The step that finishes a case writes the manifest into its marker
file (``done.json``, ``bed.json``) after every result file is in place, so
a marker with a manifest vouches for exactly those bytes. A reader checks
the bytes it reads against the manifest, so a file deleted, emptied, torn,
halved or overwritten after the fact is named, never used.
"""

from __future__ import annotations

import errno
import hashlib
import os
from pathlib import Path

from ..errors import GslrunError

_CHUNK = 1 << 20


class DamagedFile(GslrunError):
    """A result file is missing or differs from what its manifest recorded."""

    exit_code = 5

    def __init__(self, path: Path, problem: str) -> None:
        self.path = Path(path)
        self.problem = problem
        super().__init__(f"{self.path}: {problem}")


#: Free space below which a folder's disk counts as full: a solver that met a full disk
#: may have cut its output short without saying so (LIGGGHTS does not check its writes).
MIN_FREE_BYTES = 1 << 20


def check_room(folder: Path, names) -> None:
    """Refuse to vouch for ``names`` in ``folder`` when its disk is full (an OSError, ENOSPC).

    Called before a manifest is recorded: files written by another program
    onto a full disk may be torn though that program exited cleanly, and a
    manifest would then vouch for the torn bytes. The error names the first
    file and the folder whose disk is full.
    """
    folder = Path(folder)
    stats = os.statvfs(folder)
    free = stats.f_bavail * stats.f_frsize
    if free < MIN_FREE_BYTES:
        first = folder / next(iter(names), "")
        raise OSError(
            errno.ENOSPC,
            f"{os.strerror(errno.ENOSPC)}: {free} bytes free where {folder} is, so its "
            f"files may be cut short; not recorded as good",
            str(first),
        )


def digest(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


def file_entry(path: Path) -> dict:
    """Size and SHA-256 of one file, read in chunks."""
    h = hashlib.sha256()
    size = 0
    with open(path, "rb") as handle:
        while chunk := handle.read(_CHUNK):
            h.update(chunk)
            size += len(chunk)
    return {"size": size, "sha256": h.hexdigest()}


def synced_entry(path: Path) -> dict:
    """:func:`file_entry` of a file first flushed to the disk (fsync).

    For files another program wrote (the solver's restart and data files):
    a write the disk could not take may surface only at fsync (ENOSPC, EIO),
    and a checksum must not be recorded over bytes the disk does not hold.
    The OSError names ``path``.
    """
    path = Path(path)
    try:
        fd = os.open(path, os.O_RDONLY)
        try:
            os.fsync(fd)
        finally:
            os.close(fd)
        return file_entry(path)
    except OSError as err:
        raise OSError(err.errno, err.strerror or str(err), str(path)) from err


def manifest(folder: Path, names) -> dict[str, dict]:
    """Manifest of ``names`` in ``folder``, each synced to the disk first; every one must exist."""
    folder = Path(folder)
    return {name: synced_entry(folder / name) for name in names}


def problem(path: Path, entry: dict) -> str | None:
    """What is wrong with ``path`` against its manifest entry, or None."""
    path = Path(path)
    try:
        size = path.stat().st_size
    except FileNotFoundError:
        return "missing"
    except OSError as err:
        return f"unreadable ({err.strerror})"
    if size != entry.get("size"):
        return f"{size} bytes, {entry.get('size')} recorded (truncated or overwritten)"
    try:
        found = file_entry(path)["sha256"]
    except OSError as err:
        return f"unreadable ({err.strerror})"
    if found != entry.get("sha256"):
        return "checksum differs from the one recorded (damaged)"
    return None


def problems(folder: Path, recorded: dict[str, dict]) -> dict[str, str]:
    """{file name: what is wrong} for every file of a manifest that fails its check."""
    found = {}
    for name, entry in recorded.items():
        issue = problem(Path(folder) / name, entry)
        if issue:
            found[name] = issue
    return found


def read_verified(path: Path, entry: dict) -> bytes:
    """The bytes of ``path``, checked against its entry in one read."""
    path = Path(path)
    try:
        data = path.read_bytes()
    except FileNotFoundError:
        raise DamagedFile(path, "missing") from None
    except OSError as err:
        raise DamagedFile(path, f"unreadable ({err.strerror})") from err
    if len(data) != entry.get("size"):
        raise DamagedFile(path, f"{len(data)} bytes, {entry.get('size')} recorded (truncated or overwritten)")
    if digest(data) != entry.get("sha256"):
        raise DamagedFile(path, "checksum differs from the one recorded (damaged)")
    return data
