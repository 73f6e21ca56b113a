"""``gslrun scale``'s answer: the test condition that predicts a target, by the scaling law (Eq. 4).

The options are read by the study file's rules (each refusal names its flag);
the law itself is :mod:`gslrun.law.gsl`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..law import gsl
from ..plan.study import check_condition_options, factor_option, gravity_option, omega_option

#: The outputs whose target-over-test factor is listed.
OUTPUTS = ("t", "V", "s", "h", "P", "Fx", "T")


@dataclass(frozen=True)
class ScaledTest:
    factors: gsl.ScalingFactors
    rows: list[tuple[str, str, float, float]]  # (input, unit, target, test)
    back: dict[str, float]  # output -> target output / test output

    def as_json(self) -> dict:
        return {
            "factors": {"alpha": self.factors.alpha, "beta": self.factors.beta, "gamma": self.factors.gamma},
            "target": {r[0].split()[0]: r[2] for r in self.rows},
            "test": {r[0].split()[0]: r[3] for r in self.rows},
            "target_over_test": self.back,
        }


def scaled_test(
    gravity: str,
    mass: float,
    diameter: float,
    width: float,
    omega: str,
    theta: float,
    alpha: float | None,
    beta: float,
    gamma: float,
) -> ScaledTest:
    """The test predicting the target these options describe; ``alpha`` None: an Earth test."""
    g = gravity_option(gravity, "--gravity")
    omega_value = omega_option(omega)
    check_condition_options(  # the study file's rules, each option named
        gravity=g,
        mass=mass,
        diameter=diameter,
        width=width,
        omega=omega_value,
        theta=theta,
        alpha=alpha,
        beta=beta,
        gamma=gamma,
    )
    if alpha is None:  # an Earth test: its alpha follows from --gravity, and is a factor like any other
        alpha = factor_option("--gravity (an Earth test's alpha = 9.81 m/s2 / g)", gsl.EARTH_GRAVITY / g)
    target = gsl.WheelCondition(g, mass, diameter, width, omega_value, math.radians(theta))
    factors = gsl.ScalingFactors(alpha, beta, gamma)
    test = gsl.predicting_test(target, factors).condition
    rows = [
        ("gravity g", "m/s2", target.gravity, test.gravity),
        ("mass M", "kg", target.mass, test.mass),
        ("diameter D", "m", target.diameter, test.diameter),
        ("width B", "m", target.width, test.width),
        ("omega", "rad/s", target.omega, test.omega),
        ("theta", "deg", target.theta_deg, test.theta_deg),
    ]
    return ScaledTest(factors, rows, {name: gsl.output_factor(name, factors) for name in OUTPUTS})
