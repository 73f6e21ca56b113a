"""Scoring benchmark points: their cost and their errors against a reference.

Pure arithmetic on finished points (:class:`gslrun.plan.benchplan.Point`: its
``meta.json`` and series), no runs and no files; :mod:`gslrun.analysis.bench` plans
and runs the points and writes the tables these rows fill.

Metrics of a point against its reference:
- steady errors: |s - s_ref| (absolute), |h/h_ref - 1|, |P/P_ref - 1|;
- series errors: RMSE of the grouser-pitch-averaged s, h, P on the
  reference's time grid, relative to the reference's steady value (s absolute);
- cost: wall time of the wheel deck, grains, particle-steps per second.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from typing import TYPE_CHECKING

import numpy as np
import pandas as pd

from ..law import metrics

if TYPE_CHECKING:
    from ..plan.benchplan import Point

#: Sinkage "at the start of driving" is the mean h over this first part of the drive [s].
DRIVE_START_WINDOW = 0.05


def _to_target(point: Point) -> pd.DataFrame:
    """A GSL test point's series in target units; target points as they are."""
    if point.gravity == point.condition.gravity:
        return point.series
    return metrics.map_to_target(point.series, point.factors)


def errors_against(point: Point, ref: Point, n_grousers: int) -> dict:
    """Steady and series errors of ``point`` against ``ref`` (same condition)."""
    if point.status != "ok" or ref.status != "ok":
        return {}
    pitch = metrics.grouser_pitch_time(n_grousers, ref.omega)
    rows = {r["metric"]: r for r in metrics.compare_series(ref.series, _to_target(point), pitch)}
    s_ref, h_ref, p_ref = (rows[m]["steady_target"] for m in ("s", "h", "P"))
    return {
        "err_s_steady": abs(rows["s"]["steady_diff"]),
        "err_h_steady_rel": abs(rows["h"]["steady_diff"]) / abs(h_ref) if h_ref else math.nan,
        "err_P_steady_rel": abs(rows["P"]["steady_diff"]) / abs(p_ref) if p_ref else math.nan,
        "rmse_s": rows["s"]["rmse_pitch_avg"],
        "rmse_h_rel": rows["h"]["rmse_pitch_avg"] / abs(h_ref) if h_ref else math.nan,
        "rmse_P_rel": rows["P"]["rmse_pitch_avg"] / abs(p_ref) if p_ref else math.nan,
    }


def combined_error(row: dict) -> float:
    """One number to rank scenes by: the worst steady error, slip counted x10.

    A slip error of 0.03 weighs like a 30 % error in h or P, which matches
    the preset targets (slip within 0.03, h and P within 10 %).
    """
    parts = [
        10 * row.get("err_s_steady", math.nan) / 3,
        row.get("err_h_steady_rel", math.nan),
        row.get("err_P_steady_rel", math.nan),
    ]
    parts = [p for p in parts if np.isfinite(p)]
    return max(parts) if parts else math.nan


def pareto_front(costs: Iterable[float], errors: Iterable[float]) -> list[bool]:
    """True where no other point is both cheaper (or equal) and more accurate (or equal)."""
    c, e = np.asarray(list(costs), float), np.asarray(list(errors), float)
    front = []
    for i in range(len(c)):
        if not (np.isfinite(c[i]) and np.isfinite(e[i])):
            front.append(False)
            continue
        dominated = np.any((c <= c[i]) & (e <= e[i]) & ((c < c[i]) | (e < e[i])))
        front.append(not bool(dominated))
    return front


def point_row(point: Point) -> dict:
    m = point.meta
    drive = m.get("drive", {})
    walls = m.get("wall_time_s", {})
    steady = m.get("steady", {})
    return {
        "variant": point.variant.name,
        "knob": point.variant.knob,
        "condition": point.condition.name,
        "gravity": point.gravity,
        "omega": point.omega,
        "status": point.status,
        "grains": m.get("particle_count"),
        "timestep": m.get("timestep"),
        "wall_s": walls.get("wheel_deck"),
        # CPU seconds of the solver: the cost axis, since it does not depend on
        # what else the machine runs (wall time does)
        "cpu_s": m.get("solver_cpu_time_s") or walls.get("wheel_deck"),
        "settle_s": walls.get("settle"),
        "psteps_per_s_per_core": m.get("particle_steps_per_s_per_core"),
        "psteps_per_cpu_s": m.get("particle_steps_per_cpu_s"),
        "s": steady.get("s_mean"),
        "h": steady.get("h_mean"),
        "P": steady.get("P_mean"),
        "Fz_over_weight": (
            steady.get("Fz_mean", math.nan)
            / (m["inputs"]["wheel"]["mass"] * point.gravity * math.cos(math.radians(point.condition.theta_deg)))
        )
        if m
        else math.nan,
        "stopped_at_end": drive.get("stopped_at_end_of_bed"),
        "message": point.error,
    }


