"""Mohr-Coulomb fit tau = c + sigma tan(phi). Pure: numbers in, numbers out."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import asdict, dataclass

import numpy as np

from ..errors import ConfigError


@dataclass(frozen=True)
class MohrCoulombFit:
    cohesion: float  # c [Pa], the intercept (may come out negative for a cohesionless soil)
    friction_angle: float  # phi [deg]
    rms_residual: float  # root-mean-square of tau - fit [Pa]
    max_residual: float  # largest |tau - fit| [Pa]
    r_squared: float  # 1 for a perfect line; nan when all tau are equal
    n_points: int
    cohesion_stderr: float  # standard errors from the fit (nan with 2 points)
    friction_angle_stderr: float  # [deg]

    @property
    def slope(self) -> float:
        return math.tan(math.radians(self.friction_angle))

    def tau(self, sigma: float | np.ndarray) -> float | np.ndarray:
        return self.cohesion + np.asarray(sigma) * self.slope

    def to_dict(self) -> dict:
        return asdict(self)


def fit(sigma: Sequence[float], tau: Sequence[float]) -> MohrCoulombFit:
    """Least-squares line through (sigma_n, tau) pairs.

    Needs at least two distinct normal stresses; with two the residual is 0
    and the standard errors are not defined (nan).
    """
    s = np.asarray(sigma, dtype=float)
    t = np.asarray(tau, dtype=float)
    if s.shape != t.shape or s.ndim != 1:
        raise ConfigError("Mohr-Coulomb fit: sigma and tau must be equal-length lists")
    if len(s) < 2 or np.unique(s).size < 2:
        raise ConfigError("Mohr-Coulomb fit: needs at least two distinct normal stresses")
    if not (np.all(np.isfinite(s)) and np.all(np.isfinite(t))):
        raise ConfigError("Mohr-Coulomb fit: non-finite stress")
    a = np.column_stack([np.ones_like(s), s])
    coef, *_ = np.linalg.lstsq(a, t, rcond=None)
    c, slope = float(coef[0]), float(coef[1])
    resid = t - (c + slope * s)
    n = len(s)
    ss_res = float(np.sum(resid**2))
    ss_tot = float(np.sum((t - t.mean()) ** 2))
    r2 = 1.0 - ss_res / ss_tot if ss_tot > 0 else float("nan")
    if n > 2:
        var = ss_res / (n - 2)
        cov = var * np.linalg.inv(a.T @ a)
        c_err = math.sqrt(max(cov[0, 0], 0.0))
        slope_err = math.sqrt(max(cov[1, 1], 0.0))
        phi_err = math.degrees(slope_err / (1.0 + slope**2))  # d(atan)/dx
    else:
        c_err = phi_err = float("nan")
    return MohrCoulombFit(
        cohesion=c,
        friction_angle=math.degrees(math.atan(slope)),
        rms_residual=math.sqrt(ss_res / n),
        max_residual=float(np.max(np.abs(resid))),
        r_squared=r2,
        n_points=n,
        cohesion_stderr=c_err,
        friction_angle_stderr=phi_err,
    )
