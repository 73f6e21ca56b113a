"""What a particle-step costs, piece by piece (a benchmark, not a test).

    .venv/bin/python scripts/step_cost.py OUT [--callgrind] [--repeats N] [--sink S] [--drive D] [VARIANT ...]

One `standard` lunar run (flat, omega = pi, the shipped FJS-1, seed 1, on
the 0.8 m bed of a 1.5 s drive, its far field parked) is rendered from
templates/wheel_drive.j2 with a short sink-in and drive (defaults 0.01 s
and 0.03 s: a few hundred steps on the settled bed); each VARIANT (default:
all of VARIANTS) changes one thing in the deck's context: the contact model
(as contact_model.j2 writes it), the neighbour skin, or the probe-only
settings of templates/probe_step_cost.j2 (neighbour check interval,
`atom_modify sort`), spliced in after the deck's neigh_modify line. Every
variant starts from the same settled bed, written again from its data file
for the variant's contact model (templates/probe_bed_convert.j2: a restart
keeps contact histories whose size depends on the model).

Without --callgrind each variant runs natively N times (default 4),
interleaved (variant a, b, c, then a, b, c again), and the script prints the
solver's user+system CPU seconds (median) and LIGGGHTS' own timing breakdown
(Pair, Neigh, Comm, Outpt, Other: seconds summed over the deck's runs). With
--callgrind each variant runs once under `valgrind --tool=callgrind`, which
counts instructions (Ir): the same count for the same deck whatever else
the machine runs; the script prints the total, the instructions per
particle-step of the deck's runs, and the inclusive share of LIGGGHTS'
functions (the pair style, neighbour builds, the fixes by hook, output).
The bed is taken from OUT/beds (settled there if missing).
Quoted in docs/results/presets.md, "What a particle-step costs".
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import os
import re
import resource
import shutil
import statistics
import subprocess
import sys
from pathlib import Path

from gslrun.batch.bedcache import get_bed
from gslrun.io import shipped
from gslrun.model.geometry import WheelGeometry
from gslrun.model.materials import load_material
from gslrun.model.presets import get_fidelity
from gslrun.model.run_spec import RunSpec
from gslrun.run.wheel_run import DECK, RESTART, STL, WheelRunSpec, bed_spec_for, write_inputs
from gslrun.scene import decks

#: name: (context changes for the contact model, fidelity changes, probe settings)
VARIANTS: dict[str, dict] = {
    "shipped (hertz+sjkr+epsd2)": {},
    "hertz": {"contact": {"use_cohesion": False, "rolling_model": "none"}},
    "hertz+sjkr": {"contact": {"rolling_model": "none"}},
    "hertz+epsd2": {"contact": {"use_cohesion": False}},
    "hertz+cdt": {"contact": {"use_cohesion": False, "rolling_model": "cdt"}},
    "hertz+sjkr+cdt": {"contact": {"rolling_model": "cdt"}},
    "skin 0.2 r": {"fidelity": {"skin_factor": 0.2}},
    "skin 0.8 r": {"fidelity": {"skin_factor": 0.8}},
    "neigh check every 5": {"probe": {"neigh_every": 5, "neigh_check": True}},
    "sort off": {"probe": {"sort_every": 0, "sort_bin": 0.0}},
    "sort every 100": {"probe": {"sort_every": 100, "sort_bin": 0.0}},
}
PROBE_DEFAULTS = {"neigh_every": None, "neigh_check": True, "sort_every": None, "sort_bin": 0.0}
NEIGH_LINE = re.compile(r"^neigh_modify .*$", re.M)
LOOP = re.compile(r"^Loop time of \S+ on \d+ procs for (\d+) steps with (\d+) atoms", re.M)
BREAKDOWN = re.compile(r"^(Pair|Neigh|Comm|Outpt|Modify|Other)\s+time \(%\) = (\S+)", re.M)
#: LIGGGHTS' functions whose inclusive instructions the callgrind table shows, by label
FUNCTIONS = {
    "Verlet::run (the steps)": r"LAMMPS_NS::Verlet::run\(int\)",
    "Verlet::setup (each run's start)": r"LAMMPS_NS::Verlet::setup\(\)",
    "pair style (Pair)": r"LAMMPS_NS::PairGran::compute\(int, int\)",
    "neighbour builds (Neigh)": r"LAMMPS_NS::Neighbor::build\(int\)",
    "neighbour decide": r"LAMMPS_NS::Neighbor::decide\(\)",
    "fixes: initial_integrate": r"LAMMPS_NS::Modify::initial_integrate\(int\)",
    "fixes: post_integrate": r"LAMMPS_NS::Modify::post_integrate\(\)",
    "fixes: pre_force": r"LAMMPS_NS::Modify::pre_force\(int\)",
    "fixes: post_force": r"LAMMPS_NS::Modify::post_force\(int\)",
    "fixes: final_integrate": r"LAMMPS_NS::Modify::final_integrate\(\)",
    "fixes: end_of_step": r"LAMMPS_NS::Modify::end_of_step\(\)",
    "force_clear": r"LAMMPS_NS::Verlet::force_clear\(\)",
    "comm (forward/exchange/borders)": r"LAMMPS_NS::Comm\w*::(forward_comm|exchange|borders|reverse_comm)\w*\(",
    "atom sort": r"LAMMPS_NS::Atom::sort\(\)",
    "output (thermo)": r"LAMMPS_NS::Output::write\(\w*",
    "read_restart": r"LAMMPS_NS::ReadRestart::command\(",
    "read_dump": r"LAMMPS_NS::ReadDump::command\(",
    "write_dump": r"LAMMPS_NS::WriteDump::command\(",
}


def probe_spec(sink: float, drive: float) -> WheelRunSpec:
    fid = get_fidelity("standard")
    run = RunSpec(
        gravity=1.635,
        theta_deg=0.0,
        omega=3.141592653589793,
        wheel=WheelGeometry(),
        sink_time=sink,
        drive_time=drive,
        output_interval=fid.output_interval,
        seed=1,
    )
    soil = load_material(shipped.material_path()).for_fidelity(fid)
    # the bed of the 1.5 s drive (0.8 m), as the studies' lunar runs at omega = pi use
    return WheelRunSpec(run, soil, fid, bed_length=0.8)


def render_variant(base: Path, written, spec: WheelRunSpec, name: str, out: Path) -> Path:
    """The base case's deck with one variant's changes, in its own folder beside the base's inputs."""
    change = VARIANTS[name]
    ctx = dict(written.ctx)
    ctx["contact"] = {**ctx["contact"], **change.get("contact", {})}
    if "fidelity" in change:
        ctx["skin"] = dataclasses.replace(spec.fidelity, **change["fidelity"]).skin
    out.mkdir(parents=True, exist_ok=True)
    text = decks.render_text("wheel_drive.j2", ctx)
    probe = decks.render_text("probe_step_cost.j2", {**PROBE_DEFAULTS, **change.get("probe", {})})
    line = NEIGH_LINE.search(text)
    text = text[: line.end()] + "\n" + probe + text[line.end() :]
    (out / DECK).write_text(text)
    for name_ in (STL, "surface.csv"):
        shutil.copy(base / name_, out / name_)
    restart = out / RESTART
    restart.unlink(missing_ok=True)
    restart.symlink_to(converted_bed(written.bed.data, base.parent, ctx))
    return out / DECK


