"""Two studies' runs of the same labels, side by side (a script, not a test).

    .venv/bin/python scripts/paired_runs.py BEFORE_OUT AFTER_OUT [--seeds N]

For every run label (kind, omega, slope, seed) finished in both output
folders (read through gslrun.batch.results, verified): the steady slip, sinkage
and power of each, per condition and kind the mean of each over the shared
seeds (at most N, default all) and its 2 SE, the mean of the paired
differences (after - before) with its 2 SE, and the seed-to-seed sd of
each; and per condition the steady GSL slip difference (target - test,
per seed) the same way. Written for a change to how beds are made: the
same seeds' beds poured alike and settled by another rule
(docs/results/speed-and-cost.md, "Where a bed's steps go").
"""

import argparse
import math
import statistics
from collections import defaultdict
from pathlib import Path

from gslrun.batch import results

METRICS = (
    ("s_mean", "slip", 1.0, "{:+.3f}"),
    ("h_mean", "sinkage mm", 1000.0, "{:.2f}"),
    ("P_mean", "power W", 1.0, "{:.3f}"),
)


def steady_by_label(out: Path) -> dict[tuple, dict]:
    found = {}
    for run in results.finished_runs(out):
        kind, omega, theta, seed = run.label.split()[:4]
        found[(kind, omega, theta, int(seed[1:]))] = run.meta["steady"]
    return found


def two_se(values: list[float]) -> float:
    return 2 * statistics.stdev(values) / math.sqrt(len(values)) if len(values) > 1 else float("nan")


def line(label: str, before: list[float], after: list[float], fmt: str) -> str:
    diffs = [a - b for a, b in zip(after, before)]
    cells = [
        f"{fmt.format(statistics.mean(before))} +- {two_se(before):.3g}",
        f"{fmt.format(statistics.mean(after))} +- {two_se(after):.3g}",
        f"{statistics.mean(diffs):+.3g} +- {two_se(diffs):.3g}",
        f"{statistics.stdev(before):.3g} / {statistics.stdev(after):.3g}",
    ]
    return f"| {label} | {len(diffs)} | " + " | ".join(cells) + " |"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("before", type=Path)
    parser.add_argument("after", type=Path)
    parser.add_argument("--seeds", type=int, default=None)
    args = parser.parse_args()
    before, after = steady_by_label(args.before), steady_by_label(args.after)
    shared = sorted(set(before) & set(after))
    groups: dict[tuple, list[int]] = defaultdict(list)
    for kind, omega, theta, seed in shared:
        groups[(kind, omega, theta)].append(seed)
    print(
        "| condition, value | seeds | before (mean +- 2 SE) | after | after - before, paired | sd over seeds, before / after |"
    )
    print("|---|---|---|---|---|---|")
    conditions = sorted({(omega, theta) for _, omega, theta in groups})
    for omega, theta in conditions:
        for kind in ("target", "gsl"):
            seeds = sorted(groups.get((kind, omega, theta), []))[: args.seeds]
            if len(seeds) < 2:
                continue
            for key, name, scale, fmt in METRICS:
                b = [scale * before[(kind, omega, theta, s)][key] for s in seeds]
                a = [scale * after[(kind, omega, theta, s)][key] for s in seeds]
                print(line(f"{kind} {omega} {theta}, {name}", b, a, fmt))
        seeds = sorted(set(groups.get(("target", omega, theta), [])) & set(groups.get(("gsl", omega, theta), [])))
        seeds = seeds[: args.seeds]
        if len(seeds) >= 2:
            b = [
                before[("target", omega, theta, s)]["s_mean"] - before[("gsl", omega, theta, s)]["s_mean"]
                for s in seeds
            ]
            a = [
                after[("target", omega, theta, s)]["s_mean"] - after[("gsl", omega, theta, s)]["s_mean"] for s in seeds
            ]
            print(line(f"{omega} {theta}, GSL slip difference", b, a, "{:+.3f}"))


if __name__ == "__main__":
    main()
