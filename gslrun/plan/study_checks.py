"""Checks of a loaded study that need more than its schema: can every run be made?

Each unique run's wheel is meshed, its bed sized, the numbers of its
decks computed (:func:`check_deck_numbers`) and the output
interval compared with the drive, while the study loads, so a run that
could only fail inside the solver's worker is refused before any starts.
A slope at or beyond the soil's angle of repose is a warning.
"""

from __future__ import annotations

import math
import os
from collections.abc import Iterable, Mapping
from pathlib import Path

from ..errors import ConfigError
from ..model.presets import PRESETS, get_fidelity

#: A bed with more grains than this is refused (memory and days of solver time).
MAX_GRAINS = 20_000_000
#: Solid fraction of a settled bed, to estimate its grain count.
_SOLID_FRACTION = 0.6


def check_run_numbers(
    where: str, numbers: Mapping[str, float], bounds: dict[str, tuple[float, float]], about: str = ""
) -> None:
    """Refuse a scaled test whose ``numbers`` (its fields a scaling changed, by name)
    hold one that is not finite or lies outside ``bounds`` (field: (low, high],
    exclusive below), naming it; in the order of ``bounds``."""
    for name, (low, high) in bounds.items():
        if name not in numbers:
            continue
        value = abs(numbers[name]) if name == "omega" else numbers[name]
        if not (math.isfinite(value) and low < value <= high) and not (name == "grouser_height" and value == 0):
            raise ConfigError(
                f"{where}: the test's {name} would be {numbers[name]:.6g}, outside "
                f"({low:g}, {high:g}]: its scale factors take it beyond what a run can be"
                + (f" ({about})" if about else "")
            )


def check_runs(path: Path, runs: Iterable[tuple[str, str, object]], fidelity, material=None) -> None:
    """Refuse the first run the scene cannot make, naming the field behind it.

    ``runs`` holds (role, label, RunSpec): role is "target" or a method's name.
    With ``material``, the numbers of every run's decks are checked too
    (:func:`check_deck_numbers`).
    """
    from ..model.geometry import mesh_report, wheel_triangles
    from ..run.wheel_run import WheelRunSpec

    meshed: set = set()
    beds: set[tuple] = set()
    decks: set[tuple] = set()
    for role, label, spec in runs:
        where = "wheel" if role == "target" else f"methods.{role}: the test's wheel"
        if spec.wheel not in meshed:
            meshed.add(spec.wheel)
            report = mesh_report(wheel_triangles(spec.wheel))
            if report["degenerate"] or report["max_neighbours"] > 5:
                raise ConfigError(
                    f"{path}: {where}: the wheel's mesh fails LIGGGHTS' checks "
                    f"({report['degenerate']} degenerate triangles, up to "
                    f"{report['max_neighbours']} neighbours of a triangle, 5 allowed)"
                )
        bed = (spec.wheel, spec.omega, spec.drive_time)
        if bed not in beds:
            beds.add(bed)
            _check_bed(path, "fidelity" if role == "target" else f"methods.{role}", label, spec, fidelity)
        # what a deck's numbers depend on besides the wheel, omega and drive time (not the slope or the seed)
        deck = (bed, spec.gravity, spec.sink_time, spec.output_interval, spec.launch_slip)
        if material is not None and deck not in decks:
            decks.add(deck)
            where = f"{path}: " + ("" if role == "target" else f"methods.{role}: the test's run ")
            check_deck_numbers(where + label, WheelRunSpec(spec, material, fidelity))


#: Deck values and the inputs they follow from, for a message that names the field behind an overflow.
_DECK_INPUTS = (
    (
        "contact.cohesion",
        "the material's cohesion (its cohesion.energy_density, wall_energy_density, reference_gravity, "
        "gravity_exponent, reference_youngs_modulus) carried to this run's gravity and the fidelity's E",
    ),
    ("contact", "the material's values and the fidelity's youngs_modulus"),
    (
        "",
        "the time step (fidelity.rayleigh_fraction of the Rayleigh time of fidelity.particle_radius, "
        "youngs_modulus and the material's grain_density) against the run's times (durations, scaled for "
        "a test; the bed's settle time, fidelity.settle_time x sqrt(9.81 / g)) and its gravity, wheel and omega",
    ),
)


