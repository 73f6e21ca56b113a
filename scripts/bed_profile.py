"""Solid fraction of settled beds along their length (a script, not a test).

    .venv/bin/python scripts/bed_profile.py [--bins N] LABEL=BED_FOLDER[,BED_FOLDER...] ...

For each labelled group of bed folders (gslrun's bed cache entries, each with
its bed.data and bed.json): the grains' volume in N slices along x (default
16) over the slice's volume up to the bed's nominal depth, averaged over the
group's beds; then, per group, the slices around the middle of the bed
(where 2 ranks' slabs meet) against the rest. A bed poured from grains placed
on 2 ranks showed a loose band there (docs/results/grain-size.md, "Beds settled on
several ranks").
"""

import sys
from pathlib import Path

import numpy as np

from gslrun.batch import bedcache
from gslrun.run.bed import DATA, read_data_atoms


def solid_fraction(folder: Path, bins: int) -> np.ndarray:
    bed = bedcache.open_bed(folder)  # its files verified against its bed.json
    dims = bed.record["inputs"]["dims"]
    atoms = read_data_atoms(bed.read(DATA).decode(errors="replace"), source=folder / DATA)
    soil = atoms[atoms["type"] == 1]
    edges = np.linspace(0.0, dims["length"], bins + 1)
    volume, _ = np.histogram(soil["x"], edges, weights=np.pi / 6 * soil["diameter"] ** 3)
    return volume / ((dims["length"] / bins) * dims["width"] * dims["depth"])


def main(args: list[str]) -> None:
    bins = 16
    if args[:1] == ["--bins"]:
        bins, args = int(args[1]), args[2:]
    middle = [bins // 2 - 1, bins // 2] if bins % 2 == 0 else [bins // 2]
    inner = [i for i in range(1, bins - 1) if i not in middle]  # clear of the end walls too
    for group in args:
        label, folders = group.split("=", 1)
        profiles = np.array([solid_fraction(Path(f), bins) for f in folders.split(",")])
        mean = profiles.mean(axis=0)
        mid = profiles[:, middle].mean(axis=1)
        rest = profiles[:, inner].mean(axis=1)
        print(f"{label} ({len(profiles)} beds): " + " ".join(f"{v:.3f}" for v in mean))
        print(
            f"  middle slices {mean[middle].mean():.4f} against the others {mean[inner].mean():.4f}: "
            f"{100 * (mean[middle].mean() / mean[inner].mean() - 1):+.1f} %; per bed "
            + ", ".join(f"{100 * (m / r - 1):+.1f} %" for m, r in zip(mid, rest))
        )


if __name__ == "__main__":
    main(sys.argv[1:])
