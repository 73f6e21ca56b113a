"""Run the calibration tests for one material: hashed case folders, in parallel.

Each test run is a case folder named ``<kind>-<hash>`` where the hash covers
everything that determines its result (material physics, settings, the
test's own parameters). ``params.json`` holds those inputs, ``result.json``
is written last and atomically: a folder with a ``result.json`` whose params
hash matches is done and is not run again (resume); a folder without one is
run again from scratch.

At most ``jobs`` LIGGGHTS processes run at once (one semaphore shared by all
evaluations of a search), each on ``profile.ranks`` MPI ranks.
"""

from __future__ import annotations

import logging
import re
import shutil
import threading
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable

from .. import decks
from ..engine import CpuSampler, LaunchProfile, run_deck
from ..errors import GslrunError, ParseError, SolverBlowUp, SolverError
from ..materials import Material
from ..workspace import atomic_write_json, read_json, stable_hash
from . import bulk_density, direct_shear
from .mohr_coulomb import MohrCoulombFit, fit
from .settings import CalibrationSettings

log = logging.getLogger(__name__)

PARAMS = "params.json"
RESULT = "result.json"
LOST_GRAIN_LIMIT = 0.01  # a test that loses more than 1 % of its grains is a blow-up
# Bump when a template or a reader changes what a case produces: old case
# folders then no longer match and are run again.
CASE_VERSION = 2  # 2: insertion seeds from settings.prime_seed (offsets 2 and 5 collided with other streams)


class Slots:
    """At most ``jobs`` solver processes at a time."""

    def __init__(self, jobs: int) -> None:
        self.jobs = max(1, int(jobs))
        self._sem = threading.BoundedSemaphore(self.jobs)

    def __enter__(self) -> "Slots":
        self._sem.acquire()
        return self

    def __exit__(self, *exc: object) -> None:
        self._sem.release()


def material_identity(material: Material) -> dict[str, Any]:
    return material.physics()


def deck_fingerprint() -> str:
    """Hash of the templates the calibration decks are made of: an edited deck runs anew."""
    root = decks.templates_dir()
    names = sorted(p.name for p in root.glob("calib_*.j2")) + ["contact_model.j2"]
    return stable_hash({name: (root / name).read_text() for name in names})


def run_case(root: Path, kind: str, identity: dict[str, Any],
             build: Callable[[Path], Path], read: Callable[[Path], dict[str, Any]],
             slots: Slots, profile: LaunchProfile, needs: tuple[str, ...] = (),
             reread: Callable[[Path], dict[str, Any]] | None = None) -> dict[str, Any]:
    """Run (or reuse) one case; returns its result dict (with ``folder``).

    A finished case is reused when its params hash to its name and the files
    in ``needs`` (what later cases read from it) are there; a case folder
    restored without them (an archive of results) runs again.
    """
    identity = {**identity, "case_version": CASE_VERSION, "templates": deck_fingerprint()}
    key = stable_hash(identity)
    folder = Path(root) / f"{kind}-{key}"
    result_path = folder / RESULT
    if result_path.exists():
        try:
            params = read_json(folder / PARAMS)
            missing = [n for n in needs if not (folder / n).is_file()]
            if stable_hash(params) == key and not missing:
                result = read_json(result_path)
                result["reused"] = True
                result["folder"] = str(folder)  # where it is now, if it was moved
                log.info("reusing %s", folder.name)
                return result
            if missing:
                log.warning("%s: finished but without %s; running it again", folder, ", ".join(missing))
            else:
                log.warning("%s: params do not match its name; running it again", folder)
        except (OSError, ValueError):
            log.warning("%s: unreadable params or result; running it again", folder)
    elif reread is not None and (folder / PARAMS).is_file():
        # A deck that ran to its end but whose output the reader refused (a
        # reader since made wiser) is read again, not run again; ``reread``
        # raises unless the deck's final line is there.
        try:
            if stable_hash(read_json(folder / PARAMS)) == key:
                result = reread(folder)
                result.update(folder=str(folder), wall_time_s=0.0, cpu_time_s=None, reread=True)
                atomic_write_json(result_path, result)
                log.info("read %s again from its finished output", folder.name)
                result["reused"] = True
                return result
        except (OSError, ValueError, GslrunError) as exc:
            log.info("%s: its output cannot be read again (%s); running it again", folder.name, exc)
    if folder.exists():
        shutil.rmtree(folder)
    folder.mkdir(parents=True)
    atomic_write_json(folder / PARAMS, identity)
    deck = build(folder)
    with slots:
        log.info("running %s", folder.name)
        with CpuSampler(folder) as cpu:
            run = run_deck(deck, folder, profile)
    result = read(folder)
    result["wall_time_s"] = run.wall_time_s
    result["cpu_time_s"] = cpu.cpu_s  # the solver's own CPU: comparable on a shared machine
    result["folder"] = str(folder)
    atomic_write_json(result_path, result)
    result["reused"] = False
    return result