def check_deck_numbers(where: str, spec) -> None:
    """Refuse a run (a :class:`gslrun.run.wheel_run.WheelRunSpec`) whose bed or wheel deck would get a
    number that is not finite, or an integer beyond LIGGGHTS' int (``run N``, ``variable loop N``),
    naming the deck value and the inputs behind it.

    Numbers finite as written may overflow once scaled by the GSL, carried to
    another gravity (the cohesion) or divided by a time step. The decks'
    numbers are computed as a sweep computes them (``settle_context``,
    ``drive_context``), the wheel deck's on a stand-in bed: the planned bed,
    its surface level at its depth.
    """
    from ..model.fidelity import grains_in
    from ..run import bed, wheel_run
    from ..scene import decks

    run = spec.run
    about = (
        f"g = {run.gravity:.6g} m/s2, omega = {run.omega:.6g} rad/s, sink {run.sink_time:.6g} s, "
        f"drive {run.drive_time:.6g} s, output every {run.output_interval:.6g} s"
    )
    try:
        contact = decks.scene_contact(spec.material, spec.fidelity, run.gravity)
    except (OverflowError, ZeroDivisionError, ValueError) as err:
        raise ConfigError(
            f"{where}: the soil's contact numbers overflow at g = {run.gravity:.6g} m/s2 "
            f"({type(err).__name__}: {err}); they follow from {_DECK_INPUTS[0][1]}"
        ) from None
    check_deck_values(where, "wheel", {"contact": contact}, about)
    try:
        bed_spec = wheel_run.bed_spec_for(spec)
        settle = bed.settle_context(bed_spec)
        check_deck_values(where, "bed", settle, about)
        dims = bed_spec.dims
        stand_in = bed.Bed(
            folder=Path("."),
            spec_key="(planned)",
            restart=Path(bed.RESTART),
            surface=_flat_surface(dims.length, dims.depth),
            meta={
                "inputs": {"dims": dims.to_dict()},
                "box": settle["box"],
                "hub_park": settle["hub_park"],
                "n_grains": grains_in(spec.fidelity, dims),
            },
            reused=False,
        )
        drive = wheel_run.drive_context(spec, stand_in, stand_in.surface)
    except (OverflowError, ZeroDivisionError, ValueError) as err:
        raise ConfigError(
            f"{where}: the run's deck numbers overflow ({type(err).__name__}: {err}); they follow from "
            f"{_DECK_INPUTS[-1][1]} ({about})"
        ) from None
    check_deck_values(where, "wheel", drive, about)
    # a run prints once per output interval, at most once a step, and within its drive
    if run.output_interval < drive["dt"]:
        raise ConfigError(
            f"{where}: the output interval (durations.output_interval, --interval) {run.output_interval:.6g} s "
            f"is shorter than the run's time step ({drive['dt']:.3g} s): a run prints at most once a step "
            f"({about})"
        )
    if run.output_interval > run.drive_time:
        raise ConfigError(
            f"{where}: the output interval (durations.output_interval, --interval) {run.output_interval:.6g} s "
            f"is longer than the drive ({run.drive_time:.6g} s): the run would have no output"
        )


def _flat_surface(length: float, depth: float):
    import pandas as pd

    return pd.DataFrame({"x": [0.0, length / 2, length], "z": [depth, depth, depth]})


def check_deck_values(where: str, deck: str, context, about: str, field: str = "") -> None:
    """Refuse the first number of a deck's ``context`` that is not finite, or an integer beyond
    LIGGGHTS' int, naming its field (``contact.cohesion[0][0]``) and the inputs it follows from."""
    from ..io.numbers import DECK_INT_MAX

    if isinstance(context, dict):
        for key, value in context.items():
            check_deck_values(where, deck, value, about, f"{field}.{key}" if field else str(key))
        return
    if isinstance(context, (list, tuple)):
        for i, value in enumerate(context):
            check_deck_values(where, deck, value, about, f"{field}[{i}]")
        return
    if isinstance(context, bool) or not isinstance(context, (int, float)):
        return
    if isinstance(context, int):
        bad = abs(context) > DECK_INT_MAX
        problem = f"beyond LIGGGHTS' integers (at most {DECK_INT_MAX:,})"
    else:
        bad = not math.isfinite(context)
        problem = "not a finite number"
    if bad:
        inputs = next(text for prefix, text in _DECK_INPUTS if field.startswith(prefix))
        shown = f"{context:.6g}" if isinstance(context, float) else f"{context:.6g} ({len(str(abs(context)))} digits)"
        raise ConfigError(
            f"{where}: the {deck} deck's {field} would be {shown}, {problem}: it follows from {inputs} ({about})"
        )


def check_output_interval(path: Path, durations, fidelity) -> None:
    """An output interval longer than the drive would leave the run without output."""
    interval = durations.output_interval or fidelity.output_interval
    drive = durations.shortest_drive
    if interval <= drive:
        return
    if durations.output_interval:
        raise ConfigError(
            f"{path}: durations.output_interval: {interval:g} s is longer than the drive "
            f"(durations.drive: {drive:g} s); the run would have no output"
        )
    raise ConfigError(
        f"{path}: durations.drive: {drive:g} s is shorter than the output interval "
        f"of fidelity {fidelity.name} ({interval:g} s); set durations.output_interval"
    )


