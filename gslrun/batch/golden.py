"""The result regression guard: a small study whose steady figures are stored with the code.

``studies/golden/golden.yaml`` is run from an empty folder and each run's
steady slip, sinkage, power and normal force are compared with
``studies/golden/record.json``, which says the SCENE_VERSION it was recorded
at and why. A change that moves a figure beyond the record's tolerance
without a new record fails, and so does a record of another SCENE_VERSION:
a version bump says results may change, so the record must be made again,
with its reason (``make golden-record REASON="..."``).

Runs are deterministic on one binary (same seed, same deck, same numbers),
so an unchanged scene reproduces the record to the last digit; the tolerance
only absorbs a different CPU's floating point, and is far below the spread
across seeds that a real change of the scene shows.
"""

from __future__ import annotations

import json
import math
import subprocess
from pathlib import Path

from ..errors import ConfigError, GslrunError
from ..io.shipped import shipped_dir
from ..io.workspace import atomic_write_text
from ..plan.study import load_study
from ..store import keys
from . import sweep

#: The figures compared, from each run's meta.json "steady" record.
FIGURES = ("s_mean", "h_mean", "P_mean", "Fz_mean")
#: Allowed move per figure: absolute for slip (dimensionless) and sinkage (m),
#: relative for power and normal force.
TOLERANCE = {"s_mean": ("abs", 0.005), "h_mean": ("abs", 5e-4), "P_mean": ("rel", 0.05), "Fz_mean": ("rel", 0.05)}


class ResultMoved(GslrunError):
    """The golden study's results differ from their record."""

    exit_code = 9


def study_path() -> Path:
    return shipped_dir("studies") / "golden" / "golden.yaml"


def record_path() -> Path:
    return study_path().parent / "record.json"


def recorded_runs() -> dict[str, dict[str, float]]:
    return json.loads(record_path().read_text())["runs"]


def run(out: Path, jobs: int = 2) -> dict[str, dict[str, float]]:
    """Sweep the golden study into ``out`` (empty: nothing reused); each run's steady figures by label.

    A folder that already holds runs is refused: they would be reused, and the check would
    compare the record with itself. Beds are reused by design (GSLRUN_BED_CACHE).
    """
    held = Path(out) / "runs"
    if held.is_dir() and any(held.iterdir()):
        raise ConfigError(
            f"--output {out}: already holds runs ({held}); the golden study reruns every run: give an empty folder"
        )
    study = load_study(study_path(), out)
    summary = sweep.sweep(study, jobs=jobs)
    if not summary.ok:
        failed = [f"{r.label}: {r.error}" for r in summary.runs if r.error]
        raise GslrunError("the golden study did not finish:\n" + "\n".join(failed))
    store = sweep.store_of(study)
    figures = {}
    for state in sweep.plan(study):
        meta = json.loads(store.read(state.key, "meta.json"))
        figures[state.label] = {name: float(meta["steady"][name]) for name in FIGURES}
    return figures


def differences(now: dict, record: dict) -> list[str]:
    """What moved beyond the tolerance, one line per figure (empty: nothing)."""
    lines = []
    if record.get("scene_version") != keys.SCENE_VERSION:
        lines.append(
            f"the record is of SCENE_VERSION {record.get('scene_version')}, the code's is "
            f"{keys.SCENE_VERSION}: record the golden study again with its reason"
        )
    then = record["runs"]
    for label in sorted(set(then) | set(now)):
        if label not in now or label not in then:
            lines.append(f"{label}: {'not in the record' if label in now else 'not run'}")
            continue
        for name in FIGURES:
            kind, tol = TOLERANCE[name]
            a, b = now[label][name], then[label][name]
            moved = abs(a - b) if kind == "abs" else abs(a - b) / max(abs(b), 1e-12)
            if not math.isfinite(a) or moved > tol:
                lines.append(f"{label} {name}: {a:.6g}, recorded {b:.6g} (allowed {kind} {tol:g})")
    return lines


def check(out: Path, jobs: int = 2) -> dict[str, dict[str, float]]:
    """Run the golden study and compare it with its record; :class:`ResultMoved` if it moved."""
    record = json.loads(record_path().read_text())
    now = run(out, jobs)
    moved = differences(now, record)
    if moved:
        raise ResultMoved(
            "the golden study's results moved:\n  "
            + "\n  ".join(moved)
            + "\nIf the move is intended, bump SCENE_VERSION (gslrun/store/keys.py) and record the "
            'study again with its reason: make golden-record REASON="..."'
        )
    return now


def record(out: Path, reason: str, jobs: int = 2) -> dict:
    """Run the golden study and write its record (with ``reason`` and the commit)."""
    if not reason.strip():
        raise GslrunError("a golden record needs its reason (REASON=...)")
    try:
        commit = subprocess.run(
            ["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True, cwd=study_path().parent, timeout=10
        ).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        commit = ""
    data = {
        "scene_version": keys.SCENE_VERSION,
        "reason": reason,
        "recorded_at": commit,
        "tolerance": {k: list(v) for k, v in TOLERANCE.items()},
        "runs": run(out, jobs),
    }
    atomic_write_text(record_path(), json.dumps(data, indent=2, sort_keys=True) + "\n")
    return data
