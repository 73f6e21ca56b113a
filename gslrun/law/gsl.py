"""The granular scaling law of Omura & Ishigami, Eq. 4, as pure functions.

Same soil, same wheel shape. A target condition (g, M, D, B, omega, theta)
is predicted by a test at

    (alpha g, beta M, gamma D, beta gamma^-2 B, (alpha/gamma)^1/2 omega, theta)

and the test's outputs map back as V = (alpha gamma)^-1/2 V', s = s',
h = h'/gamma, P = alpha^-3/2 beta^-1 gamma^-1/2 P', t = (alpha/gamma)^1/2 t'.
Forces keep F/(M g) and torques T/(M g D). No I/O here.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field

from ..errors import ConfigError
from ..io import numbers

EARTH_GRAVITY = 9.81
GRAVITY_BY_NAME = {
    "earth": EARTH_GRAVITY,
    "moon": EARTH_GRAVITY / 6.0,  # the paper's lunar target
    "mars": 3.71,
}


class ScalingError(ConfigError):
    """Inputs outside the law's domain."""


def _positive(name: str, value: float) -> float:
    try:
        v = numbers.real_value(value)
    except numbers.NumberError:
        raise ScalingError(f"{name} must be a positive finite number, got {value!r}") from None
    if v <= 0:
        raise ScalingError(f"{name} must be a positive finite number, got {value!r}")
    return v


def parse_gravity(value: str | float) -> float:
    """Gravity from a name (``moon``, ``earth``, ``mars``) or a number in m/s2 (a command line's
    text, read by :mod:`gslrun.io.numbers`' rules)."""
    if isinstance(value, str):
        key = value.strip().lower()
        if key in GRAVITY_BY_NAME:
            return GRAVITY_BY_NAME[key]
        try:
            value = numbers.real_value(numbers.parse_number(key))
        except numbers.NumberError as err:
            names = ", ".join(sorted(GRAVITY_BY_NAME))
            raise ScalingError(f"gravity {value!r} is neither a number nor one of: {names} ({err})") from None
    return _positive("gravity", value)


@dataclass(frozen=True)
class WheelCondition:
    """The inputs of one wheel run. SI units; theta in radians."""

    gravity: float
    mass: float
    diameter: float
    width: float
    omega: float
    theta: float = 0.0

    def __post_init__(self) -> None:
        for name in ("gravity", "mass", "diameter", "width", "omega"):
            object.__setattr__(self, name, _positive(name, getattr(self, name)))
        theta = float(self.theta)
        if not math.isfinite(theta) or abs(theta) >= math.pi / 2:
            raise ScalingError(f"theta must be a finite angle in (-90, 90) degrees, got {self.theta!r} rad")
        object.__setattr__(self, "theta", theta)

    @property
    def theta_deg(self) -> float:
        return math.degrees(self.theta)


#: The range of a scale factor a study or a command accepts: bounded both ways, so
#: that no scaled length, mass, time or output over- or underflows (gamma^-2 of 1e-300).
FACTOR_MIN, FACTOR_MAX = 1e-3, 1e3


def check_factor(name: str, value: float) -> float:
    """``value`` if it is a scale factor within [FACTOR_MIN, FACTOR_MAX], else a ScalingError naming ``name``."""
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not FACTOR_MIN <= value <= FACTOR_MAX:
        raise ScalingError(f"{name}: a scale factor must lie in [{FACTOR_MIN:g}, {FACTOR_MAX:g}], got {value!r}")
    return float(value)


