"""The calibration tests on the real LIGGGHTS binary, at the `tiny` size.

Tiny: grains of 6.5 mm radius, a 10 x 10 grain shear box and a 12-grain
mould; about 100 s of solver time in all, two solver processes at once
(GSLRUN_TEST_JOBS sets how many).

What is shown:
- a cohesionless material gives a cohesion near zero compared with the
  stresses (the intercept of a small box is not exactly 0: see the bound);
- raising the sliding friction raises phi;
- raising the cohesion energy density makes the soil stronger at low stress;
- the shipped FJS-1 material is a Mohr-Coulomb soil (R^2 >= 0.95) with c > 0;
- the loose-pour bulk density lies between random loose and random close
  packing of the grains.
"""

from __future__ import annotations

import os
import shutil
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np
import pytest

from gslrun.calibration.bulk_density import RANDOM_CLOSE_PACKING, RANDOM_LOOSE_PACKING_FRICTIONAL
from gslrun.calibration.mohr_coulomb import fit
from gslrun.calibration.runner import Slots, run_bulk_density, run_fill, run_shear
from gslrun.calibration.settings import settings_for
from gslrun.model.materials import load_material
from gslrun.run.engine import LaunchProfile

ROOT = Path(__file__).resolve().parent.parent
MATERIAL = ROOT / "studies" / "materials" / "fjs1.yaml"
# The trend contrasts below were sized on the untuned cdt soil; they keep it
# whatever soil ships (the shipped one has its own test).
TREND_BASE = ROOT / "tests" / "data" / "fjs1-untuned.yaml"

pytestmark = [
    pytest.mark.solver,
    pytest.mark.skipif(shutil.which("liggghts") is None, reason="LIGGGHTS binary not installed"),
]

# Contrasts are wide on purpose: a 600-grain specimen is one random packing,
# and another packing of the same soil (any change of the neighbour skin
# makes one) moves phi by a few degrees.
BASE = {"sliding_friction": 0.2, "rolling_friction": 0.1, "cohesion_energy_density": 0.0}
VARIANTS = {
    "cohesionless": BASE,
    "high_friction": {**BASE, "sliding_friction": 0.9},
    # (6e5 J/m3 at this E = 5e6 Pa made a specimen so loose that the fit
    # broke down: phi 6 deg, R^2 0.89)
    "cohesive": {**BASE, "cohesion_energy_density": 3.0e5},
    "shipped": {},  # studies/materials/fjs1.yaml as it is
}
# Higher than the calibration's defaults: the small box's own intercept is a
# fixed force per unit box width, so it weighs less against larger stresses.
STRESSES = (4.0e3, 8.0e3, 16.0e3)


def _shear_fit(material, settings, root, slots, profile):
    fill = run_fill(material, settings, root, slots, profile)
    with ThreadPoolExecutor(max_workers=len(settings.normal_stresses)) as pool:
        shears = list(
            pool.map(lambda s: run_shear(material, settings, root, fill, s, slots, profile), settings.normal_stresses)
        )
    res = [s["shear"] for s in shears]
    return fit([r["sigma_peak"] for r in res], [r["tau_peak"] for r in res]), res


@pytest.fixture(scope="module")
def results(tmp_path_factory):
    root = tmp_path_factory.mktemp("calib")
    base = load_material(MATERIAL)
    settings = settings_for("tiny", STRESSES)
    slots = Slots(int(os.environ.get("GSLRUN_TEST_JOBS", "2")))
    profile = LaunchProfile(timeout_s=600)
    out = {}
    with ThreadPoolExecutor(max_workers=len(VARIANTS) + 1) as pool:
        trend = load_material(TREND_BASE)
        futures = {
            name: pool.submit(
                _shear_fit, base if name == "shipped" else trend.with_contact(**p), settings, root, slots, profile
            )
            for name, p in VARIANTS.items()
        }
        bulk = pool.submit(run_bulk_density, trend.with_contact(**BASE), settings, root, slots, profile)
        for name, f in futures.items():
            out[name] = f.result()
        out["bulk"] = bulk.result()["bulk_density"]
    out["grain_density"] = base.grain_density
    return out


