"""Where a sweep's time went (a script, not a test).

    .venv/bin/python scripts/sweep_cost.py runs/moonshot-quiet runs/beds-moonshot

For the run folders under STUDY_OUT/runs: solver CPU seconds (meta.json)
summed and as medians per kind (target or test) and omega, and the median
throughput in particle-steps per CPU second, which says how fast the machine
was while they ran (the same deck ran 2x slower on some days: docs/results/speed-and-cost.md).
For the beds in BEDS (the sweep's bed cache) built for this study's runs:
settling wall seconds per gravity and bed length (each bed settles on one core).
Quoted in docs/results/gsl-accuracy.md.
"""

import statistics
import sys
from collections import defaultdict
from pathlib import Path

from gslrun.batch import bedcache, results


def main(out: Path, beds: Path) -> None:
    cpu = defaultdict(list)
    throughput = []
    bed_keys = set()
    for run in results.finished_runs(out):
        meta = run.meta
        kind, omega_label = run.label.split()[:2]
        cpu[(kind, omega_label)].append(meta["solver_cpu_time_s"])
        throughput.append(meta["particle_steps_per_cpu_s"])
        bed_keys.add(meta.get("bed", {}).get("key"))
    total = sum(sum(v) for v in cpu.values())
    print(f"wheel decks: {sum(len(v) for v in cpu.values())} runs, {total:.0f} CPU s")
    for (kind, omega_label), values in sorted(cpu.items()):
        print(
            f"  {kind:<7} {omega_label:<8} n={len(values):3d}  median {statistics.median(values):6.1f} s"
            f"  sum {sum(values):7.0f} s"
        )
    if throughput:
        print(f"  median throughput {statistics.median(throughput):.3g} particle-steps per CPU s")
    settle = defaultdict(list)
    for found in bedcache.finished_beds(beds):
        bed = found.record
        if bed_keys - {None} and bed["key"] not in bed_keys:
            continue
        settle[(bed["inputs"]["gravity"], bed["inputs"]["dims"]["length"])].append(bed["settle_wall_time_s"])
    bed_total = sum(sum(v) for v in settle.values())
    print(
        f"beds: {sum(len(v) for v in settle.values())} settled, {bed_total:.0f} s of wall (one core each; more when the cores were shared)"
    )
    for (gravity, length), values in sorted(settle.items()):
        print(
            f"  g={gravity:<6g} L={length:<5g} m  n={len(values):3d}  median {statistics.median(values):6.1f} s"
            f"  sum {sum(values):7.0f} s"
        )
    print(f"total: {total + bed_total:.0f} core-s = {(total + bed_total) / 120:.1f} min on 2 cores")


if __name__ == "__main__":
    main(Path(sys.argv[1]), Path(sys.argv[2]))