# ---- the three kinds of case ---------------------------------------------------

def _contact(material: Material, settings: CalibrationSettings) -> dict[str, Any]:
    return decks.contact_context(material, settings.youngs_modulus, settings.gravity)


def run_bulk_density(material: Material, settings: CalibrationSettings, root: Path,
                     slots: Slots, profile: LaunchProfile) -> dict[str, Any]:
    identity = {"test": "bulk_density", "material": material_identity(material),
                "settings": settings.identity(), "bulk_deck": bulk_density.BULK_DECK_VERSION}
    ctx: dict[str, Any] = {}

    def build(folder: Path) -> Path:
        ctx.update(bulk_density.context(material, settings, folder))
        return decks.render(bulk_density.TEMPLATE, folder / "bulk_density.in",
                            {"s": ctx, "contact": _contact(material, settings)})

    def read(folder: Path) -> dict[str, Any]:
        text = (folder / "stdout.txt").read_text(errors="replace")
        res = bulk_density.read_result(text, ctx["geometry"]["volume"], material.grain_density,
                                       ctx["layer_height"], ctx["full_height"], ctx["wall_cell_area"])
        return {"bulk_density": res.to_dict(), "timestep": ctx["timestep"]}

    def reread(folder: Path) -> dict[str, Any]:
        # context() only rewrites the same mould mesh; the deck is not run
        ctx.update(bulk_density.context(material, settings, folder))
        return read(folder)

    return run_case(root, "bulk", identity, build, read, slots, profile, reread=reread)


def _fill_identity(material: Material, settings: CalibrationSettings) -> dict[str, Any]:
    ident = settings.identity()
    ident.pop("normal_stresses")  # the specimen does not depend on them
    return {"test": "shear_fill", "material": material_identity(material), "settings": ident}


def run_fill(material: Material, settings: CalibrationSettings, root: Path,
             slots: Slots, profile: LaunchProfile) -> dict[str, Any]:
    def build(folder: Path) -> Path:
        ctx = direct_shear.fill_context(material, settings, folder)
        return decks.render(direct_shear.FILL_TEMPLATE, folder / "shear_fill.in",
                            {"s": ctx, "contact": _contact(material, settings)})

    def read(folder: Path) -> dict[str, Any]:
        if not (folder / direct_shear.SPECIMEN_FILE).exists():
            raise ParseError(f"{folder}: the fill deck wrote no specimen")
        return {"specimen": direct_shear.SPECIMEN_FILE}

    return run_case(root, "fill", _fill_identity(material, settings), build, read, slots, profile,
                    needs=(direct_shear.SPECIMEN_FILE,))