@dataclass(frozen=True)
class ScalingFactors:
    """alpha scales gravity, beta mass, gamma length."""

    alpha: float = 1.0
    beta: float = 1.0
    gamma: float = 1.0

    def __post_init__(self) -> None:
        for name in ("alpha", "beta", "gamma"):
            object.__setattr__(self, name, _positive(name, getattr(self, name)))

    @classmethod
    def earth_test(cls, target_gravity: float, beta: float = 1.0, gamma: float = 1.0) -> ScalingFactors:
        """Factors whose test runs under Earth gravity."""
        return cls(alpha=EARTH_GRAVITY / _positive("target gravity", target_gravity), beta=beta, gamma=gamma)

    # How a test output maps back to the target: target = factor * test.
    @property
    def velocity(self) -> float:
        return (self.alpha * self.gamma) ** -0.5

    @property
    def length(self) -> float:
        return 1.0 / self.gamma

    @property
    def power(self) -> float:
        return self.alpha**-1.5 / self.beta * self.gamma**-0.5

    @property
    def time(self) -> float:
        return (self.alpha / self.gamma) ** 0.5

    @property
    def force(self) -> float:
        return 1.0 / (self.alpha * self.beta)

    @property
    def torque(self) -> float:
        return 1.0 / (self.alpha * self.beta * self.gamma)


def predicting_condition(target: WheelCondition, factors: ScalingFactors) -> WheelCondition:
    """The test that predicts ``target`` under ``factors`` (Eq. 4)."""
    a, b, c = factors.alpha, factors.beta, factors.gamma
    return WheelCondition(
        gravity=a * target.gravity,
        mass=b * target.mass,
        diameter=c * target.diameter,
        width=b * c**-2 * target.width,
        omega=(a / c) ** 0.5 * target.omega,
        theta=target.theta,
    )


def predicted_condition(test: WheelCondition, factors: ScalingFactors) -> WheelCondition:
    """The target that ``test`` predicts under ``factors``: Eq. 4 read backwards.

    The inverse of :func:`predicting_condition`, for a test that was run
    first (a measured Earth test) and a target it stands for.
    """
    a, b, c = factors.alpha, factors.beta, factors.gamma
    return WheelCondition(
        gravity=test.gravity / a,
        mass=test.mass / b,
        diameter=test.diameter / c,
        width=test.width * c**2 / b,
        omega=test.omega * (c / a) ** 0.5,
        theta=test.theta,
    )


def time_in_test(target_time: float, factors: ScalingFactors) -> float:
    """A target duration or instant expressed in the test's own time: divided by (alpha/gamma)^1/2."""
    return target_time * (1.0 / factors.time)


@dataclass(frozen=True)
class PredictingTest:
    """The test that predicts a target: its wheel condition, its other lengths, its times."""

    condition: WheelCondition
    lengths: dict[str, float] = field(default_factory=dict)
    times: dict[str, float] = field(default_factory=dict)


def predicting_test(
    target: WheelCondition,
    factors: ScalingFactors,
    *,
    lengths: Mapping[str, float] | None = None,
    times: Mapping[str, float] | None = None,
) -> PredictingTest:
    """The whole scaling law in one step: the test that predicts ``target`` (Eq. 4).

    The condition is :func:`predicting_condition`'s (g, M, D, B, omega,
    theta). Every other length of the wheel in ``lengths`` (grouser height
    and thickness, by name) is multiplied by gamma, like D; every time in
    ``times`` (sink-in, driving time, output interval, by name) is the
    target's divided by (alpha/gamma)^1/2, so the two runs sample the same
    dimensionless instants.
    """
    return PredictingTest(
        condition=predicting_condition(target, factors),
        lengths={name: value * factors.gamma for name, value in (lengths or {}).items()},
        times={name: time_in_test(value, factors) for name, value in (times or {}).items()},
    )


#: How each output maps back: name -> the ScalingFactors property giving the
#: multiplier. Slip is dimensionless and maps unchanged.
OUTPUT_SCALE = {
    "t": "time",
    "x": "length",
    "z": "length",
    "h": "length",
    "V": "velocity",
    "s": None,
    "P": "power",
    "T": "torque",
    "Fx": "force",
    "Fz": "force",
}


def output_factor(name: str, factors: ScalingFactors) -> float:
    """Multiplier taking the test's output ``name`` to the target."""
    try:
        prop = OUTPUT_SCALE[name]
    except KeyError:
        known = ", ".join(OUTPUT_SCALE)
        raise ScalingError(f"no scaling rule for output {name!r}; known: {known}") from None
    return 1.0 if prop is None else getattr(factors, prop)
