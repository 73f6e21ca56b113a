"""One wheel run's own numbers: :class:`RunSpec`, and the scene's slope limit.

A study expands into RunSpecs (a target and its tests per condition and
seed); :class:`gslrun.run.wheel_run.WheelRunSpec` is a RunSpec on a material
at a fidelity, which is what a deck is made from. A RunSpec is hashable, so
equal runs of a study are one run.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..errors import ConfigError
from ..law import gsl
from .geometry import WheelGeometry

__all__ = ["MAX_SLOPE_DEG", "RunSpec", "check_slope"]

#: The wheel scene's slope limit, deg; steeper beds slide.
MAX_SLOPE_DEG = 60.0


def check_slope(theta_deg: float) -> float:
    """``theta_deg`` if the wheel scene can run that slope, else a ValueError (a study's schema reports it)."""
    if not -MAX_SLOPE_DEG < theta_deg < MAX_SLOPE_DEG:
        raise ValueError(
            f"a slope must lie within (-{MAX_SLOPE_DEG:g}, {MAX_SLOPE_DEG:g}) deg "
            f"(the wheel scene's limit), got {theta_deg:g}"
        )
    return theta_deg


@dataclass(frozen=True)
class RunSpec:
    """Everything but the material and the fidelity that fixes a wheel run."""

    gravity: float  # m/s2
    theta_deg: float  # > 0 climbs
    omega: float  # rad/s
    wheel: WheelGeometry
    sink_time: float  # this run's own seconds (a GSL test's already scaled)
    drive_time: float
    output_interval: float
    seed: int = 1  # the bed's packing
    # the slip the drive starts at: the axle is launched at V = (1 - launch_slip) omega D/2
    # (1: from rest). Dimensionless, so a GSL test and its target start alike.
    launch_slip: float = 1.0

    def __post_init__(self) -> None:
        if self.gravity <= 0:
            raise ConfigError("gravity must be positive")
        try:
            check_slope(self.theta_deg)
        except ValueError as err:
            raise ConfigError(str(err)) from None
        if not 0.0 <= self.launch_slip <= 1.0:
            raise ConfigError("launch_slip must lie in [0, 1] (1: the drive starts from rest)")
        if self.sink_time < 0 or self.drive_time <= 0 or self.output_interval <= 0:
            raise ConfigError("sink_time >= 0, drive_time > 0 and output_interval > 0 are required")

    @property
    def condition(self) -> gsl.WheelCondition:
        """The run as the scaling law sees it."""
        w = self.wheel
        return gsl.WheelCondition(self.gravity, w.mass, w.diameter, w.width, self.omega, math.radians(self.theta_deg))
