"""Which runs of a study reached steady state, and what they cost (a script, not a test).

    .venv/bin/python scripts/steady_counts.py runs/omura2025-long

For each run folder under STUDY_OUT/runs: gslrun.law.steady's verdict on slip,
sinkage and power from its series.csv, per condition and kind (target or
test), the number of runs steady in all three, and the median solver CPU
seconds of each kind (meta.json). Quoted in docs/results/steady-state.md.
"""

import statistics
import sys
from pathlib import Path

import pandas as pd

from gslrun.batch import results
from gslrun.law import steady
from gslrun.law.metrics import grouser_pitch_time


def finished_runs(out: Path):
    """(kind, omega label, theta label, meta, series, grouser pitch time) of each verified run under OUT/runs."""
    for run in results.finished_runs(out):
        kind, omega_label, theta_label = run.label.split()[:3]
        meta = run.meta
        pitch = grouser_pitch_time(meta["inputs"]["wheel"]["n_grousers"], meta["inputs"]["omega"])
        yield kind, omega_label, theta_label, meta, run.series(), pitch


def main(out: Path) -> None:
    rows = []
    for kind, omega_label, theta_label, meta, series, pitch in finished_runs(out):
        row = {"kind": kind, "omega": omega_label, "theta": theta_label, "cpu_s": meta["solver_cpu_time_s"]}
        for metric in steady.METRICS:
            row[metric] = steady.steady_state(series["t"].to_numpy(), series[metric].to_numpy(), pitch, metric).steady
        rows.append(row)
    table = pd.DataFrame(rows)
    print(table.groupby(["omega", "theta", "kind"])[list(steady.METRICS)].sum().to_string())
    every = table[list(steady.METRICS)].all(axis=1)
    print(
        f"steady in {', '.join(steady.METRICS)}: {int(every.sum())} of {len(table)} runs; "
        f"slip alone: {int(table['s'].sum())}"
    )
    for kind, group in table.groupby("kind"):
        print(f"{kind}: median solver CPU {statistics.median(group['cpu_s']):.1f} s over {len(group)} runs")


if __name__ == "__main__":
    main(Path(sys.argv[1]))
