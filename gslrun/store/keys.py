"""Every key a result is filed under: one module, one rule.

A key is the hash of a case's declared inputs: its parameters (the run, the
material's physics, the fidelity), the text of the templates its decks are
rendered from, and a version number a person bumps when the Python that
turns inputs into decks or reads their output may give another result.
Source code is not hashed, so code can be tidied, moved and renamed without
discarding a stored result. ``tests/test_scene_version.py`` keeps the
protection that hashing code gave: it fails when the scene code differs
from the code hash recorded for the current version (``tests/data/
scene_code.json``), and says whether to bump the version or re-record.

Kinds of key:
- a wheel run (a sweep's run and a benchmark point alike): :func:`wheel_run_key`
- a settled bed: :func:`bed_key`
- a calibration test case: :func:`calibration_case_key`

A key of an older formula is carried to today's by ``gslrun store rekey``
(:mod:`gslrun.batch.rekey`) only when its recorded scene is one of
:data:`LEGACY_WHEEL_SCENES` / :data:`LEGACY_BED_CODES`: code states whose
results were shown equal to a version of today's.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Any

import gslrun

from ..io.workspace import canonical, code_only, stable_hash
from ..scene.decks import templates_dir

#: Bump when a change of Python may change a wheel run's or a bed's result
#: (a template edit re-keys by itself). Every stored run and bed then reruns.
SCENE_VERSION = 1
#: Bump when a change of Python may change a calibration case's result.
#: 2: insertion seeds from settings.prime_seed (offsets 2 and 5 collided with other streams)
CALIBRATION_VERSION = 2

#: Templates whose text is part of every wheel run's key.
WHEEL_TEMPLATES = ("contact_model.j2", "bed_*.j2", "wheel_*.j2")
#: Templates whose text is part of every bed's key.
BED_TEMPLATES = ("bed_grains.j2", "bed_insert.j2", "bed_settle.j2", "contact_model.j2")
#: Templates of a tiled bed (a preset's bed_block_length), in its key and its runs' keys
#: only when the preset sets it: no other bed or run is re-keyed by their text.
TILED_BED_TEMPLATES = ("tile_*.j2",)
#: Templates whose text is part of every calibration case's key.
CALIBRATION_TEMPLATES = ("calib_*.j2", "contact_model.j2")
#: A bed folder's layout (bed.json's fields, its files): not physics, but a reader's contract.
BED_SCHEMA = 2

#: The modules whose code makes a scene (deck numbers, meshes, readers), by
#: group: what the guard test hashes. Presets are not here: a run's key holds
#: its preset's values.
CODE_GROUPS: dict[str, tuple[str, ...]] = {
    "scene": (
        "model/geometry.py",
        "run/bed.py",
        "run/tiled_bed.py",
        "run/bed_tiling.py",
        "batch/bedcache.py",
        "run/wheel_run.py",
        "io/series.py",
        "model/fidelity.py",
        "scene/decks.py",
        "model/materials.py",
        "scene/decomposition.py",
        "model/run_spec.py",
    ),
    "calibration": (
        "calibration/settings.py",
        "calibration/meshes.py",
        "calibration/bulk_density.py",
        "calibration/direct_shear.py",
        "calibration/runner.py",
        "scene/decks.py",
        "model/materials.py",
    ),
}
VERSIONS = {"scene": "SCENE_VERSION", "calibration": "CALIBRATION_VERSION"}

#: Scene fingerprints of the former key formula (templates + the code of the
#: scene modules) whose runs equal runs of today's SCENE_VERSION, with why.
LEGACY_WHEEL_SCENES: dict[str, tuple[int, str]] = {
    "40c218387d35f6bb": (1, "main at 1260aca, where the key policy began"),
    "16244b204d52cd7d": (
        1,
        "f62c163, the 3.5 mm campaign's pin: its wheel deck renders as at 1260aca, "
        "and a bed settled there is byte-identical to one settled at 1260aca "
        "(docs/explanation/keys.md)",
    ),
}
#: Bed code hashes of the former bed key formula whose beds equal today's, with why.
LEGACY_BED_CODES: dict[str, tuple[int, str]] = {
    "02e169b87c01375d": (1, "main at 1260aca, where the key policy began"),
}

#: The package's folder: CODE_GROUPS names modules relative to it, wherever keys.py sits.
_PACKAGE = Path(gslrun.__file__).resolve().parent


def template_texts(patterns: tuple[str, ...]) -> dict[str, str]:
    """The text of the templates matching ``patterns``, by file name."""
    root = templates_dir()
    texts: dict[str, str] = {}
    for pattern in patterns:
        for path in sorted(root.glob(pattern)):
            texts[path.name] = path.read_text()
    return texts


# ---- wheel runs ---------------------------------------------------------------


def wheel_scene() -> str:
    """What every wheel run's key shares besides its inputs: the scene's templates and version."""
    return stable_hash({"templates": template_texts(WHEEL_TEMPLATES), "version": SCENE_VERSION})


def shared_wheel_inputs(material, fidelity, scene: str | None = None) -> dict[str, Any]:
    """The inputs all runs of one material and fidelity share (canonical: computed once per plan)."""
    # the cohesion goes with each run, as it acts at the run's gravity (wheel_run_inputs)
    shared = {
        "material": material.physics_besides_cohesion(),
        "fidelity": fidelity.to_dict(),
        "scene": scene or wheel_scene(),
    }
    if fidelity.bed_block_length is not None:
        shared["tiled_bed_decks"] = stable_hash(template_texts(TILED_BED_TEMPLATES))
    return canonical(shared)


#: Fields of a wheel run that only a benchmark sets, with their defaults. A run
#: at the defaults has no entry for them, so a benchmark point equal to a sweep's
#: run has the sweep run's key.
_RUN_EXTRAS = (("start_shift", 0.0), ("bed_length", None), ("max_lost_grains", None), ("ke_blowup_factor", 100.0))
_WHEEL_EXTRAS = (("rim_segments_per_grouser", 4),)


def wheel_run_inputs(spec, scene: str | None = None, shared: dict | None = None) -> dict[str, Any]:
    """Everything a wheel run's result depends on, as plain data: what its key hashes.

    ``spec`` is a :class:`gslrun.run.wheel_run.WheelRunSpec`. ``write_vtk`` is not
    an input: the snapshots are extra files, the run's numbers the same.
    """
    run, wheel = spec.run, spec.run.wheel
    # flat, wheel fields among the run's, in this order: what every stored run is filed under
    numbers: dict[str, Any] = {
        "gravity": run.gravity,
        "mass": wheel.mass,
        "diameter": wheel.diameter,
        "width": wheel.width,
        "n_grousers": wheel.n_grousers,
        "grouser_height": wheel.grouser_height,
        "grouser_thickness": wheel.grouser_thickness,
        "omega": run.omega,
        "theta_deg": run.theta_deg,
        "sink_time": run.sink_time,
        "drive_time": run.drive_time,
        "output_interval": run.output_interval,
        "seed": run.seed,
        "launch_slip": run.launch_slip,
    }
    for owner, extras in ((spec, _RUN_EXTRAS), (wheel, _WHEEL_EXTRAS)):
        for name, default in extras:
            if getattr(owner, name) != default:
                numbers[name] = getattr(owner, name)
    material, fidelity = spec.material, spec.fidelity
    # the cohesion as it acts at this run's gravity: a soil whose cohesion is fixed and
    # one whose cohesion scales with g share their runs at the reference gravity
    cohesion = material.cohesion_acting_at(run.gravity, fidelity.youngs_ratio(run.gravity, material))
    shared = shared if shared is not None else shared_wheel_inputs(material, fidelity, scene)
    return {"run": numbers, "cohesion": cohesion, **shared}


def wheel_run_key(inputs: dict[str, Any]) -> str:
    """The key of a wheel run from :func:`wheel_run_inputs`."""
    return stable_hash(inputs)


# ---- beds ---------------------------------------------------------------------


def bed_templates(tiled: bool = False) -> str:
    """Hash of the templates a bed is made with: an edited deck settles anew.
    A tiled bed's (``tiled``) hash holds the tiling decks too."""
    return stable_hash(template_texts(BED_TEMPLATES + (TILED_BED_TEMPLATES if tiled else ())))


