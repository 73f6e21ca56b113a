"""Carry stored results over to today's keys (``gslrun store rekey``).

When the key formula changes (:mod:`gslrun.store.keys`), finished runs and beds
keep their results but sit under keys nobody asks for. This moves each one
that verifies to the key today's code gives it, the way signac moves a job
whose state point changed: the folder is renamed, its inputs file rewritten,
and its record of checksums written again last.

A result is moved only when all of this holds, else it is left where it is
and named in the report:
- its checksums verify (done.json / bed.json);
- its inputs file hashes to its folder's name (it is what it says it is);
- the scene it was made with is today's, or one that :mod:`gslrun.store.keys`
  lists as giving today's results (``LEGACY_WHEEL_SCENES``, ``LEGACY_BED_CODES``);
- no verified result already sits under the new key.

A crash part-way leaves a folder whose record names its old key: the store
then calls it damaged and runs it again; nothing wrong is ever believed.
"""

from __future__ import annotations

import json
import logging
import os
import shutil
from dataclasses import dataclass, field
from pathlib import Path

from ..errors import ConfigError
from ..io.workspace import atomic_write_json, stable_hash
from ..run.bed import META as BED_META
from ..store import keys
from ..store.cases import SPEC, CaseStore
from . import bedcache

log = logging.getLogger(__name__)


@dataclass
class RekeyReport:
    """What a re-key did, folder by folder: moved (old key -> new), current, left (with why)."""

    moved: list[tuple[str, str]] = field(default_factory=list)
    current: list[str] = field(default_factory=list)
    left: list[tuple[str, str]] = field(default_factory=list)

    def merge(self, other: RekeyReport) -> None:
        self.moved += other.moved
        self.current += other.current
        self.left += other.left

    def lines(self) -> list[str]:
        out = [
            f"{len(self.moved)} moved to today's keys, {len(self.current)} already current, "
            f"{len(self.left)} left as they were"
        ]
        out += [f"  left {where}: {why}" for where, why in self.left]
        return out


def rekey(folder: Path) -> RekeyReport:
    """Re-key what ``folder`` holds: a study's output folder (its ``runs/``), a bed cache
    (its ``bed-*`` folders), or both (an output folder with a ``beds/`` cache inside)."""
    folder = Path(folder)
    caches = [cache for cache in (folder, folder / "beds") if cache.is_dir() and any(cache.glob("bed-*"))]
    if not (folder / "runs").is_dir() and not caches:
        raise ConfigError(f"{folder}: neither a study's output folder (no runs/) nor a bed cache (no bed-*)")
    report = RekeyReport()
    if (folder / "runs").is_dir():
        report.merge(rekey_runs(folder))
    for cache in (folder, folder / "beds"):
        if cache.is_dir() and any(cache.glob("bed-*")):
            report.merge(rekey_beds(cache))
    return report


# ---- wheel runs ---------------------------------------------------------------


def rekey_runs(root: Path) -> RekeyReport:
    """Move the verified wheel runs of the store at ``root`` to today's keys (under its lock)."""
    store = CaseStore(root, what="re-key")
    report = RekeyReport()
    scene = keys.wheel_scene()
    with store.lock():
        for folder in sorted(p for p in store.cases.iterdir() if p.is_dir() and not p.name.startswith(".")):
            where = str(folder)
            verdict = _run_verdict(store, folder.name, scene)
            if isinstance(verdict, str):
                (report.current.append(where) if verdict == "current" else report.left.append((where, verdict)))
                continue
            new_key, spec, record = verdict
            target = store.folder(new_key)
            if target.exists():
                if store.check(new_key).reusable:
                    report.left.append((where, f"a verified run already sits under its new key {new_key}"))
                    continue
                shutil.rmtree(target)  # an attempt that never finished: the verified result wins
            _move_run(store, folder.name, new_key, spec, record)
            report.moved.append((folder.name, new_key))
            log.info("re-keyed run %s -> %s", folder.name, new_key)
    return report