def run_shear(material: Material, settings: CalibrationSettings, root: Path, fill: dict[str, Any],
              normal_stress: float, slots: Slots, profile: LaunchProfile) -> dict[str, Any]:
    identity = {"test": "direct_shear", "fill": _fill_identity(material, settings),
                "normal_stress": normal_stress}
    geometry = direct_shear.box_geometry(settings)

    def build(folder: Path) -> Path:
        shutil.copyfile(Path(fill["folder"]) / fill["specimen"], folder / direct_shear.SPECIMEN_FILE)
        ctx = direct_shear.shear_context(material, settings, folder, normal_stress)
        return decks.render(direct_shear.SHEAR_TEMPLATE, folder / "direct_shear.in",
                            {"s": ctx, "contact": _contact(material, settings)})

    def read(folder: Path) -> dict[str, Any]:
        series = direct_shear.read_series((folder / direct_shear.SERIES_FILE).read_text())
        res = direct_shear.analyse(series, geometry.area, settings.gravity, normal_stress,
                                   geometry.length, settings.residual_window,
                                   direct_shear.core_volume(settings))
        if res.lost_grains > LOST_GRAIN_LIMIT * res.grains:
            raise SolverBlowUp("lost_grains", f"{res.lost_grains} of {res.grains} grains left the box",
                               folder=folder)
        return {"shear": res.to_dict()}

    return run_case(root, "shear", identity, build, read, slots, profile)


# ---- one evaluation: every test of one material ------------------------------------

@dataclass
class Evaluation:
    """Results of all tests for one set of contact parameters."""

    material: Material
    settings: CalibrationSettings
    bulk: dict[str, Any]
    shears: list[dict[str, Any]]
    peak_fit: MohrCoulombFit
    residual_fit: MohrCoulombFit
    core_fit: MohrCoulombFit  # peaks of the grains' own stress in the core block
    wall_time_s: float  # elapsed for this evaluation (cases run in parallel)
    cpu_time_s: float  # sum of the solver runs' wall times in this call (0 for reused cases)
    reused: bool = field(default=False)
    case_time_s: float = 0.0  # sum of the solver runs' wall times when they ran (reused or not)
    solver_cpu_s: float | None = None  # their CPU time (sampled from /proc), None where unknown
    # Packings whose settling stalled far above the threshold, by case:
    # {"fill-...": kinetic energy per grain / threshold}. Such a soil jitters
    # instead of resting, and its measured values describe no static soil.
    agitated: dict[str, float] = field(default_factory=dict)

    @property
    def settled(self) -> bool:
        return not self.agitated

    @property
    def bulk_density(self) -> float:
        return float(self.bulk["bulk_density"]["bulk_density"])

    @property
    def cohesion(self) -> float:
        return self.peak_fit.cohesion

    @property
    def friction_angle(self) -> float:
        return self.peak_fit.friction_angle

    def measured(self) -> dict[str, float]:
        """The three calibrated quantities, keyed like the material's targets."""
        return {"min_bulk_density": self.bulk_density, "cohesion": self.cohesion,
                "friction_angle": self.friction_angle}

    def to_dict(self) -> dict[str, Any]:
        ss = self.material.soil_soil
        return {
            "parameters": {"sliding_friction": ss.sliding_friction,
                           "rolling_friction": ss.rolling_friction,
                           "cohesion_energy_density": self.material.cohesion_energy_density},
            "measured": self.measured(),
            "bulk": self.bulk,
            "shears": self.shears,
            "peak_fit": self.peak_fit.to_dict(),
            "residual_fit": self.residual_fit.to_dict(),
            "core_fit": self.core_fit.to_dict(),
            "wall_time_s": self.wall_time_s,
            "cpu_time_s": self.cpu_time_s,
            "case_time_s": self.case_time_s,
            "solver_cpu_s": self.solver_cpu_s,
            "agitated": dict(self.agitated),
            "reused": self.reused,
        }


