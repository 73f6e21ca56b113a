"""VTK snapshots for finished runs that have none: ``gslrun sweep --vtk`` after the runs were made.

The snapshots are extra files, not results: ``write_vtk`` is not part of a
run's key, so a sweep with ``--vtk`` reuses a run made without it. Such a
run is run again on its bed, on the ranks it was made with, in a scratch
folder beside it (``runs/.vtk-<key>.tmp``); the scratch folder's ``post/``
then moves into the run's folder and the rest is dropped, so the run's
verified results stay as they were. ``post/rendered.json`` says so, and
whether the rerun's series equals the stored one byte for byte (then the
frames show that very run). One run at a time, on this machine.
"""

from __future__ import annotations

import dataclasses
import json
import os
import shutil
from collections.abc import Callable
from pathlib import Path

from ..errors import GslrunError
from ..io.workspace import atomic_write_json
from ..run import engine
from ..store import provenance
from . import sweep

POST = "post"
RENDERED = "rendered.json"


def has_vtk(folder: Path) -> bool:
    """Whether a run folder holds its particle snapshots."""
    return any((Path(folder) / POST).glob("soil_*.vtk"))


def missing(states: list) -> list:
    """The reused runs among ``states`` without snapshots."""
    return [s for s in states if s.status == sweep.Status.REUSED and not has_vtk(s.folder)]


def render(
    study,
    states: list,
    ranks: int = 1,
    timeout_s: float | None = None,
    on_line: Callable[[str], None] | None = None,
) -> list[tuple[object, str | None]]:
    """Write ``post/`` for each of ``states`` (reused runs without it); (state, error or None) for each."""
    say = on_line or (lambda line: None)
    store = sweep.store_of(study)
    done: list[tuple[object, str | None]] = []
    for i, state in enumerate(states, start=1):
        made_on = _ranks_of(store, state.key) or ranks
        say(
            f"VTK {i}/{len(states)}: {state.label} was made without snapshots; running it again "
            f"on its bed ({made_on} rank(s)) to write {(state.folder / POST).resolve()}"
        )
        try:
            same = _render_one(study, store, state, engine.LaunchProfile(ranks=made_on, timeout_s=timeout_s))
        except (GslrunError, OSError) as err:
            first = str(err).splitlines()[0] if str(err) else type(err).__name__
            say(f"VTK {i}/{len(states)}: {state.label}: not rendered: {first}")
            done.append((state, first))
            continue
        note = "" if same else " (the rerun's series differs from the stored one: the frames show a replica)"
        say(f"VTK {i}/{len(states)}: {state.label}: {(state.folder / POST).resolve()}{note}")
        done.append((state, None))
    return done


def _ranks_of(store, key: str) -> int | None:
    try:
        ranks = json.loads(store.read(key, "meta.json")).get("ranks")
    except (GslrunError, OSError, ValueError, AttributeError):
        return None
    return ranks if isinstance(ranks, int) and ranks >= 1 else None


def _render_one(study, store, state, profile: engine.LaunchProfile) -> bool:
    """Run ``state`` again with snapshots in a scratch folder; move its ``post/`` in. Whether the series matched."""
    scratch = state.folder.parent / f".vtk-{state.key}.tmp"
    shutil.rmtree(scratch, ignore_errors=True)
    try:
        scratch.mkdir(parents=True)
        sweep.execute_run(study, dataclasses.replace(state, folder=scratch), profile, write_vtk=True)
        if not has_vtk(scratch):
            raise GslrunError(f"the rerun in {scratch} wrote no {POST}/soil_*.vtk")
        stored = store.read(state.key, "series.csv")
        same = (scratch / "series.csv").read_bytes() == stored
        atomic_write_json(
            scratch / POST / RENDERED,
            {
                "key": state.key,
                "rendered_after_the_run": True,
                "ranks": profile.ranks,
                "series_identical": same,
                "provenance": provenance.record(profile.binary),
            },
        )
        target, staged = state.folder / POST, state.folder / f".{POST}.tmp"
        shutil.rmtree(staged, ignore_errors=True)
        os.replace(scratch / POST, staged)
        shutil.rmtree(target, ignore_errors=True)
        os.replace(staged, target)
        return same
    finally:
        shutil.rmtree(scratch, ignore_errors=True)
