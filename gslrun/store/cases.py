"""The case store: one folder per case, named by its key, and what became of it.

One store per folder of cases, for every kind of case gslrun keeps: a
sweep's wheel runs (``<output>/runs/``), the benchmark's points
(``<out>/runs/``), the calibration's test cases (``<out>/cases/``, whose
keys name their kind: ``fill-<hash>``) and the settled beds (the bed cache,
:mod:`gslrun.batch.bedcache`: folders ``bed-<key>``, record ``bed.json``). Layout
under a store's root (``runs/`` below is ``cases``, the store's case folder)::

    .gslrun.lock            who writes here now (gslrun.store.folderlock)
    runs/<key>/spec.json    the inputs the key hashes (re-checked on open)
    runs/<key>/...          the case's files
    runs/<key>/done.json    written last: the result files' sizes and SHA-256
    runs/<key>/failed.json  or this, with the error
    runs/<key>/interrupted.json   or this: stopped by a signal, not by itself

A store whose cases are shared by writers that run at once (the bed cache:
sweeps of several studies) locks one case at a time (:meth:`CaseStore.key_lock`,
``.<key>.lock``) instead of the whole folder, and builds a case in a hidden
staging folder moved into place whole (``begin(staged=True)``).

One retry rule: a case is reused only when its ``done.json`` verifies
(every file it lists has the size and checksum recorded); a case that
failed, was interrupted, was killed mid-way (a folder without a marker) or
is damaged runs again, and :meth:`CaseStore.check` says which it was so the
caller can name it. The design follows signac's job folders; signac itself
is not used because it keeps its state points in its own workspace layout
and has no notion of a verified result, a failed or an interrupted job,
which are what this store is for.
"""

from __future__ import annotations

import enum
import errno
import json
import os
import shutil
from collections.abc import Iterable, Iterator
from dataclasses import dataclass, field
from pathlib import Path

from ..errors import GslrunError
from ..io.workspace import atomic_write_json, temp_dir
from . import folderlock, integrity, provenance

SCHEMA = 2
SPEC = "spec.json"
DONE = "done.json"
FAILED = "failed.json"
INTERRUPTED = "interrupted.json"


class StoreError(GslrunError):
    """The store could not write or read its own files (disk full, permissions)."""

    exit_code = 7

    def __init__(self, message: str, disk_full: bool = False) -> None:
        self.disk_full = disk_full
        super().__init__(message)


class CaseState(str, enum.Enum):
    MISSING = "missing"  # never started here
    STARTED = "started"  # a folder without a marker: the process died mid-way
    FAILED = "failed"
    INTERRUPTED = "interrupted"
    DAMAGED = "damaged"  # done.json exists but its files do not match it
    DONE = "done"


@dataclass
class Check:
    state: CaseState
    detail: str = ""
    record: dict = field(default_factory=dict)

    @property
    def reusable(self) -> bool:
        return self.state is CaseState.DONE

    def describe(self) -> str:
        words = {
            CaseState.MISSING: "not run yet",
            CaseState.STARTED: "started but never finished (killed?)",
            CaseState.FAILED: "failed",
            CaseState.INTERRUPTED: "interrupted",
            CaseState.DAMAGED: "damaged",
            CaseState.DONE: "done",
        }[self.state]
        return f"{words}: {self.detail}" if self.detail else words


def writes(what: str | Path):
    """Turn an OSError while writing ``what`` into a :class:`StoreError` naming it."""

    class _Guard:
        def __enter__(self):
            return self

        def __exit__(self, kind, exc, tb):
            if isinstance(exc, OSError) and not isinstance(exc, (BlockingIOError, InterruptedError)):
                full = exc.errno in (errno.ENOSPC, errno.EDQUOT)
                reason = "the disk is full" if full else (exc.strerror or str(exc))
                raise StoreError(
                    f"cannot write {what}: {reason}" + (f" ({exc.filename})" if exc.filename else ""), disk_full=full
                ) from exc
            return False

    return _Guard()


