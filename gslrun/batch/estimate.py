"""What a study's runs will cost: grains, steps, memory and core-hours, before running them.

An estimate, from solver throughput measured on the machine this tool was
developed on (:data:`MEASURED`, read from ``studies/machines/reference.yaml``
with its date and command) or, once a study has finished runs, from their
own throughput (:func:`learned`). Used by ``gslrun sweep --dry-run``.

- Grains: a bed holds the grains ``fix insert/pack`` puts in its fill
  region, fill_fraction x fill region volume / mean grain volume (the fill
  region is fill_height_ratio times the bed's depth; the mean is taken over
  grain numbers). Against measured beds: docs/results/speed-and-cost.md.
- Steps: the run's sink-in and driving time over the time step, as the
  wheel deck counts them. A bed is settled once for all the runs that share
  it, in ``chunks`` of about 0.05 s until quiet (between the minimum and the
  maximum the bed deck allows).
- Core-hours at R ranks: particle-steps / (particle-steps per CPU second at
  1 rank x parallel efficiency at R). The efficiency is the one measured
  at 2 ranks, taken for every R >= 2; where none was measured on a quiet
  machine (``efficiency_2`` None) it is taken as 1, which makes the figure
  a lower bound for R >= 2. With a parked far field only the grains in the
  scene count: the window, its two shells and one slab, at most the bed
  (their share of the bed's length; a parked run costs 1.04x its active
  grains, docs/results/speed-and-cost.md). With a resident frozen far field every grain
  counts (an upper bound: frozen grains cost about a quarter of an active
  one there).
- A frozen far field's window on more ranks along x than it spans leaves
  the ranks of the other slabs waiting (:func:`busy_share`); their
  core-hours count.
- Memory per rank: a fixed part plus a part per grain owned, from the peak
  resident memory of runs of 5 k and 110 k grains; ghost grains at the
  ranks' faces are left out (thin slabs of a long box have few).
"""

from __future__ import annotations

import dataclasses
import math
import statistics
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ..errors import ConfigError
from ..io import numbers
from ..io.shipped import shipped_dir
from ..io.yamlio import load_yaml
from ..model.fidelity import BedDims, Fidelity, grains_in, mean_grain_volume  # noqa: F401 (re-exported)
from ..model.run_spec import RunSpec
from ..plan.study import Study
from ..run.bed import BedSpec, settle_context
from ..run.wheel_run import WheelRunSpec, bed_spec_for

__all__ = [
    "MEASURED",
    "Measured",
    "load_measured",
    "learned",
    "RunEstimate",
    "BedEstimate",
    "grains_in",
    "estimate_runs",
    "estimate_bed",
]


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


def load_measured(path: Path) -> Measured:
    """Solver figures from a machine file (``studies/machines/*.yaml``), every field checked."""
    data = load_yaml(path)
    fields = {f.name for f in dataclasses.fields(Measured)}
    if not isinstance(data, dict) or set(data) != fields:
        raise ConfigError(f"{path}: a machine file has exactly the fields {', '.join(sorted(fields))}")
    data = dict(data)
    for name in ("psteps_per_cpu_s", "memory_base_mb", "memory_kb_per_grain"):
        try:
            data[name] = numbers.real_value(data[name])
        except numbers.NumberError as err:
            raise ConfigError(f"{path}: {name}: must be a positive number: {err}") from None
        if not data[name] > 0:
            raise ConfigError(f"{path}: {name}: must be a positive number, got {data[name]!r}")
    eff = data["efficiency_2"]
    if eff is not None:
        try:
            eff = data["efficiency_2"] = numbers.real_value(eff)
        except numbers.NumberError as err:
            raise ConfigError(f"{path}: efficiency_2: must be a number in (0, 1.5] or null: {err}") from None
        if not 0 < eff <= 1.5:
            raise ConfigError(f"{path}: efficiency_2: must be a number in (0, 1.5] or null, got {eff!r}")
    return Measured(**{k: (str(v) if isinstance(v, str) else v) for k, v in data.items()})


