"""How dense a settled packing is: bulk density from grain positions. No I/O.

The wheel bed and the calibration mould are poured differently, so the
bed reports its own bulk density beside the calibrated minimum bulk density
(`bed.json`, docs/results/soil-calibration.md).
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd


def core_bulk_density(
    atoms: pd.DataFrame, box: tuple[float, float, float, float, float, float], margin: float
) -> dict[str, float]:
    """Bulk density [kg/m3] of the grains whose centres lie in ``box`` shrunk by ``margin``.

    ``box`` is (xlo, xhi, ylo, yhi, zlo, ztop). Counting whole grains by their
    centres is an unbiased estimate of the solid fraction of a uniform packing
    (grains cut by the faces average out); the margin keeps the layers that
    walls, floor and surface loosen out of it.
    """
    xlo, xhi, ylo, yhi, zlo, ztop = box
    lo = np.array([xlo, ylo, zlo]) + margin
    hi = np.array([xhi, yhi, ztop]) - margin
    if np.any(hi <= lo):
        raise ValueError("the bed is too small for a core volume clear of its walls and surface")
    soil = atoms[atoms["type"] == 1]
    xyz = soil[["x", "y", "z"]].to_numpy()
    inside = np.all((xyz >= lo) & (xyz < hi), axis=1)
    d = soil["diameter"].to_numpy()[inside]
    rho = soil["density"].to_numpy()[inside]
    mass = float(np.sum(rho * math.pi / 6.0 * d**3))
    volume = float(np.prod(hi - lo))
    solid = float(np.sum(math.pi / 6.0 * d**3)) / volume
    return {"bulk_density": mass / volume, "solid_fraction": solid, "grains": int(inside.sum()), "volume": volume}


__all__ = ["core_bulk_density"]
