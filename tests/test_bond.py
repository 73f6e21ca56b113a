import math

import pytest

from gslrun.errors import ConfigError
from gslrun.law import bond


def test_contact_length_is_the_leading_chord():
    # a wheel sunk by its radius would touch over its whole radius
    assert bond.contact_length(0.2, 0.1 - 1e-12) == pytest.approx(0.1)
    assert bond.contact_length(0.2, 0.01) == pytest.approx(math.sqrt(0.2 * 0.01 - 1e-4))


def test_the_earth_test_presses_alpha_times_harder_at_equal_sinkage():
    moon = bond.ground_pressure(3.0, 9.81 / 6, 0.08, 0.18, 0.005)
    earth = bond.ground_pressure(3.0, 9.81, 0.08, 0.18, 0.005)
    assert earth / moon == pytest.approx(6.0)
    # so a cohesion that does not scale with gravity is 6x less important in the test
    assert (
        bond.cohesion_ratio(2400, 3.0, 9.81 / 6, 0.08, 0.18, 0.005)
        / bond.cohesion_ratio(2400, 3.0, 9.81, 0.08, 0.18, 0.005)
    ) == pytest.approx(6.0)


def test_a_cohesionless_soil_has_ratio_zero():
    assert bond.cohesion_ratio(0.0, 3.0, 9.81, 0.08, 0.18, 0.005) == 0.0


@pytest.mark.parametrize("args", [(0.2, 0.0), (0.2, 0.1), (0.2, float("nan")), (-1.0, 0.01)])
def test_impossible_geometry_is_refused(args):
    with pytest.raises(ConfigError):
        bond.contact_length(*args)


def test_negative_cohesion_is_refused():
    with pytest.raises(ConfigError, match="cohesion"):
        bond.cohesion_ratio(-1.0, 3.0, 9.81, 0.08, 0.18, 0.005)
