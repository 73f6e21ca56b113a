"""How much cohesion matters to a wheel: the ratio of the soil's cohesion to
the wheel's ground pressure (a Bond-type number; 0 for a dry sand).

The law of :mod:`gslrun.law.gsl` keeps every dimensionless group of a cohesionless
soil. Cohesion adds c / p, with p the mean normal stress under the wheel. An
Earth test under alpha times the gravity presses alpha times harder, so a
cohesion that does not scale with gravity shrinks c / p by alpha in the test:
this ratio says how much that can matter.

Ground pressure here is the wheel's weight over its contact patch, the patch
being the wheel width times the chord of a rigid wheel sunk by ``sinkage``,
sqrt(D h - h^2) on the leading side (the rear of a driven wheel carries little
load). It is an order-of-magnitude figure, not a stress measurement.
"""

from __future__ import annotations

import math

from ..errors import ConfigError


def contact_length(diameter: float, sinkage: float) -> float:
    """Leading chord of a rigid wheel of ``diameter`` sunk by ``sinkage`` [m]."""
    if not (math.isfinite(diameter) and diameter > 0):
        raise ConfigError(f"contact length: the diameter must be positive, got {diameter!r}")
    if not (math.isfinite(sinkage) and 0 < sinkage < diameter / 2):
        raise ConfigError(f"contact length: the sinkage must lie in (0, D/2), got {sinkage!r} m")
    return math.sqrt(diameter * sinkage - sinkage * sinkage)


def ground_pressure(mass: float, gravity: float, width: float, diameter: float, sinkage: float) -> float:
    """Mean normal stress under the wheel [Pa]: M g over width x contact length."""
    if not (mass > 0 and gravity > 0 and width > 0):
        raise ConfigError("ground pressure: mass, gravity and width must be positive")
    return mass * gravity / (width * contact_length(diameter, sinkage))


def cohesion_ratio(
    cohesion: float, mass: float, gravity: float, width: float, diameter: float, sinkage: float
) -> float:
    """c / p: the soil's cohesion [Pa] over the wheel's ground pressure."""
    if not (math.isfinite(cohesion) and cohesion >= 0):
        raise ConfigError(f"cohesion ratio: the cohesion must be >= 0 Pa, got {cohesion!r}")
    return cohesion / ground_pressure(mass, gravity, width, diameter, sinkage)


__all__ = ["contact_length", "ground_pressure", "cohesion_ratio"]
