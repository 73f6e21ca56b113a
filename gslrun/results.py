"""The one way to read finished runs: through the store, every file verified.

Reports, the dry run's estimate and the analysis scripts read a study's runs
here instead of opening run folders: a run counts only when its ``done.json``
verifies, its ``spec.json`` belongs to its key, and each file read is the one
``done.json`` vouches for (:meth:`gslrun.store.CaseStore.read`). A run that
does not verify is left out and named in the log.
"""
from __future__ import annotations

import io
import json
import logging
from dataclasses import dataclass
from pathlib import Path
from typing import Iterator

import pandas as pd

from .errors import GslrunError
from .store import SPEC, CaseStore

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class FinishedRun:
    """A verified finished run: its key, label, inputs (spec.json) and record (meta.json)."""

    store: CaseStore
    key: str
    label: str
    spec: dict
    meta: dict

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
    if not store.cases.is_dir():
        return
    for folder in sorted(p for p in store.cases.iterdir() if p.is_dir() and not p.name.startswith(".")):
        key = folder.name
        if not store.check(key).reusable:
            continue
        try:
            store.open(key)  # spec.json belongs to this key
            spec = json.loads(store.read(key, SPEC))
            meta = json.loads(store.read(key, "meta.json"))
        except (GslrunError, ValueError) as err:
            log.warning("%s: left out (%s)", folder, err)
            continue
        yield FinishedRun(store, key, str(spec.get("label", key)), spec, meta)
