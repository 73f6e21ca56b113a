"""The bed cache: settled beds by key, verified before use, settled once.

The bed cache is a case store (:class:`gslrun.store.cases.CaseStore`) with the
store's rules: a bed is reused only when its record verifies, a failed,
interrupted, half-made or damaged one is settled again and named. Its names
are the cache's own since before the store: an entry ``<cache>/bed-<key>/``
whose record, ``bed.json`` (the store's done record with the bed's figures:
grain count, settle time, surface), is written last and holds the size and
SHA-256 of ``bed.restart``, ``bed.data`` and ``surface.csv``; so beds
settled by any earlier gslrun are read as they are.

Sweeps of several studies share one cache, so a bed is locked alone (the
store's :meth:`~gslrun.store.cases.CaseStore.key_lock`, ``.bed-<key>.lock``: runs
that need one bed at the same time, in threads or processes, settle it
once) and settled in the store's staging folder
``.bed-<key>.<pid>.<random>.tmp``, moved into place whole. A settle that
fails is kept in the bed's place with its ``failed.json`` (the error names
it, with its log tail); an interrupted one is removed. A staging folder
whose key nobody holds the lock of was left by a process that died:
:func:`remove_stale_temps` removes it.
"""

from __future__ import annotations

import io
import logging
import time
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

import pandas as pd

from ..errors import GslrunError, Interrupted, SolverError
from ..run.bed import DATA, META, RESTART, SURFACE, Bed, BedSpec, settle_bed
from ..run.engine import STDOUT_NAME, LaunchProfile, tail
from ..run.tiled_bed import settle_tiled
from ..store import provenance
from ..store.cases import CaseState, CaseStore, Check, StoreError
from ..store.folderlock import FolderBusy
from ..store.integrity import DamagedFile

log = logging.getLogger(__name__)

FILES = (RESTART, DATA, SURFACE)
#: What to do about a bed settled with another LIGGGHTS build (gslrun.store.provenance)
BED_ADVICE = (
    "settle the beds anew under this build in another cache (GSLRUN_BED_CACHE=NEW_FOLDER), "
    "or use them as they are (gslrun sweep --accept-build, or GSLRUN_ACCEPT_BUILD=1)"
)


def store_of(cache: Path) -> CaseStore:
    """The bed cache ``cache`` as a case store: folders ``bed-<key>``, records ``bed.json``."""
    return CaseStore(Path(cache), cases="", what="bed settle", prefix="bed-", marker=META)


def get_bed(spec: BedSpec, cache: Path, profile: LaunchProfile = LaunchProfile()) -> Bed:
    """The settled bed for ``spec``: from ``cache`` if there and intact, else settled now."""
    store = store_of(cache)
    key = spec.key()
    found = verified(store, key)
    reused = found.reusable
    if not reused:
        found, reused = settle_once(spec, store, profile)
    meta = found.record
    if reused:
        provenance.refuse_other_build(meta, f"bed {store.folder(key)}", BED_ADVICE)
        log.debug("reusing bed %s", key)
    surface = pd.read_csv(io.BytesIO(store.read(key, SURFACE, found)))
    final = store.folder(key)
    return Bed(folder=final, spec_key=key, restart=final / RESTART, surface=surface, meta=meta, reused=reused)


def bed_of_run(spec, cache: Path, profile: LaunchProfile = LaunchProfile()) -> tuple[Bed, float]:
    """The bed a wheel run (``spec``: a :class:`gslrun.run.wheel_run.WheelRunSpec`) drives on, from
    ``cache`` or settled there now, and the seconds getting it took (waiting for another run's settle too)."""
    from ..run.wheel_run import bed_spec_for

    started = time.perf_counter()
    bed = get_bed(bed_spec_for(spec), Path(cache).resolve(), profile)  # absolute: decks run in their folders
    return bed, time.perf_counter() - started


def settle_once(
    spec: BedSpec, store: CaseStore, profile: LaunchProfile, optional_lock: bool = False
) -> tuple[Check, bool]:
    """The bed of ``spec`` in ``store``, settled unless a verified one is there; (its check, reused).

    Under the bed's lock, so one settle runs per bed whoever asks (``optional_lock``:
    a filesystem without flock goes on without it, as a Slurm bed job does).
    """
    key = spec.key()
    with store.key_lock(key, optional=optional_lock):
        found = verified(store, key)  # someone may have settled it while we waited
        if found.reusable:
            return found, True
        if found.detail:
            log.warning("bed %s is %s; settling it again", store.folder(key), found.describe())
        log.info("settling bed %s (%s, g=%.4g, seed %d)", key, spec.fidelity.name, spec.gravity, spec.seed)
        started = time.perf_counter()
        _settle(spec, store, profile)
        after = verified(store, key)
        if not after.reusable:
            raise SolverError(
                f"bed cache entry {store.folder(key)} does not verify after settling: {after.describe()}",
                folder=store.folder(key),
            )
        log.info("bed %s settled in %.0f s", key, time.perf_counter() - started)
        return after, False