def _run_verdict(store: CaseStore, key: str, scene: str):
    """``(new key, new spec, done record)`` for a run to move; else why not (or ``"current"``)."""
    check = store.check(key)
    if not check.reusable:
        return f"not a verified run ({check.describe()})"
    try:
        spec = json.loads((store.folder(key) / SPEC).read_text())
    except (OSError, ValueError) as err:
        return f"{SPEC} unreadable ({err})"
    inputs = {k: v for k, v in spec.items() if k not in ("key", "label")}
    if spec.get("key") != key or stable_hash(inputs) != key:
        return f"{SPEC} does not hash to the folder's name"
    if "run" not in inputs or "scene" not in inputs:
        return "not a wheel run of today's inputs layout (a benchmark point of the former formula reruns)"
    if inputs["scene"] == scene:
        return "current"
    legacy = keys.LEGACY_WHEEL_SCENES.get(inputs["scene"])
    if legacy is None or legacy[0] != keys.SCENE_VERSION:
        return (
            f"made by scene {inputs['scene']}, which gslrun.store.keys does not list as giving "
            f"version {keys.SCENE_VERSION}'s results"
        )
    new_inputs = {**inputs, "scene": scene}
    new_key = keys.wheel_run_key(new_inputs)
    return new_key, {"key": new_key, "label": spec.get("label"), **new_inputs}, check.record


def _move_run(store: CaseStore, old: str, new: str, spec: dict, record: dict) -> None:
    os.rename(store.folder(old), store.folder(new))
    atomic_write_json(store.folder(new) / SPEC, spec)
    extra = {k: v for k, v in record.items() if k not in ("schema", "key", "files")}
    # the run was made where its record says, not by this process: no provenance of ours
    store.finish(new, list(record["files"]), {**extra, "rekeyed_from": old}, stamp=False)


# ---- beds ---------------------------------------------------------------------


def rekey_beds(cache: Path) -> RekeyReport:
    """Move the verified beds of the bed cache ``cache`` to today's keys (each under its lock)."""
    report = RekeyReport()
    store = bedcache.store_of(cache)
    for old in store.keys():
        folder = store.folder(old)
        where = str(folder)
        with store.key_lock(old):
            verdict = _bed_verdict(store, old)
            if isinstance(verdict, str):
                (report.current.append(where) if verdict == "current" else report.left.append((where, verdict)))
                continue
            new, meta = verdict
            target = store.folder(new)
            with store.key_lock(new):
                if target.exists():
                    if bedcache.check(target, new) is None:
                        report.left.append((where, f"a verified bed already sits under its new key {new}"))
                        continue
                    shutil.rmtree(target)
                os.rename(folder, target)
                if (target / SPEC).is_file():  # (beds of earlier versions have none)
                    atomic_write_json(target / SPEC, {"key": new, "inputs": meta["inputs"]})
                extra = {k: v for k, v in meta.items() if k not in ("schema", "key", "files")}
                # its record last, written as the store writes every record: it names the key
                store.finish(new, list(meta["files"]), extra, stamp=False)
        report.moved.append((old, new))
        log.info("re-keyed bed %s -> %s", old, new)
    return report


def _bed_verdict(store: CaseStore, key: str):
    """``(new key, new record)`` for a bed to move; else why not (or ``"current"``)."""
    found = bedcache.verified(store, key)
    if not found.reusable:
        return f"not a verified bed ({found.detail or found.describe()})"
    meta = found.record
    inputs = meta.get("inputs")
    if not isinstance(inputs, dict) or stable_hash(inputs) != key:
        return f"{BED_META}'s inputs do not hash to the folder's name"
    decks = keys.bed_templates(keys.bed_is_tiled(inputs.get("fidelity") or {}))
    if inputs.get("scene_version") == keys.SCENE_VERSION and "code" not in inputs:
        return "current" if inputs.get("decks") == decks else "made with other bed templates"
    legacy = keys.LEGACY_BED_CODES.get(str(inputs.get("code")))
    if legacy is None or legacy[0] != keys.SCENE_VERSION:
        return (
            f"made by bed code {inputs.get('code')}, which gslrun.store.keys does not list as giving "
            f"version {keys.SCENE_VERSION}'s beds"
        )
    if inputs.get("decks") != decks or inputs.get("schema") != keys.BED_SCHEMA:
        return "made with other bed templates or another bed layout"
    new_inputs = {k: v for k, v in inputs.items() if k != "code"}
    new_inputs["scene_version"] = keys.SCENE_VERSION
    new = stable_hash(new_inputs)
    return new, {**meta, "key": new, "inputs": new_inputs, "rekeyed_from": key}
