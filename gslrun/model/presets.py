"""The fidelity presets, all of them, by name: tiny, quick, standard, fine, reference and paper.

The one registry (:data:`PRESETS`, coarsest first, and :func:`get_fidelity`).
The ``paper`` preset's values are built in :mod:`gslrun.model.paper_scene` from the
paper's own box and grain. A run's key holds its own preset's values
(:mod:`gslrun.store.keys`), so an edit to one preset re-keys that preset's runs only.
"""

from __future__ import annotations

from dataclasses import replace

from ..errors import ConfigError
from .fidelity import Fidelity
from .paper_scene import PAPER

__all__ = ["STANDARD", "PRESETS", "get_fidelity", "fidelity_with_settings"]

# Studies (d = 10 mm, 2.9 times the paper's parcel).  The 7 mm scene's bed cross-section (2.5 B x 0.5 D): the
# narrower 2 B x 0.4 D bed slipped 0.09 more than that scene (mean of 4
# runs each); the frozen far field pays for the extra grains
# (docs/results/presets.md, "Repeated runs").
STANDARD = Fidelity(
    name="standard",
    particle_radius=0.005,
    polydispersity=0.1,
    youngs_modulus=1e7,
    rayleigh_fraction=0.2,
    bed_width_factor=2.5,
    bed_depth_factor=0.5,
    output_interval=0.005,
    max_bed_length=2.0,
    freeze_beyond=0.5,
)

# Figures measured on this machine are in docs/results/presets.md.
PRESETS: dict[str, Fidelity] = {
    # Grain sizes below are diameters d = 2 * particle_radius; the paper's
    # parcel is 3.5 mm in diameter (gslrun/model/paper_scene.py, the `paper` preset).
    # Test scenes: d = 13 mm, a few thousand grains, seconds per run.
    "tiny": Fidelity(
        name="tiny",
        particle_radius=0.0065,
        polydispersity=0.1,
        youngs_modulus=5e6,
        rayleigh_fraction=0.25,
        bed_width_factor=1.5,
        bed_depth_factor=0.30,
        output_interval=0.01,
        max_bed_length=0.8,
        min_bed_length_factor=3.0,
        end_margin_factor=0.3,
        settle_time=0.4,
    ),
    # The demo (d = 12 mm): coarse but shows every trend in minutes.
    "quick": Fidelity(
        name="quick",
        particle_radius=0.006,
        polydispersity=0.1,
        youngs_modulus=5e6,
        rayleigh_fraction=0.22,
        bed_width_factor=1.75,
        bed_depth_factor=0.35,
        output_interval=0.01,
        max_bed_length=1.6,
    ),
    "standard": STANDARD,
    # Absolute power (issue 14, docs/results/grain-size.md, "Presets chosen from it"): the standard
    # scene with d = 7 mm grains, the cheapest scene run whose slip, sinkage and power all lie
    # within 10 % of the grain-size study's converged values; standard's power is about 40 %
    # high. About 4 times standard's work a run (2.9 times the grains, 1.4 times the steps).
    # Its soil is the material's own `grains:` entry for 7 mm, where the material has one.
    "fine": replace(STANDARD, name="fine", particle_radius=0.0035),
    # The finest scene run here (issue 14, docs/results/grain-size.md): the standard scene
    # with the paper's 3.5 mm-diameter parcel, nothing else changed, as the grain-size
    # convergence study runs it. Until 2026-12-23 this was d = 7 mm at E = 2e7 Pa,
    # dt 0.15 t_R and the whole bed integrated; the benchmark plan `full` keeps that
    # scene by name (studies/benchmarks/plans/full.yaml), as docs/results/presets.md measured it.
    "reference": replace(STANDARD, name="reference", particle_radius=0.00175),
    "paper": PAPER,
}


def get_fidelity(name: str) -> Fidelity:
    """The preset ``name``; a clear error naming the presets there are."""
    try:
        return PRESETS[name]
    except KeyError:
        raise ConfigError(f"unknown fidelity preset {name!r}; choose one of {', '.join(PRESETS)}") from None


def fidelity_with_settings(fid, assignments: list[str]):
    """``fid`` with --set FIELD=VALUE changes (values read as in a study file: 2e7, true, null)."""
    from ..io.yamlio import parse_assignments

    if not assignments:
        return fid
    return fid.with_named_changes(parse_assignments(assignments, where="--set"), where="--set fidelity")
