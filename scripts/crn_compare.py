"""Common random numbers, measured: two arms of one study, beds apart and shared (a script, not a test).

    .venv/bin/python scripts/crn_compare.py runs/shared-packing-off runs/shared-packing-on

Each arm's folder must hold `gslrun compare`'s report/steady_differences.csv.
Prints, per condition and metric (GSL method): the steady difference
(prediction minus target) of each arm with 2 SE across seeds, and the
ratio of the arms' seed-to-seed standard deviations (on / off; below 1:
sharing the packing narrows the spread). Then the same pooled over the
conditions (the mean-centred differences of every condition together), the
beds (bulk density and surface of the Earth tests' beds), the pairs' state
when the drive starts (each run's axle height above its own bed surface),
and the cost of the Earth side (bed settle and wheel deck wall seconds).

The on arm needs the option `beds: {shared_packing: true}`, removed after
commit 9ead953 (it did not narrow the spread; docs/results/shared-packing.md, "Common
random numbers"): to make that arm again, `git checkout 9ead953` first. The
off arm is studies/benchmarks/shared-packing-off.yaml, still run as it is;
folders of either arm made before the removal compare as they are.
"""

import math
import sys
from pathlib import Path

import numpy as np
import pandas as pd

from gslrun.batch import bedcache, results
from gslrun.store.integrity import DamagedFile

METRICS = {"s": ("slip", 1.0, "{:+.3f}"), "h": ("sinkage mm", 1e3, "{:+.2f}"), "P": ("power W", 1.0, "{:+.3f}")}


def _runs(out: Path) -> list[dict]:
    rows = []
    for run in results.finished_runs(out):
        meta = run.meta
        inputs = meta["inputs"]
        try:
            bed = bedcache.open_bed(Path(meta["bed"]["folder"])).record
        except DamagedFile:  # the bed is gone or changed since: its figures are not known
            bed = {}
        radius = inputs["wheel"]["diameter"] / 2
        rows.append(
            {
                "gravity": inputs["gravity"],
                "omega": inputs["omega"],
                "theta_deg": inputs["theta_deg"],
                "seed": inputs["seed"],
                "mass": inputs["wheel"]["mass"],
                "bed_key": meta["bed"]["key"],
                # the GSL's dimensionless speed, equal in a pair whatever the gravity
                "omega_hat": round(inputs["omega"] * math.sqrt(inputs["wheel"]["diameter"] / inputs["gravity"]), 6),
                # recorded by runs of the on arm (made at 9ead953 or before); absent otherwise
                "shared": meta["bed"].get("packing_from") is not None,
                "bulk_density": bed.get("bulk_density", math.nan),
                "surface_mm": 1e3 * meta["bed"]["surface_mean"],
                # how high the rim's lowest point sits above the bed surface when the drive starts
                "rim_above_surface_mm": 1e3 * (meta["sink"]["z_end"] - radius - meta["bed"]["surface_mean"]),
                "bed_settle_wall_s": bed.get("settle_wall_time_s", math.nan),  # summed once per bed below
                "deck_wall_s": meta["wall_time_s"]["wheel_deck"],
                "solver_cpu_s": meta["solver_cpu_time_s"],
            }
        )
    return rows


def _steady(out: Path) -> pd.DataFrame:
    df = pd.read_csv(out / "report" / "steady_differences.csv")
    return df[df["method"] == "gsl"]


def _per_seed(out: Path, runs: pd.DataFrame) -> pd.DataFrame:
    """Per seed pair, the start-of-drive height difference (GSL Earth test minus lunar target).

    With gamma = 1 the GSL test carries the target's mass (a baseline of another mass is no pair)."""
    keys = ["omega_hat", "theta_deg", "seed", "mass"]
    both = runs[runs["gravity"] > 5].merge(runs[runs["gravity"] < 5], on=keys, suffixes=("_earth", "_moon"))
    both["start_offset_mm"] = both["rim_above_surface_mm_earth"] - both["rim_above_surface_mm_moon"]
    return both


def main(off: Path, on: Path) -> None:
    arms = {"off": off, "on": on}
    steady = {k: _steady(v) for k, v in arms.items()}
    print("| omega | theta | metric | off: diff +- 2 SE | on: diff +- 2 SE | sd on / sd off |")
    print("|---|---|---|---|---|---|")
    for metric, (label, scale, fmt) in METRICS.items():
        for _, row in steady["off"][steady["off"]["metric"] == metric].iterrows():
            other = steady["on"][
                (steady["on"]["metric"] == metric)
                & np.isclose(steady["on"]["omega"], row["omega"])
                & np.isclose(steady["on"]["theta_deg"], row["theta_deg"])
            ]
            if other.empty:
                continue
            o = other.iloc[0]
            cell = {
                k: f"{fmt.format(scale * r['steady_diff'])} +- {2 * scale * r['steady_diff_se']:.3g} (n {r['seeds']})"
                for k, r in (("off", row), ("on", o))
            }
            ratio = o["steady_diff_se"] / row["steady_diff_se"] * math.sqrt(o["seeds"] / row["seeds"])
            print(
                f"| {row['omega'] / math.pi:.3g} pi | {row['theta_deg']:+.0f} | {label} | {cell['off']} | "
                f"{cell['on']} | {ratio:.2f} |"
            )
    print()
    print("Pooled over the conditions (the seeds' SD around each condition's mean, all conditions together):")
    for metric, (label, scale, _) in METRICS.items():
        pooled = {}
        for k in arms:
            df = steady[k][steady[k]["metric"] == metric]
            # SD across seeds = SE * sqrt(n); pool the variances with n - 1 dof each
            dof = (df["seeds"] - 1).clip(lower=0)
            var = (df["steady_diff_se"] ** 2 * df["seeds"] * dof).sum() / dof.sum() if dof.sum() else math.nan
            pooled[k] = (math.sqrt(var), int(dof.sum()))
        print(
            f"- {label}: sd off {scale * pooled['off'][0]:.3g} ({pooled['off'][1]} dof), "
            f"on {scale * pooled['on'][0]:.3g} ({pooled['on'][1]} dof), ratio {pooled['on'][0] / pooled['off'][0]:.2f}"
        )
    print()
    for k, out in arms.items():
        runs = pd.DataFrame(_runs(out))
        earth_beds = runs[runs["gravity"] > 5].drop_duplicates("bed_key")
        moon_beds = runs[runs["gravity"] < 5].drop_duplicates("bed_key")
        pairs = _per_seed(out, runs)
        earth = runs[runs["gravity"] > 5]
        print(
            f"{k}: Earth beds {len(earth_beds)} (shared packing: {int(earth_beds['shared'].sum())}), bulk density "
            f"{earth_beds['bulk_density'].min():.0f}-{earth_beds['bulk_density'].max():.0f} kg/m3 "
            f"(lunar beds {moon_beds['bulk_density'].min():.0f}-{moon_beds['bulk_density'].max():.0f}); "
            f"rim above the surface at the drive's start, Earth minus Moon: mean "
            f"{pairs['start_offset_mm'].mean():+.2f} mm, sd {pairs['start_offset_mm'].std():.2f} mm "
            f"over {len(pairs)} pairs; Earth side wall s: beds {earth_beds['bed_settle_wall_s'].sum():.0f}, "
            f"wheel decks median {earth['deck_wall_s'].median():.1f} (solver CPU median "
            f"{earth['solver_cpu_s'].median():.1f})"
        )


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(Path(sys.argv[1]), Path(sys.argv[2]))
