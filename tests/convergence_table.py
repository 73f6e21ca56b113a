"""The grain-size convergence table of docs/resolution.md (a script, not a test).

    .venv/bin/python tests/convergence_table.py runs/grain-10mm runs/grain-7mm ...

Each argument is the output folder of one study of studies/convergence/, swept
and compared. Per folder: the grain diameter (from the study's resolved
fidelity), grouser height over it, the seeds, the lunar target's steady slip,
sinkage and power as mean (sd over seeds), the GSL steady slip difference with
its 2 SE (from `compare`), and the median solver CPU seconds and grain count of
a lunar run (from the runs' meta.json).
"""
import json
import statistics
import sys
from pathlib import Path

import pandas as pd
import yaml

GROUSER_HEIGHT = 0.0085  # m, the paper's wheel (studies/convergence/*.yaml)


def _mean_sd(values: pd.Series, scale: float = 1.0, digits: int = 3) -> str:
    v = values * scale
    sd = v.std(ddof=1) if len(v) > 1 else float("nan")
    return f"{v.mean():+.{digits}f} ({sd:.{digits}f})"


def row(out: Path) -> str:
    study = yaml.safe_load((out / "study.yaml").read_text())
    radius = float(study["fidelity"]["particle_radius"])
    d = 2 * radius
    errors = pd.read_csv(out / "report" / "errors.csv")
    gsl = errors[errors["method"] == "gsl"]
    by_metric = {m: gsl[gsl["metric"] == m] for m in ("s", "h", "P")}
    steady = pd.read_csv(out / "report" / "steady_differences.csv")
    s_row = steady[(steady["method"] == "gsl") & (steady["metric"] == "s")].iloc[0]
    cpu, grains = [], []
    for meta_path in (out / "runs").glob("*/meta.json"):
        meta = json.loads(meta_path.read_text())
        spec = json.loads((meta_path.parent / "spec.json").read_text())["run"]
        if spec["gravity"] < 5:  # the lunar targets
            cpu.append(meta["solver_cpu_time_s"])
            grains.append(meta["particle_count"])
    return (f"| {1e3 * d:.1f} mm | {GROUSER_HEIGHT / d:.2f} | {len(by_metric['s'])} "
            f"| {_mean_sd(by_metric['s']['steady_target'])} "
            f"| {_mean_sd(by_metric['h']['steady_target'], 1e3, 2)} "
            f"| {_mean_sd(by_metric['P']['steady_target'])} "
            f"| {s_row['steady_diff']:+.3f} +- {s_row['steady_diff_2se']:.3f} "
            f"| {statistics.median(cpu):.0f} | {statistics.median(grains):,.0f} |")


def main(folders: list[str]) -> None:
    print("| grain d | grouser h / d | seeds | slip (sd) | sinkage mm (sd) | power W (sd) "
          "| GSL slip diff +- 2 SE | solver CPU s per lunar run (median) | grains per lunar run |")
    print("|---|---|---|---|---|---|---|---|---|")
    for folder in folders:
        print(row(Path(folder)))


if __name__ == "__main__":
    main(sys.argv[1:])
