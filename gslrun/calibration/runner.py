"""Run the calibration tests for one material: cases in the case store, in parallel.

Each test run is a case of :mod:`gslrun.store.cases` in ``<out>/cases/``, named
``<kind>-<hash>`` where the hash covers everything that determines its
result (material physics, settings, the test's own parameters, the
calibration templates and :data:`CASE_VERSION`). The store's rules hold:
``spec.json`` holds those inputs, ``done.json`` is written last with the
sizes and checksums of ``spec.json``, ``result.json``, the log and the files
later cases read (a fill's specimen), and a case is reused only when they
all verify. A case that failed, was interrupted, was killed mid-way or is
damaged runs again, and the warning names it.

Case folders written before the store (``params.json`` and ``result.json``,
no ``done.json``) keep their keys: one whose ``params.json`` hashes to its
name, whose ``result.json`` reads and which has its log and the files later
cases need is adopted once (its ``done.json`` written from the files as
they are) and reused from then on; any other is run again.

The cases run through gslrun's one run loop (:func:`gslrun.batch.caseloop.execute`:
the store's markers, the failure rule, Ctrl-C); at most ``jobs`` LIGGGHTS
processes run at once (one semaphore shared by all evaluations of a
search), each on ``profile.ranks`` MPI ranks. One calibration at a time
writes to a cases folder (:func:`lock`).
"""

from __future__ import annotations

import contextlib
import json
import logging
import re
import shutil
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ..batch import caseloop
from ..batch.caseloop import RunState, Status
from ..errors import GslrunError, ParseError, SolverBlowUp, SolverError
from ..io.workspace import atomic_write_json, read_json, stable_hash
from ..model.materials import Material
from ..run.engine import STDOUT_NAME, CpuSampler, LaunchProfile, run_deck
from ..scene import decks
from ..store import keys
from ..store.cases import SPEC, CaseState, CaseStore, StoreError
from . import bulk_density, direct_shear
from .mohr_coulomb import MohrCoulombFit, fit
from .settings import CalibrationSettings

log = logging.getLogger(__name__)

RESULT = "result.json"
#: The inputs file of case folders written before the store (now ``spec.json``).
LEGACY_PARAMS = "params.json"
PARAMS = LEGACY_PARAMS
LOST_GRAIN_LIMIT = 0.01  # a test that loses more than 1 % of its grains is a blow-up
#: gslrun.store.keys.CALIBRATION_VERSION (bumped there, with the other versions)
CASE_VERSION = keys.CALIBRATION_VERSION


class Slots:
    """At most ``jobs`` solver processes at a time."""

    def __init__(self, jobs: int) -> None:
        self.jobs = max(1, int(jobs))
        self._sem = threading.BoundedSemaphore(self.jobs)

    def __enter__(self) -> Slots:
        self._sem.acquire()
        return self

    def __exit__(self, *exc: object) -> None:
        self._sem.release()


def material_identity(material: Material) -> dict[str, Any]:
    return material.physics()


def deck_fingerprint() -> str:
    """Hash of the templates the calibration decks are made of (:func:`gslrun.store.keys.calibration_templates`)."""
    return keys.calibration_templates()


def store_of(root: Path) -> CaseStore:
    """The case store of a cases folder: the case folders sit in it directly."""
    return CaseStore(Path(root), cases="", what="calibration")


def lock(root: Path, wait: bool = False):
    """Hold the cases folder's lock: one calibration at a time writes there."""
    return store_of(root).lock(wait=wait)


_KEY_LOCKS: dict[str, threading.Lock] = {}
_KEY_LOCKS_LOCK = threading.Lock()


def _key_lock(folder: Path) -> threading.Lock:
    """One thread at a time per case (two evaluations may ask for one case)."""
    with _KEY_LOCKS_LOCK:
        return _KEY_LOCKS.setdefault(str(Path(folder).resolve()), threading.Lock())


def case_key(kind: str, identity: dict[str, Any]) -> tuple[str, dict[str, Any]]:
    """The key of a case (its folder's name) and the inputs it hashes (:mod:`gslrun.store.keys`)."""
    return keys.calibration_case_key(kind, identity)


