"""Settled soil beds, cached by what determines them.

A bed is settled once per (material physics, bed dimensions, box height,
fidelity, gravity, seed) in a walled box under ``|g|`` normal to the bed (a
slope is made later by tilting gravity in the wheel deck).  The cache entry
(gslrun.batch.bedcache) is a folder named by the hash of those inputs; it holds
``bed.restart`` (the state the wheel deck reads), ``bed.data`` (positions,
for the surface profile), ``surface.csv`` (the settled surface height along
the track), ``bed.json`` (inputs, figures and the files' checksums) and the
settle log.
"""

from __future__ import annotations

import dataclasses
import logging
import math
import re
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from ..errors import ParseError, SolverBlowUp, SolverError
from ..io.workspace import atomic_write_text
from ..law.packing import core_bulk_density
from ..model.fidelity import BedDims, Fidelity
from ..model.materials import Material
from ..scene import decks
from ..store import keys
from .bed_tiling import section_lines
from .engine import LaunchProfile, run_deck, tail

log = logging.getLogger(__name__)

BED_SCHEMA = keys.BED_SCHEMA
RESTART = "bed.restart"
INSERTED = "inserted.restart"  # the placed grains, before they pour: bed_insert.j2 writes it, bed_settle.j2 reads it
DATA = "bed.data"
SURFACE = "surface.csv"
META = "bed.json"


@dataclass(frozen=True)
class BedSpec:
    material: Material
    fidelity: Fidelity
    dims: BedDims
    box_top: float  # z of the box ceiling (room for the wheel above the bed)
    gravity: float
    seed: int = 1

    def key_dict(self) -> dict:
        """What the bed's key hashes (:func:`gslrun.store.keys.bed_inputs`); bed.json keeps it."""
        return keys.bed_inputs(self)

    def key(self) -> str:
        return keys.bed_key(self)


@dataclass(frozen=True)
class Bed:
    folder: Path
    spec_key: str
    restart: Path
    surface: pd.DataFrame  # columns x, z (settled surface height along the track)
    meta: dict
    reused: bool

    @property
    def n_grains(self) -> int:
        return int(self.meta["n_grains"])

    @property
    def data(self) -> Path:
        return self.folder / DATA

    def track_surface(self, halfwidth: float) -> pd.DataFrame:
        """Settled surface along x under a track of half-width ``halfwidth``."""
        atoms = read_data_atoms(self.data.read_text(errors="replace"), source=self.data)
        soil = int((atoms["type"] == 1).sum())
        if soil != self.n_grains:
            raise ParseError(f"{self.data}: {soil} grains, bed.json records {self.n_grains}")
        dims = self.meta["inputs"]["dims"]
        r = self.meta["inputs"]["fidelity"]["particle_radius"]
        return surface_profile(atoms, dims["length"], halfwidth, r)


# ---- primes for LIGGGHTS seeds ------------------------------------------------


def _is_prime(n: int) -> bool:
    if n < 2:
        return False
    if n % 2 == 0:
        return n == 2
    k = 3
    while k * k <= n:
        if n % k == 0:
            return False
        k += 2
    return True


def seed_primes(seed: int, count: int = 5) -> list[int]:
    """Distinct primes > 10000 derived from ``seed`` (LIGGGHTS wants primes)."""
    if seed < 0:
        raise ValueError("seed must be >= 0")
    out: list[int] = []
    n = 10007 + 7919 * int(seed)
    while len(out) < count:
        n += 1
        if _is_prime(n):
            out.append(n)
            n += 97
    return out


# ---- surface profile ------------------------------------------------------------