def test_cohesionless_cohesion_is_small_against_the_stresses(results):
    mc, res = results["cohesionless"]
    sigma = np.array([r["sigma_peak"] for r in res])
    # A 10-grain box has an intercept of its own (wall and edge effects,
    # stress-dependent dilatancy); it stays a small part of the stresses.
    assert abs(mc.cohesion) < 0.15 * sigma.mean(), (mc, sigma)
    assert 10.0 < mc.friction_angle < 45.0
    assert all(r["lost_grains"] == 0 for r in res)
    # the servo held each target normal stress
    for r in res:
        assert r["plate_stress_mean"] == pytest.approx(r["normal_stress_nominal"], rel=0.15)


def test_more_sliding_friction_gives_a_larger_friction_angle(results):
    low, _ = results["cohesionless"]
    high, _ = results["high_friction"]
    assert high.friction_angle > low.friction_angle + 2.0, (low, high)


def test_more_cohesion_energy_gives_a_stronger_soil_at_low_stress(results):
    none, res_none = results["cohesionless"]
    coh, res_coh = results["cohesive"]
    # SJKR cohesion grows with the contact area, so in this 10-grain box much of
    # it shows up as friction and the intercept alone is noise (measured with
    # the corrected servo and settling: c +245 Pa, phi +8.5 deg; before them
    # c +1150 and +550 Pa for two packings). The soil's strength where
    # cohesion weighs most, at the lowest stress, rises by a third.
    low = 0  # STRESSES are in ascending order
    assert res_coh[low]["tau_peak"] > 1.15 * res_none[low]["tau_peak"], (res_none[low], res_coh[low])
    assert coh.cohesion + coh.slope * 1e4 > none.cohesion + none.slope * 1e4, (none, coh)


def test_the_shipped_material_is_a_cohesive_mohr_coulomb_soil(results):
    mc, res = results["shipped"]
    assert mc.r_squared >= 0.95, mc
    assert mc.cohesion > 0.0, mc
    assert all(r["lost_grains"] == 0 for r in res)


def test_bulk_density_between_loose_and_close_packing(results):
    b = results["bulk"]
    phi = b["bulk_density"] / results["grain_density"]
    assert phi == pytest.approx(b["solid_fraction"])
    assert RANDOM_LOOSE_PACKING_FRICTIONAL < phi < RANDOM_CLOSE_PACKING, b
    assert b["grains"] > 100


def test_a_softened_soil_below_the_si_floor_is_poured_and_weighed(tmp_path):
    """E < 5e6 Pa (the E ~ g soil at lunar gravity) needs `soft_particles yes`,
    or LIGGGHTS stops at the first deck; with it the pour runs and weighs a
    packing like any other, and a stiff soil's deck does not carry the switch."""
    from dataclasses import replace

    from gslrun.model.presets import get_fidelity

    tiny = get_fidelity("tiny")
    soft = settings_for(replace(tiny, youngs_modulus=2.0e6))
    material = load_material(TREND_BASE).with_contact(**BASE)
    got = run_bulk_density(material, soft, tmp_path / "soft", Slots(1), LaunchProfile(timeout_s=600))
    b = got["bulk_density"]
    assert RANDOM_LOOSE_PACKING_FRICTIONAL < b["solid_fraction"] < RANDOM_CLOSE_PACKING, b
    decks = {p.parent.parent.name: p.read_text() for p in tmp_path.glob("*/*/bulk_density.in")}
    assert "soft_particles yes" in decks["soft"]

    from gslrun.calibration import bulk_density, runner
    from gslrun.scene import decks as deckio

    stiff = settings_for(tiny)
    ctx = bulk_density.context(material.as_poured(), stiff, tmp_path)
    text = deckio.render(
        bulk_density.TEMPLATE,
        tmp_path / "stiff.in",
        {"s": ctx, "contact": runner._contact(material.as_poured(), stiff)},
    ).read_text()
    assert "soft_particles" not in text
