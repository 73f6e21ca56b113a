"""Runtime against error: fidelity knobs, presets, GSL error, stability.

What runs is a plan (data: :mod:`gslrun.plan.benchplan`, the shipped ones in
``studies/benchmarks/plans/``). Every point is one real wheel run, a case
of the benchmark's store (:mod:`gslrun.store.cases`: ``<out>/runs/<key>/``,
checksums in ``done.json``, one lock per folder) run by the sweep's
executor (:func:`gslrun.batch.sweep.execute`), so a rerun reuses what finished
and verifies, and reruns what failed, was interrupted or is damaged. A
blow-up is a result of the benchmark (the stability section looks for
them): it is kept as the point's ``outcome.json``, not retried. Errors are
taken against the finest scene of the same condition (the plan's
``reference``); the metrics are in :mod:`gslrun.analysis.scoring`, the Pareto figure
in :mod:`gslrun.analysis.plots`.
"""

from __future__ import annotations

import dataclasses
import io
import json
import logging
import time
from collections.abc import Callable, Iterable
from pathlib import Path

import pandas as pd

from ..batch import bedcache, sweep
from ..errors import ConfigError, SolverBlowUp
from ..io import tables
from ..io.workspace import atomic_write_json, atomic_write_text
from ..law import gsl
from ..model.fidelity import Fidelity
from ..model.geometry import WheelGeometry
from ..model.materials import Material
from ..model.presets import get_fidelity
from ..model.run_spec import RunSpec
from ..plan import study_checks
from ..plan.benchplan import (  # noqa: F401 (re-exported)
    REPLICA_SHIFT,
    BenchPlan,
    Condition,
    Durations,
    Point,
    Variant,
    earth_condition,
    earth_test,
    full_plan,
    load_plan,
    parse_candidate,
    quick_plan,
    target_condition,
    with_candidates,
)
from ..run import wheel_run
from ..run.engine import LaunchProfile
from ..store import integrity, keys, provenance
from ..store.cases import SPEC, CaseState, CaseStore, Check, StoreError
from . import frozen_cost, scoring

log = logging.getLogger(__name__)

#: A point's result files: a finished run's, or the outcome of one that blew up.
OUTCOME = "outcome.json"
RESULT_FILES = (wheel_run.SERIES_CSV, wheel_run.META_JSON, "surface.csv", OUTCOME, SPEC)


def knob_variants(base: Fidelity, material: Material, steps: dict[str, Iterable]) -> list[Variant]:
    """``base`` and each knob moved on its own (the rest kept at ``base``): ``steps`` from a plan."""
    variants = [Variant(base.name, "preset", base, material)]
    for knob, values in steps.items():
        for value in values:
            if knob == "rolling_model":
                mat = dataclasses.replace(material, rolling_model=value)
                variants.append(Variant(f"{base.name} rolling={value}", knob, base, mat))
            elif getattr(base, knob) == value:  # a step to where the base already is
                continue
            else:
                fid = dataclasses.replace(base, **{knob: value})
                shown = f"{value:g}" if isinstance(value, float) else str(value)
                variants.append(Variant(f"{base.name} {knob}={shown}", knob, fid, material))
    return variants


def preset_variants(names: Iterable[str], material: Material) -> list[Variant]:
    return [Variant(n, "preset", get_fidelity(n), material) for n in names]


def point_spec(point: Point, wheel: WheelGeometry) -> wheel_run.WheelRunSpec:
    """The wheel run of a point; a GSL test point runs in its own (scaled) time."""
    v, d = point.variant, point.durations
    times = gsl.predicting_test(
        target_condition(point.condition, wheel),
        point.factors,
        times={"sink": d.sink, "drive": d.drive, "output_interval": v.fidelity.output_interval},
    ).times
    run = RunSpec(
        gravity=point.gravity,
        theta_deg=point.condition.theta_deg,
        omega=point.omega,
        wheel=wheel,
        sink_time=times["sink"],
        drive_time=times["drive"],
        output_interval=times["output_interval"],
        seed=point.seed,
    )
    return wheel_run.WheelRunSpec(
        run,
        material=v.material.for_fidelity(v.fidelity),
        fidelity=v.fidelity,
        bed_length=v.bed_length,
        start_shift=point.start_shift,
    )