def read_data_atoms(text: str, source: Path | str = "data file") -> pd.DataFrame:
    """Atoms section of a LIGGGHTS ``write_data`` file (granular style).

    Lines are ``id type diameter density x y z [ix iy iz]``. The section
    must hold as many lines as the header's ``N atoms`` says, each complete:
    a file cut short or torn is a :class:`ParseError` naming ``source``.
    """
    header = re.search(r"^\s*(\d+)\s+atoms\s*$", text, re.MULTILINE)
    lines = section_lines(text, "Atoms")
    if lines is None:
        raise ParseError(f"{source}: no Atoms section (file cut short?)")
    rows = []
    for number, line in lines:
        fields = line.split()
        try:
            values = [float(v) for v in fields[:7]]
        except ValueError:
            values = []
        if len(values) != 7 or not all(math.isfinite(v) for v in values):
            raise ParseError(f"{source}: line {number} (in Atoms) is torn: {line[:80]!r}")
        rows.append(values)
    if not rows:
        raise ParseError(f"{source}: empty Atoms section")
    if header and int(header.group(1)) != len(rows):
        raise ParseError(f"{source}: {len(rows)} atoms listed, the header says {header.group(1)} (file cut short?)")
    arr = np.array(rows, dtype=float)
    return pd.DataFrame(
        {
            "id": arr[:, 0].astype(int),
            "type": arr[:, 1].astype(int),
            "diameter": arr[:, 2],
            "density": arr[:, 3],
            "x": arr[:, 4],
            "y": arr[:, 5],
            "z": arr[:, 6],
        }
    )


def surface_profile(
    atoms: pd.DataFrame, length: float, track_halfwidth: float, radius: float, bin_width: float | None = None
) -> pd.DataFrame:
    """Settled surface height along x under the wheel track.

    The track (|y| < track_halfwidth) is cut into cells of about two grain
    diameters; a cell's height is the top (z + r) of its highest grain, and a
    bin's surface is the mean over its cells.  This is the local surface a
    wheel rests on, not the single highest grain of the bed.
    """
    soil = atoms[atoms["type"] == 1]
    soil = soil[np.abs(soil["y"]) < track_halfwidth]
    if soil.empty:
        raise ParseError("no grains under the wheel track")
    bw = bin_width or 4.0 * radius
    nb = max(1, int(math.floor(length / bw)))
    ny = max(1, int(math.floor(2 * track_halfwidth / (4.0 * radius))))
    top = soil["z"].to_numpy() + soil["diameter"].to_numpy() / 2
    ix = np.clip((soil["x"].to_numpy() / length * nb).astype(int), 0, nb - 1)
    iy = np.clip(((soil["y"].to_numpy() + track_halfwidth) / (2 * track_halfwidth) * ny).astype(int), 0, ny - 1)
    cell = np.full((nb, ny), np.nan)
    for a, b, zt in zip(ix, iy, top):
        if not zt <= cell[a, b]:  # also true for NaN
            cell[a, b] = zt
    z = np.nanmean(cell, axis=1)
    xs = (np.arange(nb) + 0.5) * (length / nb)
    ok = np.isfinite(z)
    if not ok.any():
        raise ParseError("empty surface profile")
    z = np.interp(xs, xs[ok], z[ok])
    return pd.DataFrame({"x": xs, "z": z})


# ---- log figures ------------------------------------------------------------------

_SETTLED = re.compile(r"^GSLRUN_SETTLED chunks=(\S+) ke_per_grain=(\S+) atoms=(\S+) quiet=(\S+)", re.MULTILINE)
_INSERTED = re.compile(r"^GSLRUN_INSERTED n=(\S+)", re.MULTILINE)
# LIGGGHTS' own count, printed as it inserts: GSLRUN_INSERTED is counted after
# the first chunk, when grains an unstable step throws out are already gone
_INSERTED_LIGGGHTS = re.compile(r"a total of (\d+) particle templates \(mass \S+\) inserted so far")


def _settle_figures(text: str) -> dict:
    m = _SETTLED.search(text)
    if not m:
        raise ParseError("settle log has no GSLRUN_SETTLED line (run truncated?)")
    ins = _INSERTED.search(text)
    return {
        "settle_chunks": int(float(m.group(1))),
        "ke_per_grain": float(m.group(2)),
        "n_grains": int(float(m.group(3))),
        "quiet": float(m.group(4)) > 0.5,
        "n_inserted": _inserted(text, ins),
    }


def _inserted(text: str, marker) -> int | None:
    counts = [int(n) for n in _INSERTED_LIGGGHTS.findall(text)]
    if marker:
        counts.append(int(float(marker.group(1))))
    return max(counts) if counts else None


# ---- the bed deck ---------------------------------------------------------------


def hub_park(spec: BedSpec) -> dict:
    """Where the bed deck parks the wheel's hub atom (type 3), clear of the soil."""
    return {
        "x": spec.dims.length / 2,
        "y": 0.0,
        "z": spec.box_top - 2 * spec.fidelity.max_radius,
        "diameter": spec.fidelity.min_radius,
    }


