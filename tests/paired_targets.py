"""Two studies' target runs, seed by seed: what changing the target soil alone does (a script, not a test).

    .venv/bin/python tests/paired_targets.py runs/omura2025-fixed-cohesion runs/omura2025

For each condition, the steady means (gslrun.metrics.steady_mean) of slip,
sinkage and power of the target runs of A minus those of B, paired by seed:
the mean over the seeds and 2 SE of the paired differences. Two studies
that share their tests (omura2025 and omura2025-fixed-cohesion do) differ
in their GSL error by exactly minus this, and a pair of target runs of one
seed starts from the same bed, so pairing removes the packing's share of
the noise. Quoted in docs/study-omura2025.md.
"""
import json
import math
import sys
from pathlib import Path

import pandas as pd

from gslrun.metrics import steady_mean

METRICS = {"s": ("slip", 1.0, "{:+.3f}"), "h": ("sinkage mm", 1e3, "{:+.2f}"), "P": ("power W", 1.0, "{:+.3f}")}


def targets(out: Path) -> dict[tuple[str, str, str], dict[str, float]]:
    """(omega, theta, seed) labels -> steady means of each finished target run under OUT/runs."""
    found = {}
    for folder in sorted((out / "runs").iterdir()):
        try:
            label = json.loads((folder / "spec.json").read_text())["label"]
            json.loads((folder / "done.json").read_text())
            series = pd.read_csv(folder / "series.csv")
        except (OSError, ValueError, KeyError):
            continue
        kind, omega, theta, seed = label.split()[:4]
        if kind == "target":
            found[(omega, theta, seed)] = {m: steady_mean(series, m) for m in METRICS}
    return found


def main(a: Path, b: Path) -> None:
    ta, tb = targets(a), targets(b)
    pairs = pd.DataFrame([{"omega": k[0], "theta": k[1], "seed": k[2],
                           **{m: ta[k][m] - tb[k][m] for m in METRICS}} for k in sorted(set(ta) & set(tb))])
    print(f"{a.name} minus {b.name}, target runs paired by seed ({len(pairs)} pairs)\n")
    print("| omega | theta | seeds | " + " | ".join(f"{name} diff +- 2 SE" for name, _, _ in METRICS.values()) + " |")
    print("|---|---|---|" + "---|" * len(METRICS))
    order = pairs.assign(w=pairs["omega"].str.extract(r"([\d.]+)", expand=False).astype(float),
                         th=pairs["theta"].str.removeprefix("th=").astype(float)).sort_values(["w", "th"])
    for (omega, theta), group in order.groupby(["omega", "theta"], sort=False):
        cells = []
        for m, (_, scale, fmt) in METRICS.items():
            values = scale * group[m]
            half = 2 * values.std(ddof=1) / math.sqrt(len(values)) if len(values) > 1 else math.nan
            cells.append(f"{fmt.format(values.mean())} +- {abs(half):.2g}")
        print(f"| {omega.removeprefix('w=')} | {theta.removeprefix('th=')} | {len(group)} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main(Path(sys.argv[1]), Path(sys.argv[2]))
