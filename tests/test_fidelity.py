"""Fidelity presets: Rayleigh time step and bed sizing."""

import math

import pytest
from conftest import earth_test_of_moon

from gslrun.errors import ConfigError
from gslrun.model.fidelity import rayleigh_time
from gslrun.model.geometry import WheelGeometry
from gslrun.model.presets import PRESETS, get_fidelity


def test_rayleigh_time_formula():
    # r = 5 mm, rho = 2890, E = 1e7, nu = 0.3 by hand
    g = 1e7 / (2 * 1.3)
    expected = math.pi * 0.005 * math.sqrt(2890 / g) / (0.1631 * 0.3 + 0.8766)
    assert rayleigh_time(0.005, 2890, 1e7, 0.3) == pytest.approx(expected)
    assert expected == pytest.approx(4.655e-4, rel=1e-3)


@pytest.mark.parametrize("name", ["tiny", "quick", "standard", "fine", "reference"])
def test_presets_exist_and_use_the_smallest_grain(name):
    f = get_fidelity(name)
    dt = f.timestep(2890, 0.3)
    assert dt == pytest.approx(f.rayleigh_fraction * rayleigh_time(f.min_radius, 2890, f.youngs_modulus, 0.3))
    assert f.min_radius < f.particle_radius < f.max_radius


def test_presets_get_finer_and_cost_more():
    radii = [PRESETS[n].particle_radius for n in ("tiny", "quick", "standard", "fine", "reference")]
    assert radii == sorted(radii, reverse=True)


def test_bed_length_sized_from_travel_rounded_and_capped():
    f = get_fidelity("standard")
    w = WheelGeometry()
    short = f.bed_length(w, omega=math.pi, drive_time=1.0)
    long = f.bed_length(w, omega=2 * math.pi, drive_time=1.0)
    assert long > short
    travel = 2 * math.pi * w.radius * 1.0 * (1 + f.travel_margin)
    assert long >= travel + 2 * f.start_x(w) - 1e-9
    assert round(long / f.length_quantum, 6) == int(round(long / f.length_quantum))
    assert f.bed_length(w, omega=2 * math.pi, drive_time=100.0) == f.max_bed_length


def test_earth_and_moon_gsl_pair_share_the_bed_length():
    # GSL with alpha = 6: omega * sqrt(6), time / sqrt(6) -> same travel, same bed
    f = get_fidelity("standard")
    w = WheelGeometry()
    moon = f.bed_dims(w, omega=math.pi, drive_time=1.5)
    test = earth_test_of_moon(math.pi, w, drive=1.5)
    earth = f.bed_dims(w, omega=test.condition.omega, drive_time=test.times["drive"])
    assert moon == earth


def test_unknown_preset_and_short_bed_are_config_errors():
    with pytest.raises(ConfigError):
        get_fidelity("ultra")
    with pytest.raises(ConfigError):
        get_fidelity("tiny").bed_dims(WheelGeometry(), 1.0, 1.0, bed_length=0.1)


def test_stiffness_scaling_with_gravity_matches_dimensionless_time_step():
    import dataclasses

    base = get_fidelity("standard")
    assert base.youngs_modulus_at(1.635) == base.youngs_modulus  # off by default
    f = dataclasses.replace(base, stiffness_scales_with_gravity=True)
    assert f.youngs_modulus_at(9.81) == pytest.approx(base.youngs_modulus)
    assert f.youngs_modulus_at(9.81 / 6) == pytest.approx(base.youngs_modulus / 6)
    dt_moon, dt_earth = f.timestep(2890, 0.3, 9.81 / 6), f.timestep(2890, 0.3, 9.81)
    # dt * sqrt(g / D) is the same under both gravities
    assert dt_moon * math.sqrt(9.81 / 6) == pytest.approx(dt_earth * math.sqrt(9.81))


def test_named_changes_are_checked_by_name_and_type():
    from gslrun.errors import ConfigError
    from gslrun.model.presets import get_fidelity

    tiny = get_fidelity("tiny")
    changed = tiny.with_named_changes({"freeze_beyond": 1, "stiffness_scales_with_gravity": True})
    assert changed.freeze_beyond == 1.0 and isinstance(changed.freeze_beyond, float)
    assert changed.stiffness_scales_with_gravity and changed.youngs_modulus == tiny.youngs_modulus
    with pytest.raises(ConfigError, match=r"--set\.radius: not a fidelity field"):
        tiny.with_named_changes({"radius": 1.0}, where="--set")
    with pytest.raises(ConfigError, match=r"fidelity\.freeze_beyond: expected a number or null"):
        tiny.with_named_changes({"freeze_beyond": "far"})


def test_wheel_run_set_reads_values_as_a_study_file_does():
    from gslrun.model.presets import fidelity_with_settings as _with_overrides

    fid = _with_overrides(get_fidelity("standard"), ["youngs_modulus=2e7", "freeze_beyond=null"])
    assert fid.youngs_modulus == 2e7 and fid.freeze_beyond is None
    with pytest.raises(ConfigError, match="--set fidelity.youngs_modulus: expected a number"):
        _with_overrides(get_fidelity("standard"), ["youngs_modulus=stiff"])


def test_parked_far_field_slabs_tile_the_bed_ahead_of_the_window():
    import dataclasses

    from gslrun.run.wheel_run import freeze_window

    fid = get_fidelity("standard")
    wheel = WheelGeometry()
    x0, length = 0.16, 1.3
    win = freeze_window(fid, wheel, v_rim=0.5, chunk_time=0.05, x_start=x0, length=length)
    park = win["park"]
    slabs = park["slabs"]
    assert park["shell"] == pytest.approx(4 * fid.max_radius)  # two of the largest grains
    assert slabs[0]["lo"] == pytest.approx(x0 + win["ahead"] + park["shell"])
    assert slabs[-1]["hi"] is None  # the last slab runs to the far wall
    for a, b in zip(slabs, slabs[1:]):
        assert a["hi"] == pytest.approx(b["lo"])  # contiguous: no grain left out
        assert a["hi"] - a["lo"] >= park["shell"] - 1e-12
    assert length - slabs[-1]["lo"] >= 0.5 * park["slab_width"]
    # a slab is at least one chunk's advance of the window
    assert park["slab_width"] >= 0.5 * 0.05 * (1 + fid.travel_margin) - 1e-12
    resident = freeze_window(dataclasses.replace(fid, park_far_field=False), wheel, 0.5, 0.05, x0, length)
    assert resident["park"] is None and resident["ahead"] == win["ahead"]
    assert freeze_window(dataclasses.replace(fid, freeze_beyond=None), wheel, 0.5, 0.05, x0, length) is None


def test_park_far_field_must_be_a_flag():
    with pytest.raises(ConfigError, match="park_far_field"):
        get_fidelity("standard").with_named_changes({"park_far_field": 1.0})