def settle_context(spec: BedSpec) -> dict:
    """The bed deck's context (templates/bed_settle.j2)."""
    fid, mat, dims = spec.fidelity, spec.material, spec.dims
    r = fid.particle_radius
    t_r = fid.rayleigh_time(mat.grain_density, mat.poisson_ratio, spec.gravity)
    dt = fid.timestep(mat.grain_density, mat.poisson_ratio, spec.gravity)
    fill_top = dims.depth * fid.fill_height_ratio
    pad = fid.max_radius * 1.05
    settle_time = fid.settle_time * math.sqrt(9.81 / spec.gravity)
    chunk_steps = 100 * max(1, int(round(0.05 / dt / 100)))
    thermo_every = chunk_steps  # thermo and the time-step check once per chunk
    max_chunks = max(4, int(math.ceil(3.0 * settle_time / (chunk_steps * dt))))
    # at least settle_time, unless the preset ends the settle on its threshold alone
    # (then the pour's chunk and one more: the falling grains' KE is far above it)
    min_chunks = 2 if fid.settle_until_quiet else max(2, int(math.ceil(settle_time / (chunk_steps * dt))))
    mass = mat.grain_density * 4.0 / 3.0 * math.pi * r**3
    return {
        "contact": decks.scene_contact(mat, fid, spec.gravity),
        "bed": dims,
        "walls": {"x0": 0.0, "x1": dims.length, "y0": -dims.width / 2, "y1": dims.width / 2, "z0": 0.0},
        "box": {
            "xlo": -pad,
            "xhi": dims.length + pad,
            "ylo": -dims.width / 2 - pad,
            "yhi": dims.width / 2 + pad,
            "zlo": -pad,
            "zhi": max(spec.box_top, fill_top + pad),
        },
        "fill": {
            "xlo": pad * 0.05,
            "xhi": dims.length - pad * 0.05,
            "ylo": -dims.width / 2 + pad * 0.05,
            "yhi": dims.width / 2 - pad * 0.05,
            "zlo": pad * 0.05,
            "zhi": fill_top,
        },
        "hub_park": hub_park(spec),
        "pour_steps": thermo_every,  # one chunk pours the grains, before the settling chunks
        "gravity": spec.gravity,
        "seed": spec.seed,
        "primes": seed_primes(spec.seed, 5),
        "radii": list(fid.radii),
        "weights": list(fid.radius_weights),
        "fill_fraction": fid.fill_fraction,
        "ntry_mc": 200000,
        "skin": fid.skin,
        "dt": dt,
        "rayleigh_time": t_r,
        "rayleigh_fraction": fid.rayleigh_fraction,
        "rayleigh_check": fid.rayleigh_fraction * 1.01,
        "thermo_every": thermo_every,
        "chunk_steps": chunk_steps,
        "min_chunks": min_chunks,
        "max_chunks": max_chunks,
        "ke_threshold": fid.settle_ke_per_grain * mass * spec.gravity * r,
        "inserted": INSERTED,
    }


def settle_bed(spec: BedSpec, folder: Path, profile: LaunchProfile) -> dict:
    """Settle the bed of ``spec`` in ``folder``; return the figures for ``bed.json``.

    Writes ``bed.restart``, ``bed.data`` and ``surface.csv``; ``bed.json``
    is the cache's to write (gslrun.batch.bedcache), with the files' checksums.
    A preset with ``bed_block_length`` makes its beds in gslrun.run.tiled_bed instead.
    """
    ctx = settle_context(spec)
    # the grains are placed on one rank (bed_insert.j2 says why), then poured on the profile's ranks
    placed = run_deck(
        decks.render("bed_insert.j2", folder / "bed_insert.in", ctx), folder, dataclasses.replace(profile, ranks=1)
    )
    placed_text = placed.stdout_path.read_text(errors="replace")
    for name in (placed.stdout_path, placed.log_path):  # kept beside the settle deck's own
        name.replace(folder / f"bed_insert.{name.name}")
    deck = folder / "bed_settle.in"
    decks.render("bed_settle.j2", deck, ctx)
    run = run_deck(deck, folder, profile)
    text = placed_text + run.stdout_path.read_text(errors="replace")
    figs = _settle_figures(text)
    (folder / INSERTED).unlink(missing_ok=True)  # scratch: bed.restart holds the bed
    n_lost = (figs["n_inserted"] or figs["n_grains"]) - figs["n_grains"]
    check_lost(n_lost, figs["n_inserted"] or figs["n_grains"], ctx, folder, run.stdout_path)
    return bed_record(
        spec,
        folder,
        ctx,
        figs,
        run.stdout_path,
        {
            "n_lost_in_settling": int(n_lost),
            "settle_wall_time_s": placed.wall_time_s + run.wall_time_s,
            "settle_chunks": figs["settle_chunks"],
            "settle_steps": figs["settle_chunks"] * ctx["chunk_steps"] + ctx["pour_steps"],
        },
    )


