"""The sink-in ends when the wheel has settled (no solver): the criterion in a run's
own units, the same in dimensionless form for a GSL pair, and in the deck only when on."""

import math

import pytest
from conftest import earth_test_of_moon, tiny_drive_context

from gslrun.errors import ConfigError
from gslrun.law import gsl
from gslrun.model.geometry import WheelGeometry
from gslrun.model.presets import get_fidelity
from gslrun.run import wheel_run
from gslrun.scene import decks


def test_a_gsl_pair_is_held_to_one_dimensionless_criterion():
    fid, wheel = get_fidelity("standard"), WheelGeometry()
    test = earth_test_of_moon(math.pi, wheel)
    found = {}
    for g, d in ((gsl.GRAVITY_BY_NAME["moon"], wheel.diameter), (test.condition.gravity, test.condition.diameter)):
        dt = fid.timestep(2890.0, 0.3, g)
        settle = wheel_run.sink_settle(fid, WheelGeometry(diameter=d), g, dt)
        found[g] = (
            settle["speed"] / math.sqrt(g * d),
            settle["accel"] / g,
            settle["check_steps"] * dt / math.sqrt(d / g),
            settle["checks"],
        )
    moon, earth = found.values()
    assert moon[0] == pytest.approx(earth[0]) == pytest.approx(fid.sink_settle_speed)
    assert moon[1] == pytest.approx(earth[1]) == pytest.approx(fid.sink_settle_force)
    assert moon[2] == pytest.approx(earth[2], rel=0.01)  # within a step of 0.25 sqrt(D/g)
    assert moon[3] == earth[3] == 2


def test_a_fixed_sink_in_when_the_speed_tolerance_is_null():
    fid = get_fidelity("tiny").with_named_changes({"sink_settle_speed": None})
    assert wheel_run.sink_settle(fid, WheelGeometry(), 9.81, 1e-4) is None
    with pytest.raises(ConfigError, match="fidelity.sink_settle_checks"):
        get_fidelity("tiny").with_named_changes({"sink_settle_checks": 1.5})
    with pytest.raises(ConfigError, match="fidelity.sink_settle_force"):
        get_fidelity("tiny").with_named_changes({"sink_settle_force": 0})


def _deck(**changes):
    ctx = tiny_drive_context(get_fidelity("tiny").with_named_changes(changes), omega=7.7, sink_time=0.2)
    return ctx, decks.render_text("wheel_drive.j2", ctx)


def test_the_deck_checks_settling_between_sink_chunks_only_when_on():
    ctx, deck = _deck()
    assert ctx["sink_chunk_steps"] == ctx["settle"]["check_steps"]
    assert ctx["sink_chunks"] * ctx["sink_chunk_steps"] >= ctx["sink_steps"]  # the loop reaches the cap
    assert "GSLRUN_SETTLE" in deck and f'{ctx["settle"]["checks"]}" then "variable settled equal 1"' in deck
    ctx, deck = _deck(sink_settle_speed=None)
    assert ctx["settle"] is None and "GSLRUN_SETTLE" not in deck and "settled=${settled}" in deck