def _check_bed(path: Path, where: str, label: str, spec, fidelity) -> None:
    try:
        dims = fidelity.bed_dims(spec.wheel, spec.omega, spec.drive_time)
    except ConfigError as err:
        raise ConfigError(
            f"{path}: {where}: {label}: {err}; fidelity {fidelity.name} caps the bed at "
            f"max_bed_length = {fidelity.max_bed_length:g} m"
        ) from None
    if fidelity.bed_block_length is not None:
        from ..run.bed_tiling import block_count

        try:
            block_count(dims.length, fidelity.bed_block_length)
        except ConfigError as err:
            raise ConfigError(f"{path}: {where}: {label}: {err}") from None
    grain = 4.0 / 3.0 * math.pi * fidelity.particle_radius**3
    grains = _SOLID_FRACTION * dims.length * dims.width * dims.depth / grain
    if grains > MAX_GRAINS:
        raise ConfigError(
            f"{path}: {where}: the bed of {label} would hold about {grains:.2g} grains "
            f"(at most {MAX_GRAINS:.0e}); use larger grains (particle_radius) or a smaller wheel"
        )


def slope_warnings(path: Path, thetas: Iterable[float], material, material_path: Path) -> list[str]:
    """A warning for each slope at or beyond the soil's angle of repose (its friction angle)."""
    target = material.targets.get("friction_angle")
    if target is None:
        return []
    steep = sorted({t for t in thetas if abs(t) >= target.value})
    if not steep:
        return []
    shown = ", ".join(f"{t:+g}" for t in steep)
    return [
        f"{path}: conditions: slope {shown} deg is at or beyond the soil's angle of repose "
        f"(taken as its friction angle, {target.value:g} deg in {material_path.name}): "
        "the bed may slide under its own weight"
    ]


def calibration_warnings(path: Path, material, material_path: Path, fidelity) -> list[str]:
    """A warning when the study's grain (mean radius, E) is not one the soil was calibrated on.

    Cohesion and rolling resistance do not carry exactly to another grain or E
    (a stiffer grain's shear envelope is steeper: docs/results/soil-calibration.md),
    so values used off their calibration points are the soil's only by assumption.
    """
    radius = fidelity.particle_radius
    youngs = fidelity.youngs_modulus_at(material.reference_gravity)
    if material.calibrated_for(radius, youngs) is not False:
        return []
    where = "; ".join(f"d = {2e3 * r:g} mm, E = {_pa(e)} Pa" for r, e in material.calibration_points())
    command = f"gslrun calibrate --material {material_path} --fidelity {fidelity.name}"
    preset = get_fidelity(fidelity.name) if fidelity.name in PRESETS else None
    if preset is None or not math.isclose(preset.particle_radius, radius, rel_tol=1e-6):
        command += f" --grain-diameter {2 * radius:g}"
    if preset is None or not math.isclose(preset.youngs_modulus, fidelity.youngs_modulus, rel_tol=1e-6):
        command += f" --set youngs_modulus={_pa(fidelity.youngs_modulus)}"
    return [
        f"{path}: fidelity: the soil of {material_path.name} was calibrated on grains of {where}, not on "
        f"this study's (d = {2e3 * radius:g} mm, E = {_pa(youngs)} Pa): its contact values are carried there, "
        f"not shown to meet the soil's targets; check with {command}"
    ]


def _pa(value: float) -> str:
    return f"{value:.3g}".replace("e+0", "e").replace("e+", "e")


def check_output_dir(out: Path, field: str) -> None:
    """Refuse an output folder that is a file (or a device, a FIFO), lies under a file, is a
    symbolic link to nothing, has a name the file system cannot hold, or cannot be written.

    Every command's output folder goes through here before anything is written or run.
    """
    out = Path(out)
    try:
        if out.is_symlink() and not out.exists():
            raise ConfigError(f"{field}: {out} is a symbolic link to {os.readlink(out)}, which does not exist")
        if out.exists() and not out.is_dir():
            raise ConfigError(f"{field}: {out} exists and is not a folder")
        parent = out
        while not parent.exists():
            if parent.is_symlink():
                raise ConfigError(f"{field}: {out} lies under {parent}, a symbolic link to nothing")
            if parent.parent == parent:
                break
            parent = parent.parent
    except OSError as err:  # a name longer than the file system takes (ENAMETOOLONG), a loop of links
        raise ConfigError(f"{field}: {str(out)[:80]}{'...' if len(str(out)) > 80 else ''}: {err.strerror}") from None
    if parent.exists() and not parent.is_dir():
        raise ConfigError(f"{field}: {out} lies under {parent}, which is a file, not a folder")
    if parent.exists() and not os.access(parent, os.W_OK | os.X_OK):
        raise ConfigError(f"{field}: cannot write in {parent}")
    _check_name_lengths(out, field)


def _check_name_lengths(out: Path, field: str) -> None:
    """Each part of a folder still to be made must fit the file system (a name of at most 255 bytes)."""
    for part in out.parts:
        if len(os.fsencode(part)) > 255:
            raise ConfigError(f"{field}: a folder name of {len(os.fsencode(part)):,} bytes is longer than 255")


def check_output_file(path: Path, field: str) -> None:
    """Refuse an output file that is a folder, or whose folder :func:`check_output_dir` refuses."""
    path = Path(path)
    if path.is_dir():
        raise ConfigError(f"{field}: {path} is a folder, not a file")
    check_output_dir(path.parent, field)
