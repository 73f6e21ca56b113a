"""How fine each fidelity preset is, measured against the wheel.

Grain sizes are DIAMETERS here (``d = 2 * Fidelity.particle_radius``), as
the paper states its grain. Per preset: the mean diameter, grouser height
over d, wheel width over d, and the grains under the contact patch.

The contact patch is the wheel width B times the rim's arc in contact,
from the bottom of the rim forward to where the rim enters the soil at
sinkage h (rigid-wheel geometry; the rear contact of a driven wheel is
left out):  l = R arccos(1 - h / R), R = D / 2.  Grains under it are
counted as squares of one diameter: N = B l / d^2.  The sinkage used is
one figure for every preset (:data:`PATCH_SINKAGE`), so that the column
compares grain sizes, not the presets' own sinkages.
"""

from __future__ import annotations

import math
from collections.abc import Iterable

import pandas as pd

from ..errors import ConfigError
from ..model.fidelity import Fidelity
from ..model.geometry import WheelGeometry
from ..model.paper_scene import PAPER_GRAIN_DIAMETER
from ..model.presets import PRESETS

__all__ = ["PATCH_SINKAGE", "contact_length", "preset_row", "preset_table", "markdown_lines", "patch_note"]

#: Sinkage h for the contact patch [m]: the steady sinkage of the 7 mm scene
#: (the reference preset until 2026-12-23: E 2e7 Pa, the whole bed integrated),
#: lunar gravity, flat, omega = pi, mean of 4 runs: 13.3 +- 0.5 mm
#: (docs/results/presets.md, "Repeated runs"). One sinkage for every
#: preset, so that the column compares grain sizes.
PATCH_SINKAGE = 0.0133

#: What each preset is for (the docs' "use" column).
USES = {
    "tiny": "tests",
    "quick": "the demo",
    "standard": "studies (the GSL comparison)",
    "fine": "absolute slip, sinkage and power",
    "reference": "finest run here",
    "paper": "the paper's scene, clusters",
}


def contact_length(wheel: WheelGeometry, sinkage: float) -> float:
    """Rim arc from the bottom of the rim to the soil entry point at ``sinkage`` [m]."""
    radius = wheel.radius
    if not 0 < sinkage <= radius:
        raise ConfigError(f"sinkage: must lie in (0, D/2 = {radius:g}] m, got {sinkage!r}")
    return radius * math.acos(1.0 - sinkage / radius)


def preset_row(fid: Fidelity, wheel: WheelGeometry = WheelGeometry(), sinkage: float = PATCH_SINKAGE) -> dict:
    """The figures of one preset against ``wheel`` (SI units, diameters)."""
    d = 2.0 * fid.particle_radius
    length = contact_length(wheel, sinkage)
    return {
        "preset": fid.name,
        "grain_diameter": d,
        "polydispersity": fid.polydispersity,
        "youngs_modulus": fid.youngs_modulus,
        "rayleigh_fraction": fid.rayleigh_fraction,
        "bed_width_factor": fid.bed_width_factor,
        "bed_depth_factor": fid.bed_depth_factor,
        "freeze_beyond": fid.freeze_beyond,
        "grouser_over_d": wheel.grouser_height / d,
        "width_over_d": wheel.width / d,
        "contact_length": length,
        "grains_under_patch": wheel.width * length / d**2,
        "over_paper_grain": d / PAPER_GRAIN_DIAMETER,
        "use": USES.get(fid.name, ""),
    }


def preset_table(
    presets: Iterable[Fidelity] | None = None, wheel: WheelGeometry = WheelGeometry(), sinkage: float = PATCH_SINKAGE
) -> pd.DataFrame:
    """One row per preset (default: every registered preset, coarsest first)."""
    chosen = list(presets) if presets is not None else sorted(PRESETS.values(), key=lambda f: -f.particle_radius)
    return pd.DataFrame([preset_row(f, wheel, sinkage) for f in chosen])


def markdown_lines(table: pd.DataFrame) -> list[str]:
    """The preset table as Markdown, as docs/reference/presets.md shows it."""
    head = (
        "| preset | grain diameter d | d / paper's | E | dt / t_R | bed width × B, depth × D | frozen beyond "
        "| grouser h / d | B / d | grains under the patch | use |"
    )
    lines = [head, "|" + "---|" * head.count(" | ") + "---|"]
    for r in table.itertuples():
        frozen = "–" if pd.isna(r.freeze_beyond) else f"{r.freeze_beyond:g} D"
        lines.append(
            f"| {r.preset} | {1e3 * r.grain_diameter:.1f} mm ± {100 * r.polydispersity:.0f} % "
            f"| {r.over_paper_grain:.2f} | {_e(r.youngs_modulus)} Pa | {r.rayleigh_fraction:.2f} "
            f"| {r.bed_width_factor:g}, {r.bed_depth_factor:.2f} | {frozen} | {r.grouser_over_d:.2f} "
            f"| {r.width_over_d:.1f} | {r.grains_under_patch:.0f} | {r.use} |"
        )
    return lines


def _e(value: float) -> str:
    """1e+07 as 1e7."""
    mantissa, exponent = f"{value:.0e}".split("e")
    return f"{mantissa}e{int(exponent)}"


def patch_note(wheel: WheelGeometry = WheelGeometry(), sinkage: float = PATCH_SINKAGE) -> str:
    """One sentence saying what the patch is, with its numbers."""
    length = contact_length(wheel, sinkage)
    return (
        f"Grains under the patch: B l / d^2, the patch being the wheel width B = {1e3 * wheel.width:g} mm "
        f"times the rim arc in contact l = R arccos(1 - h/R) = {1e3 * length:.1f} mm "
        f"(R = {1e3 * wheel.radius:g} mm, h = {1e3 * sinkage:g} mm); grouser height "
        f"{1e3 * wheel.grouser_height:g} mm. The paper's grain: {1e3 * PAPER_GRAIN_DIAMETER:g} mm in diameter."
    )