def converted_bed(data: Path, out: Path, ctx: dict) -> Path:
    """The bed of ``data`` written again from its data file with ``ctx``'s contact model
    (templates/probe_bed_convert.j2): every variant starts from the same state, without contact history."""
    contact = ctx["contact"]
    name = f"{'sjkr' if contact['use_cohesion'] else 'nocoh'}-{contact['rolling_model']}"
    folder = out / "beds-converted" / name
    restart = folder / "bed.restart"
    if not restart.is_file():
        folder.mkdir(parents=True, exist_ok=True)
        shutil.copy(data, folder / "bed.data")
        context = {
            "data": "bed.data",
            "restart": "bed.restart",
            "skin": ctx["skin"],
            "dt": ctx["dt"],
            "contact": contact,
        }
        decks.render("probe_bed_convert.j2", folder / "convert.in", context)
        with open(folder / "stdout.txt", "w") as stdout:
            subprocess.run(
                ["liggghts", "-in", "convert.in", "-log", "log.liggghts"], cwd=folder, stdout=stdout, check=True
            )
    return restart


def run_native(deck: Path) -> float:
    """Run the deck; the solver's user + system CPU seconds."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    with open(deck.parent / "stdout.txt", "w") as stdout:
        subprocess.run(["liggghts", "-in", DECK, "-log", "log.liggghts"], cwd=deck.parent, stdout=stdout, check=True)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def run_callgrind(deck: Path) -> Path:
    out = deck.parent / "callgrind.out"
    cmd = ["valgrind", "--tool=callgrind", f"--callgrind-out-file={out.name}", "liggghts", "-in", DECK]
    cmd += ["-log", "log.liggghts"]
    with open(deck.parent / "stdout.txt", "w") as stdout:
        subprocess.run(cmd, cwd=deck.parent, stdout=stdout, stderr=subprocess.STDOUT, check=True)
    return out


def breakdown(log: str) -> dict:
    """LIGGGHTS' timing breakdown summed over every run of the log, and its particle-steps."""
    sums: dict[str, float] = {}
    for part, seconds in BREAKDOWN.findall(log):
        sums[part] = sums.get(part, 0.0) + float(seconds)
    sums["particle_steps"] = sum(int(n) * int(a) for n, a in LOOP.findall(log))
    sums["steps"] = sum(int(n) for n, _ in LOOP.findall(log))
    return sums


