"""Minimum (loose) bulk density: pour into a cylindrical mould, strike off, weigh.

The grains are poured in layers: each layer is inserted at rest in a short
column (``Sizes.pour_layer`` grains tall) one grain above the highest grain
already poured, and falls onto them from that small height (the spirit of
the standard loose-fill method, funnel held just above the surface). Pouring
stops once the heap stands a grain above the rim. After they settle, every grain whose centre lies above the rim is
deleted (the strike-off), and so is whatever spilled outside. Bulk density =
mass left / volume of the mould (the inscribed polygon the mesh really is).
"""

from __future__ import annotations

import math
import re
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

from ..errors import ParseError
from ..model.materials import Material
from .meshes import polygon_area, write_mould
from .settings import CalibrationSettings

TEMPLATE = "calib_bulk_density.j2"
MOULD_SIDES = 48

# Packing fractions of equal spheres, for sanity bounds: random loose packing
# ~0.555 (Onoda & Liniger 1990, in the limit of vanishing gravity), down to
# 4 / (4 + 2 sqrt 3) = 0.536 for infinitely frictional spheres (Song, Wang &
# Makse 2008); random close packing ~0.64 (Scott & Kilgour 1969). Rolling
# resistance and cohesion let grains settle looser than either RLP value.
RANDOM_LOOSE_PACKING = 0.555
RANDOM_LOOSE_PACKING_FRICTIONAL = 4.0 / (4.0 + 2.0 * 3.0**0.5)
RANDOM_CLOSE_PACKING = 0.64


@dataclass(frozen=True)
class MouldGeometry:
    radius: float  # circumscribed radius of the polygonal mould [m]
    height: float  # rim height [m]
    n_sides: int

    @property
    def volume(self) -> float:
        return polygon_area(self.radius, self.n_sides) * self.height


#: How many times the volume's layer count the pour may take (see context()).
COHESIVE_LAYER_FACTOR = 3
#: Bump when the bulk deck's Python-side layout changes (re-keys bulk cases only).
BULK_DECK_VERSION = 2


def mould_geometry(settings: CalibrationSettings) -> MouldGeometry:
    d = settings.diameter
    return MouldGeometry(
        radius=0.5 * settings.sizes.mould_diameter * d, height=settings.sizes.mould_height * d, n_sides=MOULD_SIDES
    )


def context(material: Material, settings: CalibrationSettings, folder: Path) -> dict[str, Any]:
    """Numbers for ``calib_bulk_density.j2``; writes the mould mesh into ``folder``."""
    g = mould_geometry(settings)
    write_mould(folder, g.radius, g.height, g.n_sides)
    d = settings.diameter
    rmax = settings.fidelity.max_radius
    # inscribed circle of the polygon, less a grain: the pour stays inside
    r_in = g.radius * math.cos(math.pi / g.n_sides)
    pour_radius = r_in - 1.05 * rmax
    dt = settings.timestep(material.grain_density, material.poisson_ratio)
    thermo = max(1, int(round(0.01 / dt)))
    spill = 0.5 * g.radius + 4 * d
    layer_height = settings.sizes.pour_layer * d
    # a layer at volume fraction f settles to ~f/0.55 of its height
    per_layer = layer_height * settings.pour_fraction / 0.55
    # The pour goes on until the wall is covered. Grains above the rim leave
    # after every layer, so a cohesive soil, whose grains stick where they land
    # instead of rolling to the wall, needs many more layers than its volume:
    # k_c 2.5e5 J/m3 left the wall cells 1-8 mm low after 14 layers (mu 0.6,
    # mu_r 0.3 epsd2, standard). The deck stops at the first full layer, so
    # the cap costs a free-flowing soil nothing.
    heap = g.radius
    n_layers = COHESIVE_LAYER_FACTOR * (int(math.ceil((g.height + heap) / per_layer)) + 3)
    fall = math.sqrt(2.0 * (layer_height + 2 * d) / settings.gravity)
    layer_steps = int(math.ceil(settings.pour_layer_wait * fall / dt / thermo)) * thermo
    pour_top = g.height + heap + layer_height + 3 * d
    return {
        **settings.deck_context(material, settle_max_chunks=80),
        "domain": (-g.radius - spill, g.radius + spill, -g.radius - spill, g.radius + spill, -d, pour_top + 2 * d),
        "mesh_mould": "calib_mould.stl",
        "mould_radius": g.radius,
        "rim_height": g.height,
        "pour_radius": pour_radius,
        "pour_zlo": rmax * 1.05,
        "pour_fraction": settings.pour_fraction,
        "pour_layers": n_layers,
        "layer_gap": 1.05 * rmax,
        "layer_height": layer_height,
        "layer_steps": layer_steps,
        "layer_seeds": [settings.layer_seed(k) for k in range(n_layers)],
        "wall_cells": wall_cells(r_in, d),
        "cell_zlo": g.height - 4 * d,
        # full: along the wall a grain's top reaches the rim (its centre within a radius of it)
        "full_height": g.height - 0.5 * d,
        # the share of the cross-section each wall cell stands for: an eighth of
        # the ring three grains wide inside the wall
        "wall_cell_area": math.pi * (r_in**2 - (r_in - 3 * d) ** 2) / WALL_CELLS,
        "geometry": {**asdict(g), "volume": g.volume},
    }


