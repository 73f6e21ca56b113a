"""A whole study's sweep, as ``gslrun sweep`` runs it: one call for the CLI.

Under the output folder's lock: the study as run is recorded
(``study.yaml``, its material path absolute), the finished runs of sibling
studies are adopted (:mod:`gslrun.sibling_runs`), then the runs go, in one
round or, with ``seeds: {precision: ...}``, in rounds of seeds
(:mod:`gslrun.seeding`). How progress is shown is the caller's: ``watch``
wraps each round (a live table, or a log line per change).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import yaml

from . import estimate, seeding, sibling_runs, sweep
from .study import Study
from .workspace import atomic_write_text

#: ``watch(states, run)`` runs a round by calling ``run(on_change)`` and returns its summary.
RoundWatcher = Callable[[list, Callable[[sweep.Listener | None], sweep.SweepSummary]], sweep.SweepSummary]


@dataclass
class StudyRun:
    summary: sweep.SweepSummary
    precise: seeding.PrecisionSweep | None = None  # the rounds of seeds, with a precision


@dataclass
class Preview:
    """What a dry run shows: the runs, their estimated cost, and what the estimate stands on."""

    states: list
    costs: list
    measured: estimate.Measured


def resolved_text(study: Study) -> str:
    """The study as run, with its material path made absolute (the output folder's study.yaml)."""
    raw = dict(study.raw)
    raw["material"] = str(study.material_path)
    raw.pop("output", None)
    return yaml.safe_dump(raw, sort_keys=False)


def preview(study: Study, ranks: int = 1) -> Preview:
    """The runs a sweep of ``study`` would plan (seeds realised) and their cost at ``ranks`` ranks."""
    states = sweep.plan(seeding.realised(study))
    measured = estimate.learned(sweep.finished_meta(study, states))
    costs = estimate.estimate_runs(study, [(s.label, s.spec) for s in states], ranks=ranks, measured=measured)
    return Preview(states, costs, measured)


def has_pending(study: Study) -> bool:
    return any(s.status == sweep.Status.PENDING for s in sweep.plan(seeding.realised(study)))


def run_study(
    study: Study,
    *,
    jobs: int | None = None,
    ranks: int = 1,
    timeout_s: float | None = None,
    write_vtk: bool = False,
    executor: sweep.Executor | None = None,
    wait: bool = False,
    on_wait: Callable | None = None,
    watch: RoundWatcher | None = None,
    on_adopted: Callable[[list, object], None] | None = None,
    on_round: seeding.RoundReport | None = None,
) -> StudyRun:
    """Run every run of ``study`` not done yet (see the module's notes); failures are in the summary."""
    store = sweep.store_of(study)
    watch = watch or (lambda states, run: run(None))

    def one_round(round_study: Study, states: list) -> sweep.SweepSummary:
        return watch(
            states,
            lambda on_change: sweep.sweep(
                round_study,
                jobs=jobs,
                ranks=ranks,
                timeout_s=timeout_s,
                write_vtk=write_vtk,
                states=states,
                executor=executor,
                on_change=on_change,
            ),
        )

    def planned(round_study: Study) -> list:
        """The runs, planned under the lock (what another sweep finished counts), siblings' adopted."""
        states = sweep.plan(round_study)
        taken = sibling_runs.adopt(store, states, sibling_runs.sibling_stores(round_study.output_dir))
        if taken and on_adopted is not None:
            on_adopted(taken, round_study.output_dir)
        return states

    with store.lock(wait=wait, on_wait=on_wait):
        atomic_write_text(study.output_dir / "study.yaml", resolved_text(study))
        if study.seed_precision is None:
            return StudyRun(one_round(study, planned(study)))
        precise = seeding.sweep_to_precision(study, lambda s: one_round(s, planned(s)), on_round)
        return StudyRun(precise.summary, precise)
