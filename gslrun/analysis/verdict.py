"""The report's verdict at a glance: does the scaling law predict the target, and how much better than the baselines?

Pure arithmetic on the tables :mod:`gslrun.analysis.compare` has already made (the
per-seed table of ``errors.csv`` and the per-condition ``steady_differences.csv``),
no I/O: :func:`scores` counts, per method and metric, the conditions whose
steady difference lies within 2 SE (``steady_diff_2se``) and within its 95 %
t interval, with the mean pitch-averaged RMSE next to the targets' own
seed-to-seed RMSE; :func:`paragraph` says it in one paragraph, naming the
conditions that did not reach steady state and the runs whose sink-in hit its
cap before the wheel settled. ``errors.md``, ``index.html`` and the console
all print the same paragraph.
"""

from __future__ import annotations

import math

import pandas as pd

from ..law.metrics import PRECISION_SE

__all__ = ["METRICS", "SCORE_COLUMNS", "method_name", "reference_method", "scores", "paragraph"]

#: The quantities judged, in the order the verdict names them.
METRICS = ("s", "h", "P")
QUANTITY = {"s": "slip", "h": "sinkage", "P": "power"}
#: How each metric's differences are printed: scale and unit (sinkage in mm, as the figures).
# why a run that began driving before its wheel settled matters (errors.md and index.html; Markdown code spans)
UNSETTLED_WHY = (
    "The sink-in reached its cap (`sink.settled: false` in meta.json; `target_settled`, `predicted_settled` "
    "in errors.csv), so their drive starts from a wheel still sinking and a test and its target may start "
    "from different states. A longer sink-in (`durations.sink`) lets them settle."
)
DISPLAY = {"s": (1.0, ""), "h": (1e3, " mm"), "P": (1.0, " W")}

HALF = f"steady_diff_{PRECISION_SE:g}se"

SCORE_COLUMNS = [
    "method",
    "metric",
    "unit",
    "conditions",
    "within_2se",
    "within_ci95",
    "judged_ci95",
    "mean_steady_diff",
    "mean_rmse_pitch_avg",
    "rmse_ratio",
    "seed_rmse_pitch_avg",
]


def method_name(method: str) -> str:
    """A method as a person reads it: "GSL", "reduced weight", "GSL (wheel scaled by 0.5)"."""
    if method == "gsl":
        return "GSL"
    if method.startswith("gsl_g"):  # study.scaled_wheel_name
        return f"GSL (wheel scaled by {method[len('gsl_g') :]})"
    return method.replace("_", " ")


def reference_method(methods) -> str | None:
    """The method the others are measured against: ``gsl``, else the first scaled-wheel GSL, else the first."""
    methods = list(methods)
    if "gsl" in methods:
        return "gsl"
    scaled = [m for m in methods if m.startswith("gsl")]
    return scaled[0] if scaled else (methods[0] if methods else None)


def _finite(value) -> bool:
    try:
        return math.isfinite(float(value))
    except (TypeError, ValueError):
        return False


def _seed_reference(table: pd.DataFrame) -> dict[str, float]:
    """Per metric: the targets' mean pairwise pitch-averaged RMSE between seeds, averaged over the conditions."""
    if table is None or table.empty or "seed_rmse_pitch_avg" not in table:
        return {}
    per_condition = table.drop_duplicates(["omega", "theta_deg", "metric"])
    found = {}
    for metric, group in per_condition.groupby("metric"):
        values = pd.to_numeric(group["seed_rmse_pitch_avg"], errors="coerce").dropna()
        if len(values):
            found[str(metric)] = float(values.mean())
    return found


