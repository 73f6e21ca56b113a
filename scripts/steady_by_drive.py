"""How long a drive each condition needs to be steady over its seeds (a script, not a test).

    .venv/bin/python scripts/steady_by_drive.py runs/omura2025-3s-4seeds 1.5 2 2.5 3

Each run's series is cut at a fraction of its drive (DRIVE / the study's
drive, in the run's own time, so an Earth test is cut where its mapped
target time is DRIVE) and gslrun.law.steady.ensemble_steady judges slip,
sinkage and power over the seeds of each condition and kind, as `compare`
does at the full drive. A cut run is a statistically equal stand-in for a
run with the shorter drive (the same scene on a longer bed). Prints, per
condition, the verdicts at each DRIVE ("-" steady in all three, else the
failing quantities) and the shortest drive from which every longer one
listed is steady. Quoted in docs/results/steady-state.md, "The verdicts over seeds, by drive".
"""

import sys
from pathlib import Path

from steady_counts import finished_runs

from gslrun.law import steady


def load(out: Path) -> dict:
    groups: dict = {}
    for kind, omega, theta, _, series, pitch in finished_runs(out):
        groups.setdefault((omega, theta), {}).setdefault(kind, []).append((series, pitch))
    return groups


def failing(runs: list, fraction: float) -> list[str]:
    bad = []
    for metric in steady.METRICS:
        cut = []
        for series, _pitch in runs:
            t = series["t"].to_numpy(float)
            keep = t <= fraction * t[-1] + 1e-12
            cut.append((t[keep], series[metric].to_numpy(float)[keep]))
        found = steady.ensemble_steady(cut, runs[0][1], metric)
        if found.steady is False:
            bad.append(metric)
    return bad


def main(out: Path, drives: list[float]) -> None:
    groups = load(out)
    full = max(drives)
    print("| omega | theta | seeds | " + " | ".join(f"{d:g} s" for d in drives) + " | steady from |")
    print("|---|---|---|" + "---|" * len(drives) + "---|")
    for (omega, theta), kinds in sorted(groups.items()):
        cells, ok = [], []
        for d in drives:
            bad = [
                f"{kind[0].upper()}:{m}"
                for kind, runs in sorted(kinds.items(), reverse=True)
                for m in failing(runs, d / full)
            ]
            cells.append(" ".join(bad) or "-")
            ok.append(not bad)
        first = next((d for i, d in enumerate(drives) if all(ok[i:])), None)
        seeds = min(len(r) for r in kinds.values())
        print(f"| {omega} | {theta} | {seeds} | " + " | ".join(cells) + f" | {first if first else 'none'} |")
    print(
        "(T: lunar target, G: Earth test mapped by the GSL; s slip, h sinkage, P power; "
        f"cuts of runs whose drive is {full:g} s)"
    )


if __name__ == "__main__":
    main(Path(sys.argv[1]), [float(a) for a in sys.argv[2:]])
