"""Finished runs of sibling studies, adopted instead of run again.

A run's key hashes everything that fixes its result, so a run that another
study under the same parent folder has finished (``runs/<study>/runs/<key>``)
is this study's run too: a fixed-cohesion variant of a study shares its Earth
tests, a scaled-wheel study its lunar targets. A sibling's case is adopted
by the store's own verified copy (:meth:`gslrun.store.cases.CaseStore.adopt`, the
one place a case moves between stores: never a link, as a sibling may later
be deleted or rerun).
"""

from __future__ import annotations

import logging
from pathlib import Path

from ..store.cases import CaseState, CaseStore
from .caseloop import Status

log = logging.getLogger(__name__)


def sibling_stores(output_dir: Path) -> list[CaseStore]:
    """The run stores of the other studies beside ``output_dir`` (sorted: adoption is deterministic)."""
    own = Path(output_dir).resolve()
    parent = own.parent
    if not parent.is_dir():
        return []
    return [
        CaseStore(d) for d in sorted(parent.iterdir()) if d.is_dir() and d.resolve() != own and (d / "runs").is_dir()
    ]


def adopt(store: CaseStore, states: list, siblings: list[CaseStore]) -> list:
    """Copy into ``store`` every missing run of ``states`` that a sibling holds finished.

    The caller holds ``store``'s lock. Returns the states adopted; their
    ``found`` and ``status`` say they are done (``Status.REUSED``).
    """
    adopted = []
    for state in states:
        if state.status is not Status.PENDING or state.found.state is not CaseState.MISSING:
            continue  # done already, or a folder of our own that the sweep must deal with
        check, source = store.adopt(state.key, siblings)  # none there, or changed while copied: it runs
        if source is not None:
            state.found, state.status = check, Status.REUSED
            log.info("%s [%s]: adopted from %s", state.label, state.key, source.root)
            adopted.append(state)
    return adopted
