"""ASCII STL text, the mesh format LIGGGHTS reads. One writer for every mesh."""

from __future__ import annotations

from collections.abc import Iterable, Sequence

import numpy as np


def stl_text(name: str, triangles: Iterable[Sequence[Sequence[float]]]) -> str:
    """``triangles``: three (x, y, z) vertices each, counter-clockwise seen from outside."""
    lines = [f"solid {name}"]
    for tri in triangles:
        a, b, c = (np.asarray(v, float) for v in tri)
        normal = np.cross(b - a, c - a)
        normal = normal / np.linalg.norm(normal)
        lines.append(f"  facet normal {normal[0]:.9e} {normal[1]:.9e} {normal[2]:.9e}")
        lines.append("    outer loop")
        for v in (a, b, c):
            lines.append(f"      vertex {v[0]:.9e} {v[1]:.9e} {v[2]:.9e}")
        lines.append("    endloop")
        lines.append("  endfacet")
    lines.append(f"endsolid {name}")
    return "\n".join(lines) + "\n"