def check_lost(n_lost: int, n_inserted: int, ctx: dict, folder: Path, stdout: Path) -> None:
    """An unstable time step or stiffness throws grains out of the box while
    settling: a blow-up, not a bed to drive on."""
    allowed = max(5, int(0.001 * n_inserted))
    if n_lost > allowed:
        raise SolverBlowUp(
            "lost_grains",
            f"{n_lost} grains left the box while the bed settled "
            f"(allowed {allowed}); time step {ctx['rayleigh_fraction']:g} t_R",
            folder=folder,
            log_tail=tail(stdout),
        )


def bed_record(spec: BedSpec, folder: Path, ctx: dict, figs: dict, stdout: Path, settling: dict) -> dict:
    """Read the settled ``bed.data`` in ``folder``, write ``surface.csv``; the bed's figures for
    ``bed.json``, with ``settling`` (how it was settled) after its grain count."""
    data_path = folder / DATA
    if not (folder / RESTART).is_file() or not data_path.is_file():
        raise SolverError("settle run left no bed.restart/bed.data", folder=folder, log_tail=tail(stdout))
    atoms = read_data_atoms(data_path.read_text(errors="replace"), source=data_path)
    if not figs["quiet"]:
        log.warning(
            "bed %s did not get quiet within %d chunks (KE per grain %.3g J, threshold %.3g J); using it anyway",
            spec.key(),
            figs["settle_chunks"],
            figs["ke_per_grain"],
            ctx["ke_threshold"],
        )
    fid = spec.fidelity
    # central band clear of the side walls; wheel runs recompute it for their track
    track = max(spec.dims.width / 2 - 2 * fid.max_radius, fid.max_radius)
    surf = surface_profile(atoms, spec.dims.length, track, fid.particle_radius)
    atomic_write_text(folder / SURFACE, surf.to_csv(index=False, float_format="%.7g"))
    soil = atoms[atoms["type"] == 1]
    if (atoms["type"] == 3).sum() != 1:
        raise SolverError("settled bed does not hold exactly one hub atom", folder=folder, log_tail=tail(stdout))
    zt = soil["z"] + soil["diameter"] / 2
    dims = spec.dims
    # the bed's own bulk density, clear of walls, floor and surface by two grains
    # (a quarter of the bed's depth or width in a thin test bed); compared with
    # the calibrated minimum bulk density in docs/results/soil-calibration.md
    top = float(surf["z"].mean())
    margin = min(4 * fid.particle_radius, 0.25 * min(top, dims.width))
    core = core_bulk_density(atoms, (0.0, dims.length, -dims.width / 2, dims.width / 2, 0.0, top), margin=margin)
    meta = {
        "key": spec.key(),
        "inputs": spec.key_dict(),
        "n_grains": int(len(soil)),
        **settling,
        "ke_per_grain_final": figs["ke_per_grain"],
        "settled_quiet": figs["quiet"],
        "ke_threshold": ctx["ke_threshold"],
        "timestep": ctx["dt"],
        "rayleigh_time": ctx["rayleigh_time"],
        "surface_mean": float(surf["z"].mean()),
        "surface_std": float(surf["z"].std()),
        "highest_grain_top": float(zt.max()),
        "bulk_density": core["bulk_density"],
        "solid_fraction": core["solid_fraction"],
        "bulk_density_grains": core["grains"],
        "bulk_density_margin": margin,
        "box": ctx["box"],
        "hub_park": ctx["hub_park"],
        "built_at": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
    }
    return meta