@dataclass(frozen=True)
class Case:
    """One calibration test to run or reuse: its key's inputs, how to write its deck, how to read it."""

    kind: str
    identity: dict[str, Any]
    build: Callable[[Path], Path]
    read: Callable[[Path], dict[str, Any]]
    needs: tuple[str, ...] = ()
    reread: Callable[[Path], dict[str, Any]] | None = None

    @property
    def key(self) -> str:
        return case_key(self.kind, self.identity)[0]


def run_case(
    root: Path,
    kind: str,
    identity: dict[str, Any],
    build: Callable[[Path], Path],
    read: Callable[[Path], dict[str, Any]],
    slots: Slots,
    profile: LaunchProfile,
    needs: tuple[str, ...] = (),
    reread: Callable[[Path], dict[str, Any]] | None = None,
) -> dict[str, Any]:
    """Run (or reuse) one case; returns its result dict (with ``folder`` and ``reused``) (see :func:`run_cases`)."""
    return run_cases(root, [Case(kind, identity, build, read, needs, reread)], slots, profile)[0]


def run_cases(root: Path, cases: list[Case], slots: Slots, profile: LaunchProfile) -> list[dict[str, Any]]:
    """Run (or reuse) ``cases`` side by side through gslrun's run loop; their result dicts, in order.

    A case is reused when the store verifies it (see the module's notes) and
    the files in its ``needs`` (what later cases read from it) are among its
    verified files; a case folder restored without them (an archive of
    results) runs again. With ``reread``, a case whose deck ran to its end but
    whose output the reader refused (a reader since made wiser) is read again
    rather than run again: ``reread`` raises unless the deck's final line is
    there. The others run in :func:`gslrun.batch.caseloop.execute`, at most
    ``slots.jobs`` solvers at once across every caller; a case that fails is
    recorded as failed (and runs again next time), the others go on, and the
    first failure is raised once they are done.
    """
    store = store_of(root)
    keyed = {case.key: case for case in cases}
    found: dict[str, dict[str, Any]] = {}
    with contextlib.ExitStack() as held:
        for key in sorted(keyed):  # in one order: two callers never wait on each other
            held.enter_context(_key_lock(store.folder(key)))
        pending = []
        for key, case in keyed.items():
            result = _reuse(store, key, case)
            if result is not None:
                found[key] = result
            else:
                pending.append(RunState(key, key, None, store.folder(key)))
        if pending:
            summary = caseloop.execute(store, pending, _case_kind(keyed, slots), jobs=len(pending), profile=profile)
            if summary.stopped:  # a full disk: the cases after it were not started
                raise StoreError(summary.stopped, disk_full=True)
            failed = [state for state in pending if state.status not in (Status.DONE, Status.REUSED)]
            if failed:
                raise failed[0].exception or GslrunError(f"{failed[0].folder}: {failed[0].error}")
            for state in pending:
                found[state.key] = {**json.loads(store.read(state.key, RESULT)), "reused": False}
    return [found[case.key] for case in cases]


def _reuse(store: CaseStore, key: str, case: Case) -> dict[str, Any] | None:
    """The result of ``case`` if the store holds it (or it can be read again), else None (it runs)."""
    folder = store.folder(key)
    legacy = _adopt_legacy(store, key, case.needs)
    check = store.check(key)
    missing = [n for n in case.needs if n not in check.record.get("files", {})] if check.reusable else []
    if check.reusable and not missing:
        result = json.loads(store.read(key, RESULT, check))
        result["reused"] = True
        result["folder"] = str(folder)  # where it is now, if it was moved
        log.info("reusing %s", folder.name)
        return result
    if case.reread is not None and check.state in (CaseState.FAILED, CaseState.STARTED):
        result = _read_again(store, key, case.reread, case.needs)
        if result is not None:
            return result
    if legacy:
        log.warning("%s: %s; running it again", folder, legacy)
    elif missing:
        log.warning("%s: finished but without %s; running it again", folder, ", ".join(missing))
    elif check.state is not CaseState.MISSING:
        log.warning("%s: %s; running it again", folder, check.describe())
    return None


