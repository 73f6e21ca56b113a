"""Processor grid of a windowed wheel run on 2 ranks: across the width against along x (a benchmark, not a test).

    .venv/bin/python scripts/grid_bench.py OUT [SEEDS] [PRESET]

Per seed (default 3; preset default standard; the lunar, flat, omega = pi
run of the convergence studies): `gslrun wheel-run --ranks 2` renders the
deck with the grid gslrun chooses (gslrun/scene/decomposition.py) and runs it; the
deck is then run again twice from copies of its folder, once with the grid
line LIGGGHTS chose before (`processors * 1 1`: slabs along x) and once as
rendered, in that order, so the two grids alternate. Prints each run's wall
and solver CPU seconds, the share of the busiest rank's grains over the
mean (LIGGGHTS' Nlocal, over the chunks), the steady slip, and the medians
and ratio of the wall times.
"""

import json
import re
import shutil
import statistics
import subprocess
import sys
from pathlib import Path

from gslrun.run.engine import CpuSampler, LaunchProfile, run_deck

ROOT = Path(__file__).resolve().parent.parent
OLD_GRID = "processors * 1 1"
GRID_LINE = re.compile(r"^processors .*$", re.M)
PROFILE = LaunchProfile(ranks=2, timeout_s=3600)


def imbalance(log: str) -> float:
    """Mean over the chunks of the busiest rank's grains over the mean rank's."""
    shares = [
        float(m.group(2)) / float(m.group(1))
        for m in re.finditer(r"^Nlocal:\s+([\d.]+) ave (\d+) max", log, re.M)
        if float(m.group(1)) > 0
    ]
    return statistics.mean(shares)


def rerun(case: Path, out: Path, grid_line: str | None) -> dict:
    """Run the case's deck again in a copy of its folder, with ``grid_line`` if given."""
    if out.exists():
        shutil.rmtree(out)
    out.mkdir(parents=True)
    for name in ("wheel_drive.in", "wheel.stl", "surface.csv"):
        shutil.copy(case / name, out / name)
    deck = out / "wheel_drive.in"
    if grid_line:
        deck.write_text(GRID_LINE.sub(grid_line, deck.read_text(), count=1))
    with CpuSampler(out) as cpu:
        run = run_deck(deck, out, PROFILE)
    log = (out / "log.liggghts").read_text()
    grid = re.search(r"(\d+ by \d+ by \d+) MPI processor grid", log).group(1)
    return {"wall": run.wall_time_s, "cpu": cpu.cpu_s, "grid": grid, "busiest": imbalance(log)}


def main(out: Path, seeds: int, preset: str) -> None:
    rows = []
    for seed in range(1, seeds + 1):
        case = out / f"seed{seed}" / "rendered"
        cmd = [
            str(ROOT / ".venv/bin/gslrun"),
            "wheel-run",
            "--case",
            str(case),
            "--beds",
            str(out / "beds"),
            "--fidelity",
            preset,
            "--seed",
            str(seed),
            "--ranks",
            "2",
        ]
        summary = json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)
        meta = json.loads((case / "meta.json").read_text())
        first = {
            "wall": meta["wall_time_s"]["wheel_deck"],
            "cpu": meta["solver_cpu_time_s"],
            "grid": re.search(r"(\d+ by \d+ by \d+) MPI", (case / "log.liggghts").read_text()).group(1),
            "busiest": imbalance((case / "log.liggghts").read_text()),
        }
        along_x = rerun(case, out / f"seed{seed}" / "along-x", OLD_GRID)
        again = rerun(case, out / f"seed{seed}" / "rendered-again", None)
        slip = summary.get("steady", {}).get("s_mean")
        for label, r in (("rendered", first), ("along x", along_x), ("rendered again", again)):
            rows.append({"seed": seed, "deck": label, **r})
            print(
                f"seed {seed} {label:15s} grid {r['grid']:12s} wall {r['wall']:7.1f} s  CPU {r['cpu']:7.1f} s  "
                f"busiest rank {r['busiest']:.2f} x the mean"
                + (f"  steady slip {slip:+.3f}" if label == "rendered" and slip is not None else ""),
                flush=True,
            )
    across = [r["wall"] for r in rows if r["deck"] != "along x"]
    along = [r["wall"] for r in rows if r["deck"] == "along x"]
    cpu_across = [r["cpu"] for r in rows if r["deck"] != "along x"]
    cpu_along = [r["cpu"] for r in rows if r["deck"] == "along x"]
    print(
        f"median wall: across the width {statistics.median(across):.1f} s ({len(across)} runs), "
        f"along x {statistics.median(along):.1f} s ({len(along)}); ratio {statistics.median(along) / statistics.median(across):.2f}"
    )
    print(
        f"median solver CPU: across {statistics.median(cpu_across):.1f} s, along x {statistics.median(cpu_along):.1f} s"
    )


if __name__ == "__main__":
    args = sys.argv[1:]
    main(Path(args[0]).resolve(), int(args[1]) if len(args) > 1 else 3, args[2] if len(args) > 2 else "standard")
