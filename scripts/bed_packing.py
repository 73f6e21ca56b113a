"""Settled beds' packing against the grains' stiffness (a script, not a test).

    .venv/bin/python scripts/bed_packing.py BED_CACHE [BED_CACHE ...]

Groups every verified bed of the caches by what shapes its packing (grain
radius, bed depth and width, gravity, E and the E the grains had, scaled with g or not) and
prints each group's solid fraction and bulk density (mean and sample sd over
its beds; the packing gslrun.law.packing measures clear of walls and surface)
beside the bed's lunar-equivalent modulus E * 1.635 / g: the grains'
stiffness against their own weight, on the axis the wheel runs collapse on
(scripts/stiffness_collapse.py). Beds of one group differ in seed and length.
"""

import statistics
import sys
from collections import defaultdict
from pathlib import Path

from gslrun.batch import bedcache

G_MOON = 1.635


def group_of(record: dict) -> tuple:
    """(grain radius, depth, width, gravity, the E the grains had, the block length of a tiled bed or None):
    what a bed's packing depends on here."""
    inputs = record["inputs"]
    fid, dims, gravity = inputs["fidelity"], inputs["dims"], inputs["gravity"]
    youngs = fid["youngs_modulus"]
    if fid.get("stiffness_scales_with_gravity"):  # E ~ g: the preset's E holds at its reference gravity
        youngs *= gravity / fid.get("stiffness_reference_gravity", 9.81)
    tiled = (record.get("tiled") or {}).get("block_length")  # a bed of copies of one block packs as the block
    return (fid["particle_radius"], dims["depth"], dims["width"], gravity, youngs, tiled)


def main(caches: list[str]) -> None:
    groups: dict[tuple, list[dict]] = defaultdict(list)
    for cache in caches:
        for bed in bedcache.finished_beds(Path(cache)):
            groups[group_of(bed.record)].append(bed.record)

    def sd(xs: list[float]) -> float:
        return statistics.stdev(xs) if len(xs) > 1 else float("nan")

    print(
        "| grain r [mm] | depth x width [m] | g [m/s2] | E acting [Pa] | lunar-equivalent E [Pa] | bed "
        "| beds (seeds) | solid fraction (sd) | bulk density [kg/m3] (sd) |"
    )
    print("|---|---|---|---|---|---|---|---|---|")
    order = sorted(groups, key=lambda g: (g[0], g[1], g[2], g[4] * G_MOON / g[3], g[3], g[5] or 0))
    for group in order:
        beds = groups[group]
        phi = [b["solid_fraction"] for b in beds]
        rho = [b["bulk_density"] for b in beds]
        seeds = sorted({b["inputs"]["seed"] for b in beds})
        e_acting = group[4]
        print(
            f"| {group[0] * 1e3:g} | {group[1]:g} x {group[2]:g} | {group[3]:g} | {e_acting:.3g} | "
            f"{e_acting * G_MOON / group[3]:.3g} | {f'{group[5]:g} m blocks' if group[5] else 'fresh'} | "
            f"{len(beds)} ({len(seeds)}) | "
            f"{statistics.mean(phi):.4f} ({sd(phi):.4f}) | {statistics.mean(rho):.0f} ({sd(rho):.0f}) |"
        )


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    main(sys.argv[1:])
