"""One wheel run on a settled bed: render, run, parse, check, write.

Steps, in the order of ASE's FileIOCalculator, on the bed the caller hands in
(:func:`gslrun.batch.bedcache.bed_of_run`): write the wheel STL and the deck
(:func:`write_inputs`), run LIGGGHTS (:func:`execute`), read its series and
log, check for blow-ups, write ``series.csv`` and ``meta.json`` (once, with
the steady-state reading) atomically (:func:`read_results`).

Physics of the scene (frame: x along the bed, y the axle, z up):
gravity g (-sin theta, 0, -cos theta), so theta > 0 climbs.  The wheel's
mass sits on a hub atom that integrates x and z from the mesh force and
gravity (y held); the mesh follows the hub and turns at omega about +y.
The wheel is placed with its lowest grouser just above the settled surface,
sinks in for ``sink_time`` with x held and no turning, then drives.
"""

from __future__ import annotations

import logging
import math
import os
import shutil
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from ..errors import ConfigError, ParseError, SolverBlowUp, SolverError, SolverTimeout
from ..io.series import (
    RAW_COLUMNS,
    SERIES_COLUMNS,
    abort_kind,
    parse_log,
    parse_raw_series,
    steady_summary,
    tidy_series,
)
from ..io.workspace import atomic_write_json, atomic_write_text, plain
from ..law.metrics import grouser_pitch_time
from ..law.steady import record as steady_record
from ..model.fidelity import Fidelity
from ..model.geometry import WheelGeometry, mesh_report, wheel_triangles, write_wheel_stl
from ..model.materials import Material
from ..model.run_spec import RunSpec
from ..scene import decks
from ..scene.decomposition import wheel_grid_for
from .bed import Bed, BedSpec
from .engine import STDOUT_NAME, CpuSampler, LaunchProfile, run_deck, tail

log = logging.getLogger(__name__)
#: Target time between the deck's checks and window updates [s].
CHUNK_TIME = 0.05

__all__ = [
    "WheelGeometry",
    "WheelRunSpec",
    "WheelResult",
    "run_wheel",
    "write_inputs",
    "execute",
    "read_results",
    "box_top_for",
]

SERIES_CSV = "series.csv"
META_JSON = "meta.json"
DECK = "wheel_drive.in"
STL = "wheel.stl"
#: The bed's restart file, linked into the case folder: the deck names no path outside it
#: (a user's folder name in a deck could add commands to it, or break it at a space)
RESTART = "bed.restart"


@dataclass(frozen=True)
class WheelRunSpec:
    """A run on a material at a fidelity, and the scene's own knobs: all a wheel deck is made from."""

    run: RunSpec
    material: Material
    fidelity: Fidelity
    # Start the wheel this far (m) beyond the preset's start: a replica on the
    # same bed, whose grain-scale history differs (a cheap way to sample noise).
    start_shift: float = 0.0
    write_vtk: bool = False
    bed_length: float | None = None  # None: sized from the travel
    max_lost_grains: int | None = None  # None: max(5, 0.1 % of the bed)
    ke_blowup_factor: float = 100.0  # soil KE limit, in units of the wheel's energy scale

    def __post_init__(self) -> None:
        if not 0 <= self.start_shift <= 0.5 * self.run.wheel.diameter:
            raise ConfigError("start_shift must lie in [0, D/2]")

    def inputs(self) -> dict:
        run = self.run
        return {
            "gravity": run.gravity,
            "theta_deg": run.theta_deg,
            "omega": run.omega,
            "wheel": run.wheel.to_dict(),
            "material": self.material.physics(),
            "material_name": self.material.name,
            "fidelity": self.fidelity.to_dict(),
            "sink_time": run.sink_time,
            "drive_time": run.drive_time,
            "output_interval": run.output_interval,
            "seed": run.seed,
            "start_shift": self.start_shift,
            "write_vtk": self.write_vtk,
            "bed_length": self.bed_length,
            # absent when 1, so runs from rest kept the keys they had before the option
            **({"launch_slip": run.launch_slip} if run.launch_slip != 1.0 else {}),
        }


