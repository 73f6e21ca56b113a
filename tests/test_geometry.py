"""The wheel mesh: closed bodies, LIGGGHTS' quality rules, the right size."""

import math
import re

import numpy as np
import pytest

from gslrun.errors import ConfigError
from gslrun.model.geometry import WheelGeometry, mesh_report, wheel_stl_text, wheel_triangles


def test_default_wheel_is_the_papers():
    w = WheelGeometry()
    assert (w.diameter, w.width, w.n_grousers) == (0.150, 0.080, 24)
    assert (w.grouser_height, w.grouser_thickness) == (0.0085, 0.002)
    assert w.mass > 0


def test_mesh_passes_liggghts_quality_rules():
    rep = mesh_report(wheel_triangles(WheelGeometry()))
    assert rep["degenerate"] == 0
    assert rep["max_neighbours"] <= 5
    assert rep["non_manifold_edges"] == 0  # every body is closed
    assert rep["min_angle_deg"] > 1.0


def test_triangle_count_rim_discs_and_grouser_plates():
    w = WheelGeometry()
    n = w.n_rim_segments
    assert len(wheel_triangles(w)) == 2 * n + 2 * n + 12 * w.n_grousers


def test_rim_only_volume_is_the_polygon_cylinder():
    w = WheelGeometry(n_grousers=0)
    n = w.n_rim_segments
    polygon_area = 0.5 * n * w.radius**2 * math.sin(2 * math.pi / n)
    rep = mesh_report(wheel_triangles(w))
    assert rep["volume"] == pytest.approx(polygon_area * w.width, rel=1e-9)


def test_grousers_are_outward_plates_of_real_thickness():
    w = WheelGeometry()
    plain = mesh_report(wheel_triangles(WheelGeometry(n_grousers=0)))["volume"]
    full = mesh_report(wheel_triangles(w))["volume"]
    # each plate adds at least its part outside the rim: t * h * B (positive: outward normals)
    added = full - plain
    per_plate = w.grouser_thickness * w.grouser_height * w.width
    assert added > w.n_grousers * per_plate * 0.99
    assert added < w.n_grousers * per_plate * 1.5  # only slightly embedded


def test_tip_radius_and_width_bound_the_mesh():
    w = WheelGeometry()
    tris = wheel_triangles(w, center=(0.3, 0.01, 0.2))
    pts = tris.reshape(-1, 3)
    r = np.hypot(pts[:, 0] - 0.3, pts[:, 2] - 0.2)
    assert r.max() == pytest.approx(w.outer_radius, rel=1e-9)
    assert w.outer_radius > w.radius + w.grouser_height
    assert pts[:, 1].min() == pytest.approx(0.01 - w.width / 2)
    assert pts[:, 1].max() == pytest.approx(0.01 + w.width / 2)


def test_tip_faces_are_grouser_thickness_wide():
    w = WheelGeometry(n_grousers=4)
    pts = np.unique(np.round(wheel_triangles(w).reshape(-1, 3), 12), axis=0)
    r = np.hypot(pts[:, 0], pts[:, 2])
    tips = pts[np.isclose(r, w.outer_radius) & np.isclose(pts[:, 1], w.width / 2)]
    assert len(tips) == 8  # two tip corners per plate on the +y face
    # the plate at angle 0 stands along +x: its tip corners differ by t in z
    plate0 = tips[tips[:, 0] > 0.05]
    assert abs(plate0[:, 2].max() - plate0[:, 2].min()) == pytest.approx(w.grouser_thickness)


def test_stl_text_is_ascii_stl_with_unit_normals():
    w = WheelGeometry(n_grousers=6)
    text = wheel_stl_text(w)
    assert text.startswith("solid wheel") and text.rstrip().endswith("endsolid wheel")
    facets = re.findall(r"facet normal (\S+) (\S+) (\S+)", text)
    assert len(facets) == len(wheel_triangles(w))
    assert text.count("vertex") == 3 * len(facets)
    norms = np.array(facets, dtype=float)
    assert np.allclose(np.linalg.norm(norms, axis=1), 1.0)


@pytest.mark.parametrize(
    "kwargs",
    [
        {"diameter": -0.1},
        {"mass": 0.0},
        {"n_grousers": 10, "grouser_thickness": 0.0},
        {"n_grousers": 200, "grouser_thickness": 0.003},
        {"n_grousers": 8, "grouser_height": 0.0},
    ],
)
def test_bad_wheels_are_refused(kwargs):
    with pytest.raises(ConfigError, match=next(iter(kwargs)) if "n_grousers" not in kwargs else "grouser"):
        WheelGeometry(**kwargs)