def bed_is_tiled(fidelity_values: dict) -> bool:
    """Whether a bed of these settling fields (a bed key's ``fidelity``) is tiled from a block."""
    return isinstance(fidelity_values, dict) and fidelity_values.get("bed_block_length") is not None


def bed_inputs(spec) -> dict[str, Any]:
    """What a bed's key hashes (``spec``: a :class:`gslrun.run.bed.BedSpec`); bed.json keeps it."""
    return {
        "schema": BED_SCHEMA,
        "decks": bed_templates(spec.fidelity.bed_block_length is not None),
        "scene_version": SCENE_VERSION,
        "material": spec.material.physics(),
        "fidelity": spec.fidelity.settling_dict(),
        "dims": spec.dims.to_dict(),
        "box_top": spec.box_top,
        "gravity": spec.gravity,
        "seed": spec.seed,
    }


def bed_key(spec) -> str:
    return stable_hash(bed_inputs(spec))


# ---- calibration cases --------------------------------------------------------


def calibration_templates() -> str:
    """Hash of the calibration decks' templates: an edited deck reruns its cases."""
    return stable_hash(template_texts(CALIBRATION_TEMPLATES))


def calibration_case_key(kind: str, identity: dict[str, Any]) -> tuple[str, dict[str, Any]]:
    """The key of a calibration case (its folder's name: ``kind-<hash>``) and the inputs it hashes."""
    full = {**identity, "case_version": CALIBRATION_VERSION, "templates": calibration_templates()}
    return f"{kind}-{stable_hash(full)}", full


# ---- the guard's code hashes --------------------------------------------------


def code_hashes() -> dict[str, dict[str, Any]]:
    """Per code group, its version and the hash of its modules' code (comments,
    docstrings and layout left out). Modules are named by file name alone, so a
    module moved unchanged keeps its part of the hash."""
    hashes = {}
    for group, modules in CODE_GROUPS.items():
        code = {Path(name).name: code_only((_PACKAGE / name).read_text()) for name in modules}
        version = {"scene": SCENE_VERSION, "calibration": CALIBRATION_VERSION}[group]
        hashes[group] = {"version": version, "code": stable_hash(code)}
    return hashes


def main() -> None:
    """``python -m gslrun.store.keys``: print today's code hashes as the guard records them."""
    json.dump(code_hashes(), sys.stdout, indent=2, sort_keys=True)
    sys.stdout.write("\n")


if __name__ == "__main__":
    main()