def verified(store: CaseStore, key: str) -> Check:
    """What ``store`` holds for bed ``key``: the store's check, and a bed's own fields."""
    found = store.check(key)
    if found.reusable:
        files, grains = found.record.get("files", {}), found.record.get("n_grains")
        if set(files) != set(FILES) or not isinstance(grains, int):
            return Check(
                CaseState.DAMAGED,
                f"{store.folder(key) / META}: records no checksums or grain count (written by an older gslrun)",
            )
    return found


def check(folder: Path, key: str) -> str | None:
    """What is wrong with the cache entry ``folder`` for ``key``, or None when it verifies."""
    folder = Path(folder)
    found = verified(store_of(folder.parent), key)
    if found.reusable:
        return None
    return found.detail or found.describe()


@dataclass(frozen=True)
class FinishedBed:
    """A verified bed of a cache: its key and record (``bed.json``); its files read verified."""

    store: CaseStore
    key: str
    record: dict

    @property
    def folder(self) -> Path:
        return self.store.folder(self.key)

    def read(self, name: str) -> bytes:
        """The bytes of the bed's file ``name``, checked against its record."""
        return self.store.read(self.key, name)


def finished_beds(cache: Path) -> Iterator[FinishedBed]:
    """Every verified bed of ``cache``, by key (what reports and analysis scripts read)."""
    store = store_of(cache)
    for key in store.keys():
        found = verified(store, key)
        if found.reusable:
            yield FinishedBed(store, key, found.record)


def open_bed(folder: Path) -> FinishedBed:
    """The verified bed in ``folder`` (``<cache>/bed-<key>``); raises
    :class:`~gslrun.store.integrity.DamagedFile` if it is not one."""
    folder = Path(folder)
    store = store_of(folder.parent)
    key = folder.name[len(store.prefix) :]
    found = (
        verified(store, key) if folder.name.startswith(store.prefix) else Check(CaseState.MISSING, "not a bed folder")
    )
    if not found.reusable:
        raise DamagedFile(folder / META, found.describe())
    return FinishedBed(store, key, found.record)


def _settle(spec: BedSpec, store: CaseStore, profile: LaunchProfile) -> None:
    key = spec.key()
    tmp = store.begin(key, {"inputs": spec.key_dict()}, staged=True)
    try:
        make = settle_tiled if spec.fidelity.bed_block_length is not None else settle_bed
        meta = make(spec, tmp, profile)
        meta["provenance"] = provenance.record(profile.binary)
        store.finish(key, FILES, meta, staged=tmp)  # its record last: it vouches for the files
    except (Interrupted, StoreError):  # stopped, or a full disk: its files are worth nothing
        store.discard(tmp)
        raise
    except GslrunError as err:
        named = _named(err, _keep_failed(store, key, tmp, err))
        if named is err:
            raise
        raise named from err
    except BaseException:
        store.discard(tmp)
        raise


def _keep_failed(store: CaseStore, key: str, tmp: Path, err: GslrunError) -> Path:
    """Keep a failed settle's folder in the bed's place, with its failed.json (the last failure per key)."""
    try:
        return store.fail(key, f"bed settle failed: {err}", staged=tmp)
    except StoreError as why:  # keep it where it is rather than lose the log
        log.warning("could not keep the failed settle %s as %s: %s", tmp, store.folder(key), why)
        return tmp


def _named(err: GslrunError, kept: Path) -> GslrunError:
    """``err`` pointing at the folder that was kept, with that folder's log tail."""
    log_tail = tail(kept / STDOUT_NAME)
    if isinstance(err, SolverError):
        err.folder = kept
        err.log_tail = log_tail or err.log_tail
        err.message = f"bed settle failed: {err.message}"
        return err
    return SolverError(f"bed settle failed: {err}", folder=kept, log_tail=log_tail)


def key_lock(cache: Path, key: str, optional: bool = False):
    """The lock of one bed of ``cache`` (:meth:`gslrun.store.cases.CaseStore.key_lock`)."""
    return store_of(cache).key_lock(key, optional=optional)


def remove_stale_temps(cache: Path) -> list[Path]:
    """Remove staging folders of settles whose owner is gone; return them.

    A settle holds its key's lock from start to end, so a staging folder whose
    key lock is free was left by a process that died (a SIGKILL leaves no
    chance to clean up); one whose lock is held is a settle under way.
    """
    cache = Path(cache)
    removed: list[Path] = []
    if not cache.is_dir():
        return removed
    store = store_of(cache)
    for tmp in sorted(cache.glob(".bed-*.tmp")):
        if not tmp.is_dir():
            continue
        key = tmp.name[len(".bed-") :].split(".")[0]
        try:
            with store.key_lock(key, wait=False):
                store.discard(tmp)
                removed.append(tmp)
                log.info("removed %s, left by a settle whose process is gone", tmp)
        except FolderBusy:
            continue  # being settled now
    return removed