def scores(steady_table: pd.DataFrame, table: pd.DataFrame | None = None) -> pd.DataFrame:
    """Per method and metric of :data:`METRICS`: how many conditions the prediction got right, and its RMSE.

    ``within_2se``: conditions whose steady difference (prediction minus
    target, mean over seeds) is at most ``steady_diff_2se`` (2 times the
    larger SE) from zero, of ``conditions`` with a finite difference;
    ``within_ci95``: at most its 95 % t half-width, of ``judged_ci95``
    (conditions with two or more seeds). ``mean_rmse_pitch_avg``: the mean
    over those conditions of the pitch-averaged RMSE; ``rmse_ratio``: it over
    the reference method's (:func:`reference_method`) on the conditions both
    have. ``seed_rmse_pitch_avg``: the same RMSE between two seeds of one
    target, averaged over the conditions (``table``, ``errors.csv``; empty
    with one seed): what a perfect prediction would score.
    """
    if steady_table is None or steady_table.empty:
        return pd.DataFrame(columns=SCORE_COLUMNS)
    seed_rmse = _seed_reference(table) if table is not None else {}
    methods = list(dict.fromkeys(steady_table["method"]))
    reference = reference_method(methods)
    rows = []
    for method in methods:
        for metric in METRICS:
            part = steady_table[(steady_table["method"] == method) & (steady_table["metric"] == metric)]
            part = part[part["steady_diff"].map(_finite)]
            if part.empty:
                continue
            diff = part["steady_diff"].astype(float).abs()
            judged = part[part["steady_diff_ci95"].map(_finite)]
            ratio = math.nan
            if reference is not None:
                ref = steady_table[(steady_table["method"] == reference) & (steady_table["metric"] == metric)]
                both = part.merge(ref, on=["omega", "theta_deg"], suffixes=("", "_ref"))
                ref_rmse = both["rmse_pitch_avg_ref"].astype(float).mean()
                if len(both) and ref_rmse > 0:
                    ratio = float(both["rmse_pitch_avg"].astype(float).mean() / ref_rmse)
            rows.append(
                {
                    "method": method,
                    "metric": metric,
                    "unit": part["unit"].iloc[0],
                    "conditions": len(part),
                    "within_2se": int((diff <= part[HALF].astype(float)).sum()),
                    "within_ci95": int((judged["steady_diff"].astype(float).abs() <= judged["steady_diff_ci95"]).sum()),
                    "judged_ci95": len(judged),
                    "mean_steady_diff": float(part["steady_diff"].astype(float).mean()),
                    "mean_rmse_pitch_avg": float(part["rmse_pitch_avg"].astype(float).mean()),
                    "rmse_ratio": ratio,
                    "seed_rmse_pitch_avg": seed_rmse.get(metric, math.nan),
                }
            )
    return pd.DataFrame(rows, columns=SCORE_COLUMNS)


def _number(value: float, metric: str, signed: bool = False) -> str:
    scale, unit = DISPLAY[metric]
    return f"{value * scale:{'+' if signed else ''}.2g}{unit}"


def _label(omega: float, theta: float) -> str:
    """A condition as the console and the seed lines name it (study.Condition.label)."""
    return f"w={omega / math.pi:.6g}pi th={theta:+.6g}"


def _not_steady(steady_table: pd.DataFrame) -> list[str]:
    """Conditions whose slip, sinkage or power did not reach steady state, with what did not.

    The condition's own verdict over its seeds where it has one (two or more
    seeds); with one seed, the runs' own verdicts.
    """
    rows = steady_table[steady_table["metric"].isin(METRICS)]
    found: dict[tuple, dict[str, list[str]]] = {}  # condition -> side (target or method) -> metrics
    for _, r in rows.iterrows():
        sides = found.setdefault((float(r["omega"]), float(r["theta_deg"])), {})
        over_seeds = r.get("target_steady_over_seeds")
        if isinstance(over_seeds, str) and over_seeds:
            target_no, prediction_no = over_seeds == "no", r.get("prediction_steady_over_seeds") == "no"
        else:
            target_no = int(r["targets_steady"]) < int(r["seeds"])
            prediction_no = int(r["predictions_steady"]) < int(r["seeds"])
        for side, no in (("target", target_no), (method_name(r["method"]), prediction_no)):
            metrics = sides.setdefault(side, [])
            if no and r["metric"] not in metrics:
                metrics.append(r["metric"])
    named = []
    for key, sides in found.items():
        what = [f"{side} {', '.join(metrics)}" for side, metrics in sides.items() if metrics]
        if what:
            named.append(f"{_label(*key)} ({'; '.join(what)})")
    return named