def evaluate(material: Material, settings: CalibrationSettings, root: Path, slots: Slots,
             profile: LaunchProfile = LaunchProfile()) -> Evaluation:
    """Bulk density and direct shear at every normal stress, in parallel."""
    start = time.perf_counter()
    root = Path(root)
    n = len(settings.normal_stresses)
    threshold = settings.settle_threshold(material.grain_density)
    # a specimen that never came to rest is no static soil: with its fill
    # known to be agitated, no test of this point is worth running
    known = _finished_fill(material, settings, root)
    if known is not None:
        _refuse_agitated(known, threshold)
    with ThreadPoolExecutor(max_workers=n + 2) as pool:
        bulk_f = pool.submit(run_bulk_density, material, settings, root, slots, profile)
        fill = run_fill(material, settings, root, slots, profile)
        _refuse_agitated(fill, threshold)  # (the bulk test already running finishes first)
        shear_fs = [pool.submit(run_shear, material, settings, root, fill, s, slots, profile)
                    for s in settings.normal_stresses]
        shears = [f.result() for f in shear_fs]
        bulk = bulk_f.result()
    peak = fit([r["shear"]["sigma_peak"] for r in shears], [r["shear"]["tau_peak"] for r in shears])
    resid = fit([r["shear"]["sigma_residual"] for r in shears],
                [r["shear"]["tau_residual"] for r in shears])
    core = fit([r["shear"]["core_sigma_peak"] for r in shears],
               [r["shear"]["core_tau_peak"] for r in shears])
    cases = [bulk, fill, *shears]
    cpu = sum(c.get("wall_time_s", 0.0) for c in cases if not c.get("reused"))
    return Evaluation(
        material=material, settings=settings, bulk=bulk, shears=shears,
        peak_fit=peak, residual_fit=resid, core_fit=core,
        wall_time_s=time.perf_counter() - start, cpu_time_s=cpu,
        reused=all(c.get("reused") for c in cases),
        case_time_s=sum(c.get("wall_time_s", 0.0) for c in cases),
        solver_cpu_s=(sum(c["cpu_time_s"] for c in cases)
                      if all(c.get("cpu_time_s") is not None for c in cases) else None),
        agitated=agitated_cases(cases, settings.settle_threshold(material.grain_density)),
    )


# A packing that stalls at more than this many times the settling threshold
# (a mean speed ~10 times the threshold's, ~4 cm/s for the standard grain)
# is agitated: mu 0.8, mu_r 0.45 epsd2, k_c 5.6e5 J/m3 stalled its fill at ~1200.
AGITATED_RATIO = 100.0
_STALLED = re.compile(r"^calib: stalled (\S+) at step \S+ ke/grain (\S+)", re.MULTILINE)


class AgitatedPacking(SolverError):
    """The shear specimen kept jittering instead of settling: nothing to measure."""


def _finished_fill(material: Material, settings: CalibrationSettings, root: Path) -> dict[str, Any] | None:
    """The fill case of this material if it has finished (its folder), else None."""
    identity = {**_fill_identity(material, settings), "case_version": CASE_VERSION,
                "templates": deck_fingerprint()}
    folder = Path(root) / f"fill-{stable_hash(identity)}"
    if (folder / RESULT).is_file() and (folder / direct_shear.SPECIMEN_FILE).is_file():
        return {"folder": str(folder)}
    return None


def _refuse_agitated(fill: dict[str, Any], threshold: float) -> None:
    found = agitated_cases([fill], threshold)
    if found:
        name, ratio = next(iter(found.items()))
        raise AgitatedPacking(f"{name}: the shear specimen stalled at {ratio:.0f} times the settling "
                              "threshold instead of coming to rest; no test of this point is run")


def agitated_cases(cases: list[dict[str, Any]], threshold: float) -> dict[str, float]:
    """Cases whose deck stopped waiting for a packing that stayed far above ``threshold``
    (read from each case's log, so reused cases are judged too)."""
    out: dict[str, float] = {}
    for case in cases:
        folder = Path(case.get("folder", ""))
        try:
            text = (folder / "stdout.txt").read_text(errors="replace")
        except OSError:
            continue
        for _stage, ke in _STALLED.findall(text):
            ratio = float(ke) / threshold
            if ratio > AGITATED_RATIO:
                out[folder.name] = max(ratio, out.get(folder.name, 0.0))
    return out