WALL_CELLS = 8


def wall_cells(inscribed_radius: float, d: float) -> list[tuple[float, float, float, float]]:
    """(xlo, xhi, ylo, yhi) of square columns two grains wide along the mould's wall.

    The deck counts the mould full when each holds a grain above the rim.
    """
    rc = inscribed_radius - 1.5 * d
    cells = []
    for k in range(WALL_CELLS):
        a = 2.0 * math.pi * k / WALL_CELLS
        x, y = rc * math.cos(a), rc * math.sin(a)
        cells.append((x - d, x + d, y - d, y + d))
    return cells


@dataclass(frozen=True)
class BulkDensityResult:
    bulk_density: float  # [kg/m3]
    solid_fraction: float  # bulk density / grain density
    mass: float  # [kg] in the mould after the strike-off
    grains: int
    mould_volume: float  # [m3]
    poured_grains: int
    layer_height: float  # [m] each pour layer starts this tall, one grain above the surface
    wall_deficit: float = 0.0  # bound on the empty share of the mould along its wall (0: full)

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)


_RESULT = re.compile(r"calib: result grains (\S+) mass (\S+) top (\S+)")
_NOT_FULL = re.compile(r"calib: mould not full after")
_POURED = re.compile(r"calib: poured grains (\S+) top (\S+)")
_WALL_CELLS = re.compile(r"calib: wall cells top ((?:\S+ )+)rim (\S+)")

#: A mould left low at its wall reads low by at most this share of its mass,
#: or it is refused. Cohesive soils bridge over a pocket: k_c 5.6e5 J/m3 left
#: one of 8 wall cells 3.6 mm low after 42 layers, a bound of 0.1 %.
MAX_WALL_DEFICIT = 0.005


def wall_deficit(stdout: str, full_height: float, cell_area: float, mould_volume: float) -> float:
    """Upper bound on the share of the mould's volume left empty along its wall.

    Each wall cell stands for ``cell_area`` of the mould's cross-section (an
    eighth of a ring three grains wide at the wall); a cell whose top grain is
    below ``full_height`` counts its whole area as empty down to that grain.
    """
    m = _WALL_CELLS.search(stdout)
    if m is None:
        raise ParseError("bulk density: the deck printed no wall cell heights")
    tops = [float(v) for v in m.group(1).split()]
    return sum(max(0.0, full_height - t) for t in tops) * cell_area / mould_volume


def read_result(
    stdout: str,
    mould_volume: float,
    grain_density: float,
    layer_height: float,
    full_height: float | None = None,
    cell_area: float | None = None,
) -> BulkDensityResult:
    deficit = 0.0
    if _NOT_FULL.search(stdout):
        if full_height is not None and cell_area is not None:
            deficit = wall_deficit(stdout, full_height, cell_area, mould_volume)
        if full_height is None or cell_area is None or deficit > MAX_WALL_DEFICIT:
            bound = f" (up to {100 * deficit:.2g} % of its volume)" if deficit else ""
            raise ParseError(
                "bulk density: the mould was not full at its wall after the last pour "
                f"layer{bound}, so its mass would read low; nothing is reported"
            )
    m = _RESULT.search(stdout)
    p = _POURED.search(stdout)
    if m is None or p is None:
        raise ParseError("bulk density: the deck printed no result line (did the run finish?)")
    mass = float(m.group(2))
    rho = mass / mould_volume
    return BulkDensityResult(
        bulk_density=rho,
        solid_fraction=rho / grain_density,
        mass=mass,
        grains=int(float(m.group(1))),
        mould_volume=mould_volume,
        poured_grains=int(float(p.group(1))),
        layer_height=layer_height,
        wall_deficit=deficit,
    )