def _unsettled(table: pd.DataFrame | None) -> str:
    """Which runs' sink-in reached its cap before the wheel settled, by condition."""
    if table is None or table.empty or "target_settled" not in table:
        return ""

    def capped(value) -> bool:
        return value is not None and not (isinstance(value, float) and math.isnan(value)) and not bool(value)

    runs = table.drop_duplicates(["method", "omega", "theta_deg", "seed"])
    targets = runs.drop_duplicates(["omega", "theta_deg", "seed"])
    per: dict[tuple, list[int]] = {}  # condition -> [capped runs, runs judged]
    for frame, column in ((targets, "target_settled"), (runs, "predicted_settled")):
        for _, r in frame.iterrows():
            value = r[column]
            if value is None or (isinstance(value, float) and math.isnan(value)):
                continue  # no settle criterion: a fixed sink-in
            count = per.setdefault((float(r["omega"]), float(r["theta_deg"])), [0, 0])
            count[0] += capped(value)
            count[1] += 1
    capped_runs = sum(c for c, _ in per.values())
    if not capped_runs:
        return ""
    judged = sum(n for _, n in per.values())
    where = [key for key, (c, _) in per.items() if c]
    if len(where) == len(per):
        conditions = (
            "the one condition"
            if len(per) == 1
            else "both conditions"
            if len(per) == 2
            else f"all {len(per)} conditions"
        )
    else:
        conditions = ", ".join(f"{_label(*key)} ({per[key][0]} of {per[key][1]})" for key in where)
    return (
        f"Sink-in ended at its cap before the wheel met the settle criterion (docs/reference/wheel-scene.md): "
        f"{capped_runs} of {judged} runs, in {conditions}."
    )


def paragraph(steady_table: pd.DataFrame | None, table: pd.DataFrame | None = None) -> str:
    """The verdict in one paragraph (plain text, no markup); "" when there is nothing to judge."""
    if steady_table is None or steady_table.empty:
        return ""
    found = scores(steady_table, table)
    if found.empty:
        return ""
    methods = [str(m) for m in dict.fromkeys(found["method"])]
    reference = reference_method(methods) or methods[0]
    others = [m for m in methods if m != reference]
    ordered = [reference, *others]

    def row(method: str, metric: str):
        sel = found[(found["method"] == method) & (found["metric"] == metric)]
        return None if sel.empty else sel.iloc[0]

    sentences = []
    for metric in METRICS:
        parts = []
        for method in ordered:
            r = row(method, metric)
            if r is None:
                continue
            difference = _number(r["mean_steady_diff"], metric, signed=True)
            if method == reference:
                conditions = "condition" if r["conditions"] == 1 else "conditions"
                ci = f"; {r['within_ci95']}/{r['judged_ci95']} within the 95 % t interval" if r["judged_ci95"] else ""
                parts.append(
                    f"{method_name(method)} {r['within_2se']}/{r['conditions']} {conditions} "
                    f"(mean difference {difference}{ci})"
                )
            else:
                parts.append(f"{method_name(method)} {r['within_2se']}/{r['conditions']} ({difference})")
        if parts:
            sentences.append(f"Steady {QUANTITY[metric]} within {PRECISION_SE:g} SE of the target: {', '.join(parts)}.")
    first = row(reference, "s")
    if first is not None:
        rmse = [f"{method_name(reference)} {_number(first['mean_rmse_pitch_avg'], 's')}"]
        for method in others:
            r = row(method, "s")
            if r is not None and _finite(r["rmse_ratio"]):
                rmse.append(
                    f"{method_name(method)} {_number(r['mean_rmse_pitch_avg'], 's')} "
                    f"({r['rmse_ratio']:.2g}x {method_name(reference)}'s)"
                )
        line = f"Slip RMSE (pitch-averaged, mean over conditions): {', '.join(rmse)}"
        if _finite(first["seed_rmse_pitch_avg"]):
            line += f"; two seeds of one target differ by {_number(first['seed_rmse_pitch_avg'], 's')}"
        else:
            line += "; no seed-to-seed reference (one seed per condition)"
        if not others:
            line += "; no baseline in this study"
        sentences.append(line + ".")
    unsteady = _not_steady(steady_table)
    if unsteady:
        sentences.append("Not steady (95 % tests: about 1 in 20 fails by chance): " + "; ".join(unsteady) + ".")
    else:
        sentences.append("Every condition's slip, sinkage and power reached steady state.")
    unsettled = _unsettled(table)
    if unsettled:
        sentences.append(unsettled)
    return "Verdict: " + " ".join(sentences)
