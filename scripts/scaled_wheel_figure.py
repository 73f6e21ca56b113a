"""The scaled-wheel study's figure: GSL error against grouser height over grain diameter (a script, not a test).

    .venv/bin/python scripts/scaled_wheel_figure.py runs/scaled-wheel-precision docs/figures/scaled_wheels.png

Left: each test's steady slip difference (prediction minus lunar target)
with 2 SE over the seeds, from report/steady_differences.csv. Middle and
right: what the scaled test adds to the control's (gamma = 1) error in slip
and in sinkage, paired by seed (scripts/scaled_vs_control.py). The x axis is
each test wheel's grouser height over the grain diameter, read from its
runs' meta.json (the wheel and the fidelity).
"""

import math
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import pandas as pd
from paired_targets import mean_2se
from scaled_vs_control import added_error
from steady_counts import finished_runs


def grouser_over_grain(out: Path) -> dict[str, float]:
    """Each test's wheel's grouser height over the grain diameter, from its finished runs' inputs."""
    return {
        kind: meta["inputs"]["wheel"]["grouser_height"] / (2 * meta["inputs"]["fidelity"]["particle_radius"])
        for kind, _, _, meta, _, _ in finished_runs(out)
        if kind != "target"
    }


def main(out: Path, figure: Path) -> None:
    ratio = grouser_over_grain(out)
    steady = pd.read_csv(out / "report" / "steady_differences.csv")
    half = next(c for c in steady.columns if c.startswith("steady_diff_") and c.endswith("2se"))
    added = added_error(pd.read_csv(out / "report" / "errors.csv"), "gsl")
    conditions = sorted(set(zip(steady["omega"], steady["theta_deg"])))
    fig, axes = plt.subplots(1, 3, figsize=(13, 4))
    for i, (omega, theta) in enumerate(conditions):
        label = f"omega = {omega / math.pi:g} pi, theta = {theta:+g} deg"
        shift = 0.02 * (i - (len(conditions) - 1) / 2)  # side by side, not on top
        rows = steady[(steady["omega"] == omega) & (steady["theta_deg"] == theta) & (steady["metric"] == "s")]
        x = [ratio[m] + shift for m in rows["method"]]
        axes[0].errorbar(x, rows["steady_diff"], yerr=rows[half], fmt="o", capsize=3, label=label)
        for ax, metric, scale in ((axes[1], "s", 1.0), (axes[2], "h", 1e3)):
            cond = added[(added["omega"] == omega) & (added["theta_deg"] == theta) & (added["metric"] == metric)]
            points = [(ratio[m] + shift, *mean_2se(scale * g["added"])) for m, g in cond.groupby("method")]
            ax.errorbar(
                [p[0] for p in points],
                [p[1] for p in points],
                yerr=[p[2] for p in points],
                fmt="o",
                capsize=3,
                label=label,
            )
    titles = (
        "GSL steady slip error (prediction - target)",
        "slip error added by the scaled wheel",
        "sinkage added by the scaled wheel [mm] (< 0: rim higher)",
    )
    for ax, title in zip(axes, titles):
        ax.axhline(0, color="0.5", lw=0.8)
        ax.set_xlabel("test wheel's grouser height / grain diameter")
        ax.set_title(title, fontsize=10)
        ax.set_xlim(axes[0].get_xlim())  # one axis for all three: the control sits at the right
    axes[0].legend(fontsize=8)
    fig.suptitle(f"{out.name}: mean +- 2 SE over the seeds", fontsize=10)
    fig.tight_layout()
    figure.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(figure, dpi=120)
    print(f"figure: {figure}")


if __name__ == "__main__":
    main(Path(sys.argv[1]), Path(sys.argv[2]))
