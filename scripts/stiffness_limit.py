"""The GSL's steady error at fixed E, extrapolated to rigid grains (issue 35 item 5; a script, not a test).

    .venv/bin/python scripts/stiffness_limit.py 1e7=runs/regime/mass-10 4e7=runs/regime/mass-10-e4e7 \\
        1.6e8=runs/regime/mass-10-e1.6e8

Each argument is E=FOLDER: a study output folder swept and compared at that Young's modulus with
the same E under both gravities. Reads FOLDER/report/steady_differences.csv (the GSL rows) and
fits, per condition and metric, the steady difference against E as

    diff(E) = diff_rigid + k * E**(-p)

by least squares weighted with each difference's standard error. Why this form: in a Hertz contact
under the soil's own weight the relative overlap goes as (rho g d / E)**(2/3), so at fixed E the two
gravities' overlaps differ by an amount proportional to E**(-2/3); an error linear in that mismatch
falls as E**(-2/3) and vanishes for rigid grains. p = 2/3 is that assumption; p = 1/2 and 1 are
printed beside it as the form's uncertainty. diff_rigid's SE comes from the points' SEs alone.
The form holds only where the error shrinks as E grows; the last column says whether it does
(|diff| at the stiffest E against the softest, beyond their 2 SE): where it grows, the grains are
not stiff enough yet for the extrapolation to mean anything, and it is not printed.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pandas as pd

EXPONENTS = (0.5, 2 / 3, 1.0)
SCALE = {"s": 1.0, "h": 1e3, "P": 1.0}  # report units: slip -, sinkage mm, power W
UNIT = {"s": "-", "h": "mm", "P": "W"}


def fit(e: np.ndarray, diff: np.ndarray, se: np.ndarray, p: float) -> tuple[float, float, float]:
    """(diff_rigid, its SE, chi2 per dof) of the weighted fit diff = a + k E^-p; chi2 is nan with no dof."""
    x = e ** (-p) / e.min() ** (-p)  # 1 at the softest grain: keeps the normal equations well scaled
    design = np.column_stack([np.ones_like(x), x])
    w = 1.0 / se**2
    normal = design.T @ (design * w[:, None])
    cov = np.linalg.inv(normal)
    coef = cov @ (design.T @ (w * diff))
    dof = len(e) - 2
    chi2 = float(np.sum(w * (diff - design @ coef) ** 2) / dof) if dof > 0 else float("nan")
    return float(coef[0]), float(np.sqrt(cov[0, 0])), chi2


def _trend(diff: np.ndarray, se: np.ndarray) -> str:
    """Whether |diff| shrinks or grows from the softest to the stiffest grain, beyond their 2 SE."""
    change = abs(diff[-1]) - abs(diff[0])
    if abs(change) <= 2 * np.hypot(se[0], se[-1]):
        return "within noise"
    return "shrinks" if change < 0 else "grows"


def load(args: list[str]) -> pd.DataFrame:
    frames = []
    for arg in args:
        e, _, folder = arg.partition("=")
        table = pd.read_csv(Path(folder) / "report" / "steady_differences.csv")
        table = table[(table.method == "gsl") & table.metric.isin(list(SCALE))].copy()
        table["E"] = float(e)
        frames.append(table[["E", "omega", "theta_deg", "metric", "seeds", "steady_diff", "steady_diff_2se"]])
    return pd.concat(frames, ignore_index=True)


def main(args: list[str]) -> None:
    if len(args) < 2:
        sys.exit(__doc__)
    data = load(args)
    print("| condition | metric | " + " | ".join(f"E = {e:.3g} Pa" for e in sorted(data.E.unique())), end="")
    print(" | rigid, p = 2/3 | rigid, p = 1/2 .. 1 | chi2/dof (p = 2/3) | |diff| from softest to stiffest |")
    print("|---" * (5 + data.E.nunique()) + "|")
    for (omega, theta, metric), group in data.groupby(["omega", "theta_deg", "metric"], sort=True):
        group = group.sort_values("E")
        scale = SCALE[metric]
        e, diff, se = (
            group.E.to_numpy(),
            scale * group.steady_diff.to_numpy(),
            scale * group.steady_diff_2se.to_numpy() / 2,
        )
        cells = [f"{d:+.3f} +- {2 * s:.3f}" for d, s in zip(diff, se)]
        trend = _trend(diff, se)
        if len(e) >= 2 and trend != "grows":
            fits = {p: fit(e, diff, se, p) for p in EXPONENTS}
            a, a_se, chi2 = fits[2 / 3]
            lo, hi = min(f[0] for f in fits.values()), max(f[0] for f in fits.values())
            tail = [f"{a:+.3f} +- {2 * a_se:.3f}", f"{lo:+.3f} .. {hi:+.3f}", f"{chi2:.2f}", trend]
        else:
            tail = ["", "", "", trend]
        condition = f"omega {omega / np.pi:.0f} pi, {theta:+.0f} deg"
        print(f"| {condition} | {metric} [{UNIT[metric]}] | " + " | ".join(cells + tail) + " |")
    print("\nCells: steady GSL difference (Earth test mapped minus lunar run) +- 2 SE; rigid: diff_rigid +- 2 SE.")


if __name__ == "__main__":
    main(sys.argv[1:])