def annotate(out: Path) -> tuple[int, dict[str, int], list[tuple[int, str]]]:
    """Total Ir, the inclusive Ir of FUNCTIONS, and the top functions by their own (exclusive) Ir."""

    def lines(inclusive: bool) -> list[tuple[int, str]]:
        text = subprocess.run(
            ["callgrind_annotate", f"--inclusive={'yes' if inclusive else 'no'}", "--threshold=100", str(out)],
            capture_output=True,
            text=True,
            check=True,
        ).stdout
        rows = []
        for m in re.finditer(r"^\s*([\d,]+)\s+(?:\([^)]*\)\s+)?(\S.*)$", text, re.M):
            rows.append((int(m.group(1).replace(",", "")), m.group(2)))
        return rows

    total = int(re.search(r"^summary:\s+(\d+)", out.read_text(errors="replace"), re.M).group(1))
    inclusive = lines(True)
    found = {}
    for label, pattern in FUNCTIONS.items():
        rx = re.compile(pattern)
        found[label] = sum(ir for ir, fn in inclusive if rx.search(fn))
    return total, found, lines(False)[:15]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out", type=Path)
    parser.add_argument("variants", nargs="*", default=list(VARIANTS))
    parser.add_argument("--callgrind", action="store_true")
    parser.add_argument("--repeats", type=int, default=4)
    parser.add_argument("--sink", type=float, default=0.01)
    parser.add_argument("--drive", type=float, default=0.03)
    args = parser.parse_intermixed_args()
    unknown = [v for v in args.variants if v not in VARIANTS]
    if unknown:
        sys.exit(f"unknown variant(s) {unknown}; choose from {list(VARIANTS)}")
    out = args.out.resolve()
    spec = probe_spec(args.sink, args.drive)
    bed = get_bed(bed_spec_for(spec), out / "beds")
    base = out / "base"
    base.mkdir(parents=True, exist_ok=True)
    written = write_inputs(spec, base, bed)
    print(f"bed {bed.spec_key}: {bed.n_grains} grains; sink {args.sink} s, drive {args.drive} s", flush=True)
    results: dict[str, list[dict]] = {v: [] for v in args.variants}
    rounds = 1 if args.callgrind else args.repeats
    for k in range(rounds):
        for name in args.variants:
            folder = out / ("callgrind" if args.callgrind else f"native-{k}") / re.sub(r"[^\w.+-]+", "_", name)
            deck = render_variant(base, written, spec, name, folder)
            row: dict = {}
            if args.callgrind:
                total, found, top = annotate(run_callgrind(deck))
                row.update(total_ir=total, functions=found, top=top)
            else:
                row["cpu_s"] = run_native(deck)
            row.update(breakdown((folder / "log.liggghts").read_text(errors="replace")))
            results[name].append(row)
            (folder / "probe.json").write_text(json.dumps({"variant": name, **row}, indent=1))
            line = f"{name:28s} particle-steps {row['particle_steps']:>10,d}"
            if args.callgrind:
                line += (
                    f"  Ir {row['total_ir']:>16,d}  per particle-step {row['total_ir'] / row['particle_steps']:8.0f}"
                )
            else:
                line += f"  CPU {row['cpu_s']:7.2f} s"
            print(line, flush=True)
    print()
    report(results, args.callgrind)


def report(results: dict[str, list[dict]], callgrind: bool) -> None:
    base = next(iter(results.values()))
    if callgrind:
        ref = base[0]["total_ir"]
        print(
            "| variant | Ir (total) | vs first | Ir per particle-step (whole deck) | Ir in Verlet::run per particle-step |"
        )
        print("|---|---|---|---|---|")
        for name, (row,) in results.items():
            steps = row["functions"]["Verlet::run (the steps)"]
            print(
                f"| {name} | {row['total_ir'] / 1e9:.2f} G | {row['total_ir'] / ref:.3f} | "
                f"{row['total_ir'] / row['particle_steps']:.0f} | {steps / row['particle_steps']:.0f} |"
            )
        for name, (row,) in results.items():
            print(f"\n{name}: inclusive shares of the total")
            for label, ir in row["functions"].items():
                print(f"  {label:36s} {100 * ir / row['total_ir']:6.1f} %")
            print("  top functions by their own instructions:")
            for ir, fn in row["top"]:
                print(f"    {100 * ir / row['total_ir']:5.1f} %  {fn[:150]}")
        return
    ref = statistics.median(r["cpu_s"] for r in base)
    print("| variant | CPU s (median) | runs | vs first | Pair s | Neigh s | Comm s | Other s |")
    print("|---|---|---|---|---|---|---|---|")
    for name, rows in results.items():
        runs = ", ".join(f"{r['cpu_s']:.2f}" for r in rows)
        med = {p: statistics.median(r.get(p, 0.0) for r in rows) for p in ("cpu_s", "Pair", "Neigh", "Comm", "Other")}
        print(
            f"| {name} | {med['cpu_s']:.2f} ({runs}) | {len(rows)} | "
            f"{med['cpu_s'] / ref:.3f} | {med['Pair']:.2f} | {med['Neigh']:.2f} | {med['Comm']:.3f} | {med['Other']:.2f} |"
        )


if __name__ == "__main__":
    os.environ.setdefault("OMP_NUM_THREADS", "1")
    main()
