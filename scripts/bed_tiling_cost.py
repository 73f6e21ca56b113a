"""What tiling beds from a 0.4 m block saves, in grain-steps (a probe, not a test).

    .venv/bin/python scripts/bed_tiling_cost.py BEDS [--settle OUT]

BEDS is a bed cache of fresh `standard` beds (read only). For the shipped
study's beds (E = 2.4e8 Pa; 2.0 m and 0.8 m long, 0.2 m wide, 0.075 m deep, at
Earth and lunar gravity) it prints, per bed, the grains and settle steps of the
untiled beds in BEDS (their bed.json, mean over the seeds found) against a bed
tiled from a 0.4 m block: the block's grains (the bed's per metre, times 0.4 m)
for the same settle steps (the block settles by the bed's own rule), then the
bed's grains for the re-settle (at least 2 chunks; and the chunks the tiled
bed of --settle took, if given), and the --dry-run estimate's figures
(gslrun.batch.estimate) for both. Grain-steps do not depend on the machine's load.

--settle OUT settles one tiled bed for real, in the cache OUT (niced by the
caller): the lunar 0.8 m bed at E = 1e7 Pa, seed 1, and prints its figures and
solid fraction beside the untiled beds of that kind in BEDS (mean, sd).
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import statistics
from pathlib import Path

from gslrun.batch import bedcache, estimate
from gslrun.io import shipped
from gslrun.model.geometry import WheelGeometry
from gslrun.model.materials import load_material
from gslrun.model.presets import get_fidelity
from gslrun.run import tiled_bed
from gslrun.run.bed import BedSpec, settle_context
from gslrun.run.engine import LaunchProfile
from gslrun.run.wheel_run import box_top_for

BLOCK = 0.4  # m: divides both bed lengths (0.8 and 2.0 m)
STUDY_E = 2.4e8  # Pa, studies/omura2025.yaml
LENGTHS = {"2.0 m": (2 * math.pi, 3.0), "0.8 m": (math.pi, 1.5)}  # (omega, drive time) that size each bed
GRAVITIES = {"Earth": 9.81, "lunar": 1.635}


def bed_spec(youngs: float, gravity: float, omega: float, drive: float, seed: int = 1, block=None) -> BedSpec:
    """The study's bed (the paper's wheel geometry, the shipped soil) at ``youngs`` and ``gravity``."""
    fid = get_fidelity("standard").with_changes(youngs_modulus=youngs, bed_block_length=block)
    material = load_material(shipped.material_path()).for_fidelity(fid).as_poured()
    wheel = WheelGeometry()
    dims = fid.bed_dims(wheel, omega, drive)
    return BedSpec(material, fid, dims, box_top_for(dims.depth, wheel), gravity, seed)


def fresh_beds(cache: Path, spec: BedSpec) -> list[dict]:
    """The records of the beds in ``cache`` that are ``spec`` at some seed (matched by key)."""
    found = []
    for bed in bedcache.finished_beds(cache):
        seed = bed.record["inputs"].get("seed")
        if isinstance(seed, int) and bed.key == dataclasses.replace(spec, seed=seed).key():
            found.append(bed.record)
    return found


def cost_table(cache: Path, resettle_chunks: int | None) -> None:
    print(f"beds of the shipped study (standard, E = {STUDY_E:g} Pa), untiled against tiled from a {BLOCK} m block")
    print(
        "| bed | seeds in BEDS | grains | settle steps | untiled grain-steps | block grains x steps | "
        "re-settle steps (2 chunks / measured) | tiled grain-steps | tiled / untiled | estimate untiled / tiled (min-max, M) |"
    )
    print("|---|---|---|---|---|---|---|---|---|---|")
    for gname, g in GRAVITIES.items():
        for lname, (omega, drive) in LENGTHS.items():
            spec = bed_spec(STUDY_E, g, omega, drive)
            tiled = dataclasses.replace(spec, fidelity=spec.fidelity.with_changes(bed_block_length=BLOCK))
            records = fresh_beds(cache, spec)
            ctx = settle_context(spec)
            est, est_t = estimate.estimate_bed(spec), estimate.estimate_bed(tiled)
            est_cell = (
                f"{est.grains * est.steps_min / 1e6:.0f}-{est.grains * est.steps_max / 1e6:.0f} / "
                f"{est_t.grain_steps_min / 1e6:.0f}-{est_t.grain_steps_max / 1e6:.0f}"
            )
            if not records:
                print(f"| {gname} {lname} | 0 | | | | | | | | {est_cell} |")
                continue
            grains = statistics.mean(r["n_grains"] for r in records)
            steps = statistics.mean(r["settle_steps"] for r in records)
            block_grains = grains * BLOCK / spec.dims.length
            chunks = [2] + ([resettle_chunks] if resettle_chunks else [])
            resettle = [c * ctx["chunk_steps"] for c in chunks]
            tiled_gs = [block_grains * steps + grains * s for s in resettle]
            print(
                f"| {gname} {lname} | {len(records)} | {grains:,.0f} | {steps:,.0f} | {grains * steps / 1e6:,.0f} M | "
                f"{block_grains:,.0f} x {steps:,.0f} | {' / '.join(f'{s:,}' for s in resettle)} | "
                f"{' / '.join(f'{t / 1e6:,.0f} M' for t in tiled_gs)} | "
                f"{' / '.join(f'{t / (grains * steps):.2f}' for t in tiled_gs)} | {est_cell} |"
            )


def settle_one(cache: Path, out: Path) -> int:
    """Settle the lunar 0.8 m tiled bed at E = 1e7 Pa, seed 1, in ``out``; print it beside the fresh ones."""
    omega, drive = LENGTHS["0.8 m"]
    spec = bed_spec(1e7, GRAVITIES["lunar"], omega, drive)
    fresh = [r["solid_fraction"] for r in fresh_beds(cache, spec)]
    tiled = dataclasses.replace(spec, fidelity=spec.fidelity.with_changes(bed_block_length=BLOCK))
    bed = bedcache.get_bed(tiled, out, LaunchProfile(ranks=1, timeout_s=6 * 3600))
    m, t = bed.meta, bed.meta["tiled"]
    print(f"tiled lunar 0.8 m bed at E = 1e7 Pa, seed 1 ({bed.folder}):")
    print(
        f"  {m['n_grains']:,} grains = {t['blocks']} x {t['block_grains']:,} - {t['dropped_at_end_walls']} dropped "
        f"(- {m['n_lost_in_settling']} lost); block settle {t['block_settle_steps']:,} steps "
        f"({t['block_settle_chunks']} chunks, quiet {t['block_settled_quiet']}); re-settle {t['resettle_steps']:,} steps "
        f"({t['resettle_chunks']} chunks, quiet {m['settled_quiet']}: KE per grain beyond {t['end_zone']:g} m of the "
        f"end walls {m['ke_per_grain_final']:.3g} J against {m['ke_threshold']:.3g} J; whole bed "
        f"{t['ke_per_grain_whole_bed']:.3g} J); {t['grain_steps'] / 1e6:,.1f} M grain-steps"
    )
    if fresh:
        sd = statistics.stdev(fresh) if len(fresh) > 1 else float("nan")
        print(
            f"  solid fraction {m['solid_fraction']:.4f}; the {len(fresh)} untiled beds of this kind in BEDS: "
            f"{statistics.mean(fresh):.4f} +- {sd:.4f} (sd), {m['solid_fraction'] - statistics.mean(fresh):+.4f} from their mean"
        )
    else:
        print(f"  solid fraction {m['solid_fraction']:.4f}; no untiled bed of this kind in BEDS")
    return int(t["resettle_chunks"])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("beds", type=Path, help="a bed cache of fresh standard beds (read only)")
    parser.add_argument("--settle", type=Path, help="settle the lunar 0.8 m tiled bed at E = 1e7 Pa in this cache")
    args = parser.parse_args()
    chunks = settle_one(args.beds, args.settle.resolve()) if args.settle else None
    cost_table(args.beds, chunks)
    print(f"re-settle: at least {tiled_bed.RESETTLE_MIN_CHUNKS} chunks, at most a fresh bed's minimum settle")


if __name__ == "__main__":
    main()
