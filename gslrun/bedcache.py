"""The bed cache: settled beds by key, verified before use, settled once.

An entry ``<cache>/bed-<key>/`` is settled in a temporary sibling
``.bed-<key>.<pid>.<random>.tmp`` under the per-key lock ``.bed-<key>.lock``
(an ``fcntl.flock``: cases that need one bed at the same time, in threads or
processes, settle it once), then moved into place. Its ``bed.json`` is
written last and records the size and SHA-256 of ``bed.restart``,
``bed.data`` and ``surface.csv`` with the grain count; an entry whose files
do not match is named in a warning and settled again, never driven on.

A settle that fails keeps its folder as ``<cache>/failed/bed-<key>/`` (the
error names it, with its log tail); an interrupted one is removed. A temp
folder whose key nobody holds the lock of was left by a process that died:
:func:`remove_stale_temps` removes it.
"""

from __future__ import annotations

import contextlib
import fcntl
import json
import logging
import os
import shutil
import time
from pathlib import Path

import pandas as pd

from . import integrity, provenance
from .bed import DATA, META, RESTART, SURFACE, Bed, BedSpec, settle_bed
from .engine import STDOUT_NAME, LaunchProfile, tail
from .errors import GslrunError, Interrupted, SolverError
from .store import StoreError, writes
from .workspace import atomic_write_json, temp_dir

log = logging.getLogger(__name__)

FILES = (RESTART, DATA, SURFACE)
FAILED_DIR = "failed"
#: What to do about a bed settled with another LIGGGHTS build (gslrun.provenance)
BED_ADVICE = (
    "settle the beds anew under this build in another cache (GSLRUN_BED_CACHE=NEW_FOLDER), "
    "or use them as they are (gslrun sweep --accept-build, or GSLRUN_ACCEPT_BUILD=1)"
)


def get_bed(spec: BedSpec, cache: Path, profile: LaunchProfile = LaunchProfile()) -> Bed:
    """The settled bed for ``spec``: from ``cache`` if there and intact, else settled now."""
    cache = Path(cache)
    cache.mkdir(parents=True, exist_ok=True)
    key = spec.key()
    final = cache / f"bed-{key}"
    problem = check(final, key)
    reused = problem is None
    if not reused:
        with key_lock(cache / f".bed-{key}.lock"):
            problem = check(final, key)  # someone may have settled it while we waited
            reused = problem is None
            if not reused:
                if final.exists():
                    log.warning("bed %s is damaged (%s); settling it again", final, problem)
                    shutil.rmtree(final)
                log.info("settling bed %s (%s, g=%.4g, seed %d)", key, spec.fidelity.name, spec.gravity, spec.seed)
                started = time.perf_counter()
                _settle(spec, cache, final, profile)
                after = check(final, key)
                if after is not None:
                    raise SolverError(f"bed cache entry {final} does not verify after settling: {after}", folder=final)
                log.info("bed %s settled in %.0f s", key, time.perf_counter() - started)
    meta = json.loads((final / META).read_text())
    if reused:
        provenance.refuse_other_build(meta, f"bed {final}", BED_ADVICE)
        log.debug("reusing bed %s", key)
    surface = pd.read_csv(final / SURFACE)
    return Bed(folder=final, spec_key=key, restart=final / RESTART, surface=surface, meta=meta, reused=reused)


def check(folder: Path, key: str) -> str | None:
    """What is wrong with the cache entry ``folder`` for ``key``, or None when it verifies."""
    if not folder.is_dir():
        return "missing"
    try:
        meta = json.loads((folder / META).read_text())
    except FileNotFoundError:
        return f"{folder / META}: missing (settle never finished)"
    except (OSError, ValueError) as err:
        return f"{folder / META}: unreadable ({err})"
    if meta.get("key") != key:
        return f"{folder / META}: belongs to key {meta.get('key')!r}"
    files = meta.get("files")
    if not isinstance(files, dict) or set(files) != set(FILES) or not isinstance(meta.get("n_grains"), int):
        return f"{folder / META}: records no checksums or grain count (written by an older gslrun)"
    found = integrity.problems(folder, files)
    if found:
        return "; ".join(f"{folder / name}: {issue}" for name, issue in sorted(found.items()))
    return None


def _settle(spec: BedSpec, cache: Path, final: Path, profile: LaunchProfile) -> None:
    key = spec.key()
    tmp = temp_dir(cache, prefix=f".bed-{key}.{os.getpid()}.")
    try:
        meta = settle_bed(spec, tmp, profile)
        meta["provenance"] = provenance.record(profile.binary)
        with writes(tmp / META):  # a full or failing disk: a StoreError naming the file, nothing cached
            integrity.check_room(tmp, FILES)  # LIGGGHTS may have cut its restart short on a full disk
            meta["files"] = integrity.manifest(tmp, FILES)  # each file synced to the disk first
            atomic_write_json(tmp / META, meta)  # last, verified: it vouches for the files above
        os.replace(tmp, final)
    except (Interrupted, StoreError):  # stopped, or a full disk: its files are worth nothing
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    except GslrunError as err:
        named = _named(err, _keep_failed(tmp, cache, key))
        if named is err:
            raise
        raise named from err
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise


def _keep_failed(tmp: Path, cache: Path, key: str) -> Path:
    """Move a failed settle's folder where it stays (the last failure per key)."""
    kept = cache / FAILED_DIR / f"bed-{key}"
    try:
        kept.parent.mkdir(exist_ok=True)
        if kept.exists():
            shutil.rmtree(kept)
        os.replace(tmp, kept)
    except OSError as err:  # keep it where it is rather than lose the log
        log.warning("could not move the failed settle %s to %s: %s", tmp, kept, err)
        return tmp
    return kept


def _named(err: GslrunError, kept: Path) -> GslrunError:
    """``err`` pointing at the folder that was kept, with that folder's log tail."""
    log_tail = tail(kept / STDOUT_NAME)
    if isinstance(err, SolverError):
        err.folder = kept
        err.log_tail = log_tail or err.log_tail
        err.message = f"bed settle failed: {err.message}"
        return err
    return SolverError(f"bed settle failed: {err}", folder=kept, log_tail=log_tail)


@contextlib.contextmanager
def key_lock(path: Path):
    """Exclusive lock on one key's bed (flock: blocks other threads and processes)."""
    with open(path, "a+") as handle:
        fcntl.flock(handle.fileno(), fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(handle.fileno(), fcntl.LOCK_UN)


def remove_stale_temps(cache: Path) -> list[Path]:
    """Remove temp folders of settles whose owner is gone; return them.

    A settle holds its key's lock from start to end, so a temp folder whose
    key lock is free was left by a process that died (a SIGKILL leaves no
    chance to clean up); one whose lock is held is a settle under way.
    """
    cache = Path(cache)
    removed = []
    if not cache.is_dir():
        return removed
    for tmp in sorted(cache.glob(".bed-*.tmp")):
        if not tmp.is_dir():
            continue
        key = tmp.name[len(".bed-") :].split(".")[0]
        with open(cache / f".bed-{key}.lock", "a+") as handle:
            try:
                fcntl.flock(handle.fileno(), fcntl.LOCK_EX | fcntl.LOCK_NB)
            except BlockingIOError:
                continue  # being settled now
            try:
                shutil.rmtree(tmp, ignore_errors=True)
                removed.append(tmp)
                log.info("removed %s, left by a settle whose process is gone", tmp)
            finally:
                fcntl.flock(handle.fileno(), fcntl.LOCK_UN)
    return removed
