"""Where a bed's settling steps go (a script, not a test).

    .venv/bin/python scripts/bed_steps.py BEDS [BEDS ...]

For every verified bed of the bed caches named (gslrun's bed cache folders),
read from its settle log (the thermo line at the end of each chunk: the
soil's kinetic energy): the steps of the pour (until the kinetic energy
peaks: the grains land) and of its decay, the chunk at which the kinetic
energy per grain first fell below the bed's threshold (bed.json's
`ke_threshold`), and the steps the deck ran after that because its minimum
settling time was not over. Per gravity, Young's modulus and bed length:
the median steps of each phase, and what the beds would have cost had each
ended at its first quiet chunk (grain-steps, which is what a bed's CPU
follows), as a share of what they cost. Quoted in docs/results/speed-and-cost.md.
"""

import re
import statistics
import sys
from collections import defaultdict
from pathlib import Path

from gslrun.batch import bedcache

#: a thermo line of bed_settle.j2: step atoms c_ke_soil f_ts[1] f_ts[2] f_ts[3]
THERMO = re.compile(r"^\s*(\d+)\s+(\d+)\s+(\S+)\s+\S+\s+\S+\s+\S+\s*$", re.M)
#: the chunks of the settle loop: every thermo line at a chunk's end (LIGGGHTS prints its first line again)
SETTLE_FROM = re.compile(r"^GSLRUN_INSERTED", re.M)


def phases(record: dict, log: str) -> dict | None:
    """Steps of a bed's pour, decay and minimum-time tail from its settle log."""
    n, threshold = record["n_grains"], record["ke_threshold"]
    energy: dict[int, float] = {}
    for m in THERMO.finditer(log):
        energy[int(m.group(1))] = float(m.group(3)) / max(int(m.group(2)), 1)
    start = SETTLE_FROM.search(log)
    if not energy or start is None:
        return None
    pour_end = max((int(m.group(1)) for m in THERMO.finditer(log, 0, start.start())), default=0)
    steps = sorted(energy)
    peak = max(steps, key=lambda s: energy[s])
    # chunk ends after the pour; the deck's own test: at least 2 chunks, KE per grain below the threshold
    chunk_ends = [s for s in steps if s > pour_end and s % 100 == 0]
    quiet = next((s for k, s in enumerate(chunk_ends, start=1) if k >= 2 and energy[s] < threshold), None)
    total = record["settle_steps"]
    return {
        "steps": total,
        "landed": peak,
        "first_quiet": quiet if quiet is not None else total,
        "tail": total - quiet if quiet is not None else 0,
        "grains": n,
    }


def main(caches: list[Path]) -> None:
    groups = defaultdict(list)
    for cache in caches:
        for bed in bedcache.finished_beds(cache):
            inputs = bed.record["inputs"]
            got = phases(bed.record, bed.folder.joinpath("stdout.txt").read_text(errors="replace"))
            if got is None:
                continue
            fid = inputs["fidelity"]
            key = (fid["name"], inputs["gravity"], fid["youngs_modulus"], inputs["dims"]["length"])
            groups[key].append(got)
    print(
        "| preset | g | E Pa | bed m | beds | grains | steps | KE peak (landed) at | first quiet chunk at | steps after it | cost had it ended there |"
    )
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    all_cost = all_quiet = 0.0
    for (name, g, e, length), rows in sorted(groups.items()):
        cost = sum(r["steps"] * r["grains"] for r in rows)
        quiet = sum(r["first_quiet"] * r["grains"] for r in rows)
        all_cost, all_quiet = all_cost + cost, all_quiet + quiet
        med = {k: statistics.median(r[k] for r in rows) for k in ("grains", "steps", "landed", "first_quiet", "tail")}
        print(
            f"| {name} | {g:g} | {e:.3g} | {length:g} | {len(rows)} | {med['grains']:,.0f} | {med['steps']:,.0f} | "
            f"{med['landed']:,.0f} | {med['first_quiet']:,.0f} | {med['tail']:,.0f} | {100 * quiet / cost:.0f} % |"
        )
    if all_cost:
        print(
            f"all beds: ended at their first quiet chunk, they would cost {100 * all_quiet / all_cost:.0f} % of their grain-steps"
        )


if __name__ == "__main__":
    main([Path(p) for p in sys.argv[1:]])
