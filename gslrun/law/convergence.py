"""The converged value of a grain-size study, and how far each grain is from it.

A quantity Q measured at grain diameters d_i, as a mean over seeds with its
standard error, is fitted by weighted least squares with Q(d) = Q_0 + b d:
first order in d, the lowest order a DEM's grain error starts at, and all
that four sizes with seed noise can carry. Q_0 is the extrapolation to
d -> 0. Where the slope is not resolved (|b| < 2 SE) the data show no trend,
and the converged value is the weighted mean of the sizes instead: an
extrapolation would only add the slope's noise. Where the points scatter
about the line more than their errors allow (reduced chi^2 > 1), the errors
of the fit are widened by sqrt(chi^2 / dof).

Pure arithmetic; `docs/results/grain-size.md` shows the points each estimate rests on.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = ["Point", "Convergence", "converged_value"]


@dataclass(frozen=True)
class Point:
    """One grain size: its diameter [m] and a quantity's mean over seeds with the standard error."""

    diameter: float
    mean: float
    se: float


@dataclass(frozen=True)
class Convergence:
    value: float  # the converged value: Q_0 where the trend is resolved, else the weighted mean
    se: float
    slope: float  # b, per metre of grain diameter
    slope_se: float
    intercept: float  # Q_0 of the fit, whether or not the trend is resolved
    intercept_se: float
    reduced_chi2: float  # of the line; nan with two points
    trend: bool  # |b| > 2 SE: the value is the extrapolation

    def offset(self, point: Point) -> tuple[float, float]:
        """The point's mean minus the converged value, and the SE of that difference
        (the two taken as independent, which overstates it a little for a point of the fit)."""
        return point.mean - self.value, math.hypot(point.se, self.se)


def converged_value(points: list[Point]) -> Convergence:
    """Fit Q = Q_0 + b d to ``points`` (two or more sizes, each with a positive SE)."""
    if len({p.diameter for p in points}) < 2:
        raise ValueError("a convergence needs two or more grain sizes")
    if any(not (p.se > 0 and math.isfinite(p.se)) for p in points):
        raise ValueError("every point needs a positive, finite standard error")
    d = np.array([p.diameter for p in points])
    y = np.array([p.mean for p in points])
    w = 1.0 / np.array([p.se for p in points]) ** 2
    design = np.column_stack([np.ones_like(d), d])
    covariance = np.linalg.inv(design.T @ (design * w[:, None]))
    intercept, slope = covariance @ design.T @ (w * y)
    dof = len(points) - 2
    chi2 = float(np.sum(w * (y - intercept - slope * d) ** 2))
    reduced = chi2 / dof if dof > 0 else math.nan
    widen = math.sqrt(reduced) if dof > 0 and reduced > 1 else 1.0
    intercept_se = math.sqrt(covariance[0, 0]) * widen
    slope_se = math.sqrt(covariance[1, 1]) * widen
    trend = bool(abs(slope) > 2 * slope_se)
    if trend:
        value, se = float(intercept), intercept_se
    else:
        value = float(np.sum(w * y) / np.sum(w))
        scatter = float(np.sum(w * (y - value) ** 2)) / (len(points) - 1)
        se = math.sqrt(1.0 / np.sum(w)) * (math.sqrt(scatter) if scatter > 1 else 1.0)
    return Convergence(
        value=value,
        se=se,
        slope=float(slope),
        slope_se=slope_se,
        intercept=float(intercept),
        intercept_se=intercept_se,
        reduced_chi2=reduced,
        trend=trend,
    )
