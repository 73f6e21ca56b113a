"""Where a study's wheel runs are: their keys, folders and what the store holds for each.

The one place that names a study's runs in its case store (``<output>/runs/<key>/``,
the key from :mod:`gslrun.store.keys`): the sweep plans from it, and the reports
(compare, predict, seeding, :mod:`gslrun.batch.results`) read through it and the
store's verified read, without going through the sweep that runs them.
"""

from __future__ import annotations

import json
import logging
import os
from pathlib import Path

from ..errors import GslrunError
from ..model.run_spec import RunSpec
from ..plan.study import Study
from ..store import keys
from ..store.cases import SPEC, CaseStore
from .caseloop import RunState, Status

log = logging.getLogger(__name__)

#: The files of a finished run whose checksums done.json records.
RESULT_FILES = ("series.csv", "meta.json", "surface.csv", SPEC)


def scene_fingerprint() -> str:
    """What every wheel run's key shares: the scene's templates and version (:func:`gslrun.store.keys.wheel_scene`)."""
    return keys.wheel_scene()


def shared_inputs(study: Study, fingerprint: str) -> dict:
    """The inputs every run of ``study`` shares (canonical: computed once per plan)."""
    return keys.shared_wheel_inputs(study.material, study.fidelity, fingerprint)


def run_inputs(study: Study, spec: RunSpec, fingerprint: str, shared: dict | None = None) -> dict:
    """Everything a run's result depends on, as plain data: what its key hashes (:mod:`gslrun.store.keys`)."""
    shared = shared if shared is not None else shared_inputs(study, fingerprint)
    return keys.wheel_run_inputs(wheel_spec_of(study, spec), fingerprint, shared)


def run_key(study: Study, spec: RunSpec, fingerprint: str | None = None, shared: dict | None = None) -> str:
    """The store's key of a run (compare and the CLI ask :func:`locate`)."""
    fingerprint = fingerprint or scene_fingerprint()
    return keys.wheel_run_key(run_inputs(study, spec, fingerprint, shared))


def store_of(study: Study) -> CaseStore:
    return CaseStore(study.output_dir)


def locate(study: Study) -> dict[RunSpec, RunState]:
    """Every run of ``study`` by spec, with its key, folder and what the store holds.

    Runs are told apart by their key (the hash of everything that fixes
    their result), never by their label; two specs with one key are one run.
    """
    fingerprint = scene_fingerprint()
    store = store_of(study)
    shared = shared_inputs(study, fingerprint)
    by_key: dict[str, RunState] = {}
    found: dict[RunSpec, RunState] = {}
    for label, spec in study.runs():
        key = run_key(study, spec, fingerprint, shared)
        state = by_key.get(key)
        if state is None:
            state = RunState(key, label, spec, store.folder(key), fingerprint)
            state.found = store.check(key)
            if state.found.reusable:
                state.status = Status.REUSED
            by_key[key] = state
        found[spec] = state
    return found


def plan(study: Study) -> list[RunState]:
    """The runs of a study with their folders and whether each is done already."""
    unique: dict[str, RunState] = {}
    for state in locate(study).values():
        unique.setdefault(state.key, state)
    return list(unique.values())


def finished_meta(study: Study, states: list[RunState]) -> list[dict]:
    """The ``meta.json`` of every finished run among ``states``, each verified by the store."""
    store = store_of(study)
    found = []
    for state in states:
        if state.status == Status.REUSED:
            try:
                found.append(json.loads(store.read(state.key, "meta.json")))
            except (GslrunError, OSError, ValueError) as err:  # a damaged one teaches nothing
                log.warning("%s: %s", state.label, err)
    return found


def bed_cache_dir(study: Study) -> Path:
    env = os.environ.get("GSLRUN_BED_CACHE")
    return (Path(env) if env else study.output_dir.parent / "beds").resolve()


def wheel_spec(study: Study, state: RunState, write_vtk: bool = False):
    """The :class:`gslrun.run.wheel_run.WheelRunSpec` of one run of ``study``."""
    return wheel_spec_of(study, state.spec, write_vtk)


def wheel_spec_of(study: Study, s: RunSpec, write_vtk: bool = False):
    """The :class:`gslrun.run.wheel_run.WheelRunSpec` of the run ``s`` of ``study``: on its material at its fidelity."""
    from ..run.wheel_run import WheelRunSpec

    return WheelRunSpec(s, study.material, study.fidelity, write_vtk=write_vtk)
