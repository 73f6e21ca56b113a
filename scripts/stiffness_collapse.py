"""Do the lunar runs and Earth tests fall on one curve of the grains' stiffness? (issue 35 item 5; a script.)

    .venv/bin/python scripts/stiffness_collapse.py OUT.csv runs/regime/mass-10 runs/regime/mass-10-e4e7 \\
        runs/regime/mass-10-e1.6e8 runs/regime/mass-10-e-scaled

Why: with beta = gamma = 1 the GSL maps slip and sinkage one to one, and the only group of the DEM
pair that differs between the gravities is the grains' stiffness against their load, E / (rho g d).
If that mismatch is the whole of the GSL's error, every run (lunar or Earth) lies on one curve of that
group, and the rigid-grain answer is the curve's stiff end. The group is printed as the lunar-equivalent
modulus E * g_moon / g: the E a lunar run needs to be as stiff against its load as this run.

Reads each folder's verified finished runs (gslrun.batch.results); one row per (condition, role, study):
the steady slip and sinkage, mean and SD over the seeds, sorted by the lunar-equivalent modulus.
An Earth test is listed under its lunar condition (its omega divided by the GSL's sqrt(g / g_moon)).
"""

from __future__ import annotations

import math
import statistics
import sys
from collections import defaultdict
from pathlib import Path

import pandas as pd

from gslrun.batch.results import finished_runs

MOON = 9.81 / 6


def runs_table(out: Path) -> list[dict]:
    rows = []
    for run in finished_runs(out):
        r, steady = run.spec["run"], run.meta.get("steady") or {}
        if "s_mean" not in steady:
            continue
        rows.append(
            {
                "study": out.name,
                "role": "lunar" if run.label.startswith("target") else "earth",
                "mass": r["mass"],
                # the condition in lunar terms: an Earth test's omega is the GSL's sqrt(g / g_moon) faster
                "omega": r["omega"] * math.sqrt(MOON / r["gravity"]),
                "theta_deg": r["theta_deg"],
                "youngs_modulus": run.meta["youngs_modulus"],
                "lunar_equivalent_E": run.meta["youngs_modulus"] * MOON / r["gravity"],
                "s": steady["s_mean"],
                "h_mm": 1e3 * steady["h_mean"],
            }
        )
    return rows


def _sd(values: list[float]) -> float:
    return statistics.stdev(values) if len(values) > 1 else float("nan")


def collapse(rows: list[dict]) -> pd.DataFrame:
    groups: dict[tuple, list[dict]] = defaultdict(list)
    for row in rows:
        key = (
            row["mass"],
            round(row["omega"], 6),
            row["theta_deg"],
            row["role"],
            row["study"],
            round(row["lunar_equivalent_E"], -3),
        )
        groups[key].append(row)
    out = []
    for (mass, omega, theta, role, study, e_eq), members in groups.items():
        out.append(
            {
                "mass": mass,
                "omega": omega,
                "theta_deg": theta,
                "lunar_equivalent_E": e_eq,
                "role": role,
                "study": study,
                "E": members[0]["youngs_modulus"],
                "seeds": len(members),
                "s_mean": statistics.fmean(m["s"] for m in members),
                "s_sd": _sd([m["s"] for m in members]),
                "h_mm_mean": statistics.fmean(m["h_mm"] for m in members),
                "h_mm_sd": _sd([m["h_mm"] for m in members]),
            }
        )
    return pd.DataFrame(out).sort_values(["mass", "omega", "theta_deg", "lunar_equivalent_E", "role"])


def markdown(table: pd.DataFrame) -> str:
    lines = [
        "| M [kg] | condition (lunar) | lunar-equivalent E [Pa] | run | study (its E) | seeds | slip | sinkage [mm] |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for row in table.to_dict("records"):
        condition = (
            f"{'climb' if row['theta_deg'] > 0 else 'descend'} {abs(row['theta_deg']):g}, {row['omega'] / math.pi:g} pi"
        )
        lines.append(
            f"| {row['mass']:g} | {condition} | {row['lunar_equivalent_E']:.3g} | {row['role']} | {row['study']} ({row['E']:.3g}) "
            f"| {row['seeds']} | {row['s_mean']:.3f} +- {row['s_sd']:.3f} | {row['h_mm_mean']:+.1f} +- {row['h_mm_sd']:.1f} |"
        )
    return "\n".join(lines)


def main(csv_out: Path, outs: list[Path]) -> None:
    table = collapse([row for out in outs for row in runs_table(out)])
    table.to_csv(csv_out, index=False)
    print(markdown(table))


if __name__ == "__main__":
    main(Path(sys.argv[1]), [Path(p) for p in sys.argv[2:]])