def _case_kind(cases: dict[str, Case], slots: Slots) -> caseloop.CaseKind:
    """Calibration tests as a kind of case of the run loop: write the deck, run it (in a slot), read it."""

    def run(state: RunState, profile: LaunchProfile) -> dict[str, Any]:
        case, folder = cases[state.key], state.folder
        deck = case.build(folder)
        with slots:
            log.info("running %s", folder.name)
            with CpuSampler(folder) as cpu:
                ran = run_deck(deck, folder, profile)
        result = case.read(folder)
        result["wall_time_s"] = ran.wall_time_s
        result["cpu_time_s"] = cpu.cpu_s  # the solver's own CPU: comparable on a shared machine
        result["folder"] = str(folder)
        atomic_write_json(folder / RESULT, result)
        return {"solver_wall_s": ran.wall_time_s}

    return caseloop.CaseKind(
        inputs=lambda state: case_key(cases[state.key].kind, cases[state.key].identity)[1],
        run=run,
        results_of=lambda state: (SPEC, RESULT, STDOUT_NAME, *cases[state.key].needs),
        record=lambda state: {"kind": state.key.split("-")[0]},
        cost=lambda state: float(bool(cases[state.key].needs)),  # a fill first: the shears wait on it
    )


def _read_again(store: CaseStore, key: str, reread, needs: tuple[str, ...]) -> dict[str, Any] | None:
    """The result of a finished deck whose output was refused, read again; None if it cannot be."""
    folder = store.folder(key)
    try:
        if (folder / SPEC).is_file():
            spec = read_json(store.open(key) / SPEC)  # its spec.json belongs to it
            if stable_hash({k: v for k, v in spec.items() if k != "key"}) != key.split("-", 1)[1]:
                return None
        elif stable_hash(read_json(folder / LEGACY_PARAMS)) == key.split("-", 1)[1]:
            atomic_write_json(folder / SPEC, {"key": key, **read_json(folder / LEGACY_PARAMS)})
        else:
            return None
        result = reread(folder)
        result.update(folder=str(folder), wall_time_s=0.0, cpu_time_s=None, reread=True)
        atomic_write_json(folder / RESULT, result)
        store.finish(
            key, (SPEC, LEGACY_PARAMS, RESULT, STDOUT_NAME, *needs), {"kind": key.split("-")[0], "reread": True}
        )
    except (OSError, ValueError, GslrunError) as exc:
        log.info("%s: its output cannot be read again (%s); running it again", folder.name, exc)
        return None
    log.info("read %s again from its finished output", folder.name)
    result["reused"] = True
    return result


def _adopt_legacy(store: CaseStore, key: str, needs: tuple[str, ...]) -> str | None:
    """Adopt a finished case folder written before the store, if it is one.

    Only a folder without any marker of the store whose ``params.json``
    hashes to its name (the key re-checked, as signac does), whose
    ``result.json`` reads, and which holds its log and ``needs``: its
    ``spec.json`` and ``done.json`` are written from the files as they are.
    Returns why a folder of an older gslrun cannot be adopted (it then runs
    again), or None.
    """
    folder = store.folder(key)
    if not (folder / LEGACY_PARAMS).is_file() or store.check(key).state is not CaseState.STARTED:
        return None
    files = (STDOUT_NAME, *needs)
    try:
        params = read_json(folder / LEGACY_PARAMS)
        result = read_json(folder / RESULT)
    except (OSError, ValueError) as err:
        return f"a case of an older gslrun whose params or result do not read ({err})"
    if not isinstance(params, dict) or stable_hash(params) != key.split("-", 1)[1]:
        return f"a case of an older gslrun whose {LEGACY_PARAMS} does not hash to its name"
    absent = [n for n in files if not (folder / n).is_file()]
    if not isinstance(result, dict) or absent:
        return f"a case of an older gslrun without {', '.join(absent) or 'a readable result'}"
    atomic_write_json(folder / SPEC, {"key": key, **params})
    store.finish(
        key,
        (SPEC, LEGACY_PARAMS, RESULT, *files),
        {"kind": key.split("-")[0], "adopted": "a case folder of an older gslrun, without checksums"},
    )
    log.info("%s: adopted (a case of an older gslrun: its params hash to its name)", folder.name)
    return None


# ---- the three kinds of case ---------------------------------------------------


def _contact(material: Material, settings: CalibrationSettings) -> dict[str, Any]:
    return decks.contact_context(material, settings.youngs_modulus, settings.gravity, settings.youngs_ratio(material))


def run_bulk_density(
    material: Material, settings: CalibrationSettings, root: Path, slots: Slots, profile: LaunchProfile
) -> dict[str, Any]:
    return run_cases(root, [bulk_case(material, settings)], slots, profile)[0]


