"""What one bed per seed, re-equilibrated for the other gravity, would cost (a probe, not a test).

    .venv/bin/python scripts/bed_regravitate.py BEDS OUT [SEED ...]

For each seed (default 1 2 3), the `standard` Earth bed and lunar bed of the
0.8 m bed (a 1.5 s drive at omega = pi) are taken from the bed cache BEDS
(verified); the Earth bed's restart is run under lunar gravity
(templates/probe_regravitate.j2, in OUT/seed<N>) until its kinetic energy per
grain is below the lunar bed's threshold (from the second chunk on). Prints,
per seed, the steps that took against the lunar bed's own settle (its steps
and its first quiet chunk, scripts/bed_steps.py), and the three beds' bulk
solid fraction and mean surface height, measured as gslrun/run/bed.py measures
a settled bed. The packing is the Earth bed's: whether runs on it give a
lunar bed's answers is a separate question this probe does not answer.
"""

import subprocess
import sys
from pathlib import Path

import bed_steps

from gslrun.batch import bedcache
from gslrun.law.packing import core_bulk_density
from gslrun.model.fidelity import BedDims
from gslrun.run.bed import DATA, RESTART, read_data_atoms, settle_context, surface_profile
from gslrun.scene import decks


def packing(data_text: str, dims: BedDims, radius: float, max_radius: float) -> dict:
    atoms = read_data_atoms(data_text)
    track = max(dims.width / 2 - 2 * max_radius, max_radius)
    surf = surface_profile(atoms, dims.length, track, radius)
    top = float(surf["z"].mean())
    margin = min(4 * radius, 0.25 * min(top, dims.width))
    core = core_bulk_density(atoms, (0.0, dims.length, -dims.width / 2, dims.width / 2, 0.0, top), margin=margin)
    return {"solid_fraction": core["solid_fraction"], "surface": top}


def find(cache: Path, gravity: float, seed: int):
    """The bed of the standard lunar run's scene (0.8 m long, the default wheel's bed) at ``gravity`` and ``seed``."""
    for bed in bedcache.finished_beds(cache):
        inputs = bed.record["inputs"]
        if inputs["gravity"] == gravity and inputs["seed"] == seed and bed.key == _spec(inputs, gravity).key():
            return bed
    raise SystemExit(f"no standard 0.8 m bed at g = {gravity}, seed {seed} in {cache}")


def main(cache: Path, out: Path, seeds: list[int]) -> None:
    print(
        "| seed | lunar bed: steps | its first quiet chunk | Earth bed re-equilibrated: steps | solid fraction Earth / re-equilibrated / lunar | surface mm Earth / re-eq. / lunar |"
    )
    print("|---|---|---|---|---|---|")
    for seed in seeds:
        earth, lunar = find(cache, 9.81, seed), find(cache, 1.635, seed)
        dims = BedDims(**lunar.record["inputs"]["dims"])
        fid = lunar.record["inputs"]["fidelity"]
        spec = _spec(lunar.record["inputs"], 1.635)
        ctx = settle_context(spec)
        folder = out / f"seed{seed}"
        folder.mkdir(parents=True, exist_ok=True)
        (folder / RESTART).write_bytes(earth.read(RESTART))
        context = {**ctx, "restart": RESTART, "min_chunks": 2}
        decks.render("probe_regravitate.j2", folder / "regravitate.in", context)
        with open(folder / "stdout.txt", "w") as stdout:
            subprocess.run(
                ["liggghts", "-in", "regravitate.in", "-log", "log.liggghts"], cwd=folder, stdout=stdout, check=True
            )
        text = (folder / "stdout.txt").read_text()
        chunks = int(text.split("GSLRUN_SETTLED chunks=")[1].split()[0])
        own = bed_steps.phases(lunar.record, lunar.folder.joinpath("stdout.txt").read_text(errors="replace"))
        r, rmax = fid["particle_radius"], fid["particle_radius"] * (1 + fid["polydispersity"])
        beds = [
            packing(earth.read(DATA).decode(errors="replace"), dims, r, rmax),
            packing((folder / "regravitated.data").read_text(), dims, r, rmax),
            packing(lunar.read(DATA).decode(errors="replace"), dims, r, rmax),
        ]
        print(
            f"| {seed} | {lunar.record['settle_steps']:,} | {own['first_quiet']:,} | {chunks * ctx['chunk_steps']:,} | "
            + " / ".join(f"{b['solid_fraction']:.4f}" for b in beds)
            + " | "
            + " / ".join(f"{1000 * b['surface']:.2f}" for b in beds)
            + " |",
            flush=True,
        )


def _spec(inputs: dict, gravity: float):
    """The bed of today's standard preset and shipped soil, for the default wheel's 0.8 m bed."""
    from gslrun.io import shipped
    from gslrun.model.geometry import WheelGeometry
    from gslrun.model.materials import load_material
    from gslrun.model.presets import get_fidelity
    from gslrun.run.bed import BedSpec
    from gslrun.run.wheel_run import box_top_for

    fid = get_fidelity("standard")
    material = load_material(shipped.material_path()).for_fidelity(fid).as_poured()
    dims = fid.bed_dims(WheelGeometry(), 3.141592653589793, 1.5)
    return BedSpec(material, fid, dims, box_top_for(dims.depth, WheelGeometry()), gravity, inputs["seed"])


if __name__ == "__main__":
    args = sys.argv[1:]
    main(Path(args[0]), Path(args[1]).resolve(), [int(s) for s in args[2:]] or [1, 2, 3])
