"""What frozen soil costs: the benchmark's ``frozen`` section, scored.

Every run of the section drives the same condition on the same bed; they
differ in the frozen far field's window (``freeze_beyond``) and its layout
(parked or resident, see :func:`gslrun.run.wheel_run.freeze_window`), plus runs
with nothing frozen. Each scene runs a few times (the wheel started a little
further each time) and its median counts: CPU time on this machine scatters
by several per cent. The nothing-frozen runs give the solver's cost per
grain-step when every grain is active, ``c0``. A scene with ``A`` active
grains on average out of ``N``, costing ``C`` CPU s per step, then shows

- ``cost_vs_active_only = C / (c0 A)``: 1 means the frozen soil is free
  (fixed costs, such as the wheel's mesh, count against the active grains);
- ``frozen_cost_share = (C - c0 A) / (c0 (N - A))``: what one frozen grain
  costs as a share of an active one (0: free, 1: as dear).
"""

from __future__ import annotations

import math
import statistics


def _steps(meta: dict) -> int:
    return int(meta.get("sink", {}).get("steps", 0) or 0) + int(meta.get("drive", {}).get("steps", 0) or 0)


def _cpu_per_step(meta: dict) -> float:
    steps = _steps(meta)
    cpu = meta.get("solver_cpu_time_s")
    return cpu / steps if cpu and steps else math.nan


def _layout(meta: dict) -> str:
    window = meta.get("frozen_far_field") or {}
    return "nothing frozen" if not window else "parked" if window.get("parked") else "resident"


def frozen_cost_rows(scenes: list[list], unfrozen: list) -> list[dict]:
    """One row per scene (the nothing-frozen one first); each scene is the list of its runs."""
    done = [p for p in unfrozen if p.status == "ok"]
    c0 = statistics.median(_cpu_per_step(p.meta) / p.meta["particle_count"] for p in done) if done else math.nan
    rows = []
    for runs in [unfrozen] + list(scenes):
        ok = [p for p in runs if p.status == "ok"]
        fid = runs[0].variant.fidelity
        row = {"freeze_beyond_D": fid.freeze_beyond, "runs": len(runs), "ok": len(ok)}
        if ok:
            n = ok[0].meta["particle_count"]
            windows = [p.meta.get("frozen_far_field") or {} for p in ok]
            active = statistics.mean(w.get("mean_active_grains", n) for w in windows)
            resident = statistics.mean(w.get("mean_resident_grains", n) for w in windows)
            per_step = [_cpu_per_step(p.meta) for p in ok]
            cost = statistics.median(per_step)
            row.update(
                {
                    "layout": _layout(ok[0].meta),
                    "grains": n,
                    "active_share": active / n,
                    "resident_share": resident / n,
                    "cpu_s_median": statistics.median(p.meta.get("solver_cpu_time_s") for p in ok),
                    "cpu_spread": (max(per_step) - min(per_step)) / cost,
                    "steps": _steps(ok[0].meta),
                    "us_per_active_grain_step": 1e6 * cost / active,
                    "cost_vs_active_only": cost / (c0 * active),
                    "frozen_cost_share": ((cost - c0 * active) / (c0 * (n - active))) if n > active else math.nan,
                }
            )
        rows.append(row)
    return rows