def bulk_case(material: Material, settings: CalibrationSettings) -> Case:
    """The loose-pour bulk density test."""
    material = material.as_poured()  # the loose pour: no cohesion if it acts only once the soil lies
    identity = {
        "test": "bulk_density",
        "material": material_identity(material),
        "settings": settings.identity(),
        "bulk_deck": bulk_density.BULK_DECK_VERSION,
    }
    ctx: dict[str, Any] = {}

    def build(folder: Path) -> Path:
        ctx.update(bulk_density.context(material, settings, folder))
        return decks.render(
            bulk_density.TEMPLATE, folder / "bulk_density.in", {"s": ctx, "contact": _contact(material, settings)}
        )

    def read(folder: Path) -> dict[str, Any]:
        text = (folder / "stdout.txt").read_text(errors="replace")
        res = bulk_density.read_result(
            text,
            ctx["geometry"]["volume"],
            material.grain_density,
            ctx["layer_height"],
            ctx["full_height"],
            ctx["wall_cell_area"],
        )
        return {"bulk_density": res.to_dict(), "timestep": ctx["timestep"]}

    def reread(folder: Path) -> dict[str, Any]:
        # context() only rewrites the same mould mesh; the deck is not run
        ctx.update(bulk_density.context(material, settings, folder))
        return read(folder)

    return Case("bulk", identity, build, read, reread=reread)


def _fill_identity(material: Material, settings: CalibrationSettings) -> dict[str, Any]:
    ident = settings.identity()
    ident.pop("normal_stresses")  # the specimen does not depend on them
    # the specimen is poured as the soil pours (without cohesion if it acts only once it lies)
    return {"test": "shear_fill", "material": material_identity(material.as_poured()), "settings": ident}


def run_fill(
    material: Material, settings: CalibrationSettings, root: Path, slots: Slots, profile: LaunchProfile
) -> dict[str, Any]:
    return run_cases(root, [fill_case(material, settings)], slots, profile)[0]


def fill_case(material: Material, settings: CalibrationSettings) -> Case:
    """The shear specimen's fill: its packing, which every shear test of the material starts from."""

    def build(folder: Path) -> Path:
        poured = material.as_poured()
        ctx = direct_shear.fill_context(poured, settings, folder)
        return decks.render(
            direct_shear.FILL_TEMPLATE, folder / "shear_fill.in", {"s": ctx, "contact": _contact(poured, settings)}
        )

    def read(folder: Path) -> dict[str, Any]:
        if not (folder / direct_shear.SPECIMEN_FILE).exists():
            raise ParseError(f"{folder}: the fill deck wrote no specimen")
        return {"specimen": direct_shear.SPECIMEN_FILE}

    return Case("fill", _fill_identity(material, settings), build, read, needs=(direct_shear.SPECIMEN_FILE,))


def _shear_identity(material: Material, settings: CalibrationSettings, normal_stress: float) -> dict[str, Any]:
    identity = {"test": "direct_shear", "fill": _fill_identity(material, settings), "normal_stress": normal_stress}
    if material.cohesion_after_pour:  # the fill no longer names the cohesion the shear runs with
        identity["material"] = material_identity(material)
    youngs_ratio = settings.youngs_ratio(material)
    if settings.gravity != material.reference_gravity or youngs_ratio != 1.0:
        # the law that scales it to this gravity and this preset's E
        identity["cohesion_acting"] = material.cohesion_acting_at(settings.gravity, youngs_ratio)
    return identity


def run_shear(
    material: Material,
    settings: CalibrationSettings,
    root: Path,
    fill: dict[str, Any],
    normal_stress: float,
    slots: Slots,
    profile: LaunchProfile,
) -> dict[str, Any]:
    return run_cases(root, [shear_case(material, settings, fill, normal_stress)], slots, profile)[0]