def estimated_cost(spec: wheel_run.WheelRunSpec) -> float:
    """Grain-steps a point's run will take, roughly: to start the longest first."""
    fid, mat, run = spec.fidelity, spec.material, spec.run
    dims = fid.bed_dims(run.wheel, run.omega, run.drive_time, spec.bed_length)
    grains = dims.length * dims.width * dims.depth / fid.particle_radius**3
    return grains * (run.sink_time + run.drive_time) / fid.timestep(mat.grain_density, mat.poisson_ratio)


def point_key(spec, fingerprint: str) -> str:
    """A point's key in the store: the key a sweep's run of the same case has (:mod:`gslrun.store.keys`)."""
    return keys.wheel_run_key(keys.wheel_run_inputs(spec, fingerprint))


def point_label(point: Point) -> str:
    extra = (f" seed {point.seed}" if point.seed != 1 else "") + (
        f" shift {point.start_shift * 1e3:g} mm" if point.start_shift else ""
    )
    return f"{point.variant.name} / {point.condition.name} g={point.gravity:.4g}{extra}"


def point_cases(bed_cache: Path, specs: dict[str, wheel_run.WheelRunSpec]) -> sweep.CaseKind:
    """The benchmark's points as a kind of case for the sweep's executor; ``specs``: each one's wheel run, by key."""

    def run(state: sweep.RunState, profile: LaunchProfile) -> dict:
        spec = specs[state.key]
        try:  # a bed that blows up settling is a blow-up of the point, as its run's would be
            bed, waited = bedcache.bed_of_run(spec, bed_cache, profile)
            result = wheel_run.run_wheel(spec, state.folder.resolve(), bed, profile, bed_wall_s=waited)
        except SolverBlowUp as exc:  # what the stability section looks for: a result, kept
            atomic_write_json(
                state.folder / OUTCOME, {"status": f"blow-up: {exc.kind}", "message": str(exc).splitlines()[0]}
            )
            return {"solver_wall_s": 0.0}
        walls = result.metadata.get("wall_time_s", {})
        return {"solver_wall_s": float(walls.get("bed", 0.0)) + float(walls.get("wheel_deck", 0.0))}

    return sweep.CaseKind(
        inputs=lambda state: {"label": state.label, **keys.wheel_run_inputs(specs[state.key], state.fingerprint)},
        run=run,
        results=RESULT_FILES,
        bed_cache=bed_cache,
        cost=lambda state: estimated_cost(specs[state.key]),
    )


def read_point(store: CaseStore, point: Point, check: Check) -> Point:
    """Fill ``point`` from what the store holds for it, every file verified first."""
    point.folder = store.folder(point.key)
    point.meta, point.series, point.error = {}, None, None
    if check.state is CaseState.FAILED:
        point.status, point.error = "failed", check.detail
        return point
    if check.state is not CaseState.DONE:
        point.status = "not run"
        point.error = None if check.state is CaseState.MISSING else check.describe()
        return point
    try:
        if OUTCOME in check.record["files"]:
            outcome = json.loads(store.read(point.key, OUTCOME))
            point.status, point.error = outcome["status"], outcome.get("message")
            return point
        point.meta = json.loads(store.read(point.key, wheel_run.META_JSON))
        point.series = pd.read_csv(io.BytesIO(store.read(point.key, wheel_run.SERIES_CSV)))
    except (integrity.DamagedFile, ValueError, KeyError) as err:
        point.meta, point.series = {}, None
        point.status, point.error = "not run", f"damaged: {err}"
        return point
    point.status = "ok"
    return point


Listener = Callable[[str], None]