def score(points: list[Point], refs: dict[str, Point], n_grousers: int) -> list[dict]:
    rows = []
    for p in points:
        row = point_row(p)
        if p.condition.name in refs:
            row.update(errors_against(p, refs[p.condition.name], n_grousers))
        row["error"] = combined_error(row)
        rows.append(row)
    front = pareto_front([r["cpu_s"] if r["cpu_s"] else math.nan for r in rows], [r["error"] for r in rows])
    for r, f in zip(rows, front):
        r["pareto"] = f
    return rows


def gsl_row(key, target: Point, test: Point, ref: Point | None, n: int) -> dict:
    same = errors_against(test, target, n)  # GSL error within one fidelity
    vs_ref = errors_against(test, ref, n) if ref else {}
    target_vs_ref = errors_against(target, ref, n) if ref else {}
    return {
        "preset": key[0],
        "condition": key[1],
        "status": "ok" if test.status == target.status == "ok" else f"{target.status}/{test.status}",
        "gsl_rmse_s": same.get("rmse_s"),
        "gsl_err_s_steady": same.get("err_s_steady"),
        "gsl_rmse_h_rel": same.get("rmse_h_rel"),
        "gsl_rmse_P_rel": same.get("rmse_P_rel"),
        "prediction_vs_reference_err_s": vs_ref.get("err_s_steady"),
        "target_vs_reference_err_s": target_vs_ref.get("err_s_steady"),
        "test_wall_s": point_row(test)["wall_s"],
        "target_wall_s": point_row(target)["wall_s"],
    }


def group_stats(points: list[Point], n_grousers: int) -> dict:
    ok = [p for p in points if p.status == "ok"]
    out = {"runs": len(points), "ok": len(ok)}
    # mean pairwise RMSE between the runs' pitch-averaged slip: the floor under
    # any RMSE between two single runs (a GSL prediction against its target)
    pitch = metrics.grouser_pitch_time(n_grousers, ok[0].omega) if ok else 0.0
    out["rmse_s_between_runs"] = (
        metrics.seed_spread([p.series for p in ok], pitch)["s"]["seed_rmse_pitch_avg"] if len(ok) > 1 else math.nan
    )
    steady = {}
    for m in ("s", "h", "P"):
        steady[m] = vals = np.array([p.meta["steady"][f"{m}_mean"] for p in ok], float)
        out[f"{m}_mean"] = float(vals.mean()) if len(vals) else math.nan
        out[f"{m}_sd"] = float(vals.std(ddof=1)) if len(vals) > 1 else math.nan
    # sinkage in two parts: where the wheel stands when it starts to turn
    # (the static sinkage under its weight) and how much deeper it digs by the
    # steady window; they follow different knobs (docs/results/presets.md)
    start = np.array([p.series["h"][p.series["t"] <= DRIVE_START_WINDOW].mean() for p in ok], float)
    out["h_start_mean"] = float(start.mean()) if len(start) else math.nan
    out["h_dug_mean"] = float((steady["h"] - start).mean()) if len(start) else math.nan
    cpu = [point_row(p)["cpu_s"] for p in ok]
    out["cpu_s"] = float(np.median(cpu)) if cpu else math.nan
    out["grains"] = point_row(ok[0])["grains"] if ok else None
    return out


def spread_rows(
    replicas: dict[str, list[Point]], reference: str, seeded: list[Point], base: str, n_grousers: int
) -> list[dict]:
    """Mean and spread of each scene's replicas; errors of means against the reference's mean."""
    groups = {**replicas, f"{base} (bed seeds)": seeded}
    stats = {name: group_stats(ps, n_grousers) for name, ps in groups.items()}
    ref = stats[reference]
    rows = []
    for name, st in stats.items():
        row = {"variant": name, "status": "ok" if st["ok"] == st["runs"] else f"{st['ok']}/{st['runs']} ok", **st}
        if name != reference and st["ok"] and ref["ok"]:
            for m, rel in (("s", False), ("h", True), ("P", True)):
                diff = abs(st[f"{m}_mean"] - ref[f"{m}_mean"])
                se = math.sqrt(
                    np.nan_to_num(st[f"{m}_sd"]) ** 2 / st["ok"] + np.nan_to_num(ref[f"{m}_sd"]) ** 2 / ref["ok"]
                )
                scale = abs(ref[f"{m}_mean"]) if rel else 1.0
                row[f"err_{m}"] = diff / scale
                row[f"noise_{m}"] = 2 * se / scale
            row["cost_vs_reference"] = st["cpu_s"] / ref["cpu_s"] if ref["cpu_s"] else math.nan
        rows.append(row)
    return rows


def stability_rows(points: list[Point], n: int) -> list[dict]:
    finest = min(
        (p for p in points if p.variant.knob == "rayleigh_fraction" and p.status == "ok"),
        key=lambda p: p.variant.fidelity.rayleigh_fraction,
        default=None,
    )
    rows = []
    for p in points:
        row = point_row(p)
        row["rayleigh_fraction"] = p.variant.fidelity.rayleigh_fraction
        row["youngs_modulus"] = p.variant.fidelity.youngs_modulus
        if finest is not None and p.variant.knob == "rayleigh_fraction":
            row.update(errors_against(p, finest, n))
        rows.append(row)
    return rows
