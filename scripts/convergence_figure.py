"""The grain-size study's figure: each quantity against grouser height over grain diameter (a script, not a test).

    .venv/bin/python scripts/convergence_figure.py docs/resolution/convergence-points.csv docs/figures/grain_convergence.png

Reads the per-size points (scripts/convergence_table.py --csv) and draws, per
quantity of the lunar target (steady slip, sinkage, power) and for the GSL
slip difference: the points with 2 SE over their seeds, the weighted line
of gslrun.law.convergence (dashed) and the converged value with its 2 SE (the
band), i.e. the fit of scripts/convergence_fit.py and the points it rests on.
The last panel is the cost: the median solver CPU seconds of a lunar run.
"""

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from convergence_fit import gsl_points, quantity_points

from gslrun.law.convergence import converged_value

GROUSER_MM = 8.5  # the paper's wheel (Sec. 3.3), the wheel of studies/convergence/*.yaml

PANELS = [  # the points of each panel (scripts/convergence_fit.py's), their label
    (lambda points: quantity_points(points, "slip"), "steady slip"),
    (lambda points: quantity_points(points, "sinkage_mm"), "steady sinkage [mm]"),
    (lambda points: quantity_points(points, "power_w"), "steady power [W]"),
    (gsl_points, "GSL slip difference (Earth test - lunar)"),
]


def main(csv: Path, figure: Path) -> None:
    points = pd.read_csv(csv).sort_values("grain_diameter_mm")
    ratio = GROUSER_MM / points["grain_diameter_mm"]
    fig, axes = plt.subplots(2, 3, figsize=(13, 7.5))
    d_line = np.linspace(0.0, points["grain_diameter_mm"].max(), 50)
    for ax, (points_of, label) in zip(axes.flat, PANELS):
        pts = points_of(points)
        fit = converged_value(pts)
        ax.errorbar(
            ratio,
            [p.mean for p in pts],
            yerr=[2 * p.se for p in pts],
            fmt="o",
            capsize=3,
            color="C0",
            label="mean over seeds +- 2 SE",
        )
        line_x = GROUSER_MM / d_line[1:]
        ax.plot(
            line_x,
            fit.intercept + fit.slope * d_line[1:] / 1e3,
            "--",
            color="C1",
            label=f"weighted line: slope {fit.slope / 1e3:+.2g} per mm (2 SE {2 * fit.slope_se / 1e3:.1g})",
        )
        ax.axhspan(
            fit.value - 2 * fit.se,
            fit.value + 2 * fit.se,
            color="C2",
            alpha=0.2,
            label=f"converged {fit.value:+.3g} +- {2 * fit.se:.2g}"
            + (" (line at d=0)" if fit.trend else " (weighted mean)"),
        )
        for x, p in zip(ratio, pts):
            ax.annotate(f"{1e3 * p.diameter:g} mm", (x, p.mean), textcoords="offset points", xytext=(6, 4), fontsize=7)
        ax.set_xlim(0.5, ratio.max() + 0.4)
        ax.set_title(label, fontsize=10)
        ax.legend(fontsize=7)
    cost = axes.flat[4]
    cost.semilogy(ratio, points["solver_cpu_s_median"], "o-", color="C3")
    cost.set_title("cost: median solver CPU s of a lunar run", fontsize=10)
    axes.flat[5].axis("off")
    for ax in axes.flat[:5]:
        ax.set_xlabel("grouser height / grain diameter")
        ax.grid(alpha=0.3)
    fig.suptitle(f"Grain-size convergence, lunar flat omega = pi ({csv.name})", fontsize=11)
    fig.tight_layout()
    figure.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(figure, dpi=120)
    print(f"figure: {figure}")


if __name__ == "__main__":
    main(Path(sys.argv[1]), Path(sys.argv[2]))