#: The development machine's figures (studies/machines/reference.yaml: date, command and scene there).
MEASURED = load_measured(shipped_dir("studies") / "machines" / "reference.yaml")


def learned(runs: list[dict], measured: Measured = MEASURED) -> Measured:
    """``measured`` with the throughput of finished runs (their meta.json) in place of its own.

    The median particle-steps per CPU second of the runs on 1 rank (the
    figure is per CPU second, so other load on the machine counts little);
    the parallel efficiency and the memory stay the measured ones. Without
    such runs, ``measured`` as it is.
    """
    rates = [
        float(m["particle_steps_per_cpu_s"])
        for m in runs
        if m.get("ranks", 1) == 1
        and isinstance(m.get("particle_steps_per_cpu_s"), (int, float))
        and m["particle_steps_per_cpu_s"] > 0
    ]
    if not rates:
        return measured
    n = len(rates)
    median = statistics.median(rates)
    return dataclasses.replace(
        measured,
        psteps_per_cpu_s=median,
        date="the finished runs",
        command="their meta.json (particle_steps_per_cpu_s)",
        scene=f"the median of {n} finished run(s) of this study on 1 rank",
        machine="the machine that ran them",
    )


@dataclass(frozen=True)
class BedEstimate:
    key: str
    dims: BedDims
    gravity: float
    seed: int
    grains: int
    steps_min: int
    steps_max: int
    core_hours_min: float
    core_hours_max: float
    # a tiled bed (the preset's bed_block_length): the block's grains and steps; the bed's
    # grains then settle again for steps_min..steps_max (gslrun/run/tiled_bed.py)
    block_grains: int = 0
    block_steps_min: int = 0
    block_steps_max: int = 0

    @property
    def grain_steps_min(self) -> int:
        return self.block_grains * self.block_steps_min + self.grains * self.steps_min

    @property
    def grain_steps_max(self) -> int:
        return self.block_grains * self.block_steps_max + self.grains * self.steps_max


@dataclass(frozen=True)
class RunEstimate:
    label: str
    grains: int
    steps: int
    memory_mb_per_rank: float
    core_hours: float
    wall_hours: float
    bed: BedEstimate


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
    return bed_spec_for(WheelRunSpec(run, study.material, study.fidelity))


def estimate_bed(spec: BedSpec, ranks: int = 1, measured: Measured = MEASURED) -> BedEstimate:
    """The cost of settling the bed ``spec`` at ``ranks`` MPI ranks."""
    return _bed(spec, ranks, measured)


def _bed(spec: BedSpec, ranks: int, measured: Measured) -> BedEstimate:
    if spec.fidelity.bed_block_length is not None:
        return _tiled_bed(spec, ranks, measured)
    ctx = settle_context(spec)
    grains = grains_in(spec.fidelity, spec.dims)
    lo, hi = _settle_steps(ctx)
    return BedEstimate(
        spec.key(),
        spec.dims,
        spec.gravity,
        spec.seed,
        grains,
        lo,
        hi,
        core_hours(grains * lo, ranks, measured),
        core_hours(grains * hi, ranks, measured),
    )


def _settle_steps(ctx: dict) -> tuple[int, int]:
    """One chunk pours, then min_chunks..max_chunks chunks settle (templates/bed_settle.j2)."""
    lo = ctx["pour_steps"] + ctx["min_chunks"] * ctx["chunk_steps"]
    hi = ctx["pour_steps"] + ctx["max_chunks"] * ctx["chunk_steps"]
    return lo, hi


def _tiled_bed(spec: BedSpec, ranks: int, measured: Measured) -> BedEstimate:
    """A tiled bed: its block poured and settled by the bed's rule (with its grains), then
    the whole bed's grains settled again for the re-settle's chunks (no pour)."""
    from ..run.tiled_bed import block_context, block_spec, resettle_context

    bctx, tctx = block_context(spec), resettle_context(spec)
    block_grains = grains_in(spec.fidelity, block_spec(spec).dims)
    grains = grains_in(spec.fidelity, spec.dims)
    block_lo, block_hi = _settle_steps(bctx)
    lo, hi = tctx["min_chunks"] * tctx["chunk_steps"], tctx["max_chunks"] * tctx["chunk_steps"]
    est = BedEstimate(
        spec.key(), spec.dims, spec.gravity, spec.seed, grains, lo, hi, 0.0, 0.0, block_grains, block_lo, block_hi
    )
    return dataclasses.replace(
        est,
        core_hours_min=core_hours(est.grain_steps_min, ranks, measured),
        core_hours_max=core_hours(est.grain_steps_max, ranks, measured),
    )