@dataclass
class WheelResult:
    series: pd.DataFrame
    metadata: dict
    case_dir: Path

    @property
    def steady(self) -> dict:
        return self.metadata["steady"]


def box_top_for(depth: float, wheel: WheelGeometry) -> float:
    """Box ceiling: room for the wheel resting on a bed a bit above ``depth``."""
    top = 1.15 * depth + 2.0 * wheel.outer_radius + 0.7 * wheel.diameter
    return math.ceil(top / 0.01) * 0.01


def bed_spec_for(spec: WheelRunSpec) -> BedSpec:
    """The bed of ``spec``: poured and settled under its own gravity, sized for its travel."""
    run = spec.run
    dims = spec.fidelity.bed_dims(run.wheel, run.omega, run.drive_time, spec.bed_length)
    return BedSpec(
        material=spec.material.as_poured(),  # the drive deck switches on the cohesion it leaves out
        fidelity=spec.fidelity,
        dims=dims,
        box_top=box_top_for(dims.depth, run.wheel),
        gravity=run.gravity,
        seed=run.seed,
    )


def _steps(duration: float, dt: float, quantum: int) -> int:
    n = int(math.ceil(duration / dt - 1e-9))
    return max(quantum, int(math.ceil(n / quantum)) * quantum)


def drive_context(spec: WheelRunSpec, bed: Bed, surface: pd.DataFrame, ranks: int = 1) -> dict:
    run, fid, mat = spec.run, spec.fidelity, spec.material
    wheel = run.wheel
    dims = bed.meta["inputs"]["dims"]
    box = bed.meta["box"]
    dt = fid.timestep(mat.grain_density, mat.poisson_ratio, run.gravity)
    t_r = fid.rayleigh_time(mat.grain_density, mat.poisson_ratio, run.gravity)
    th = math.radians(run.theta_deg)
    gdir = (-math.sin(th), 0.0, -math.cos(th))
    gvec = tuple(run.gravity * c for c in gdir)

    # placement: lowest grouser tip a quarter grain above the surface under the wheel
    r_out = wheel.outer_radius
    x0 = fid.start_x(wheel) + spec.start_shift
    xs, zs = surface["x"].to_numpy(), surface["z"].to_numpy()
    under = (xs > x0 - r_out) & (xs < x0 + r_out)
    z_surf = float(zs[under].max()) if under.any() else float(np.interp(x0, xs, zs))
    z0 = z_surf + r_out + 0.25 * fid.particle_radius
    if z0 + r_out > box["zhi"]:
        raise ConfigError(f"the box of bed {bed.spec_key} is too low for this wheel")

    print_every = max(1, int(round(run.output_interval / dt)))
    # chunks of ~0.05 s between the deck's checks (thermo at each chunk's end);
    # runs may have any length, so the drive ends within one step of drive_time
    # and a GSL pair samples equal dimensionless instants
    chunk_steps = max(10, int(round(CHUNK_TIME / dt)))
    drive_steps = _steps(run.drive_time, dt, 1)
    sink_steps = _steps(run.sink_time, dt, 1) if run.sink_time > 0 else 1
    check_every = max(1, min(chunk_steps * 4, sink_steps))
    settle = sink_settle(fid, wheel, run.gravity, dt)
    # while sinking, the chunks are the settling checks (when there are any)
    sink_chunk_steps = settle["check_steps"] if settle else chunk_steps
    length = dims["length"]
    park = bed.meta["hub_park"]
    hub_d = park["diameter"]
    hub_density = wheel.mass / (math.pi / 6.0 * hub_d**3)
    v_rim = abs(run.omega) * r_out
    energy_scale = 0.5 * wheel.mass * v_rim**2 + wheel.mass * run.gravity * wheel.diameter
    n_grains = bed.n_grains
    max_lost = spec.max_lost_grains if spec.max_lost_grains is not None else max(5, int(0.001 * n_grains))
    freeze = freeze_window(fid, wheel, v_rim, chunk_steps * dt, x0, length)
    return {
        "processor_grid": wheel_grid_for(fid, ranks, dims["width"], windowed=freeze is not None),
        "restart": RESTART,
        "contact": decks.scene_contact(mat, fid, run.gravity),
        "gravity": run.gravity,
        "theta_deg": run.theta_deg,
        "gdir": gdir,
        "gvec": gvec,
        "omega": run.omega,
        "mass": wheel.mass,
        "dt": dt,
        "rayleigh_time": t_r,
        "rayleigh_fraction": fid.rayleigh_fraction,
        "rayleigh_check": fid.rayleigh_fraction * 1.01,
        "skin": fid.skin,
        "walls": {"x1": length, "y0": -dims["width"] / 2, "y1": dims["width"] / 2},
        "hub": {
            "x": x0,
            "y": 0.0,
            "z": z0,
            "diameter": hub_d,
            "density": hub_density,
            "dx": x0 - park["x"],
            "dy": 0.0 - park["y"],
            "dz": z0 - park["z"],
        },
        "stl": STL,
        "sink_steps": sink_steps,
        "chunk_steps": chunk_steps,
        "drive_steps": drive_steps,
        "drive_chunks": -(-drive_steps // chunk_steps),
        "sink_chunks": -(-sink_steps // sink_chunk_steps),
        "sink_chunk_steps": sink_chunk_steps,
        "settle": settle,
        "thermo_every": chunk_steps,
        "check_every": check_every,
        "print_every": print_every,
        "series_columns": list(RAW_COLUMNS),  # the deck prints what parse_raw_series reads
        "max_lost": max_lost,
        "ke_limit": spec.ke_blowup_factor * energy_scale,
        # "far above the surface", and low enough that the mesh is still inside the box
        "z_max": min(z0 + 0.5 * wheel.diameter, box["zhi"] - r_out - 0.1 * wheel.diameter),
        "x_min": r_out + 0.5 * fid.max_radius,
        "x_stop": length - fid.start_x(wheel),  # the same clear margin as at the start
        "freeze": freeze,
        "launch_slip": run.launch_slip,
        "launch_speed": (1.0 - run.launch_slip) * run.omega * wheel.radius,  # signed like omega
        "write_vtk": spec.write_vtk,
        "vtk_every": max(1, int(round(max(run.output_interval, 0.02) / dt))),
        # for the record
        "z_surface_start": z_surf,
    }


def sink_settle(fid, wheel: WheelGeometry, gravity: float, dt: float) -> dict | None:
    """When the sink-in ends: the fidelity's settling tolerances in this run's units (None: a fixed sink-in).

    Velocities in units of sqrt(g D), forces of M g and times of sqrt(D / g)
    map onto each other under the GSL, so a target and its test are held to
    the same dimensionless criterion.
    """
    if fid.sink_settle_speed is None:
        return None
    time_scale = math.sqrt(wheel.diameter / gravity)
    return {
        "speed": fid.sink_settle_speed * math.sqrt(gravity * wheel.diameter),  # m/s
        # the change of the axle's mean vertical speed from one check to the next, over a
        # check's time, is (mean Fz - M g cos theta) / M, Fz averaged over both checks
        # with a triangular weight (mean speeds are travels: no jitter of the velocity)
        "accel": fid.sink_settle_force * gravity,  # m/s2
        "check_steps": max(10, int(round(fid.sink_check_time * time_scale / dt))),
        "checks": int(fid.sink_settle_checks),
        "time_scale": time_scale,
    }


def freeze_window(
    fid, wheel: WheelGeometry, v_rim: float, chunk_time: float, x_start: float, length: float
) -> dict | None:
    """The frozen far field: the window kept active around the axle, and where
    the soil beyond it is parked (None: the whole bed is active).

    Ahead, the window also holds the travel one chunk can reach at the rim
    speed plus the travel margin, so the wheel never meets frozen soil.
    With ``park_far_field``, only a frozen shell of ``shell`` (two of the
    largest grains: what a window grain can touch) stays on each side. The
    soil ahead is parked in slabs, each read back once the window's front
    plus its shell reaches it; the soil behind the rear shell is deleted.
    """
    if fid.freeze_beyond is None:
        return None
    reach = wheel.outer_radius + fid.freeze_beyond * wheel.diameter
    step = v_rim * chunk_time * (1.0 + fid.travel_margin)
    window = {"behind": reach, "ahead": reach + step}
    if not fid.park_far_field:
        return {**window, "park": None}
    shell = 4.0 * fid.max_radius
    # a slab holds at least one chunk's advance: one read per update at most
    width = max(step, shell)
    first = x_start + window["ahead"] + shell
    edges = []
    lo = first
    while lo < length:
        edges.append(lo)
        lo += width
    if len(edges) > 1 and length - edges[-1] < 0.5 * width:
        edges.pop()  # no thin last slab (it may hold no grain)
    slabs = [
        {"index": i + 1, "lo": e, "hi": (edges[i + 1] if i + 1 < len(edges) else None)} for i, e in enumerate(edges)
    ]
    return {**window, "park": {"shell": shell, "slab_width": width, "slabs": slabs}}


@dataclass
class Written:
    """What :func:`write_inputs` put into a case folder, for the two steps after it."""

    bed: Bed
    surface: pd.DataFrame  # the settled surface under the track
    ctx: dict  # the deck's numbers
    mesh: dict  # the wheel mesh's report


def run_wheel(
    spec: WheelRunSpec, case_dir: Path, bed: Bed, profile: LaunchProfile = LaunchProfile(), bed_wall_s: float = 0.0
) -> WheelResult:
    """One wheel case in ``case_dir`` on the bed handed in, in three steps: write the inputs, execute,
    read the results (``bed_wall_s``: what getting the bed took, for the record).

    The caller gets the bed (:func:`gslrun.batch.bedcache.bed_of_run`: from the cache, settled there if
    missing). Raises :class:`SolverBlowUp` (with the log tail) when grains are lost, the
    soil's kinetic energy explodes, the wheel leaves the bed or NaN appears
    (also when LIGGGHTS itself aborts on one of these between the deck's
    checks, see :func:`gslrun.io.series.abort_kind`); :class:`SolverError` when
    LIGGGHTS fails otherwise.
    """
    case_dir = Path(case_dir)
    case_dir.mkdir(parents=True, exist_ok=True)
    written = write_inputs(spec, case_dir, bed, profile.ranks)
    run, cpu_s = execute(spec, case_dir, written, profile)
    return read_results(spec, case_dir, written, run, cpu_s, profile.ranks, bed_wall_s)


def write_inputs(spec: WheelRunSpec, case_dir: Path, bed: Bed, ranks: int = 1) -> Written:
    """The case folder's inputs: the track's surface, the wheel mesh, the deck and the bed's restart."""
    surface = bed.track_surface(spec.run.wheel.width / 2.0)
    atomic_write_text(case_dir / "surface.csv", surface.to_csv(index=False, float_format="%.7g"))

    ctx = drive_context(spec, bed, surface, ranks)
    hub = ctx["hub"]
    tris = wheel_triangles(spec.run.wheel, (hub["x"], hub["y"], hub["z"]))
    report = mesh_report(tris)
    if report["degenerate"] or report["max_neighbours"] > 5:
        raise ConfigError(f"wheel mesh fails the LIGGGHTS checks: {report}")
    write_wheel_stl(case_dir / STL, spec.run.wheel, (hub["x"], hub["y"], hub["z"]))
    if spec.write_vtk:
        (case_dir / "post").mkdir(exist_ok=True)
    decks.render("wheel_drive.j2", case_dir / DECK, ctx)
    _link_bed_restart(bed, case_dir)
    for stale in ("series.txt", SERIES_CSV, META_JSON):
        (case_dir / stale).unlink(missing_ok=True)

    return Written(bed, surface, ctx, report)


def execute(spec: WheelRunSpec, case_dir: Path, written: Written, profile: LaunchProfile) -> tuple:
    """Run the deck in ``case_dir``; the finished run and the solver's CPU seconds (blow-ups raised typed)."""
    bed, ctx = written.bed, written.ctx
    log.info(
        "wheel run in %s: g=%.4g theta=%.3g omega=%.4g", case_dir, spec.run.gravity, spec.run.theta_deg, spec.run.omega
    )
    with CpuSampler(case_dir) as cpu:
        try:
            run = run_deck(case_dir / DECK, case_dir, profile)
        except SolverTimeout:
            raise
        except SolverError as err:
            _raise_if_blowup(err, case_dir, bed, ctx)
            raise
        finally:
            for parked in case_dir.glob("park*.dump"):
                parked.unlink()  # the parked far field's slabs: scratch, the bed holds them
            (case_dir / RESTART).unlink(missing_ok=True)  # the bed cache keeps the bed
    return run, cpu.cpu_s


def read_results(
    spec: WheelRunSpec, case_dir: Path, written: Written, run, cpu_s: float | None, ranks: int, bed_wall_s: float
) -> WheelResult:
    """Read the finished run's log and series, check them, and write ``series.csv`` and ``meta.json``."""
    bed, surface, ctx, report = written.bed, written.surface, written.ctx, written.mesh
    hub = ctx["hub"]
    log_text = run.stdout_path.read_text(errors="replace")
    facts = parse_log(log_text)
    log_tail = tail(run.stdout_path)
    if facts.blowup:
        raise SolverBlowUp(facts.blowup, _blowup_message(facts.blowup, facts, ctx), folder=case_dir, log_tail=log_tail)
    if not facts.complete:
        raise SolverError("wheel run ended without its GSLRUN_DONE line", folder=case_dir, log_tail=log_tail)
    try:
        raw = parse_raw_series((case_dir / "series.txt").read_text())
    except FileNotFoundError as err:
        raise ParseError(f"{case_dir}: the run wrote no series.txt") from err
    if (
        raw[["x", "z", "fx", "fz", "ty"]].isna().any().any()
        or not np.isfinite(raw[["x", "z", "fx", "fz"]].to_numpy()).all()
    ):
        raise SolverBlowUp("nan", "NaN or infinite values in the wheel series", folder=case_dir, log_tail=log_tail)
    series = tidy_series(
        raw,
        dt=ctx["dt"],
        omega=spec.run.omega,
        diameter=spec.run.wheel.diameter,
        surface_x=surface["x"].to_numpy(),
        surface_z=surface["z"].to_numpy(),
        drive_start_step=facts.drive_start_step,
    )
    series = series[SERIES_COLUMNS]
    steady = steady_summary(series)
    drive = facts.phase_totals("drive")
    sink = facts.phase_totals("sink")
    lost = int(facts.done.get("lost", 0) or 0)
    meta = {
        "inputs": spec.inputs(),
        "bed": {
            "key": bed.spec_key,
            "folder": str(bed.folder),
            "reused": bed.reused,
            "dims": bed.meta["inputs"]["dims"],
            "n_grains": bed.n_grains,
            "settle_wall_time_s": bed.meta["settle_wall_time_s"],
            "surface_mean": float(surface["z"].mean()),
            "surface_std": float(surface["z"].std()),
        },
        "particle_count": bed.n_grains,
        "grains_lost": lost,
        "timestep": ctx["dt"],
        "youngs_modulus": spec.fidelity.youngs_modulus_at(spec.run.gravity),
        "rayleigh_time": ctx["rayleigh_time"],
        "rayleigh_fraction": spec.fidelity.rayleigh_fraction,
        "rayleigh_fraction_liggghts": facts.rayleigh_measured,
        "skin_ratio_max": facts.skin_ratio_max,
        "hub_mass": facts.hub_mass,
        "placement": {"x0": hub["x"], "z0": hub["z"], "z_surface": ctx["z_surface_start"]},
        "sink": _sink_record(spec, ctx, sink, facts.sunk),
        "drive": {
            **drive,
            "stopped_at_end_of_bed": facts.stop == "end_of_bed",
            "driven_time": float(series["t"].iloc[-1]) if len(series) else 0.0,
        },
        "wall_time_s": {
            "bed": bed_wall_s if not bed.reused else 0.0,
            "settle": bed.meta["settle_wall_time_s"],
            "wheel_deck": run.wall_time_s,
        },
        "particle_steps_per_s_per_core": drive["particle_steps_per_s_per_core"],
        # per CPU-second of the solver processes: independent of other load on the machine
        "solver_cpu_time_s": cpu_s,
        "particle_steps_per_cpu_s": (_all_particle_steps(facts) / cpu_s) if cpu_s else None,
        "frozen_far_field": _window_record(ctx["freeze"], facts, bed.n_grains),
        "mesh": {k: report[k] for k in ("n_triangles", "min_angle_deg", "max_neighbours", "degenerate")},
        "ranks": ranks,
        "steady": steady,
        # whether it reached steady state: a reading of series.csv, which compare makes afresh
        "steady_state": steady_record(series, grouser_pitch_time(spec.run.wheel.n_grousers, spec.run.omega)),
        "finished_at": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
    }
    ratio = facts.rayleigh_measured
    if ratio is not None and abs(ratio / spec.fidelity.rayleigh_fraction - 1) > 0.05:
        log.warning("LIGGGHTS reports dt/t_R = %.4g, gslrun computed %.4g", ratio, spec.fidelity.rayleigh_fraction)
    atomic_write_text(case_dir / SERIES_CSV, series.to_csv(index=False, float_format="%.8g"))
    atomic_write_json(case_dir / META_JSON, plain(meta))
    return WheelResult(series=series, metadata=meta, case_dir=case_dir)


def _link_bed_restart(bed: Bed, case_dir: Path) -> Path:
    """Put the bed's restart file into ``case_dir`` under :data:`RESTART`."""
    link = case_dir / RESTART
    link.unlink(missing_ok=True)
    try:
        os.link(bed.restart, link)  # no copy of a large file
    except OSError:
        shutil.copyfile(bed.restart, link)  # the cache is on another file system
    return link


def _sink_record(spec: WheelRunSpec, ctx: dict, totals: dict, sunk: dict) -> dict:
    """How the sink-in went: its steps and end time, and whether the wheel settled before the cap."""
    settle = ctx["settle"]
    end = totals["steps"] * ctx["dt"]
    record = {
        "steps": totals["steps"],
        "wall_time_s": totals["wall_time_s"],
        "z_end": sunk.get("z"),
        "end_time": end,
        "cap": spec.run.sink_time,
        "criterion": settle,
    }
    if settle is None:
        return {**record, "settled": None, "end_time_scaled": None}
    # sqrt(D/g) units: a GSL pair that settled alike has equal end_time_scaled
    return {**record, "settled": bool(sunk.get("settled", 0) == 1), "end_time_scaled": end / settle["time_scale"]}


def _window_record(freeze: dict | None, facts, n_grains: int) -> dict | None:
    if freeze is None:
        return None
    active = facts.active_counts
    mean_active = float(np.mean(active)) if active else math.nan
    record = {
        "behind": freeze["behind"],
        "ahead": freeze["ahead"],
        "updates": len(active),
        "mean_active_grains": mean_active,
        "mean_active_fraction": mean_active / n_grains if n_grains else math.nan,
        "parked": freeze["park"] is not None,
    }
    if freeze["park"] is not None:
        resident = facts.resident_counts
        mean_resident = float(np.mean(resident)) if resident else math.nan
        record.update(
            {
                "shell": freeze["park"]["shell"],
                "slab_width": freeze["park"]["slab_width"],
                "slabs": len(freeze["park"]["slabs"]),
                "mean_resident_grains": mean_resident,
                "mean_resident_fraction": mean_resident / n_grains if n_grains else math.nan,
            }
        )
    return record


def _all_particle_steps(facts) -> int:
    return sum(r[3] * r[4] for r in facts.runs)


def _raise_if_blowup(err: SolverError, case_dir: Path, bed: Bed, ctx: dict) -> None:
    """Re-raise a LIGGGHTS abort that is a blow-up as :class:`SolverBlowUp`."""
    try:
        log_text = (case_dir / STDOUT_NAME).read_text(errors="replace")
    except FileNotFoundError:
        return
    try:
        raw = parse_raw_series((case_dir / "series.txt").read_text())
    except (FileNotFoundError, ParseError):
        raw = None
    kind = abort_kind(log_text, raw, n_grains=bed.n_grains, max_lost=ctx["max_lost"], ke_limit=ctx["ke_limit"])
    if kind is None:
        return
    where = ""
    if raw is not None and not raw.empty:
        last = raw.iloc[-1]
        where = (
            f"; last output at step {int(last['step'])}: axle x={last['x']:.4g}, z={last['z']:.4g}, "
            f"soil KE {last['ke']:.3g} J, {bed.n_grains - last['n_soil']:.0f} grains gone"
        )
    raise SolverBlowUp(
        kind,
        f"LIGGGHTS aborted: {err.message}{where}",
        folder=case_dir,
        returncode=err.returncode,
        log_tail=err.log_tail,
    ) from err


def _blowup_message(kind: str, facts, ctx: dict) -> str:
    where = {"sink": "while the wheel sank in", "drive": "while driving"}.get(facts.blowup_phase)
    what = _blowup_cause(kind, facts, ctx)
    step = facts.done.get("step")
    by = f", by step {int(step)}" if step is not None and math.isfinite(step) else ""
    return f"{what} {where}{by}" if where else what


def _blowup_cause(kind: str, facts, ctx: dict) -> str:
    done = facts.done
    if kind == "lost_grains":
        lost = done.get("lost")
        lost = int(lost) if lost is not None and math.isfinite(lost) else lost
        return f"{lost} grains left the box (limit {ctx['max_lost']})"
    if kind == "energy":
        return f"soil kinetic energy above {ctx['ke_limit']:.3g} J"
    if kind == "wheel_left_bed":
        return (
            f"the wheel left the bed: axle at x={done.get('x')}, z={done.get('z')} "
            f"(allowed x >= {ctx['x_min']:.3g}, z <= {ctx['z_max']:.3g})"
        )
    return kind


def run_summary(result: WheelResult) -> dict:
    """The figures of a finished run a person wants to see first (``gslrun wheel-run`` prints them)."""
    m = result.metadata
    return {
        "particle_count": m["particle_count"],
        "bed_reused": m["bed"]["reused"],
        "settle_wall_time_s": m["bed"]["settle_wall_time_s"],
        "wheel_deck_wall_time_s": m["wall_time_s"]["wheel_deck"],
        "drive_particle_steps_per_s_per_core": m["particle_steps_per_s_per_core"],
        "particle_steps_per_cpu_s": m["particle_steps_per_cpu_s"],
        "steady": {k: m["steady"][k] for k in ("s_mean", "h_mean", "P_mean", "T_mean", "V_mean", "Fz_mean")},
    }
