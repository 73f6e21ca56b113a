"""``gslrun calibrate``'s options as a checked set-up: the material, the test settings, the folder, the solver.

Every refusal names its option and comes before any case starts.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

from ..errors import ConfigError
from ..io import shipped
from ..io.workspace import stable_hash
from ..model.fidelity import Fidelity
from ..model.materials import Material, load_material
from ..model.presets import fidelity_with_settings, get_fidelity
from ..plan.study_checks import check_output_dir
from ..run import engine
from ..run.engine import LaunchProfile
from ..scene import decks
from .search import METHODS
from .settings import CalibrationSettings, parse_stresses, settings_for

MAX_GRAIN_DIAMETER = 0.1  # m: twice the largest radius a preset accepts (gslrun/model/fidelity.py RANGES)


@dataclass
class Setup:
    """What a calibration runs with, every option checked."""

    material: Material  # with the preset grain's own contact values, when the file has them
    material_file: Path
    settings: CalibrationSettings
    out: Path
    profile: LaunchProfile
    grain_note: str | None  # the file's grains entry used for this grain, in words


def prepare(
    material_file: Path | None,
    fidelity: str,
    grain_diameter: float | None,
    stresses: str,
    out: Path | None,
    assignments: list[str],
    *,
    method: str,
    ranks: int,
    timeout: float,
    search: bool,
) -> Setup:
    """The calibration's set-up from ``gslrun calibrate``'s options (default material: the shipped FJS-1)."""
    if method not in METHODS:
        raise ConfigError(f"--method {method!r}: one of {', '.join(METHODS)}")
    if ranks > 1:
        # the specimens are poured by insert/pack inside the test decks, and insert/pack places
        # no grain across a boundary between ranks: a wheel bed so placed kept a loose band there
        raise ConfigError(
            f"--ranks {ranks}: calibration runs each case on 1 rank. LIGGGHTS' insert/pack "
            "places no grain across a boundary between ranks, and a bed placed so on 2 ranks "
            'kept a loose band there (docs/results/grain-size.md, "Beds settled on several ranks"); the '
            "specimens' would bias the bulk density and the shear. Run cases side by side with --jobs."
        )
    material_file = Path(material_file) if material_file is not None else shipped.material_path()
    mat = load_material(material_file)
    settings = settings_for(
        fidelity_with_settings(preset_grain(fidelity, grain_diameter), assignments), parse_stresses(stresses)
    )
    grain = mat.calibrated_grain(settings.radius, settings.youngs_modulus_at(mat.reference_gravity))
    note = None
    if grain is not None:  # this preset's grain has contact values of its own in the file
        note = (
            f"{material_file}: the contact values of its grains entry for d = {2e3 * grain.particle_radius:g} mm, "
            f"E = {grain.youngs_modulus:g} Pa (mu {grain.sliding_friction:g}, mu_r {grain.rolling_friction:g}, "
            f"k_c {grain.cohesion_energy_density:g} J/m3)"
        )
        mat = mat.for_grain(grain.particle_radius, grain.youngs_modulus)
    out = (
        Path(out)
        if out is not None
        else Path("runs/calibration") / default_folder(material_file, settings, grain_diameter, assignments)
    )
    check_output_dir(out, "--out")
    check_deck_numbers(material_file, mat, settings, search)
    profile = LaunchProfile(ranks=ranks, timeout_s=timeout)
    engine.check_installed(ranks)  # a missing solver is one message, before any case starts, as for a sweep
    return Setup(mat, material_file, settings, out, profile, note)


def preset_grain(preset: str, grain_diameter: float | None) -> Fidelity:
    """The preset, with its grain changed to ``grain_diameter`` [m] if one is given."""
    fid = get_fidelity(preset)
    if grain_diameter is None:
        return fid
    if not (math.isfinite(grain_diameter) and 0.0 < grain_diameter <= MAX_GRAIN_DIAMETER):
        raise ConfigError(
            f"--grain-diameter {grain_diameter:g}: a diameter in metres in (0, {MAX_GRAIN_DIAMETER:g}], "
            "e.g. 0.007 for 7 mm"
        )
    return fid.with_changes(particle_radius=grain_diameter / 2.0)


def default_folder(material: Path, settings, grain_diameter: float | None, assignments: list[str] = ()) -> str:
    """<material>-<preset>, with -d<mm>mm when the grain is not the preset's and -set<hash>
    when --set changed other fields (so two scenes never share a folder)."""
    name = f"{material.stem}-{settings.fidelity.name}"
    if grain_diameter is not None:
        name += f"-d{2e3 * settings.radius:g}mm"
    return name + (f"-set{stable_hash(sorted(assignments))[:8]}" if assignments else "")


def check_deck_numbers(path: Path, material: Material, settings, search: bool) -> None:
    """The numbers every calibration deck shares (contact tables, time step, output and settle
    steps) finite and within LIGGGHTS' integers, for the material and, with --search, at the
    upper end of each search bound, before any case starts."""
    from ..plan.study_checks import check_deck_values

    variants = [("", material)]
    if search:
        variants += [
            (f" with search_bounds.{name} at {high:g}", material.with_contact(**{name: high}))
            for name, (_, high) in material.search_bounds.items()
        ]
    about = f"g = {settings.gravity:g} m/s2, E = {settings.youngs_modulus:g} Pa, grain radius {settings.radius:g} m"
    for label, mat in variants:
        try:
            contact = decks.contact_context(mat, settings.youngs_modulus, settings.gravity, settings.youngs_ratio(mat))
            shared = settings.deck_context(mat, 1)
        except (OverflowError, ZeroDivisionError, ValueError) as err:
            raise ConfigError(
                f"{path}{label}: the calibration decks' numbers overflow ({type(err).__name__}: {err}); "
                f"they follow from the material's values and cohesion carried to {about}"
            ) from None
        check_deck_values(f"{path}{label}", "calibration", {"contact": contact, **shared}, about)