def run_points(
    points: list[Point],
    out: Path,
    wheel: WheelGeometry,
    jobs: int = 1,
    profile: LaunchProfile = LaunchProfile(),
    on_progress: Listener | None = None,
    run: bool = True,
) -> sweep.SweepSummary | None:
    """Run (or, with ``run=False``, only read) the points through the store; fill them in.

    Points with one key are one run. Holds ``out``'s lock throughout.
    """
    store = CaseStore(out, what="benchmark")
    fingerprint = sweep.scene_fingerprint()
    summary = None
    with store.lock():
        states: dict[str, sweep.RunState] = {}
        specs: dict[str, wheel_run.WheelRunSpec] = {}
        for p in points:
            spec = point_spec(p, wheel)
            p.key = point_key(spec, fingerprint)
            if p.key not in states:
                specs[p.key] = spec
                state = sweep.RunState(p.key, point_label(p), spec.run, store.folder(p.key), fingerprint)
                state.found = store.check(p.key)
                if state.found.reusable:
                    state.status = sweep.Status.REUSED
                states[p.key] = state
        if run:
            say = on_progress or (lambda msg: None)
            pending = sum(s.status == sweep.Status.PENDING for s in states.values())
            say(
                f"{len(states)} distinct wheel runs ({len(states) - pending} done already), "
                f"{jobs} at a time, costliest first"
            )

            def changed(state: sweep.RunState, _all) -> None:
                if state.status in (sweep.Status.DONE, sweep.Status.FAILED):
                    outcome = "failed" if state.status == sweep.Status.FAILED else _outcome(state.folder)
                    say(
                        f"{time.strftime('%H:%M:%S')} {outcome:<18} {state.label}"
                        + (f" ({state.wall_s:.0f} s)" if state.wall_s else "")
                    )

            summary = sweep.execute(
                store,
                list(states.values()),
                point_cases(out / "beds", specs),
                jobs=jobs,
                ranks=profile.ranks,
                timeout_s=profile.timeout_s,
                on_change=changed,
            )
            if summary.stopped:
                raise StoreError(summary.stopped, disk_full=True)
        checks = {key: store.check(key) for key in states}
    for p in points:
        read_point(store, p, checks[p.key])
    return summary


def _outcome(folder: Path) -> str:
    try:
        return json.loads((folder / OUTCOME).read_text())["status"]
    except (OSError, ValueError, KeyError):
        return "ok"


def write_table(rows: list[dict], path_stem: Path, title: str, notes: list[str]) -> None:
    df = pd.DataFrame(rows)
    atomic_write_text(path_stem.with_suffix(".csv"), df.to_csv(index=False))
    lines = [f"## {title}", "", *notes, ""]
    cols = [c for c in df.columns if c != "message"]
    lines += tables.markdown(df, cols)
    failed = df[df["status"] != "ok"] if "status" in df else df.iloc[0:0]
    for _, r in failed.iterrows():
        where = " / ".join(str(r[k]) for k in ("variant", "preset", "condition") if k in r)
        lines.append(f"\n- {where}: {r['status']}" + (f": {r['message']}" if r.get("message") else ""))
    atomic_write_text(path_stem.with_suffix(".md"), "\n".join(lines) + "\n")


# ---- the benchmark as a whole ----------------------------------------------------

SECTIONS = ("knobs", "presets", "gsl", "stability", "spread", "frozen")


def sections_named(names: Iterable[str] | None) -> tuple[str, ...]:
    """The sections --section names (all when none), each one known."""
    sections = tuple(names) if names else SECTIONS
    unknown = sorted(set(sections) - set(SECTIONS))
    if unknown:
        raise ConfigError(f"--section: unknown {', '.join(unknown)}; choose from {', '.join(SECTIONS)}")
    return sections


def plan_from_options(quick: bool, plan_file: Path | None, candidates: Iterable[str] | None) -> BenchPlan:
    """The plan --quick or --plan names (default: the shipped full plan), with the --try candidates added."""
    if quick and plan_file is not None:
        raise ConfigError("--quick and --plan: give one of them")
    plan = load_plan(plan_file) if plan_file is not None else (quick_plan() if quick else full_plan())
    if candidates:
        base = get_fidelity(plan.base)
        plan = with_candidates(plan, [parse_candidate(c, base) for c in candidates])
    return plan


