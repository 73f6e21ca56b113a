"""What frozen soil costs: the benchmark's ``frozen`` section, scored.

Every run of the section drives the same condition on the same bed; they
differ in the frozen far field's window (``freeze_beyond``) and its layout
(parked or resident, see :func:`gslrun.wheel_run.freeze_window`), plus one
run with nothing frozen. That run gives the solver's cost per grain-step
when every grain is active, ``c0``. A run with ``A`` active grains on
average out of ``N``, costing ``C`` CPU s per step, then shows

- ``cost_vs_active_only = C / (c0 A)``: 1 means the frozen soil is free;
- ``frozen_cost_share = (C - c0 A) / (c0 (N - A))``: what one frozen grain
  costs as a share of an active one (0: free, 1: as dear).
"""
from __future__ import annotations

import math


def _steps(meta: dict) -> int:
    return int(meta.get("sink", {}).get("steps", 0) or 0) + int(meta.get("drive", {}).get("steps", 0) or 0)


def _cpu_per_step(meta: dict) -> float:
    steps = _steps(meta)
    cpu = meta.get("solver_cpu_time_s")
    return cpu / steps if cpu and steps else math.nan


def frozen_cost_rows(points: list, unfrozen) -> list[dict]:
    """One row per run of the section (``unfrozen`` first), from the runs' metadata."""
    rows = []
    c0 = math.nan
    if unfrozen is not None and unfrozen.status == "ok":
        m = unfrozen.meta
        c0 = _cpu_per_step(m) / m["particle_count"]
    for p in ([unfrozen] if unfrozen is not None else []) + list(points):
        row = {"scene": p.variant.name, "status": p.status}
        if p.status == "ok":
            m = p.meta
            n = m["particle_count"]
            window = m.get("frozen_far_field") or {}
            active = window.get("mean_active_grains", n)
            resident = window.get("mean_resident_grains", n)
            per_step = _cpu_per_step(m)
            row.update({
                "freeze_beyond_D": p.variant.fidelity.freeze_beyond,
                "layout": ("nothing frozen" if not window else "parked" if window.get("parked") else "resident"),
                "grains": n,
                "active_share": active / n,
                "resident_share": resident / n,
                "cpu_s": m.get("solver_cpu_time_s"),
                "steps": _steps(m),
                "us_per_active_grain_step": 1e6 * per_step / active,
                "cost_vs_active_only": per_step / (c0 * active),
                "frozen_cost_share": ((per_step - c0 * active) / (c0 * (n - active))) if n > active else math.nan,
            })
        rows.append(row)
    return rows
