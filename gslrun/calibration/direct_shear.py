"""Direct shear test: split box, servo top plate, constant-rate shear.

Three steps, kept apart: :func:`fill_context` / :func:`shear_context` give the
numbers for the templates (``calib_shear_fill.j2``, ``calib_direct_shear.j2``),
the engine runs them, :func:`read_series` and :func:`analyse` turn the series
file into a :class:`ShearResult`.

Stresses on the shear plane: the shear force is the x force on the fixed
upper half plus the plate (the plate only moves along z, so it belongs to the
fixed side); the normal force on the plane is the plate force plus the weight
of the grains above the plane plus the z force the upper walls take (negative
while they carry grains by friction, positive when a dilating specimen lifts
them). Both are divided by the box area. The nominal stress (plate force over
area) is kept beside it.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import ParseError
from ..model.materials import Material
from .meshes import ShearBoxGeometry, write_shear_box
from .settings import CalibrationSettings

FILL_TEMPLATE = "calib_shear_fill.j2"
SHEAR_TEMPLATE = "calib_direct_shear.j2"
SPECIMEN_FILE = "specimen.data"
SERIES_FILE = "shear_series.txt"
SERIES_COLUMNS = (
    "step",
    "disp",
    "fx_upper",
    "fx_plate",
    "fx_lower",
    "fz_plate",
    "fz_upper",
    "z_plate",
    "m_upper",
    "atoms",
    "core_szz",
    "core_sxz",
)


def box_geometry(settings: CalibrationSettings) -> ShearBoxGeometry:
    d = settings.diameter
    sz = settings.sizes
    length = sz.box_length * d
    h_split = sz.half_height * d
    return ShearBoxGeometry(
        length=length,
        width=sz.box_width * d,
        h_split=h_split,
        h_top=_fill_top(settings) + 1.5 * d,
        flange=settings.shear_strain * length + 2.0 * d,
        plate_gap=0.2 * settings.fidelity.min_radius,
        split_gap=settings.split_gap * 2.0 * settings.fidelity.min_radius,
    )


def _specimen_height(settings: CalibrationSettings) -> float:
    """Settled specimen height aimed at: both halves and one grain more."""
    return (2.0 * settings.sizes.half_height + 1.0) * settings.diameter


def _fill_top(settings: CalibrationSettings) -> float:
    """Top of the insertion column (its grains fill it at ``fill_fraction``)."""
    return _specimen_height(settings) * settings.packing_fraction / settings.fill_fraction


def mean_grain_volume(settings: CalibrationSettings) -> float:
    """Mean volume of one grain for the mass-share distribution of the preset."""
    fid = settings.fidelity
    vols = [4.0 / 3.0 * math.pi * r**3 for r in fid.radii]
    shares = fid.radius_weights  # volume (= mass) shares
    # number of grains per unit solid volume = sum(share_i / v_i)
    return sum(shares) / sum(w / v for w, v in zip(shares, vols))


def grain_count(volume: float, packing: float, settings: CalibrationSettings) -> int:
    return int(round(volume * packing / mean_grain_volume(settings)))


def servo_speed(
    material: Material, settings: CalibrationSettings, normal_stress: float, youngs_modulus: float, dt: float
) -> float:
    """Plate speed limit: a fraction of the Hertz overlap at the target stress per step."""
    nu = material.poisson_ratio
    e_star = youngs_modulus / (2.0 * (1.0 - nu**2))
    r = settings.radius
    # contact force ~ stress on one grain's share of the area; Hertz overlap for it
    force = normal_stress * (2.0 * r) ** 2
    r_star = r / 2.0
    overlap = (3.0 * force / (4.0 * e_star * math.sqrt(r_star))) ** (2.0 / 3.0)
    return min(settings.servo_vel_cap, settings.servo_step_fraction * overlap / dt)


def _base(material: Material, settings: CalibrationSettings) -> dict[str, Any]:
    return {
        **settings.deck_context(material, settle_max_chunks=60),
        "mesh_lower": "calib_lower.stl",
        "mesh_upper": "calib_upper.stl",
        "mesh_plate": "calib_plate.stl",
        "specimen_file": SPECIMEN_FILE,
    }


def fill_context(material: Material, settings: CalibrationSettings, folder: Path) -> dict[str, Any]:
    """Numbers for the fill deck; writes the box meshes into ``folder``."""
    g = box_geometry(settings)
    write_shear_box(folder, g, plate_z=0.0)
    d = settings.diameter
    rmax = settings.fidelity.max_radius
    s = _base(material, settings)
    x_hi = g.length + g.flange + settings.shear_strain * g.length + d
    s.update(
        {
            "domain": (-g.flange - d, x_hi, -g.flange - d, g.width + g.flange + d, -d, g.h_top + d),
            "fill_region": (
                rmax * 1.05,
                g.length - rmax * 1.05,
                rmax * 1.05,
                g.width - rmax * 1.05,
                rmax * 1.05,
                _fill_top(settings),
            ),
            "fill_grains": grain_count(g.area * _specimen_height(settings), settings.packing_fraction, settings),
            "geometry": asdict(g),
        }
    )
    return s


def shear_context(
    material: Material, settings: CalibrationSettings, folder: Path, normal_stress: float
) -> dict[str, Any]:
    """Numbers for one shear deck at ``normal_stress`` [Pa]; writes the meshes into ``folder``."""
    g = box_geometry(settings)
    write_shear_box(folder, g, plate_z=0.0)
    s = _base(material, settings)
    dt = s["timestep"]
    force = normal_stress * g.area
    displacement = settings.shear_strain * g.length
    s.update(
        {
            "normal_stress": normal_stress,
            "plate_force": force,
            "plate_com": (0.5 * g.length, 0.5 * g.width),
            "plate_clearance": settings.fidelity.max_radius + 0.1 * settings.radius,
            "servo_vel_max": servo_speed(material, settings, normal_stress, settings.youngs_modulus, dt),
            "servo_kp": settings.servo_kp,
            "h_split": g.h_split + 0.5 * g.split_gap,
            # whole chunks: the chunk-averaged plate force is current only at their ends
            "consolidate_steps": s["settle_chunk_steps"]
            * max(1, int(math.ceil(settings.consolidate_time / dt / s["settle_chunk_steps"]))),
            "consolidated_ke_per_grain": settings.settle_threshold(
                material.grain_density, settings.consolidated_ke_per_grain
            ),
            "force_tolerance": settings.consolidated_force_tolerance,
            "shear_velocity": settings.shear_velocity,
            "shear_steps": int(math.ceil(displacement / settings.shear_velocity / dt)),
            "output_steps": max(1, int(round(settings.output_every / dt))),
            "series_file": SERIES_FILE,
            "series_columns": list(SERIES_COLUMNS),  # the deck prints what read_series reads
            "core": core_region(settings),
            "geometry": asdict(g),
        }
    )
    return s


def core_region(settings: CalibrationSettings) -> tuple[float, ...]:
    """Block around the shear plane, clear of every wall for the whole test:
    the middle of the overlap of the halves in x, the middle half in y,
    1.5 grains either side of the plane in z."""
    g = box_geometry(settings)
    d = settings.diameter
    u = settings.shear_strain * g.length
    x_lo, x_hi = u + 0.2 * (g.length - u), g.length - 0.2 * (g.length - u)
    z = g.h_split + 0.5 * g.split_gap
    return (x_lo, x_hi, 0.25 * g.width, 0.75 * g.width, z - 1.5 * d, z + 1.5 * d)


def core_volume(settings: CalibrationSettings) -> float:
    c = core_region(settings)
    return (c[1] - c[0]) * (c[3] - c[2]) * (c[5] - c[4])


# ---- reading -----------------------------------------------------------------


def read_series(text: str) -> np.ndarray:
    """The shear series as a structured array (a truncated last line is dropped)."""
    rows = []
    for line in text.splitlines():
        parts = line.split()
        if not parts or parts[0] == "step" or parts[0].startswith("#"):
            continue
        if len(parts) != len(SERIES_COLUMNS):
            continue  # a row cut short by a stopped run
        try:
            rows.append(tuple(float(p) for p in parts))
        except ValueError:
            continue
    if len(rows) < 3:
        raise ParseError(f"shear series has {len(rows)} complete rows; the run did not shear")
    return np.array(rows, dtype=[(c, float) for c in SERIES_COLUMNS])


@dataclass(frozen=True)
class ShearResult:
    """One direct shear test, stresses in Pa, displacements in m."""

    normal_stress_nominal: float  # target of the plate servo
    plate_stress_mean: float  # measured plate force / area, mean while shearing
    sigma_peak: float  # normal stress on the shear plane at the peak
    tau_peak: float
    disp_peak: float
    sigma_residual: float  # mean over the last part of the test
    tau_residual: float
    final_displacement: float
    core_sigma_peak: float  # the same from the grains' stress in the core block
    core_tau_peak: float
    core_disp_peak: float
    core_sigma_residual: float
    core_tau_residual: float
    grains: int
    lost_grains: int
    rows: int

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)


def curves(series: np.ndarray, area: float, gravity: float, core_volume: float | None = None) -> dict[str, np.ndarray]:
    """Displacement, shear stress, plane and plate normal stress. First row dropped
    (mesh forces are doubled on the first output of a run).

    With ``core_volume``, also the grains' own mean stress in the core block
    (compressive positive; LIGGGHTS' per-atom stress is minus the virial)."""
    s = series[1:]
    tau = (s["fx_upper"] + s["fx_plate"]) / area
    sigma = (s["fz_plate"] + s["m_upper"] * gravity + s["fz_upper"]) / area
    plate = s["fz_plate"] / area
    out = {"disp": s["disp"], "tau": tau, "sigma": sigma, "plate": plate}
    if core_volume:
        out["core_sigma"] = -s["core_szz"] / core_volume
        out["core_tau"] = -s["core_sxz"] / core_volume
    return out


def smooth(y: np.ndarray, window: int) -> np.ndarray:
    """Centred moving average, shrinking at the ends."""
    if window <= 1 or len(y) < 3:
        return np.asarray(y, dtype=float)
    window = min(window, len(y))
    kernel = np.ones(window)
    num = np.convolve(y, kernel, mode="same")
    den = np.convolve(np.ones_like(y), kernel, mode="same")
    return num / den


def analyse(
    series: np.ndarray,
    area: float,
    gravity: float,
    normal_stress: float,
    box_length: float,
    residual_window: float = 0.25,
    core_volume: float | None = None,
) -> ShearResult:
    """Peak and residual of one test.

    The curve is smoothed over 1 % of the box length (grain-scale stick-slip
    would otherwise set the peak); the peak is the largest smoothed shear
    stress, the residual the mean over the last ``residual_window`` of the
    displacement.
    """
    c = curves(series, area, gravity, core_volume)
    disp = c["disp"]
    if len(disp) < 3:
        raise ParseError("shear series too short to analyse")
    step = float(np.median(np.diff(disp))) if len(disp) > 1 else 0.0
    window = max(1, int(round(0.01 * box_length / step))) if step > 0 else 1
    tau_s = smooth(c["tau"], window)
    sigma_s = smooth(c["sigma"], window)
    i_peak = int(np.argmax(tau_s))
    final = float(disp[-1])
    tail = disp >= final * (1.0 - residual_window)
    atoms = series["atoms"]
    if "core_tau" in c:
        core_tau_s = smooth(c["core_tau"], window)
        core_sig_s = smooth(c["core_sigma"], window)
        j = int(np.argmax(core_tau_s))
        core = dict(
            core_sigma_peak=float(core_sig_s[j]),
            core_tau_peak=float(core_tau_s[j]),
            core_disp_peak=float(disp[j]),
            core_sigma_residual=float(np.mean(c["core_sigma"][tail])),
            core_tau_residual=float(np.mean(c["core_tau"][tail])),
        )
    else:
        core = dict.fromkeys(
            ("core_sigma_peak", "core_tau_peak", "core_disp_peak", "core_sigma_residual", "core_tau_residual"),
            float("nan"),
        )
    return ShearResult(
        normal_stress_nominal=normal_stress,
        plate_stress_mean=float(np.mean(c["plate"])),
        sigma_peak=float(sigma_s[i_peak]),
        tau_peak=float(tau_s[i_peak]),
        disp_peak=float(disp[i_peak]),
        sigma_residual=float(np.mean(c["sigma"][tail])),
        tau_residual=float(np.mean(c["tau"][tail])),
        final_displacement=final,
        **core,
        grains=int(atoms[0]),
        lost_grains=int(atoms[0] - atoms[-1]),
        rows=len(disp),
    )
