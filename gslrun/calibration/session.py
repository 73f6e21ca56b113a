"""One calibration of a material, start to end: what `gslrun calibrate` calls once.

Under the cases folder's lock (one calibration at a time writes there), a
plain calibration evaluates the material on ``packings`` packings side by
side; a search (:func:`gslrun.calibration.search.search`) tunes its contact
parameters and writes the tuned material file with its record. Either way
the report (``report.md``/``report.json`` and figures) is written from the
evaluations. The cases run through gslrun's run loop
(:func:`gslrun.calibration.runner.run_cases`); this module only composes.
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ..errors import ConfigError
from ..io.workspace import stable_hash
from ..model.materials import Material, dump_material
from ..run.engine import LaunchProfile
from . import report
from .runner import Evaluation, Slots, evaluate, lock
from .search import DEFAULT_PACKINGS, Point, tuned_material, tuned_provenance
from .search import search as run_search
from .settings import CalibrationSettings

#: A plain calibration's figure is the mean of independent packings, with their spread.
PLAIN_PACKINGS = 2


@dataclass
class Outcome:
    """What a calibration made: its report (as :func:`gslrun.calibration.report.write` returns it),
    the evaluation it reports and, after a search, the tuned material file and why the search stopped."""

    evaluation: Evaluation
    report: dict[str, Any]
    elapsed_s: float
    tuned_material: Path | None = None
    tuned_was_there: bool = False  # written by an earlier run (same physics, same name)
    stopped_because: str = ""
    best_index: int | None = None
    extra: dict[str, Any] = field(default_factory=dict)


def packings_for(search: bool, packings: int | None) -> int:
    """The packings per evaluation: as asked, else the default of a plain calibration or a search."""
    return packings or (DEFAULT_PACKINGS if search else PLAIN_PACKINGS)


def calibrate(
    material: Material,
    material_file: Path,
    settings: CalibrationSettings,
    out: Path,
    jobs: int,
    profile: LaunchProfile,
    command: str,
    search: bool = False,
    packings: int | None = None,
    budget: int = 0,
    method: str = "",
    stop_at_tolerance: bool = True,
    on_start: Callable[[int], None] | None = None,
    on_point: Callable[[Point], None] | None = None,
) -> Outcome:
    """Calibrate ``material`` (read from ``material_file``) into ``out``: evaluate, or search, then report.

    ``on_start(packings)`` is called once the cases folder's lock is held;
    ``on_point`` with every point a search measures. ``command`` is recorded
    in the report and the tuned file.
    """
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    cases = out / "cases"
    slots = Slots(jobs)
    start = time.perf_counter()
    packings = packings_for(search, packings)
    with lock(cases):  # a second calibration of the folder says who holds it
        if on_start is not None:
            on_start(packings)
        if not search:
            outcome_extra: dict[str, Any] = {}
            packing_evs = _packings(material, settings, cases, slots, profile, packings)
            ev, tuned, was_there, stopped, best = packing_evs[0], None, False, "", None
        else:
            ev, evaluations, record = run_search(
                material,
                settings,
                cases,
                slots,
                budget,
                profile,
                on_point=on_point,
                packings=packings,
                method=method,
                stop_at_tolerance=stop_at_tolerance,
            )
            tuned, was_there = _write_tuned(material, material_file, settings, ev, record, out, command)
            outcome_extra = {"search": record.to_dict(), "tuned_material": str(tuned)}
            stopped, best = record.stopped_because, record.best_index
            # the best point's packings (same contact parameters, another seed_offset)
            packing_evs = [e for e in evaluations if e.material == ev.material]
        rep = report.write(
            ev,
            out,
            command,
            {**outcome_extra, "total_wall_time_s": time.perf_counter() - start},
            packings=packing_evs,
        )
    return Outcome(ev, rep, time.perf_counter() - start, tuned, was_there, stopped, best, outcome_extra)


def _packings(
    material: Material, settings: CalibrationSettings, cases: Path, slots: Slots, profile: LaunchProfile, packings: int
) -> list[Evaluation]:
    """The material evaluated on packings 0..packings-1 side by side (the solver slots bound the runs)."""
    with ThreadPoolExecutor(max_workers=packings) as pool:
        return list(
            pool.map(
                lambda k: evaluate(material, dataclasses.replace(settings, seed_offset=k), cases, slots, profile),
                range(packings),
            )
        )


def _write_tuned(
    material: Material,
    material_file: Path,
    settings: CalibrationSettings,
    ev: Evaluation,
    record,
    out: Path,
    command: str,
) -> tuple[Path, bool]:
    """The tuned material file (named by its physics) and whether an earlier run wrote it already."""
    tuned = tuned_material(material, ev, settings.youngs_modulus_at(material.reference_gravity), settings.fidelity.name)
    key = stable_hash(tuned.physics(), length=8)
    path = out / f"{Path(material_file).stem}-tuned-{settings.fidelity.name}-{key}.yaml"
    if path.resolve() == Path(material_file).resolve():
        raise ConfigError(f"{path}: would overwrite the input material file")
    if path.exists():
        return path, True
    dump_material(tuned, path, tuned_provenance(record, ev, material_file, settings, command))
    return path, False
