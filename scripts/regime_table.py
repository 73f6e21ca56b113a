"""The wheel's regime across sensitivity studies, as CSV and a Markdown table (a script, not a test).

    .venv/bin/gslrun compare studies/regime/mass-12.yaml --output runs/regime/mass-12   # per study
    .venv/bin/python scripts/regime_table.py OUT.csv runs/regime/mass-*

Reads each study output folder's verified finished runs (gslrun.batch.results) and,
when `gslrun compare` has run, its report/steady_differences.csv. Per study
(wheel mass, material), condition and role (lunar target, Earth GSL test):
the steady slip, sinkage and power as mean and sd over the seeds, the force
balance Fz / (M g cos theta) (must be near 1: the soil carries the wheel),
how many runs reached steady state, and the GSL's steady slip, sinkage and
power differences with their 2 SE. Quoted in docs/results/paper-regime.md.
"""

from __future__ import annotations

import math
import statistics
import sys
from collections import defaultdict
from pathlib import Path

import pandas as pd

from gslrun.batch.results import finished_runs


def _sd(values: list[float]) -> float:
    return statistics.stdev(values) if len(values) > 1 else float("nan")


def runs_table(out: Path) -> pd.DataFrame:
    """One row per verified finished run of the study output folder ``out``."""
    rows = []
    for run in finished_runs(out):
        r, steady = run.spec["run"], run.meta.get("steady") or {}
        weight = r["mass"] * r["gravity"] * math.cos(math.radians(r["theta_deg"]))
        state = run.meta.get("steady_state") or {}
        rows.append(
            {
                "study": out.name,
                "material": run.meta.get("inputs", {}).get("material_name", ""),
                "role": "target" if run.label.startswith("target") else run.label.split()[0],
                "mass": r["mass"],
                "gravity": r["gravity"],
                "omega": r["omega"],
                "theta_deg": r["theta_deg"],
                "seed": r["seed"],
                "s": steady.get("s_mean"),
                "h_mm": 1e3 * steady["h_mean"] if "h_mean" in steady else None,
                "P": steady.get("P_mean"),
                "fz_over_weight": steady["Fz_mean"] / weight if "Fz_mean" in steady else None,
                "slip_steady": bool((state.get("s") or {}).get("steady", False)),
            }
        )
    return pd.DataFrame(rows)


def summary(runs: pd.DataFrame) -> pd.DataFrame:
    """Mean and sd over seeds per study, condition and role."""
    groups: dict[tuple, list[dict]] = defaultdict(list)
    for row in runs.to_dict("records"):
        groups[(row["study"], row["material"], row["role"], row["mass"], row["omega"], row["theta_deg"])].append(row)
    out = []
    for (study, material, role, mass, omega, theta), rows in sorted(groups.items()):
        entry = {
            "study": study,
            "material": material,
            "role": role,
            "mass": mass,
            "omega": omega,
            "theta_deg": theta,
            "seeds": len(rows),
        }
        for m in ("s", "h_mm", "P", "fz_over_weight"):
            values = [r[m] for r in rows if r[m] is not None]
            entry[f"{m}_mean"] = statistics.fmean(values) if values else float("nan")
            entry[f"{m}_sd"] = _sd(values)
        entry["slip_steady"] = sum(r["slip_steady"] for r in rows)
        out.append(entry)
    return pd.DataFrame(out)


def gsl_differences(out: Path) -> pd.DataFrame | None:
    path = out / "report" / "steady_differences.csv"
    if not path.is_file():
        return None
    df = pd.read_csv(path)
    df = df[df["method"] == "gsl"]
    wide = df.pivot_table(index=["omega", "theta_deg"], columns="metric", values=["steady_diff", "steady_diff_2se"])
    wide.columns = [f"gsl_{m}_{'diff' if v == 'steady_diff' else '2se'}" for v, m in wide.columns]
    wide = wide.reset_index()
    wide["study"] = out.name
    return wide


def _diff(row: dict, metric: str, scale: float = 1.0, digits: int = 3) -> str:
    """A GSL steady difference with its 2 SE, bold when beyond them."""
    d, se = row.get(f"gsl_{metric}_diff"), row.get(f"gsl_{metric}_2se")
    if d is None or pd.isna(d):
        return "-"
    text = f"{scale * d:+.{digits}f} +- {scale * se:.{digits}f}"
    return f"**{text}**" if abs(d) > se else text


def markdown(table: pd.DataFrame) -> str:
    lines = [
        "| study | omega | theta | M [kg] | seeds | lunar slip | lunar sinkage [mm] | lunar power [W] "
        "| Fz/W | steady | GSL slip diff +- 2 SE | GSL sinkage diff [mm] | GSL power diff [W] |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for row in table.to_dict("records"):
        lines.append(
            f"| {row['study']} | {row['omega'] / math.pi:g} pi | {row['theta_deg']:+g} | {row['mass']:g} "
            f"| {row['seeds']} | {row['s_mean']:.3f} +- {row['s_sd']:.3f} | {row['h_mm_mean']:+.1f} +- "
            f"{row['h_mm_sd']:.1f} | {row['P_mean']:.2f} +- {row['P_sd']:.2f} | {row['fz_over_weight_mean']:.2f} "
            f"| {row['slip_steady']}/{row['seeds']} | {_diff(row, 's')} | {_diff(row, 'h', 1e3, 1)} | {_diff(row, 'P', 1.0, 2)} |"
        )
    return "\n".join(lines)


def main(csv_out: Path, outs: list[Path]) -> None:
    runs = pd.concat([runs_table(out) for out in outs], ignore_index=True)
    table = summary(runs)
    targets = table[table["role"] == "target"].copy()
    diffs = [d for d in (gsl_differences(out) for out in outs) if d is not None]
    if diffs:
        targets = targets.merge(pd.concat(diffs), on=["study", "omega", "theta_deg"], how="left")
    table.to_csv(csv_out, index=False)
    print(markdown(targets.sort_values(["omega", "theta_deg", "mass"])))


if __name__ == "__main__":
    main(Path(sys.argv[1]), [Path(p) for p in sys.argv[2:]])
