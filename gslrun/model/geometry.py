"""Wheel geometry and its ASCII STL mesh.

The wheel is a closed polygonal cylinder (rim of diameter ``D``, width ``B``,
closed by two flat side discs) plus ``n_grousers`` grousers, each a closed
rectangular plate of real thickness standing on the rim across its whole
width.  The plates are separate closed bodies slightly embedded in the rim,
so no edge is shared by more than two triangles: every triangle has exactly
three edge neighbours (LIGGGHTS refuses more than five), none is degenerate.

Frame: the axle is along +y; x along the bed, z up.  The mesh is written
centred on ``center`` so that it can be placed in the box without ``move``.
Pure functions, no I/O except :func:`write_wheel_stl`.
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import ConfigError
from ..io.stl import stl_text

__all__ = [
    "WheelGeometry",
    "wheel_triangles",
    "wheel_stl_text",
    "write_wheel_stl",
    "mesh_report",
]


@dataclass(frozen=True)
class WheelGeometry:
    """Rigid grouser wheel.  Defaults are the paper's wheel (Omura & Ishigami).

    ``mass`` is ASSUMED: the paper does not give the wheel mass.  3.0 kg is a
    typical single-wheel test-bed load for a 150 mm x 80 mm wheel (about 30 N
    on Earth, 5 N on the Moon) and keeps the ground pressure moderate.
    """

    diameter: float = 0.150  # rim diameter D [m]
    width: float = 0.080  # B [m]
    n_grousers: int = 24
    grouser_height: float = 0.0085  # radial height above the rim [m]
    grouser_thickness: float = 0.002  # plate thickness [m]
    mass: float = 3.0  # M [kg], assumed (see docstring)
    rim_segments_per_grouser: int = 4  # mesh resolution of the rim polygon

    def __post_init__(self) -> None:
        """Refuse a wheel the mesh cannot make; the message names the field."""
        for name in ("diameter", "width", "mass", "grouser_height", "grouser_thickness"):
            value = getattr(self, name)
            if not isinstance(value, numbers.Real) or isinstance(value, bool) or not math.isfinite(value):
                raise ConfigError(f"{name}: must be a finite number, got {value!r}")
        if isinstance(self.n_grousers, bool) or not isinstance(self.n_grousers, numbers.Integral):
            raise ConfigError(f"n_grousers: must be an integer, got {self.n_grousers!r}")
        for name in ("diameter", "width", "mass"):
            if getattr(self, name) <= 0:
                raise ConfigError(f"{name}: must be positive, got {getattr(self, name)!r}")
        if self.n_grousers < 0 or self.grouser_height < 0:
            raise ConfigError("n_grousers and grouser_height: must not be negative")
        if self.n_grousers and (self.grouser_thickness <= 0 or self.grouser_height <= 0):
            raise ConfigError("grouser_thickness and grouser_height: must be positive when n_grousers > 0")
        if self.n_grousers and self.grouser_thickness * self.n_grousers >= math.pi * self.diameter:
            raise ConfigError(
                f"n_grousers: {self.n_grousers} grousers {self.grouser_thickness * 1e3:g} mm thick do not fit "
                f"around a rim of {math.pi * self.diameter * 1e3:.0f} mm"
            )
        if self.grouser_height > self.diameter:
            raise ConfigError(
                f"grouser_height: {self.grouser_height:g} m is taller than the rim's diameter ({self.diameter:g} m)"
            )

    @property
    def radius(self) -> float:
        return self.diameter / 2.0

    @property
    def outer_radius(self) -> float:
        """Radius of the grouser tips (the wheel's bounding radius)."""
        if self.n_grousers == 0:
            return self.radius
        half_t = self.grouser_thickness / 2.0
        tip = self.radius + self.grouser_height
        return math.hypot(tip, half_t)

    @property
    def n_rim_segments(self) -> int:
        if self.n_grousers == 0:
            return 96
        return max(24, self.n_grousers * self.rim_segments_per_grouser)

    def to_dict(self) -> dict:
        return {
            "diameter": self.diameter,
            "width": self.width,
            "n_grousers": self.n_grousers,
            "grouser_height": self.grouser_height,
            "grouser_thickness": self.grouser_thickness,
            "mass": self.mass,
            "rim_segments_per_grouser": self.rim_segments_per_grouser,
        }


def _xz(radius: float, angle: float) -> tuple[float, float]:
    return radius * math.cos(angle), radius * math.sin(angle)


def _quad(a, b, c, d) -> list[tuple]:
    """Two triangles of the planar quad a-b-c-d (counter-clockwise)."""
    return [(a, b, c), (a, c, d)]


def _box_triangles(corners: np.ndarray) -> list[tuple]:
    """12 outward triangles of a hexahedron given 8 corners.

    Corner order: bottom face 0-1-2-3 (counter-clockwise seen from outside the
    bottom, i.e. from below), top face 4-5-6-7 above 0-1-2-3.
    """
    c = [tuple(p) for p in corners]
    tris: list[tuple] = []
    tris += _quad(c[0], c[3], c[2], c[1])  # bottom (seen from below)
    tris += _quad(c[4], c[5], c[6], c[7])  # top
    tris += _quad(c[0], c[1], c[5], c[4])
    tris += _quad(c[1], c[2], c[6], c[5])
    tris += _quad(c[2], c[3], c[7], c[6])
    tris += _quad(c[3], c[0], c[4], c[7])
    return tris


def wheel_triangles(geom: WheelGeometry, center=(0.0, 0.0, 0.0)) -> np.ndarray:
    """All triangles of the wheel, shape (n, 3, 3), outward oriented."""
    cx, cy, cz = (float(v) for v in center)
    r = geom.radius
    hw = geom.width / 2.0
    n = geom.n_rim_segments
    # Rim polygon in the x-z plane; offset by half a segment so that each
    # grouser (at angle 2*pi*k/N) sits on the middle of a rim facet.
    seg = 2.0 * math.pi / n
    angles = [seg * (i + 0.5) for i in range(n)]
    ring = [_xz(r, a) for a in angles]

    tris: list[tuple] = []
    # Rim surface: quads between y=-hw and y=+hw.  Outward normal points
    # radially out.  With angle increasing from +x towards +z and y the axle,
    # (x, z) counter-clockwise seen from -y.
    for i in range(n):
        x0, z0 = ring[i]
        x1, z1 = ring[(i + 1) % n]
        a = (x0, -hw, z0)
        b = (x1, -hw, z1)
        c = (x1, hw, z1)
        d = (x0, hw, z0)
        tris += _quad(a, d, c, b)
    # Side discs: fans from the centre.  Each fan triangle has two fan
    # neighbours and one rim neighbour.
    for i in range(n):
        x0, z0 = ring[i]
        x1, z1 = ring[(i + 1) % n]
        tris.append(((0.0, hw, 0.0), (x1, hw, z1), (x0, hw, z0)))  # +y side
        tris.append(((0.0, -hw, 0.0), (x0, -hw, z0), (x1, -hw, z1)))  # -y side

    # Grousers: closed plates from slightly inside the rim facet to
    # rim + grouser_height, full width.
    if geom.n_grousers:
        apothem = r * math.cos(seg / 2.0)
        # the plate's inner face sits inside the rim (0.5 mm, or less for tiny
        # grousers), so no grain can reach it and no edge is shared with the rim
        embed = min(5e-4, 0.25 * geom.grouser_height)
        r_in = apothem - embed
        r_out = r + geom.grouser_height
        ht = geom.grouser_thickness / 2.0
        for k in range(geom.n_grousers):
            phi = 2.0 * math.pi * k / geom.n_grousers
            er = np.array([math.cos(phi), 0.0, math.sin(phi)])  # radial
            et = np.array([-math.sin(phi), 0.0, math.cos(phi)])  # tangential
            ey = np.array([0.0, 1.0, 0.0])

            def p(rad, tan, yy, er=er, et=et, ey=ey):  # this grouser's frame, bound now
                return rad * er + tan * et + yy * ey

            # corners: inner face first, then the tip face above it
            corners = np.array(
                [
                    p(r_in, -ht, -hw),
                    p(r_in, ht, -hw),
                    p(r_in, ht, hw),
                    p(r_in, -ht, hw),
                    p(r_out, -ht, -hw),
                    p(r_out, ht, -hw),
                    p(r_out, ht, hw),
                    p(r_out, -ht, hw),
                ]
            )
            box = _box_triangles(corners)
            # orient the plate's triangles outward (positive enclosed volume)
            if _signed_volume(np.array(box)) < 0:
                box = [(t[0], t[2], t[1]) for t in box]
            tris += box

    arr = np.array(tris, dtype=float)
    arr[..., 0] += cx
    arr[..., 1] += cy
    arr[..., 2] += cz
    return arr


def _signed_volume(tris: np.ndarray) -> float:
    a, b, c = tris[:, 0], tris[:, 1], tris[:, 2]
    return float(np.einsum("ij,ij->i", a, np.cross(b, c)).sum() / 6.0)


def wheel_stl_text(geom: WheelGeometry, center=(0.0, 0.0, 0.0), name: str = "wheel") -> str:
    return stl_text(name, wheel_triangles(geom, center))


def write_wheel_stl(path: Path, geom: WheelGeometry, center=(0.0, 0.0, 0.0)) -> Path:
    path = Path(path)
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(wheel_stl_text(geom, center))
    tmp.replace(path)
    return path


def mesh_report(tris: np.ndarray, decimals: int = 9) -> dict:
    """Quality figures LIGGGHTS cares about.

    Returns the triangle count, the smallest triangle angle (degrees), the
    smallest area, the largest number of edge neighbours of any triangle
    (LIGGGHTS accepts at most 5), the number of edges used by other than two
    triangles (0 for closed manifold bodies), the enclosed volume and the
    bounding box.
    """
    tris = np.asarray(tris, dtype=float)
    keyed = np.round(tris, decimals)
    vid: dict[tuple, int] = {}
    faces = np.empty((len(tris), 3), dtype=int)
    for i, t in enumerate(keyed):
        for j, v in enumerate(t):
            faces[i, j] = vid.setdefault(tuple(v), len(vid))
    edge_faces: dict[tuple, list[int]] = {}
    for i, (a, b, c) in enumerate(faces):
        for e in ((a, b), (b, c), (c, a)):
            edge_faces.setdefault(tuple(sorted(e)), []).append(i)
    neigh = np.zeros(len(tris), dtype=int)
    for fs in edge_faces.values():
        for f in fs:
            neigh[f] += len(fs) - 1
    bad_edges = sum(1 for fs in edge_faces.values() if len(fs) != 2)
    e0 = tris[:, 1] - tris[:, 0]
    e1 = tris[:, 2] - tris[:, 1]
    e2 = tris[:, 0] - tris[:, 2]
    area = 0.5 * np.linalg.norm(np.cross(e0, -e2), axis=1)

    def ang(u, v):
        cosv = np.einsum("ij,ij->i", u, v) / (np.linalg.norm(u, axis=1) * np.linalg.norm(v, axis=1))
        return np.degrees(np.arccos(np.clip(cosv, -1.0, 1.0)))

    angles = np.stack([ang(e0, -e2), ang(e1, -e0), ang(e2, -e1)], axis=1)
    degenerate = int(((angles.min(axis=1) < 1e-3) | (area < 1e-14)).sum())
    return {
        "n_triangles": int(len(tris)),
        "min_angle_deg": float(angles.min()),
        "min_area": float(area.min()),
        "max_neighbours": int(neigh.max()) if len(neigh) else 0,
        "non_manifold_edges": int(bad_edges),
        "degenerate": degenerate,
        "volume": _signed_volume(tris),
        "bbox_min": tris.reshape(-1, 3).min(axis=0).tolist(),
        "bbox_max": tris.reshape(-1, 3).max(axis=0).tolist(),
    }
