"""Bulk density from grain positions (gslrun/law/packing.py)."""

import math

import numpy as np
import pandas as pd
import pytest

from gslrun.law.packing import core_bulk_density


def _simple_cubic(n: int, d: float, rho: float) -> pd.DataFrame:
    """n^3 touching spheres on a cubic lattice: solid fraction pi/6 exactly."""
    c = (np.arange(n) + 0.5) * d
    x, y, z = (a.ravel() for a in np.meshgrid(c, c, c, indexing="ij"))
    return pd.DataFrame({"id": np.arange(x.size) + 1, "type": 1, "diameter": d, "density": rho, "x": x, "y": y, "z": z})


def test_a_cubic_lattice_has_solid_fraction_pi_over_six():
    d, rho = 0.01, 2890.0
    atoms = _simple_cubic(12, d, rho)
    out = core_bulk_density(atoms, (0, 12 * d, 0, 12 * d, 0, 12 * d), margin=2 * d)
    assert out["solid_fraction"] == pytest.approx(math.pi / 6, rel=1e-9)
    assert out["bulk_density"] == pytest.approx(rho * math.pi / 6, rel=1e-9)
    assert out["grains"] == 8**3


def test_grains_of_other_types_are_not_soil():
    d = 0.01
    atoms = _simple_cubic(8, d, 2890.0)
    atoms.loc[atoms.index[:10], "type"] = 3
    full = core_bulk_density(_simple_cubic(8, d, 2890.0), (0, 8 * d, 0, 8 * d, 0, 8 * d), margin=0.0)
    part = core_bulk_density(atoms, (0, 8 * d, 0, 8 * d, 0, 8 * d), margin=0.0)
    assert part["grains"] == full["grains"] - 10


def test_a_bed_thinner_than_its_margins_is_refused():
    atoms = _simple_cubic(3, 0.01, 2890.0)
    with pytest.raises(ValueError, match="too small"):
        core_bulk_density(atoms, (0, 0.03, 0, 0.03, 0, 0.03), margin=0.02)
