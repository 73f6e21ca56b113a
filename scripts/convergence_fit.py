"""The converged values of the grain-size study (a script, not a test).

    .venv/bin/python scripts/convergence_fit.py docs/resolution/convergence-points.csv [--without D_MM ...]

Reads the per-size points (scripts/convergence_table.py --csv), fits each of
the lunar target's steady slip, sinkage and power with gslrun.law.convergence
(a weighted line in d, SE = sd / sqrt(seeds)), and prints, per quantity, the
points, the fit, the converged value and each size's offset from it with
2 SE; then whether the GSL slip difference (Earth test against lunar run)
depends on d (issue 14 item 4: a resolved slope says it does). ``--without``
leaves sizes out (to see what one point does).
"""

import math
import sys

import pandas as pd

from gslrun.law.convergence import Point, converged_value

QUANTITIES = {  # column stem, label, unit, relative offsets
    "slip": ("slip", "", False),
    "sinkage_mm": ("sinkage", "mm", True),
    "power_w": ("power", "W", True),
}


def quantity_points(points: pd.DataFrame, stem: str) -> list[Point]:
    """One size a row: the lunar target's mean of STEM over its seeds, SE = sd / sqrt(seeds)."""
    return [
        Point(r.grain_diameter_mm / 1e3, r[f"{stem}_mean"], r[f"{stem}_sd"] / math.sqrt(r.seeds))
        for _, r in points.iterrows()
    ]


def gsl_points(points: pd.DataFrame) -> list[Point]:
    """One size a row: the GSL slip difference, its SE the study's own 2 SE / 2."""
    return [Point(r.grain_diameter_mm / 1e3, r.gsl_slip_diff, r.gsl_slip_diff_2se / 2) for _, r in points.iterrows()]


def report(points: pd.DataFrame) -> list[str]:
    lines = []
    for stem, (label, unit, relative) in QUANTITIES.items():
        pts = quantity_points(points, stem)
        fit = converged_value(pts)
        verdict = (
            f"trend resolved (slope {fit.slope / 1e3:+.4g} {unit} per mm of d, 2 SE {2 * fit.slope_se / 1e3:.2g}): "
            f"the extrapolation to d -> 0"
            if fit.trend
            else f"no trend resolved (slope {fit.slope / 1e3:+.4g} {unit} per mm of d, 2 SE {2 * fit.slope_se / 1e3:.2g}): "
            f"the weighted mean (the line's intercept would be {fit.intercept:+.4g} +- {2 * fit.intercept_se:.2g})"
        )
        lines += [
            f"### {label}",
            "",
            f"Converged {label}: **{fit.value:+.4g} +- {2 * fit.se:.2g}{' ' + unit if unit else ''}** "
            f"(2 SE), {verdict}; reduced chi^2 of the line {fit.reduced_chi2:.2f}.",
            "",
            f"| d [mm] | {label} mean (2 SE) | offset from converged (2 SE) |" + (" relative |" if relative else ""),
            "|---|---|---|" + ("---|" if relative else ""),
        ]
        for p in pts:
            off, off_se = fit.offset(p)
            rel = f" {100 * off / abs(fit.value):+.0f} % |" if relative and fit.value else (" |" if relative else "")
            lines.append(
                f"| {1e3 * p.diameter:.1f} | {p.mean:+.4g} ({2 * p.se:.2g}) | {off:+.3g} ({2 * off_se:.2g}) |{rel}"
            )
        lines.append("")
    return lines


def gsl_report(points: pd.DataFrame) -> list[str]:
    """The GSL slip difference against d: the same weighted line, its SE the study's own 2 SE / 2."""
    pts = gsl_points(points)
    fit = converged_value(pts)
    verdict = "resolved: the law's agreement depends on d" if fit.trend else "not resolved"
    return (
        [
            "### GSL slip difference against d",
            "",
            f"Slope {fit.slope / 1e3:+.4g} per mm of d (2 SE {2 * fit.slope_se / 1e3:.2g}), {verdict}; "
            f"weighted mean {fit.value:+.4g} +- {2 * fit.se:.2g} (2 SE); reduced chi^2 of the line {fit.reduced_chi2:.2f}.",
            "",
            "| d [mm] | GSL slip difference (2 SE) |",
            "|---|---|",
        ]
        + [f"| {1e3 * p.diameter:.1f} | {p.mean:+.4g} ({2 * p.se:.2g}) |" for p in pts]
        + [""]
    )


def main(args: list[str]) -> None:
    path, rest = args[0], args[1:]
    points = pd.read_csv(path)
    if rest[:1] == ["--without"]:
        drop = [float(x) for x in rest[1:]]
        points = points[~points["grain_diameter_mm"].isin(drop)]
    print("\n".join(report(points) + gsl_report(points)))


if __name__ == "__main__":
    main(sys.argv[1:])