class CaseStore:
    """The cases under ``root/cases`` (``cases=""``: the case folders are in ``root`` itself).

    ``what`` names the writer in a :class:`~gslrun.store.folderlock.FolderBusy` message.
    A case's folder is ``prefix + key``; its record of checksums is ``marker``
    (``done.json``; the bed cache keeps its historical names, ``bed-<key>/bed.json``).
    """

    def __init__(self, root: Path, cases: str = "runs", what: str = "sweep", prefix: str = "", marker: str = DONE):
        self.root = Path(root)
        self.cases = self.root / cases if cases else self.root
        self.what = what
        self.prefix = prefix
        self.marker = marker

    def folder(self, key: str) -> Path:
        return self.cases / f"{self.prefix}{key}"

    def keys(self) -> list[str]:
        """The keys of every case folder here (finished or not), sorted."""
        if not self.cases.is_dir():
            return []
        return sorted(
            p.name[len(self.prefix) :]
            for p in self.cases.iterdir()
            if p.is_dir() and not p.name.startswith(".") and p.name.startswith(self.prefix)
        )

    def finished(self) -> Iterator[tuple[str, Check]]:
        """``(key, check)`` of every case here whose record verifies, by key."""
        for key in self.keys():
            check = self.check(key)
            if check.reusable:
                yield key, check

    # ---- reading ---------------------------------------------------------

    def check(self, key: str) -> Check:
        """What the store holds for ``key``, with every result file verified."""
        folder = self.folder(key)
        if not folder.is_dir():
            return Check(CaseState.MISSING)
        marker = folder / self.marker
        if marker.exists():
            try:
                record = json.loads(marker.read_text())
            except (OSError, ValueError) as err:
                return Check(CaseState.DAMAGED, f"{marker} is unreadable ({err})")
            if record.get("key") != key:
                return Check(CaseState.DAMAGED, f"{marker} belongs to key {record.get('key')!r}")
            files = record.get("files")
            if not isinstance(files, dict) or not files:
                return Check(CaseState.DAMAGED, f"{marker} records no checksums (written by an older gslrun)")
            found = integrity.problems(folder, files)
            if found:
                return Check(
                    CaseState.DAMAGED,
                    "; ".join(f"{folder / name}: {issue}" for name, issue in sorted(found.items())),
                    record,
                )
            return Check(CaseState.DONE, "", record)
        for name, state in ((INTERRUPTED, CaseState.INTERRUPTED), (FAILED, CaseState.FAILED)):
            path = folder / name
            if path.exists():
                try:
                    record = json.loads(path.read_text())
                except (OSError, ValueError):
                    record = {}
                text = str(record.get("error") or record.get("reason") or "")
                return Check(state, text.splitlines()[0] if text else "", record)
        return Check(CaseState.STARTED)

    def open(self, key: str) -> Path:
        """The folder of ``key``, its ``spec.json`` re-checked to belong to it."""
        folder = self.folder(key)
        try:
            spec = json.loads((folder / SPEC).read_text())
        except (OSError, ValueError) as err:
            raise integrity.DamagedFile(folder / SPEC, f"unreadable ({err})") from None
        if spec.get("key") != key:
            raise integrity.DamagedFile(folder / SPEC, f"belongs to key {spec.get('key')!r}, not {key}")
        return folder

    def read(self, key: str, name: str, check: Check | None = None) -> bytes:
        """The bytes of result ``name`` of a done case, verified against its ``done.json``.

        ``check``: this case's :meth:`check`, made just before (so its files are not hashed twice).
        """
        check = check if check is not None else self.check(key)
        folder = self.folder(key)
        if check.state is CaseState.DAMAGED:
            raise integrity.DamagedFile(folder / name, check.detail)
        if check.state is not CaseState.DONE:
            raise integrity.DamagedFile(folder / name, f"the case is {check.describe()}")
        entry = check.record["files"].get(name)
        if entry is None:
            raise integrity.DamagedFile(folder / name, "not among the case's recorded results")
        return integrity.read_verified(folder / name, entry)

    # ---- writing (the caller holds the lock) -----------------------------

    def begin(self, key: str, inputs: dict, staged: bool = False) -> Path:
        """A clean folder for ``key`` with its ``spec.json``; an earlier attempt is removed.

        ``staged``: a new hidden folder beside the case's instead, which :meth:`finish`
        (or :meth:`fail`) moves into place; a reader meanwhile sees the case as it was.
        The caller holds the store's lock, or with ``staged`` the case's (:meth:`key_lock`).
        """
        folder = self.folder(key)
        with writes(folder / SPEC):
            if staged:
                self.cases.mkdir(parents=True, exist_ok=True)
                folder = temp_dir(self.cases, prefix=f".{folder.name}.{os.getpid()}.")
            else:
                if folder.exists():
                    shutil.rmtree(folder)
                folder.mkdir(parents=True)
            atomic_write_json(folder / SPEC, {"key": key, **inputs})
        return folder

    def finish(
        self, key: str, results: Iterable[str], record: dict, stamp: bool = True, staged: Path | None = None
    ) -> dict:
        """Record ``key`` as done: the results' checksums go into ``done.json``, last.

        With ``stamp``, the record gets this process's :func:`gslrun.store.provenance.record`
        (gslrun's version, the LIGGGHTS build, host, command line, time) unless it has one.
        ``staged``: the folder :meth:`begin` staged, moved into place once its record is written.
        """
        folder = staged if staged is not None else self.folder(key)
        names = [name for name in results if (folder / name).is_file()]
        if stamp and "provenance" not in record:
            record = {**record, "provenance": provenance.record()}
        with writes(folder / self.marker):
            integrity.check_room(folder, names)  # no checksum over files a full disk cut short
            files = integrity.manifest(folder, names)
            done = {**record, "schema": SCHEMA, "key": key, "files": files}
            atomic_write_json(folder / self.marker, done)
            for stale in (FAILED, INTERRUPTED):  # an earlier attempt's (a case read again)
                (folder / stale).unlink(missing_ok=True)
            if staged is not None:
                self._place(key, staged)
        return done

    def discard(self, staged: Path) -> None:
        """Drop a staged folder whose files are worth nothing (stopped, or a full disk)."""
        shutil.rmtree(staged, ignore_errors=True)

    def _place(self, key: str, staged: Path) -> None:
        final = self.folder(key)
        if final.exists():  # a failed or damaged attempt, or one a dead process began
            shutil.rmtree(final)
        os.replace(staged, final)

    def copy_from(self, other: CaseStore, key: str) -> Check:
        """Copy the verified case ``key`` of ``other`` into this store; what this store then holds.

        The copy goes to a hidden sibling first and is moved into place whole;
        it is verified again where it lands, and dropped if it does not verify
        (the source changed while it was copied). The caller holds the lock.
        """
        if not other.check(key).reusable:
            return Check(CaseState.MISSING, f"{other.folder(key)} holds no verified case")
        target = self.folder(key)
        partial = target.with_name(f".{target.name}.adopting")
        with writes(target):
            shutil.rmtree(partial, ignore_errors=True)
            target.parent.mkdir(parents=True, exist_ok=True)
            shutil.copytree(other.folder(key), partial)
            os.replace(partial, target)
        check = self.check(key)
        if not check.reusable:
            shutil.rmtree(target, ignore_errors=True)
            return Check(CaseState.MISSING, f"the copy of {other.folder(key)} did not verify: {check.describe()}")
        return check

    def adopt(self, key: str, sources: Iterable[CaseStore]) -> tuple[Check, CaseStore | None]:
        """Copy the case ``key`` from the first of ``sources`` that holds it verified
        (:meth:`copy_from`); what this store then holds, and where it came from (None: nowhere)."""
        for source in sources:
            check = self.copy_from(source, key)
            if check.reusable:
                return check, source
        return Check(CaseState.MISSING), None

    def fail(self, key: str, error: str, staged: Path | None = None) -> Path:
        """Record ``key`` as failed; a ``staged`` folder is kept in the case's place, with its log. Its folder."""
        if staged is not None:
            with writes(self.folder(key)):
                self._place(key, staged)
        self._mark(key, FAILED, {"error": error})
        return self.folder(key)

    def interrupt(self, key: str, reason: str) -> None:
        self._mark(key, INTERRUPTED, {"reason": reason})

    def _mark(self, key: str, name: str, record: dict) -> None:
        folder = self.folder(key)
        with writes(folder / name):
            folder.mkdir(parents=True, exist_ok=True)
            # the latest verdict is the one that counts (a batch job may
            # have recorded an interruption its sweep then calls a failure)
            for other in (self.marker, FAILED, INTERRUPTED):
                if other != name:
                    (folder / other).unlink(missing_ok=True)
            atomic_write_json(folder / name, {"key": key, **record})

    def lock(self, wait: bool = False, on_wait=None):
        """Hold the store's lock (see :mod:`gslrun.store.folderlock`)."""
        return folderlock.hold(self.root, wait=wait, on_wait=on_wait, what=self.what)

    def key_lock(self, key: str, wait: bool = True, optional: bool = False):
        """Hold the lock of the one case ``key`` (``.<folder>.lock``): against other
        processes and this one's other threads (see :mod:`gslrun.store.folderlock`)."""
        return folderlock.hold(
            self.cases,
            wait=wait,
            what=self.what,
            name=f".{self.folder(key).name}.lock",
            per_thread=True,
            optional=optional,
        )
