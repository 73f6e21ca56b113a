"""The one way to read finished runs: through the store, every file verified.

Reports (compare, predict, seeding), the dry run's estimate and the
analysis scripts read a study's runs here instead of opening run folders: a run counts only when its ``done.json``
verifies, its ``spec.json`` belongs to its key, and each file read is the one
``done.json`` vouches for (:meth:`gslrun.store.cases.CaseStore.read`). A run that
does not verify is left out and named in the log. Settled beds are read the
same way, through the bed cache's store (:func:`gslrun.batch.bedcache.finished_beds`,
:func:`gslrun.batch.bedcache.open_bed`).
"""

from __future__ import annotations

import io
import json
import logging
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

import pandas as pd

from ..errors import GslrunError, ParseError
from ..law.metrics import METRICS
from ..store import integrity
from ..store.cases import SPEC, CaseStore

if TYPE_CHECKING:
    from ..model.run_spec import RunSpec
    from ..plan.study import Study

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class FinishedRun:
    """A verified finished run: its key, label, inputs (spec.json), record (meta.json) and
    the store's record of it (done.json: which files it vouches for)."""

    store: CaseStore
    key: str
    label: str
    spec: dict
    meta: dict
    done: dict = field(default_factory=dict)

    @property
    def folder(self) -> Path:
        return self.store.folder(self.key)

    def series(self) -> pd.DataFrame:
        """The run's ``series.csv``, verified against its checksum."""
        return pd.read_csv(io.BytesIO(self.store.read(self.key, "series.csv")))

    def read_json(self, name: str) -> dict:
        return json.loads(self.store.read(self.key, name))


def finished_runs(output_dir: Path) -> Iterator[FinishedRun]:
    """Every verified finished wheel run of the study output folder ``output_dir``, by key."""
    store = CaseStore(Path(output_dir))
    for key, check in store.finished():
        folder = store.folder(key)
        try:
            spec = json.loads(store.read(key, SPEC, check))
            meta = json.loads(store.read(key, "meta.json", check))
        except (GslrunError, ValueError) as err:
            log.warning("%s: left out (%s)", folder, err)
            continue
        if spec.get("key") != key:  # spec.json must belong to this key
            log.warning("%s: left out (%s belongs to key %r)", folder, SPEC, spec.get("key"))
            continue
        yield FinishedRun(store, key, str(spec.get("label", key)), spec, meta, check.record)


def parse_series(data: bytes, path: Path) -> pd.DataFrame:
    """A run's series from the bytes of its ``series.csv`` (``path`` names it in errors)."""
    try:
        df = pd.read_csv(io.BytesIO(data))
    except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError) as err:
        raise ParseError(f"{path}: unreadable series: {err}") from err
    missing = [c for c in ("t", *METRICS) if c not in df.columns]
    if missing:
        raise ParseError(f"{path}: series lacks column(s) {', '.join(missing)}")
    return df


def read_series(study: Study, records: list[dict] | None = None) -> tuple[dict[RunSpec, pd.DataFrame], list[str]]:
    """The verified series of every finished run, and a line for every run without one.

    The store answers: a run counts only when its ``done.json`` verifies
    and the bytes read match it; a damaged one is named with its file and
    left out, never used in part. ``records``, when given, gets the
    ``done.json`` record of every run read.
    """
    from . import study_runs
    from .caseloop import Status

    store = study_runs.store_of(study)
    located = study_runs.locate(study)
    by_key: dict[str, pd.DataFrame | None] = {}
    missing: list[str] = []
    for state in {s.key: s for s in located.values()}.values():
        if state.status != Status.REUSED:
            missing.append(f"{state.label} [{state.key}]: {where(state)}")
            by_key[state.key] = None
            continue
        path = state.folder / "series.csv"
        try:
            by_key[state.key] = parse_series(store.read(state.key, "series.csv"), path)
            if records is not None:
                records.append(state.found.record)
        except (integrity.DamagedFile, ParseError) as err:
            missing.append(f"{state.label} [{state.key}]: damaged: {err}; `gslrun sweep` runs it again")
            by_key[state.key] = None
    series = {spec: by_key[state.key] for spec, state in located.items() if by_key[state.key] is not None}
    return series, missing


def where(state) -> str:
    """What the store holds for a run not finished, with its folder's absolute path."""
    from ..store.cases import CaseState

    folder = Path(state.folder).resolve()
    if state.found.state is CaseState.MISSING:
        return f"not run yet: no folder {folder}"
    return f"{state.found.describe()} ({folder})"


def not_found_hint(study: Study) -> str:
    """Why a study's runs may be elsewhere: its output folder relative to the current one, as absolute paths."""
    out = Path(study.output_dir)
    if out.is_absolute():
        return ""
    return (
        f" (the output folder {out} is taken from the current folder, {Path.cwd()}: if the sweep ran "
        "in another folder, run this there or give --output)"
    )