def estimate_runs(
    study: Study, runs: list[tuple[str, RunSpec]], ranks: int = 1, measured: Measured = MEASURED
) -> list[RunEstimate]:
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
        window = _window(fid, run, bed)
        in_scene = resident_grains(fid, run, bed, window)
        hours = core_hours(in_scene * steps, ranks, measured) / busy_share(fid, run, bed, ranks, window)
        # memory: the deck reads the whole bed before it parks the far field
        out.append(
            RunEstimate(
                label, in_scene, steps, memory_per_rank(bed.grains, ranks, measured), hours, hours / max(1, ranks), bed
            )
        )
    return out


#: "Not given": the window is computed from the run (None is a window too: all grains active).
_UNSET: Any = object()


def _window(fid: Fidelity, run: RunSpec, bed: BedEstimate) -> dict | None:
    """The run's frozen-far-field window, as the wheel deck sets it (None: all active)."""
    from ..run.wheel_run import CHUNK_TIME, freeze_window

    wheel = run.wheel
    return freeze_window(
        fid, wheel, abs(run.omega) * wheel.outer_radius, CHUNK_TIME, fid.start_x(wheel), bed.dims.length
    )


def resident_grains(fid: Fidelity, run: RunSpec, bed: BedEstimate, window: dict | None = _UNSET) -> int:
    """Grains in the scene while the wheel drives: the bed's, or with a parked
    far field the share of them in the window, its shells and one slab."""
    window = _window(fid, run, bed) if window is _UNSET else window
    if window is None or window["park"] is None:
        return bed.grains
    park = window["park"]
    length = window["behind"] + window["ahead"] + 2 * park["shell"] + park["slab_width"]
    return int(round(bed.grains * min(1.0, length / bed.dims.length)))


def busy_share(fid: Fidelity, run: RunSpec, bed: BedEstimate, ranks: int, window: dict | None = _UNSET) -> float:
    """The share of a run's ranks with grains to work on at a time.

    1, unless a frozen far field's window travels through more slabs along x
    than it spans (gslrun/scene/decomposition.py cuts such a scene across its width
    first): the window then covers its length over a slab's length, plus
    one, of the px slabs, and the ranks of the others wait, burning their
    core-hours all the same.
    """
    from ..scene.decomposition import wheel_grid_for

    window = _window(fid, run, bed) if window is _UNSET else window
    if window is None:
        return 1.0
    px, _, _ = wheel_grid_for(fid, ranks, bed.dims.width, windowed=True)
    if px == 1:
        return 1.0
    shells = 2 * window["park"]["shell"] if window["park"] else 0.0
    spans = (window["behind"] + window["ahead"] + shells) / (bed.dims.length / px) + 1.0
    return min(float(px), spans) / px


def source_line(measured: Measured = MEASURED) -> str:
    """Where the estimate comes from, for the output that shows it."""
    if measured.efficiency_2 is None:
        scaling = (
            "parallel efficiency not measured on a quiet machine: taken as 100 %, so the core-hours "
            "at R >= 2 ranks are a lower bound"
        )
    else:
        scaling = f"{100 * measured.efficiency_2:.0f} % parallel efficiency measured at 2 ranks, taken for any R >= 2"
    return (
        f"estimate from {measured.psteps_per_cpu_s / 1e6:.3g} M particle-steps per CPU second on 1 rank, "
        f"measured {measured.date} on {measured.machine} ({measured.scene}; the command: "
        f"{measured.command}, docs/results/speed-and-cost.md); {scaling}; memory {measured.memory_base_mb:g} MB + "
        f"{measured.memory_kb_per_grain:g} kB per grain per rank; your machine's speed differs"
    )
