"""Two studies' target runs, seed by seed: what changing the target soil alone does (a script, not a test).

    .venv/bin/python scripts/paired_targets.py runs/omura2025-fixed-cohesion runs/omura2025-light-wheel

For each condition, the steady means (gslrun.law.metrics.steady_mean) of slip,
sinkage and power of the target runs of A minus those of B, paired by seed:
the mean over the seeds and 2 SE of the paired differences. Two studies
that share their tests (omura2025-light-wheel and omura2025-fixed-cohesion do) differ
in their GSL error by exactly minus this, and a pair of target runs of one
seed starts from the same bed, so pairing removes the packing's share of
the noise. Quoted in docs/results/physical-cohesion.md.
"""

import math
import sys
from pathlib import Path

import pandas as pd
from steady_counts import finished_runs

from gslrun.law.metrics import steady_mean

METRICS = {"s": ("slip", 1.0, "{:+.3f}"), "h": ("sinkage mm", 1e3, "{:+.2f}"), "P": ("power W", 1.0, "{:+.3f}")}


def targets(out: Path) -> dict[tuple[float, float, int], dict[str, float]]:
    """(omega, theta, seed) -> steady means of each finished target run under OUT/runs."""
    return {
        (meta["inputs"]["omega"], meta["inputs"]["theta_deg"], meta["inputs"]["seed"]): {
            m: steady_mean(series, m) for m in METRICS
        }
        for kind, _, _, meta, series, _ in finished_runs(out)
        if kind == "target"
    }


def paired_differences(a: Path, b: Path) -> pd.DataFrame:
    """One row per seed pair: omega, theta and A's target minus B's, per metric."""
    ta, tb = targets(a), targets(b)
    return pd.DataFrame(
        [{"omega": k[0], "theta": k[1], **{m: ta[k][m] - tb[k][m] for m in METRICS}} for k in sorted(set(ta) & set(tb))]
    )


def mean_2se(values: pd.Series) -> tuple[float, float]:
    """The mean of paired differences and its 2 SE (nan from one pair)."""
    half = 2 * values.std(ddof=1) / math.sqrt(len(values)) if len(values) > 1 else math.nan
    return values.mean(), abs(half)


def main(a: Path, b: Path) -> None:
    pairs = paired_differences(a, b)
    print(f"{a.name} minus {b.name}, target runs paired by seed ({len(pairs)} pairs)\n")
    print("| omega | theta | seeds | " + " | ".join(f"{name} diff +- 2 SE" for name, _, _ in METRICS.values()) + " |")
    print("|---|---|---|" + "---|" * len(METRICS))
    for (omega, theta), group in pairs.groupby(["omega", "theta"]):
        cells = []
        for m, (_, scale, fmt) in METRICS.items():
            mean, half = mean_2se(scale * group[m])
            cells.append(f"{fmt.format(mean)} +- {half:.2g}")
        print(f"| {omega / math.pi:g}pi | {theta:+g} | {len(group)} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main(Path(sys.argv[1]), Path(sys.argv[2]))