def run_bench(
    material: Material,
    out: Path,
    plan: BenchPlan,
    sections=SECTIONS,
    jobs: int = 1,
    wheel: WheelGeometry = WheelGeometry(),
    profile: LaunchProfile = LaunchProfile(),
    on_progress: Listener | None = None,
    run: bool = True,
) -> dict[str, Path]:
    """Run the chosen sections; write tables, plots and a summary. Returns written files.

    All points of all sections go to the sweep's executor at once, the
    costliest first, each distinct run once; then every section is scored
    from the finished points. With ``run=False`` nothing runs: the tables
    are written from what the store holds (the rest is "not run").
    """
    start = time.perf_counter()
    first = plan.conditions[0]
    base = get_fidelity(plan.base)
    unique: dict[str, Point] = {}

    def point(
        variant: Variant,
        cond: Condition,
        gravity: float,
        omega: float,
        durations: Durations = plan.durations,
        seed: int = 1,
        shift: float = 0.0,
    ) -> Point:
        p = Point(variant, cond, gravity, omega, durations, seed=seed, start_shift=shift)
        return unique.setdefault(keys.wheel_run_key(keys.wheel_run_inputs(point_spec(p, wheel), "")), p)

    refs = {
        first.name: point(
            Variant(plan.reference.name, "reference", plan.reference, material), first, first.gravity, first.omega
        )
    }
    knobs = [point(v, first, first.gravity, first.omega) for v in knob_variants(base, material, plan.knob_steps)]
    presets = preset_variants(plan.presets, material)
    targets = {(v.name, c.name): point(v, c, c.gravity, c.omega) for c in plan.conditions for v in presets}
    earth = {c.name: earth_test(c, wheel) for c in plan.conditions}
    tests = {
        key: point(t.variant, t.condition, earth[t.condition.name].gravity, earth[t.condition.name].omega)
        for key, t in targets.items()
    }
    cond_s = plan.stability_condition or first
    stab_d = plan.stability_durations
    stability = [
        point(
            Variant(f"dt={f:g} t_R", "rayleigh_fraction", dataclasses.replace(base, rayleigh_fraction=f), material),
            cond_s,
            cond_s.gravity,
            cond_s.omega,
            stab_d,
        )
        for f in plan.dt_fractions
    ]
    stability += [
        point(
            Variant(f"E={e:.0e}", "youngs_modulus", dataclasses.replace(base, youngs_modulus=e), material),
            cond_s,
            cond_s.gravity,
            cond_s.omega,
            stab_d,
        )
        for e in plan.stiffnesses
    ]

    spread_variants = [refs[first.name].variant] + [
        Variant(name, "spread", base.with_named_changes(changes, where=name), material) for name, changes in plan.spread
    ]
    replicas = {
        v.name: [point(v, first, first.gravity, first.omega, shift=k * REPLICA_SHIFT) for k in range(plan.replicas)]
        for v in spread_variants
    }
    base_variant = Variant(plan.base, "preset", base, material)
    seeded = [point(base_variant, first, first.gravity, first.omega, seed=sd) for sd in plan.seeds]

    def repeats(variant: Variant) -> list[Point]:
        return [
            point(variant, first, first.gravity, first.omega, shift=k * REPLICA_SHIFT)
            for k in range(plan.frozen_repeats)
        ]

    unfrozen = repeats(Variant("nothing frozen", "frozen", dataclasses.replace(base, freeze_beyond=None), material))
    frozen = [
        repeats(
            Variant(
                f"frozen beyond {w:g} D, {'parked' if parked else 'resident'}",
                "frozen",
                dataclasses.replace(base, freeze_beyond=w, park_far_field=parked),
                material,
            )
        )
        for w in plan.frozen_windows
        for parked in (True, False)
    ]

    wanted: list[Point] = []
    if {"knobs", "presets", "gsl"} & set(sections):
        wanted += list(refs.values())
    if "knobs" in sections:
        wanted += knobs
    if "presets" in sections or "gsl" in sections:
        wanted += list(targets.values())
    if "gsl" in sections:
        wanted += list(tests.values())
    if "stability" in sections:
        wanted += stability
    if "spread" in sections:
        wanted += [p for ps in replicas.values() for p in ps] + seeded
    if "frozen" in sections and frozen:
        wanted += unfrozen + [p for runs in frozen for p in runs]
    todo = list({id(p): p for p in wanted}.values())
    if run:  # every point's decks get numbers LIGGGHTS can read, or nothing starts
        source = f"{plan.source}: " if plan.source else ""
        for p in todo:
            study_checks.check_deck_numbers(f"{source}benchmark point {point_label(p)}", point_spec(p, wheel))
    out.mkdir(parents=True, exist_ok=True)
    run_points(todo, out, wheel, jobs=jobs, profile=profile, on_progress=on_progress, run=run)

    written: dict[str, Path] = {}
    n = wheel.n_grousers
    if "knobs" in sections:
        rows = scoring.score(knobs, refs, n)
        write_table(
            rows,
            out / "knobs",
            f"Fidelity knobs, one at a time from `{plan.base}`",
            [
                f"Condition `{first.name}`: g = {first.gravity:.4g} m/s2, omega = {first.omega:.4g} rad/s, "
                f"theta = {first.theta_deg:+g} deg; errors against `{plan.reference.name}` "
                f"({_describe(refs[first.name])})."
            ],
        )
        written["knobs"] = out / "knobs.md"
        from . import plots  # matplotlib only when a figure is drawn

        written["pareto"] = plots.pareto_figure(
            rows, out / "pareto.png", f"Runtime against error ({first.name} condition)"
        )
    if "presets" in sections:
        rows = scoring.score(list(targets.values()), refs, n)
        write_table(
            rows,
            out / "presets",
            "Presets at every condition",
            [f"Errors against `{plan.reference.name}` where it ran (the `{first.name}` condition)."],
        )
        written["presets"] = out / "presets.md"
    if "gsl" in sections:
        rows = [scoring.gsl_row(key, targets[key], test, refs.get(key[1]), n) for key, test in tests.items()]
        write_table(
            rows,
            out / "gsl_error",
            "GSL error against fidelity",
            [
                "`gsl_*`: the Earth test mapped by Eq. 4 against the direct lunar run of the same preset "
                "(RMSE of grouser-pitch-averaged series; h and P relative to the steady target value). "
                f"`*_vs_reference`: steady slip error against the `{plan.reference.name}` lunar run, where "
                "it ran."
            ],
        )
        written["gsl"] = out / "gsl_error.md"
    if "stability" in sections:
        rows = scoring.stability_rows(stability, n)
        write_table(
            rows,
            out / "stability",
            "Stability: time step and stiffness sweeps",
            [
                f"Condition `{cond_s.name}` (g = {cond_s.gravity:.4g} m/s2, omega = {cond_s.omega:.4g} rad/s), "
                f"base `{plan.base}`, driving {stab_d.drive} s. Time-step errors are against the smallest "
                "time step that ran. A run that blew up was stopped by the runner with a typed error "
                "(status `blow-up: kind`) instead of returning numbers."
            ],
        )
        written["stability"] = out / "stability.md"
    if "spread" in sections:
        rows = scoring.spread_rows(replicas, refs[first.name].variant.name, seeded, plan.base, n)
        write_table(
            rows,
            out / "spread",
            "Spread of repeated runs, and errors of means",
            [
                f"Condition `{first.name}`. Each scene ran {plan.replicas} times on one bed, the wheel "
                f"started {REPLICA_SHIFT * 1e3:g} mm further each time; `{plan.base} (bed seeds)` ran on "
                f"{len(plan.seeds)} independently packed beds instead. sd: standard deviation of the runs' "
                "steady values; err_*: difference of means against the reference's mean (h, P relative); "
                "noise_*: two standard errors of that difference, so an error below it is noise. "
                "rmse_s_between_runs: mean pairwise RMSE of the pitch-averaged slip series, the floor "
                "under an RMSE between two single runs."
            ],
        )
        written["spread"] = out / "spread.md"
    if "frozen" in sections and frozen:
        rows = frozen_cost.frozen_cost_rows(frozen, unfrozen)
        write_table(
            rows,
            out / "frozen_cost",
            "What frozen soil costs",
            [
                f"Condition `{first.name}`, base `{plan.base}`, one bed. cost_vs_active_only: solver CPU per "
                "step over what the run's mean active grains cost at the nothing-frozen run's CPU per "
                "grain-step (1: frozen soil is free). frozen_cost_share: a frozen grain's cost as a share "
                "of an active one's (both from the median CPU per step of each scene's runs, "
                f"{plan.frozen_repeats} each, the wheel started {REPLICA_SHIFT * 1e3:g} mm further each "
                "time; cpu_spread: their range over the median). parked: only a shell of frozen grains "
                "is in the scene (gslrun/run/wheel_run.py, freeze_window); resident: every frozen grain is."
            ],
        )
        written["frozen"] = out / "frozen_cost.md"
    atomic_write_json(
        out / "bench.json",
        {
            "sections": list(sections),
            "wall_s": time.perf_counter() - start,
            "jobs": jobs,
            "reference": _describe(refs[first.name]) if refs[first.name].status == "ok" else None,
            "written": {k: str(v) for k, v in written.items()},
            "provenance": provenance.record(),
        },
    )
    return written


def _describe(p: Point) -> str:
    if p.status != "ok":
        return p.status
    r = scoring.point_row(p)
    return (
        f"{r['grains']} grains, wheel run {r['wall_s']:.0f} s wall / {r['cpu_s']:.0f} s CPU, "
        f"settling {r['settle_s']:.0f} s"
    )
