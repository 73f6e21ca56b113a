"""The slip transient of each finished run, averaged over a grouser pitch (issue 35; a script, not a test).

    .venv/bin/python scripts/slip_transient.py runs/regime/mass-10-e1.6e8

Quoted in docs/results/paper-regime.md. Reads the study output folder's verified finished runs
(gslrun.batch.results) and prints, per run, the pitch-averaged slip at fixed times after the drive
starts, both in the run's own time and, for an Earth test, in the lunar run's time (the GSL's
time scale: t_lunar = t * sqrt(g / g_moon)), so that a lunar run and its Earth test can be read
at the same scaled time.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np

from gslrun.batch.results import finished_runs
from gslrun.law.metrics import grouser_pitch_time, pitch_average

MOON = 9.81 / 6
#: Times after the start of the drive, in the lunar run's time [s].
LUNAR_TIMES = (0.1, 0.25, 0.5, 1.0, 1.5, 2.0, 2.9, 5.9)


def main(folder: Path) -> None:
    header = "run".ljust(28) + "".join(f"{t:>7g}s" for t in LUNAR_TIMES) + "   (pitch-averaged slip at lunar-time t)"
    print(header)
    for run in sorted(finished_runs(folder), key=lambda r: r.label):
        spec = run.spec["run"]
        series = run.series()
        start = run.meta["sink"]["end_time"]
        drive = series[series["t"] > start]
        window = grouser_pitch_time(spec["n_grousers"], spec["omega"])
        slip = pitch_average(drive, window, columns=("s",))["s"].to_numpy()
        t = drive["t"].to_numpy() - start
        to_lunar = math.sqrt(spec["gravity"] / MOON)
        cells = []
        for lunar_t in LUNAR_TIMES:
            own_t = lunar_t / to_lunar
            if own_t > t[-1]:
                cells.append("".rjust(8))
                continue
            value = slip[min(int(np.searchsorted(t, own_t)), len(slip) - 1)]
            cells.append(f"{value:8.2f}")
        print(run.label.ljust(28) + "".join(cells))


if __name__ == "__main__":
    main(Path(sys.argv[1]))
