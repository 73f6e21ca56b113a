"""Pack a study's verified finished runs into one compact archive (a script, not a test).

    .venv/bin/python scripts/archive_runs.py runs/moonshot docs/results/data/moonshot-runs.tar.xz

Keeps, of each run that verifies (gslrun.batch.results), what a resume and
`gslrun compare` need: spec.json, done.json and the files done.json vouches
for (series.csv, meta.json, surface.csv). Unpack into an output folder
(`tar -xJf ARCHIVE -C OUT`) and `gslrun compare STUDY --output OUT`, or
`gslrun sweep STUDY --output OUT` to go on from the finished runs.
"""

import sys
import tarfile
from pathlib import Path

from gslrun.batch import results


def main(out: Path, archive: Path) -> None:
    count = 0
    archive.parent.mkdir(parents=True, exist_ok=True)
    with tarfile.open(archive, "w:xz") as tar:
        for run in results.finished_runs(out):
            names = {"spec.json", "done.json", *run.done["files"]}
            for name in sorted(names):
                tar.add(run.folder / name, arcname=f"runs/{run.key}/{name}")
            count += 1
        study = out / "study.yaml"
        if study.is_file():
            tar.add(study, arcname="study.yaml")
    print(f"{count} verified runs in {archive} ({archive.stat().st_size / 1e6:.2f} MB)")


if __name__ == "__main__":
    main(Path(sys.argv[1]), Path(sys.argv[2]))
