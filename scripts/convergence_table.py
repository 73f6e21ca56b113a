"""The grain-size convergence table of docs/results/grain-size.md (a script, not a test).

    .venv/bin/python scripts/convergence_table.py runs/grain-10mm runs/grain-7mm ...

Each argument is the output folder of one study of studies/convergence/, swept
and compared. Per folder: the grain diameter (from the study's resolved
fidelity), grouser height over it, the seeds, the lunar target's steady slip,
sinkage and power as mean (sd over seeds), the GSL steady slip difference with
its 2 SE (from `compare`), and the median solver CPU seconds and grain count of
a lunar run (from the runs' meta.json).

    .venv/bin/python scripts/convergence_table.py --csv FOLDER ...

prints the same as rows of docs/resolution/convergence-points.csv instead
(the points scripts/convergence_fit.py extrapolates).
"""

import statistics
import sys
from pathlib import Path

import pandas as pd
import yaml

from gslrun.batch import results

GROUSER_HEIGHT = 0.0085  # m, the paper's wheel (studies/convergence/*.yaml)


def _mean_sd(values: pd.Series, scale: float = 1.0, digits: int = 3) -> str:
    v = values * scale
    sd = v.std(ddof=1) if len(v) > 1 else float("nan")
    return f"{v.mean():+.{digits}f} ({sd:.{digits}f})"


def figures(out: Path) -> dict:
    """The folder's figures: the study's grain, its lunar targets' steady values, the GSL difference, cost."""
    study = yaml.safe_load((out / "study.yaml").read_text())
    radius = float(study["fidelity"]["particle_radius"])
    d = 2 * radius
    errors = pd.read_csv(out / "report" / "errors.csv")
    gsl = errors[errors["method"] == "gsl"]
    by_metric = {m: gsl[gsl["metric"] == m] for m in ("s", "h", "P")}
    steady = pd.read_csv(out / "report" / "steady_differences.csv")
    s_row = steady[(steady["method"] == "gsl") & (steady["metric"] == "s")].iloc[0]
    cpu, grains = [], []
    for run in results.finished_runs(out):
        meta, spec = run.meta, run.spec["run"]
        if spec["gravity"] < 5:  # the lunar targets
            cpu.append(meta["solver_cpu_time_s"])
            grains.append(meta["particle_count"])
    return {
        "d": d,
        "seeds": len(by_metric["s"]),
        "s": by_metric["s"]["steady_target"],
        "h": by_metric["h"]["steady_target"],
        "P": by_metric["P"]["steady_target"],
        "gsl": s_row["steady_diff"],
        "gsl_2se": s_row["steady_diff_2se"],
        "cpu": statistics.median(cpu),
        "grains": statistics.median(grains),
    }


def row(out: Path) -> str:
    f = figures(out)
    return (
        f"| {1e3 * f['d']:.1f} mm | {GROUSER_HEIGHT / f['d']:.2f} | {f['seeds']} "
        f"| {_mean_sd(f['s'])} | {_mean_sd(f['h'], 1e3, 2)} | {_mean_sd(f['P'])} "
        f"| {f['gsl']:+.3f} +- {f['gsl_2se']:.3f} "
        f"| {f['cpu']:.0f} | {f['grains']:,.0f} |"
    )


def csv_row(out: Path) -> str:
    f = figures(out)
    stat = {k: (f[k].mean(), f[k].std(ddof=1)) for k in ("s", "h", "P")}
    return (
        f"{1e3 * f['d']:.1f},SOIL,{f['seeds']},{stat['s'][0]:.4f},{stat['s'][1]:.4f},"
        f"{1e3 * stat['h'][0]:.3f},{1e3 * stat['h'][1]:.3f},{stat['P'][0]:.4f},{stat['P'][1]:.4f},"
        f'{f["gsl"]:.4f},{f["gsl_2se"]:.4f},{f["cpu"]:.0f},{f["grains"]:.0f},"{out}; scripts/convergence_table.py"'
    )


def main(args: list[str]) -> None:
    if args and args[0] == "--csv":
        for folder in args[1:]:
            print(csv_row(Path(folder)))  # SOIL: name the soil by hand (the material's entry for the grain)
        return
    print(
        "| grain d | grouser h / d | seeds | slip (sd) | sinkage mm (sd) | power W (sd) "
        "| GSL slip diff +- 2 SE | solver CPU s per lunar run (median) | grains per lunar run |"
    )
    print("|---|---|---|---|---|---|---|---|---|")
    for folder in args:
        print(row(Path(folder)))


if __name__ == "__main__":
    main(sys.argv[1:])
