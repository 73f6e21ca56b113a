"""What a study's runs will cost: grains, steps, memory and core-hours, before running them.

An estimate, from solver throughput measured on the machine this tool was
developed on (:data:`MEASURED`, with its date and command), not from the
machine it runs on. Used by ``gslrun sweep --dry-run``.

- Grains: a bed holds the grains ``fix insert/pack`` puts in its fill
  region, fill_fraction x fill region volume / mean grain volume (the fill
  region is fill_height_ratio times the bed's depth; the mean is taken over
  grain numbers). Against measured beds: docs/cluster.md.
- Steps: the run's sink-in and driving time over the time step, as the
  wheel deck counts them. A bed is settled once for all the runs that share
  it, in ``chunks`` of about 0.05 s until quiet (between the minimum and the
  maximum the bed deck allows).
- Core-hours at R ranks: particle-steps / (particle-steps per CPU second at
  1 rank x parallel efficiency at R). The efficiency is the one measured
  at 2 ranks, taken for every R >= 2; where none was measured on a quiet
  machine (``efficiency_2`` None) it is taken as 1, which makes the figure
  a lower bound for R >= 2. Every grain is counted, as LIGGGHTS does: with
  a frozen far field the runs go faster than this (an upper bound for those
  presets).
- Memory per rank: a fixed part plus a part per grain owned, from the peak
  resident memory of runs of 5 k and 110 k grains; ghost grains at the
  ranks' faces are left out (thin slabs of a long box have few).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from .bed import BedSpec, settle_context
from .fidelity import BedDims, Fidelity
from .geometry import WheelGeometry
from .study import RunSpec, Study

__all__ = ["MEASURED", "Measured", "RunEstimate", "BedEstimate", "grains_in", "estimate_runs"]


@dataclass(frozen=True)
class Measured:
    """Solver figures measured on one machine, and how."""

    psteps_per_cpu_s: float  # particle-steps per CPU second, 1 rank
    efficiency_2: float | None  # CPU per particle-step at 1 rank / the same at 2 ranks; None: not measured
    memory_base_mb: float  # resident memory of one rank with no grains [MB]
    memory_kb_per_grain: float  # and per grain it owns [kB]
    date: str
    command: str
    scene: str
    machine: str


#: Measured 2026-12-15 on this project's 2-core machine while a calibration
#: search and other sessions' runs held it (load average 15 on 2 cores), so
#: CPU caches were shared and the figure is likely low. Throughput: one
#: wheel deck on 1 rank, the paper grain on a bed segment, 5,464 grains,
#: 14,155 steps in 35.2 CPU s (the command below; docs/cluster.md).
#: Memory: peak resident memory per rank, 43.7 MB with 2,732 grains per rank
#: (that scene on 2 ranks) and 118 MB with 57,800 (a 115,643-grain bed
#: settling on 2 ranks, tests/mpi_scaling.py). The 2-rank efficiency could
#: not be measured on this loaded machine (docs/cluster.md): ``make scaling``
#: measures it on a quiet one.
MEASURED = Measured(
    psteps_per_cpu_s=2.2e6,
    efficiency_2=None,
    memory_base_mb=40.0,
    memory_kb_per_grain=1.35,
    date="2026-12-15",
    command=("gslrun wheel-run --fidelity paper --set end_margin_factor=0.05 --set max_bed_length=0.26 "
             "--set min_bed_length_factor=1.7333333 --set bed_depth_factor=0.07 --set bed_width_factor=1 "
             "--set settle_time=0.05 --set settle_ke_per_grain=1e-3 --gravity 9.81 --sink 0.02 --drive 0.2 "
             "--ranks 1 --case C --beds B"),
    scene="the paper grain on a 0.26 x 0.094 x 0.0105 m bed, 5,464 grains, 1 rank",
    machine="a 2-core Intel Xeon under load",
)


@dataclass(frozen=True)
class BedEstimate:
    key: str
    dims: BedDims
    gravity: float
    grains: int
    steps_min: int
    steps_max: int
    core_hours_min: float
    core_hours_max: float


@dataclass(frozen=True)
class RunEstimate:
    label: str
    grains: int
    steps: int
    memory_mb_per_rank: float
    core_hours: float
    wall_hours: float
    bed: BedEstimate


def mean_grain_volume(fid: Fidelity) -> float:
    """Mean volume of a grain [m3]: the preset's weights are shares of MASS
    (LIGGGHTS' particledistribution/discrete), so small grains are more numerous."""
    volumes = [4.0 / 3.0 * math.pi * r ** 3 for r in fid.radii]
    return 1.0 / sum(w / v for w, v in zip(fid.radius_weights, volumes))


def grains_in(fid: Fidelity, dims: BedDims) -> int:
    """Grains a settled bed of ``dims`` holds, about (see the module's notes)."""
    solid = fid.fill_fraction * fid.fill_height_ratio * dims.length * dims.width * dims.depth
    return int(round(solid / mean_grain_volume(fid)))


def efficiency(ranks: int, measured: Measured = MEASURED) -> float:
    if ranks <= 1 or measured.efficiency_2 is None:
        return 1.0
    return measured.efficiency_2


def core_hours(particle_steps: float, ranks: int, measured: Measured = MEASURED) -> float:
    return particle_steps / (measured.psteps_per_cpu_s * efficiency(ranks, measured)) / 3600.0


def memory_per_rank(grains: int, ranks: int, measured: Measured = MEASURED) -> float:
    return measured.memory_base_mb + measured.memory_kb_per_grain * grains / max(1, ranks) / 1024.0


def _steps(duration: float, dt: float) -> int:
    return max(1, int(math.ceil(duration / dt - 1e-9)))


def _bed_spec(study: Study, run: RunSpec) -> BedSpec:
    from .wheel_run import WheelRunSpec, bed_spec_for

    wheel = WheelGeometry(diameter=run.diameter, width=run.width, n_grousers=run.n_grousers,
                          grouser_height=run.grouser_height, grouser_thickness=run.grouser_thickness,
                          mass=run.mass)
    return bed_spec_for(WheelRunSpec(
        gravity=run.gravity, theta_deg=run.theta_deg, omega=run.omega, wheel=wheel,
        material=study.material, fidelity=study.fidelity, sink_time=run.sink_time,
        drive_time=run.drive_time, output_interval=run.output_interval, seed=run.seed))


def _bed(spec: BedSpec, ranks: int, measured: Measured) -> BedEstimate:
    ctx = settle_context(spec)
    grains = grains_in(spec.fidelity, spec.dims)
    # one chunk inserts, then min_chunks..max_chunks chunks settle (templates/bed_settle.j2)
    lo = (1 + ctx["min_chunks"]) * ctx["chunk_steps"]
    hi = (1 + ctx["max_chunks"]) * ctx["chunk_steps"]
    return BedEstimate(spec.key(), spec.dims, spec.gravity, grains, lo, hi,
                       core_hours(grains * lo, ranks, measured), core_hours(grains * hi, ranks, measured))


def estimate_runs(study: Study, runs: list[tuple[str, RunSpec]], ranks: int = 1,
                  measured: Measured = MEASURED) -> list[RunEstimate]:
    """The cost of each of ``runs`` (label, spec) of ``study`` at ``ranks`` MPI ranks."""
    fid, mat = study.fidelity, study.material
    beds: dict[str, BedEstimate] = {}
    out = []
    for label, run in runs:
        spec = _bed_spec(study, run)
        key = spec.key()
        bed = beds.get(key) or beds.setdefault(key, _bed(spec, ranks, measured))
        dt = fid.timestep(mat.grain_density, mat.poisson_ratio, run.gravity)
        steps = (_steps(run.sink_time, dt) if run.sink_time > 0 else 1) + _steps(run.drive_time, dt)
        hours = core_hours(bed.grains * steps, ranks, measured)
        out.append(RunEstimate(label, bed.grains, steps, memory_per_rank(bed.grains, ranks, measured),
                               hours, hours / max(1, ranks), bed))
    return out


def source_line(measured: Measured = MEASURED) -> str:
    """Where the estimate comes from, for the output that shows it."""
    if measured.efficiency_2 is None:
        scaling = ("parallel efficiency not measured on a quiet machine: taken as 100 %, so the core-hours "
                   "at R >= 2 ranks are a lower bound")
    else:
        scaling = f"{100 * measured.efficiency_2:.0f} % parallel efficiency measured at 2 ranks, taken for any R >= 2"
    return (f"estimate from {measured.psteps_per_cpu_s / 1e6:.3g} M particle-steps per CPU second on 1 rank, "
            f"measured {measured.date} on {measured.machine} ({measured.scene}; the command: "
            f"gslrun/estimate.py, docs/cluster.md); {scaling}; memory {measured.memory_base_mb:g} MB + "
            f"{measured.memory_kb_per_grain:g} kB per grain per rank; your machine's speed differs")