def shear_case(material: Material, settings: CalibrationSettings, fill: dict[str, Any], normal_stress: float) -> Case:
    """The direct shear test at ``normal_stress``, from the specimen of the finished ``fill``."""
    identity = _shear_identity(material, settings, normal_stress)
    geometry = direct_shear.box_geometry(settings)

    def build(folder: Path) -> Path:
        shutil.copyfile(Path(fill["folder"]) / fill["specimen"], folder / direct_shear.SPECIMEN_FILE)
        ctx = direct_shear.shear_context(material, settings, folder, normal_stress)
        return decks.render(
            direct_shear.SHEAR_TEMPLATE, folder / "direct_shear.in", {"s": ctx, "contact": _contact(material, settings)}
        )

    def read(folder: Path) -> dict[str, Any]:
        series = direct_shear.read_series((folder / direct_shear.SERIES_FILE).read_text())
        res = direct_shear.analyse(
            series,
            geometry.area,
            settings.gravity,
            normal_stress,
            geometry.length,
            settings.residual_window,
            direct_shear.core_volume(settings),
        )
        if res.lost_grains > LOST_GRAIN_LIMIT * res.grains:
            raise SolverBlowUp("lost_grains", f"{res.lost_grains} of {res.grains} grains left the box", folder=folder)
        return {"shear": res.to_dict()}

    return Case("shear", identity, build, read)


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
        return {"min_bulk_density": self.bulk_density, "cohesion": self.cohesion, "friction_angle": self.friction_angle}

    def to_dict(self) -> dict[str, Any]:
        ss = self.material.soil_soil
        return {
            "parameters": {
                "sliding_friction": ss.sliding_friction,
                "rolling_friction": ss.rolling_friction,
                "cohesion_energy_density": self.material.cohesion_energy_density,
            },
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


def evaluate(
    material: Material,
    settings: CalibrationSettings,
    root: Path,
    slots: Slots,
    profile: LaunchProfile = LaunchProfile(),
) -> Evaluation:
    """Bulk density and direct shear at every normal stress, in parallel."""
    start = time.perf_counter()
    root = Path(root)
    threshold = settings.settle_threshold(material.grain_density)
    # a specimen that never came to rest is no static soil: with its fill
    # known to be agitated, no test of this point is worth running
    known = _finished_fill(material, settings, root)
    if known is not None:
        _refuse_agitated(known, threshold)
    # through the run loop, side by side: the fill and the bulk test, then the shears from the fill's specimen
    fill, bulk = run_cases(root, [fill_case(material, settings), bulk_case(material, settings)], slots, profile)
    _refuse_agitated(fill, threshold)
    shears = run_cases(
        root, [shear_case(material, settings, fill, s) for s in settings.normal_stresses], slots, profile
    )
    peak = fit([r["shear"]["sigma_peak"] for r in shears], [r["shear"]["tau_peak"] for r in shears])
    resid = fit([r["shear"]["sigma_residual"] for r in shears], [r["shear"]["tau_residual"] for r in shears])
    core = fit([r["shear"]["core_sigma_peak"] for r in shears], [r["shear"]["core_tau_peak"] for r in shears])
    cases = [bulk, fill, *shears]
    cpu = sum(c.get("wall_time_s", 0.0) for c in cases if not c.get("reused"))
    return Evaluation(
        material=material,
        settings=settings,
        bulk=bulk,
        shears=shears,
        peak_fit=peak,
        residual_fit=resid,
        core_fit=core,
        wall_time_s=time.perf_counter() - start,
        cpu_time_s=cpu,
        reused=all(c.get("reused") for c in cases),
        case_time_s=sum(c.get("wall_time_s", 0.0) for c in cases),
        solver_cpu_s=(
            sum(c["cpu_time_s"] for c in cases) if all(c.get("cpu_time_s") is not None for c in cases) else None
        ),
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
    """The fill case of this material if the store holds it finished (its folder), else None."""
    store = store_of(root)
    key, _ = case_key("fill", _fill_identity(material, settings))
    with _key_lock(store.folder(key)):
        _adopt_legacy(store, key, (direct_shear.SPECIMEN_FILE,))
        check = store.check(key)
    if check.reusable and direct_shear.SPECIMEN_FILE in check.record.get("files", {}):
        return {"folder": str(store.folder(key))}
    return None


def _refuse_agitated(fill: dict[str, Any], threshold: float) -> None:
    found = agitated_cases([fill], threshold)
    if found:
        name, ratio = next(iter(found.items()))
        raise AgitatedPacking(
            f"{name}: the shear specimen stalled at {ratio:.0f} times the settling "
            "threshold instead of coming to rest; no test of this point is run"
        )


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
