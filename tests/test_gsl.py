"""The scaling law (gslrun.law.gsl): Table 3 of the paper, invariance, round trips."""

import math
import random

import pytest

from gslrun.law import gsl
from gslrun.law.gsl import ScalingError, ScalingFactors, WheelCondition


def moon_target(omega=math.pi, theta_deg=5.0):
    return WheelCondition(
        gravity=9.81 / 6, mass=1.5, diameter=0.15, width=0.08, omega=omega, theta=math.radians(theta_deg)
    )


def test_paper_table3_case_gives_earth_gravity_and_sqrt6_omega():
    target = moon_target(omega=math.pi)
    test = gsl.predicting_condition(target, ScalingFactors(alpha=6, beta=1, gamma=1))
    assert test.gravity == pytest.approx(9.81)
    assert test.omega == pytest.approx(math.sqrt(6) * math.pi)
    assert (test.mass, test.diameter, test.width, test.theta) == pytest.approx(
        (target.mass, target.diameter, target.width, target.theta)
    )


def test_earth_test_factors_for_the_moon_are_alpha_6():
    assert ScalingFactors.earth_test(9.81 / 6).alpha == pytest.approx(6.0)


def dimensionless_groups(cond: WheelCondition) -> dict[str, float]:
    """The input groups of Eq. 4 that must match between target and test (same soil:
    rho cancels), written here independently of gsl.py."""
    return {
        "g/(D omega^2)": cond.gravity / (cond.diameter * cond.omega**2),
        "B D^2/M": cond.width * cond.diameter**2 / cond.mass,
        "theta": cond.theta,
    }


@pytest.mark.parametrize("seed", range(20))
def test_dimensionless_groups_are_invariant_for_random_factors(seed):
    rng = random.Random(seed)
    factors = ScalingFactors(*(math.exp(rng.uniform(-2, 2)) for _ in range(3)))
    target = moon_target(omega=rng.uniform(0.5, 10), theta_deg=rng.uniform(-20, 20))
    test = gsl.predicting_condition(target, factors)
    before, after = dimensionless_groups(target), dimensionless_groups(test)
    for name in before:
        assert after[name] == pytest.approx(before[name], rel=1e-12), name
    # and the ratios of gravity, mass and diameter are the factors
    back = (test.gravity / target.gravity, test.mass / target.mass, test.diameter / target.diameter)
    assert back == pytest.approx((factors.alpha, factors.beta, factors.gamma))


@pytest.mark.parametrize("seed", range(10))
def test_round_trip_target_to_test_to_prediction_recovers_target_outputs(seed):
    """Build test outputs from target outputs with Eq. 4's forward rules, map back."""
    rng = random.Random(100 + seed)
    a, b, c = (math.exp(rng.uniform(-1.5, 1.5)) for _ in range(3))
    factors = ScalingFactors(a, b, c)
    target_out = {"V": 0.12, "s": 0.31, "h": 0.021, "P": 3.4, "t": 1.7, "Fx": 2.0, "T": 0.4}
    test_out = {  # the paper's forward statement, written independently of gsl.py
        "V": (a * c) ** 0.5 * target_out["V"],
        "s": target_out["s"],
        "h": c * target_out["h"],
        "P": a**1.5 * b * c**0.5 * target_out["P"],
        "t": target_out["t"] / (a / c) ** 0.5,
        "Fx": a * b * target_out["Fx"],
        "T": a * b * c * target_out["T"],
    }
    predicted = {name: value * gsl.output_factor(name, factors) for name, value in test_out.items()}
    for name, value in target_out.items():
        assert predicted[name] == pytest.approx(value, rel=1e-12), name


@pytest.mark.parametrize("seed", range(5))
def test_predicted_condition_undoes_predicting_condition(seed):
    """A measured test read backwards gives the target that would have asked for it."""
    rng = random.Random(200 + seed)
    factors = ScalingFactors(*(math.exp(rng.uniform(-2, 2)) for _ in range(3)))
    target = moon_target(omega=rng.uniform(0.5, 10), theta_deg=rng.uniform(-20, 20))
    back = gsl.predicted_condition(gsl.predicting_condition(target, factors), factors)
    for name in ("gravity", "mass", "diameter", "width", "omega", "theta"):
        assert getattr(back, name) == pytest.approx(getattr(target, name), rel=1e-12), name
    # the paper's Earth test of the lunar wheel: omega' = sqrt(6) pi predicts omega = pi
    earth = WheelCondition(9.81, 1.5, 0.15, 0.08, math.sqrt(6) * math.pi)
    moon = gsl.predicted_condition(earth, ScalingFactors.earth_test(9.81 / 6))
    assert (moon.gravity, moon.omega) == pytest.approx((9.81 / 6, math.pi))


def test_slip_is_consistent_with_scaled_velocity_and_omega():
    """Eq. B.2: s = 1 - V/(omega D/2) is the same computed on either side."""
    factors = ScalingFactors(6, 0.5, 2)
    target = moon_target()
    test = gsl.predicting_condition(target, factors)
    v_test = 0.7 * test.omega * test.diameter / 2  # slip 0.3 in the test
    v_target = v_test * factors.velocity
    assert 1 - v_target / (target.omega * target.diameter / 2) == pytest.approx(0.3)


def test_predicting_test_scales_the_condition_every_length_and_every_time():
    factors = ScalingFactors(alpha=6, beta=0.5, gamma=2)
    target = moon_target()
    test = gsl.predicting_test(
        target, factors, lengths={"grouser_height": 0.0085}, times={"sink": 0.5, "drive": 2.0, "output_interval": 0.01}
    )
    assert test.condition == gsl.predicting_condition(target, factors)
    assert test.lengths == {"grouser_height": pytest.approx(0.017)}
    assert test.times == pytest.approx(
        {"sink": 0.5 / math.sqrt(3), "drive": 2.0 / math.sqrt(3), "output_interval": 0.01 / math.sqrt(3)}
    )


def test_time_in_test_divides_by_sqrt_alpha_over_gamma():
    assert gsl.time_in_test(6.0, ScalingFactors(alpha=6)) == pytest.approx(6 / math.sqrt(6))


@pytest.mark.parametrize(
    "field, value",
    [
        ("gravity", 0.0),
        ("mass", -1.0),
        ("diameter", float("nan")),
        ("width", float("inf")),
        ("omega", -3.0),
    ],
)
def test_non_positive_or_non_finite_condition_is_refused(field, value):
    kwargs = dict(gravity=9.81, mass=1.0, diameter=0.15, width=0.08, omega=1.0)
    kwargs[field] = value
    with pytest.raises(ScalingError, match=field):
        WheelCondition(**kwargs)


@pytest.mark.parametrize("value", [0, -6, float("nan")])
def test_non_positive_factor_is_refused(value):
    with pytest.raises(ScalingError, match="alpha"):
        ScalingFactors(alpha=value)


def test_gravity_by_name_and_value():
    assert gsl.parse_gravity("moon") == pytest.approx(9.81 / 6)
    assert gsl.parse_gravity("Earth") == pytest.approx(9.81)
    assert gsl.parse_gravity("3.7") == pytest.approx(3.7)
    with pytest.raises(ScalingError, match="pluto"):
        gsl.parse_gravity("pluto")
    with pytest.raises(ScalingError):
        gsl.parse_gravity(-1)


def test_unknown_output_has_no_scaling_rule():
    with pytest.raises(ScalingError, match="Q"):
        gsl.output_factor("Q", ScalingFactors())
