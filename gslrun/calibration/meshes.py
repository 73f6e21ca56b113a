"""ASCII STL meshes for the calibration scenes: split shear box, servo plate, mould.

Pure geometry, SI units (m). Every triangle is non-degenerate and every planar
face is split into a few large triangles, so LIGGGHTS' mesh checks (no
collinear triangles, at most 5 neighbours per element) pass.

Frame of the shear box: the box footprint is [0, L] x [0, W] in x, y; the
lower half spans z in [0, h_split], the upper half [h_split, h_top]. The lower
half moves in +x during shear; both halves carry a horizontal flange in the
split plane, reaching ``flange`` beyond the walls, so grains never fall out of
the gap that opens when the halves slide apart. The upper half may stand a
small ``split_gap`` above the lower one (less than a grain: nothing leaks),
so that grains of the lower half that stand a little proud of the shear
plane pass under the fixed half's wall instead of being ploughed by its edge.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from ..io.stl import stl_text

Vec = tuple[float, float, float]
Tri = tuple[Vec, Vec, Vec]


def _sub(a: Vec, b: Vec) -> Vec:
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def _cross(a: Vec, b: Vec) -> Vec:
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def _normal(t: Tri) -> Vec:
    n = _cross(_sub(t[1], t[0]), _sub(t[2], t[0]))
    length = math.sqrt(n[0] ** 2 + n[1] ** 2 + n[2] ** 2)
    if length <= 0.0:
        raise ValueError(f"degenerate triangle {t}")
    return (n[0] / length, n[1] / length, n[2] / length)


def quad(a: Vec, b: Vec, c: Vec, d: Vec) -> list[Tri]:
    """Two triangles for the planar quad a-b-c-d (in order around its edge)."""
    return [(a, b, c), (a, c, d)]


def write_stl(path: Path, name: str, triangles: Sequence[Tri]) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(stl_text(name, triangles))
    tmp.replace(path)
    return path


def _walls(length: float, width: float, z0: float, z1: float) -> list[Tri]:
    """Four vertical walls around [0, L] x [0, W] between z0 and z1."""
    L, W = length, width
    return (
        quad((0, 0, z0), (L, 0, z0), (L, 0, z1), (0, 0, z1))
        + quad((L, 0, z0), (L, W, z0), (L, W, z1), (L, 0, z1))
        + quad((L, W, z0), (0, W, z0), (0, W, z1), (L, W, z1))
        + quad((0, W, z0), (0, 0, z0), (0, 0, z1), (0, W, z1))
    )


def _flange(length: float, width: float, z: float, reach: float) -> list[Tri]:
    """A horizontal frame in the plane z, from the box outline out by reach."""
    L, W, f = length, width, reach
    # four trapezoids around the rim, each split into two triangles
    return (
        quad((0, 0, z), (-f, -f, z), (L + f, -f, z), (L, 0, z))
        + quad((L, 0, z), (L + f, -f, z), (L + f, W + f, z), (L, W, z))
        + quad((L, W, z), (L + f, W + f, z), (-f, W + f, z), (0, W, z))
        + quad((0, W, z), (-f, W + f, z), (-f, -f, z), (0, 0, z))
    )


@dataclass(frozen=True)
class ShearBoxGeometry:
    """Split box for direct shear (m)."""

    length: float  # along x, the shear direction
    width: float  # along y
    h_split: float  # height of the lower half (the shear plane)
    h_top: float  # top of the upper half's walls
    flange: float  # reach of the split-plane flanges beyond the walls
    plate_gap: float  # clearance between the top plate and the walls
    split_gap: float = 0.0  # vertical gap between the halves (smaller than any grain)

    @property
    def area(self) -> float:
        return self.length * self.width


def lower_half(g: ShearBoxGeometry) -> list[Tri]:
    """Bottom, four walls and the split-plane flange of the moving half."""
    L, W = g.length, g.width
    bottom = quad((0, 0, 0), (0, W, 0), (L, W, 0), (L, 0, 0))
    return bottom + _walls(L, W, 0.0, g.h_split) + _flange(L, W, g.h_split, g.flange)


def upper_half(g: ShearBoxGeometry) -> list[Tri]:
    """Four walls and the flange of the fixed half, ``split_gap`` above the lower half."""
    z0 = g.h_split + g.split_gap
    return _walls(g.length, g.width, z0, g.h_top) + _flange(g.length, g.width, z0, g.flange)


def top_plate(g: ShearBoxGeometry, z: float) -> list[Tri]:
    """Square loading plate at height z, inset by plate_gap from the walls."""
    e = g.plate_gap
    L, W = g.length, g.width
    return quad((e, e, z), (L - e, e, z), (L - e, W - e, z), (e, W - e, z))


def write_shear_box(folder: Path, g: ShearBoxGeometry, plate_z: float) -> dict[str, Path]:
    """Write lower.stl, upper.stl and plate.stl into folder."""
    folder = Path(folder)
    return {
        "lower": write_stl(folder / "calib_lower.stl", "lower", lower_half(g)),
        "upper": write_stl(folder / "calib_upper.stl", "upper", upper_half(g)),
        "plate": write_stl(folder / "calib_plate.stl", "plate", top_plate(g, plate_z)),
    }


def mould_wall(radius: float, height: float, n_sides: int = 32, n_rings: int = 2) -> list[Tri]:
    """Lateral surface of a cylindrical mould (axis z, centre at the origin).

    The bottom is the floor of the scene (a plane wall), so the mould is open
    at both ends here. n_rings strips keep the triangles' aspect ratio sane.
    """
    if n_sides < 8:
        raise ValueError("a mould needs at least 8 sides")
    tris: list[Tri] = []
    for k in range(n_rings):
        z0 = height * k / n_rings
        z1 = height * (k + 1) / n_rings
        for i in range(n_sides):
            a0 = 2 * math.pi * i / n_sides
            a1 = 2 * math.pi * (i + 1) / n_sides
            p00 = (radius * math.cos(a0), radius * math.sin(a0), z0)
            p10 = (radius * math.cos(a1), radius * math.sin(a1), z0)
            p11 = (radius * math.cos(a1), radius * math.sin(a1), z1)
            p01 = (radius * math.cos(a0), radius * math.sin(a0), z1)
            tris += quad(p00, p10, p11, p01)
    return tris


def polygon_area(radius: float, n_sides: int) -> float:
    """Area of the regular n-gon inscribed in a circle of this radius."""
    return 0.5 * n_sides * radius**2 * math.sin(2 * math.pi / n_sides)


def write_mould(folder: Path, radius: float, height: float, n_sides: int = 32) -> Path:
    return write_stl(Path(folder) / "calib_mould.stl", "mould", mould_wall(radius, height, n_sides))
