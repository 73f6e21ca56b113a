"""Throughput, memory and MPI scaling of the paper's grain on this machine (make scaling).

    nice -n 19 .venv/bin/python scripts/mpi_scaling.py [--out runs/scaling] [--length 0.9]

One bed segment of the ``paper`` preset's grains (3.5 mm in diameter, its
stiffness and time step; ``length`` x 0.2 x 0.03 m, about 110 k grains at
0.9 m) is settled once on 2 ranks into ``OUT/beds``. The wheel deck then
runs on it for a few hundred steps (Earth gravity, flat, omega = pi) at each
rank count, the counts interleaved ``--repeats`` times so that a change of
load on the machine shows as spread. Per run it prints grains, steps,
particle-steps, solver CPU seconds (all ranks), wall seconds, particle-steps
per CPU second and per wall second, the peak resident memory of one rank and
LIGGGHTS' own memory figure, with the machine's load average. The figures
of docs/results/speed-and-cost.md and gslrun/batch/estimate.py come from this script.

On a machine where other work holds the cores, CPU seconds of 2 ranks are
inflated (an MPI rank spins while it waits for a descheduled peer) and wall
seconds say little: the script prints the load so that the figures can be
read for what they are.
"""

from __future__ import annotations

import argparse
import json
import logging
import math
import os
import re
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent

from gslrun.batch.bedcache import bed_of_run  # noqa: E402
from gslrun.model.geometry import WheelGeometry  # noqa: E402
from gslrun.model.materials import load_material  # noqa: E402
from gslrun.model.paper_scene import segment  # noqa: E402
from gslrun.model.run_spec import RunSpec  # noqa: E402
from gslrun.run.engine import LaunchProfile, PeakRssSampler  # noqa: E402
from gslrun.run.wheel_run import WheelRunSpec, run_wheel  # noqa: E402

FJS1 = ROOT / "studies" / "materials" / "fjs1.yaml"
_MEMORY = re.compile(r"Memory usage per processor = ([\d.]+) Mbytes")
_GRID = re.compile(r"(\d+ by \d+ by \d+) MPI processor grid")


def one_run(fid, out: Path, ranks: int, label: str, sink: float, drive: float) -> dict:
    run = RunSpec(
        gravity=9.81,
        theta_deg=0.0,
        omega=math.pi,
        wheel=WheelGeometry(),
        sink_time=sink,
        drive_time=drive,
        output_interval=0.001,
    )
    spec = WheelRunSpec(run, load_material(FJS1), fid)
    case = out / label
    load0 = os.getloadavg()[0]
    with PeakRssSampler(case, interval=0.5) as rss:
        profile = LaunchProfile(ranks=ranks, timeout_s=6 * 3600)
        bed, waited = bed_of_run(spec, out / "beds", profile)
        result = run_wheel(spec, case, bed, profile, bed_wall_s=waited)
    meta = result.metadata
    log_text = (case / "log.liggghts").read_text(errors="replace")
    cpu = meta["solver_cpu_time_s"]
    psteps = meta["particle_steps_per_cpu_s"] * cpu if cpu else math.nan
    memory = [float(v) for v in _MEMORY.findall(log_text)]
    grid = _GRID.search(log_text)
    return {
        "label": label,
        "ranks": ranks,
        "grains": meta["particle_count"],
        "steps": meta["sink"]["steps"] + meta["drive"]["steps"],
        "particle_steps": psteps,
        "cpu_s": cpu,
        "wall_s": meta["wall_time_s"]["wheel_deck"],
        "psteps_per_cpu_s": meta["particle_steps_per_cpu_s"],
        "psteps_per_wall_s": psteps / meta["wall_time_s"]["wheel_deck"],
        "peak_rss_mb_per_rank": max(rss.seen.values()) if rss.seen else math.nan,
        "liggghts_memory_mb_per_rank": max(memory) if memory else math.nan,
        "grid": grid.group(1) if grid else None,
        "load_before": load0,
        "load_after": os.getloadavg()[0],
        "bed_settle_wall_s": meta["bed"]["settle_wall_time_s"],
        "bed_dims": meta["bed"]["dims"],
    }


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=ROOT / "runs" / "scaling")
    parser.add_argument("--length", type=float, default=0.9, help="bed length, m (0.9: about 110 k grains)")
    parser.add_argument("--ranks", type=int, nargs="+", default=[1, 2])
    parser.add_argument("--repeats", type=int, default=2)
    parser.add_argument("--sink", type=float, default=0.005, help="sink-in time, s (322 steps)")
    parser.add_argument("--drive", type=float, default=0.01, help="driving time, s (644 steps)")
    args = parser.parse_args(argv)
    logging.basicConfig(level=logging.INFO, format="%(message)s")
    # settled quickly (a shallow bed): the figures are about the solver's speed, not the soil
    fid = segment(args.length, 0.03, settle_time=0.1).with_changes(settle_ke_per_grain=1e-3)
    args.out.mkdir(parents=True, exist_ok=True)
    print(
        f"# {time.strftime('%Y-%m-%d %H:%M %Z')}, {os.cpu_count()} cores, load {os.getloadavg()}; "
        f"command: nice -n 19 .venv/bin/python scripts/mpi_scaling.py {' '.join(argv or sys.argv[1:])}",
        flush=True,
    )
    # the bed first, on the most ranks (its settling is not part of the figures)
    rows = [one_run(fid, args.out, max(args.ranks), "warmup", args.sink, args.drive)]
    for repeat in range(args.repeats):
        for ranks in args.ranks:
            rows.append(one_run(fid, args.out, ranks, f"r{ranks}-{repeat}", args.sink, args.drive))
            print(json.dumps(rows[-1]), flush=True)
    (args.out / "scaling.json").write_text(json.dumps(rows, indent=1))
    cols = (
        "label",
        "ranks",
        "grains",
        "steps",
        "cpu_s",
        "wall_s",
        "psteps_per_cpu_s",
        "psteps_per_wall_s",
        "peak_rss_mb_per_rank",
        "liggghts_memory_mb_per_rank",
        "grid",
        "load_before",
        "load_after",
    )
    print("| " + " | ".join(cols) + " |\n|" + "---|" * len(cols))
    for r in rows:
        print("| " + " | ".join(f"{r[c]:.4g}" if isinstance(r[c], float) else str(r[c]) for c in cols) + " |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
