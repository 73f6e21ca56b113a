"""Budgeted search of the soil-soil contact parameters against the lab targets.

Parameters: sliding friction mu, rolling friction mu_r, cohesion energy
density k_c (bounds from the material file's ``search_bounds``). Targets:
minimum bulk density, cohesion c and friction angle phi (``targets``).

What counts as close enough is the acceptance tolerance of the calibration
(:func:`tolerances`): bulk density within 3 % of its target, phi within
1.5 deg, c within 15 % of its target or 0.5 kPa, whichever is larger. The
misfit is the sum of the squared errors in units of those tolerances; an
evaluation is *within tolerance* when every error is at most one tolerance,
and the search stops at the first such evaluation (``stop_at_tolerance``).

One evaluation is one parameter point measured on ``packings`` independent
packings (``CalibrationSettings.seed_offset`` = base + 0 .. packings-1): the
measured values are the means, each packing's values and their spread are
kept in the record.

Method (default): sequential linear response surfaces in transformed
coordinates. Every parameter is scaled to [0, 1] inside its bounds; k_c is
scaled by its square root (``KC_TRANSFORM``), because c grows much faster
than linearly with k_c and the interesting cohesions sit in the lower part of
bounds that reach ~2e6 J/m3 (see docs/explanation/calibration-search.md for the
comparison that chose it).
1. A two-level fractional factorial design (2^(3-1), resolution III, 4 runs)
   at the quarter points of the unit cube plus the centre: 5 evaluations, run
   in parallel. Enough for a first-order model of each response with one
   spare degree of freedom.
2. Fit y_j = b0 + b . x for each response by weighted least squares,
   weighting points by how close they came to the targets; minimise the
   tolerance-scaled misfit of the model inside the cube (bounded linear
   least squares); evaluate that point; refit; repeat until the budget is
   spent, an evaluation is within tolerance, or the proposal repeats a point
   already run.

The loop (:func:`run_search`) does not know what an evaluation is: it calls
a :data:`PointEvaluator`, ``(parameters, packing) -> (measured, evaluation)``.
:func:`liggghts_evaluator` makes the real one (the LIGGGHTS tests of
:mod:`.runner`); :mod:`.search_benchmark` plugs in a synthetic noisy
response model to compare methods.

Resume: every evaluation's runs live in hashed case folders (see
:mod:`.runner`); the proposals are a deterministic function of the results,
so a rerun walks the same path and reuses every finished run.
"""

from __future__ import annotations

import dataclasses
import itertools
import logging
import math
import time
from collections.abc import Callable, Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from datetime import UTC, datetime
from pathlib import Path
from typing import Any, Protocol

import numpy as np

from ..errors import ConfigError, GslrunError, SolverError
from ..model.materials import Material
from .runner import Evaluation, Slots, evaluate
from .settings import CalibrationSettings

log = logging.getLogger(__name__)

PARAMETERS = ("sliding_friction", "rolling_friction", "cohesion_energy_density")
TARGETS = ("min_bulk_density", "cohesion", "friction_angle")
DESIGN_POINTS = 5
DEFAULT_BUDGET = 9
DEFAULT_PACKINGS = 1
DEFAULT_CONFIRM_PACKINGS = 2  # packings the chosen point is measured on before it is shipped
MAX_PACKINGS = 6  # each packing is one more full evaluation; more belongs in a study of the noise
KC_INDEX = 2

# Acceptance tolerances of the calibration (issue 11): bulk density 3 % of the
# target, phi 1.5 deg, c 15 % of the target or 0.5 kPa, whichever is larger.
TOL_BULK_RELATIVE = 0.03
TOL_PHI_DEG = 1.5
TOL_C_RELATIVE = 0.15
TOL_C_ABSOLUTE_PA = 500.0

# 2^(3-1) fractional factorial (x3 = x1 * x2 in +-1 coding) and the centre,
# at the quarter points so that every design point is an ordinary soil.
_DESIGN = np.array([[-1, -1, 1], [1, -1, -1], [-1, 1, -1], [1, 1, 1], [0, 0, 0]], dtype=float)


# ---- coordinates --------------------------------------------------------------------

# How k_c maps to its unit coordinate u in [0, 1]:
#   linear: u = s;  sqrt: u = s^(1/2);  cbrt: u = s^(1/3);
#   log: u = log(1 + s / s0) / log(1 + 1 / s0) with s0 = LOG_S0,
# where s = (k_c - low) / (high - low). The other two parameters are linear.
KC_TRANSFORMS = ("linear", "sqrt", "cbrt", "log")
KC_TRANSFORM = "sqrt"
LOG_S0 = 0.01


def _kc_forward(s: np.ndarray | float, transform: str) -> np.ndarray:
    s = np.clip(np.asarray(s, dtype=float), 0.0, 1.0)
    if transform == "linear":
        return s
    if transform == "sqrt":
        return np.sqrt(s)
    if transform == "cbrt":
        return np.cbrt(s)
    if transform == "log":
        return np.log1p(s / LOG_S0) / math.log1p(1.0 / LOG_S0)
    raise ConfigError(f"unknown k_c transform {transform!r}: one of {', '.join(KC_TRANSFORMS)}")


def _kc_inverse(u: np.ndarray | float, transform: str) -> np.ndarray:
    u = np.clip(np.asarray(u, dtype=float), 0.0, 1.0)
    if transform == "linear":
        return u
    if transform == "sqrt":
        return u**2
    if transform == "cbrt":
        return u**3
    if transform == "log":
        return LOG_S0 * np.expm1(u * math.log1p(1.0 / LOG_S0))
    raise ConfigError(f"unknown k_c transform {transform!r}: one of {', '.join(KC_TRANSFORMS)}")


def design_points() -> np.ndarray:
    """The first-stage design in unit coordinates (rows of x in [0, 1]^3)."""
    return 0.5 + 0.25 * _DESIGN


def bounds_of(material: Material) -> np.ndarray:
    missing = [p for p in PARAMETERS if p not in material.search_bounds]
    if missing:
        raise ConfigError(f"material {material.name}: search_bounds lacks {', '.join(missing)}")
    b = np.array([material.search_bounds[p] for p in PARAMETERS], dtype=float)
    if np.any(b[:, 0] < 0):
        raise ConfigError(f"material {material.name}: search_bounds must not be negative")
    return b


def targets_of(material: Material) -> dict[str, float]:
    missing = [t for t in TARGETS if t not in material.targets]
    if missing:
        raise ConfigError(f"material {material.name}: targets lacks {', '.join(missing)}")
    return {t: float(material.targets[t].value) for t in TARGETS}


def to_params(x: np.ndarray, bounds: np.ndarray, transform: str = KC_TRANSFORM) -> dict[str, float]:
    """Unit (transformed) coordinates -> parameter values, rounded to 6 digits."""
    s = np.clip(np.asarray(x, dtype=float), 0.0, 1.0).copy()
    s[KC_INDEX] = _kc_inverse(s[KC_INDEX], transform)
    values = bounds[:, 0] + s * (bounds[:, 1] - bounds[:, 0])
    return {p: float(f"{v:.6g}") for p, v in zip(PARAMETERS, values)}


def to_unit(params: dict[str, float], bounds: np.ndarray, transform: str = KC_TRANSFORM) -> np.ndarray:
    """Parameter values -> unit (transformed) coordinates."""
    span = np.where(bounds[:, 1] > bounds[:, 0], bounds[:, 1] - bounds[:, 0], 1.0)
    s = np.array([(params[p] - bounds[i, 0]) / span[i] for i, p in enumerate(PARAMETERS)])
    s[KC_INDEX] = _kc_forward(s[KC_INDEX], transform)
    return s


# ---- misfit -------------------------------------------------------------------------


def tolerances(targets: dict[str, float]) -> dict[str, float]:
    """The acceptance tolerance of each quantity, in its own unit.

    Bulk density: 3 % of its target; friction angle: 1.5 deg; cohesion: 15 %
    of its target or 0.5 kPa, whichever is larger (a target near zero must
    not make every run look infinitely wrong).
    """
    return {
        "min_bulk_density": TOL_BULK_RELATIVE * abs(targets["min_bulk_density"]),
        "cohesion": max(TOL_C_RELATIVE * abs(targets["cohesion"]), TOL_C_ABSOLUTE_PA),
        "friction_angle": TOL_PHI_DEG,
    }


def scales(targets: dict[str, float], stress_scale: float | None = None) -> dict[str, float]:
    """What counts as one unit of misfit per quantity: the acceptance tolerances.

    ``stress_scale`` is accepted for callers of the earlier version (whose
    cohesion scale depended on the mean normal stress) and ignored.
    """
    return tolerances(targets)


def misfit(measured: dict[str, float], targets: dict[str, float], scale: dict[str, float]) -> float:
    """Sum of squared scaled errors (0 is a perfect match)."""
    return float(sum(((measured[t] - targets[t]) / scale[t]) ** 2 for t in TARGETS))


def scaled_errors(measured: dict[str, float], targets: dict[str, float], scale: dict[str, float]) -> dict[str, float]:
    """(measured - target) / tolerance per quantity."""
    return {t: float((measured[t] - targets[t]) / scale[t]) for t in TARGETS}


def within_tolerance(measured: dict[str, float], targets: dict[str, float], scale: dict[str, float]) -> bool:
    """True when every quantity is within one tolerance of its target."""
    return all(abs(e) <= 1.0 for e in scaled_errors(measured, targets, scale).values())


# ---- the response-surface proposal --------------------------------------------------


def propose(xs: np.ndarray, ys: np.ndarray, targets: dict[str, float], scale: dict[str, float]) -> np.ndarray:
    """Next point: the minimiser, inside [0, 1]^3, of the linear models' misfit.

    xs: (n, 3) unit coordinates run so far; ys: (n, 3) measured responses in
    TARGETS order. Points are weighted by exp(-misfit / 2 / median misfit),
    so the fit is local around the good points once there are several.
    """
    t = np.array([targets[k] for k in TARGETS])
    s = np.array([scale[k] for k in TARGETS])
    err = np.sum(((ys - t) / s) ** 2, axis=1)
    med = float(np.median(err)) if np.median(err) > 0 else 1.0
    w = np.exp(-0.5 * err / med)
    w = np.maximum(w, 1e-3)
    a = np.column_stack([np.ones(len(xs)), xs])
    sw = np.sqrt(w)[:, None]
    coef, *_ = np.linalg.lstsq(a * sw, ys * sw, rcond=None)  # (4, 3): b0, b for each response
    b0, b = coef[0], coef[1:]  # b: (3 params, 3 responses)
    # minimise || (b0 + x b - t) / s ||^2  ->  (b.T / s[:,None]) x = (t - b0) / s
    m = (b / s).T
    rhs = (t - b0) / s
    # a small pull to the centre keeps directions the data cannot resolve fixed
    reg = 1e-3
    m = np.vstack([m, reg * np.eye(3)])
    rhs = np.concatenate([rhs, reg * 0.5 * np.ones(3)])
    return np.clip(box_least_squares(m, rhs), 0.0, 1.0)


def box_least_squares(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """argmin ||a x - b|| over x in [0, 1]^n, for small n (exact).

    The minimum of a convex quadratic over a box is the unconstrained minimum
    of the free coordinates for one pattern of coordinates held at 0, held
    at 1 or free; trying all 3^n patterns and keeping the best feasible one
    finds it (27 small solves for the three parameters here).
    """
    n = a.shape[1]
    best_x, best_r = None, math.inf
    for pattern in itertools.product((0, 1, 2), repeat=n):  # 0: at 0, 1: at 1, 2: free
        x = np.array([float(p) if p < 2 else 0.0 for p in pattern])
        free = [i for i, p in enumerate(pattern) if p == 2]
        if free:
            rhs = b - a @ x
            sol, *_ = np.linalg.lstsq(a[:, free], rhs, rcond=None)
            if np.any(sol < -1e-12) or np.any(sol > 1 + 1e-12):
                continue
            x[free] = sol
        r = float(np.sum((a @ x - b) ** 2))
        if r < best_r - 1e-15:
            best_x, best_r = x, r
    assert best_x is not None  # the all-at-bounds patterns are always feasible
    return best_x


# ---- methods: what proposes the next point ------------------------------------------


class Proposer(Protocol):
    """A search method: a first batch (run in parallel), then one point at a time.

    ``initial()`` returns the first batch of unit points; ``next(xs, ys,
    misfits)`` gets every point run so far (unit coordinates, mean measured
    responses in TARGETS order, misfits) and returns the next unit point, or
    None to stop (``why`` then says why). Both must be deterministic
    functions of their inputs, so that a rerun proposes the same points.
    """

    name: str
    description: str
    why: str

    def initial(self) -> list[np.ndarray]: ...

    def next(self, xs: np.ndarray, ys: np.ndarray, misfits: np.ndarray) -> np.ndarray | None: ...


class ResponseSurface:
    """Sequential linear response surfaces (this module's docstring)."""

    name = "response_surface"

    def __init__(
        self, targets: dict[str, float], scale: dict[str, float], bounds: np.ndarray, transform: str = KC_TRANSFORM
    ) -> None:
        self.targets, self.scale, self.bounds, self.transform = targets, scale, bounds, transform
        self.why = ""
        self.description = (
            "sequential linear response surfaces: 2^(3-1) fractional factorial + centre "
            "(5 evaluations, parallel), then refits of weighted first-order models and "
            f"bounded least-squares proposals; k_c in {transform} coordinates"
        )

    def initial(self) -> list[np.ndarray]:
        return list(design_points())

    def next(self, xs: np.ndarray, ys: np.ndarray, misfits: np.ndarray) -> np.ndarray | None:
        x_new = propose(xs, ys, self.targets, self.scale)
        x_new = to_unit(to_params(x_new, self.bounds, self.transform), self.bounds, self.transform)
        if min(np.max(np.abs(x_new - x)) for x in xs) < 0.01:
            self.why = "the model's best point was already evaluated"
            return None
        return x_new


# Other methods register here: name -> factory(targets, scale, bounds, transform, seed).
METHODS: dict[str, Callable[..., Proposer]] = {
    "response_surface": lambda targets, scale, bounds, transform, seed=0: ResponseSurface(
        targets, scale, bounds, transform
    ),
}
DEFAULT_METHOD = "response_surface"
METHOD = ResponseSurface({}, {}, np.zeros((3, 2))).description  # the default's description


# ---- evaluating a point -------------------------------------------------------------

# (parameters, packing index) -> (measured values keyed like TARGETS, what to keep:
# a runner.Evaluation for LIGGGHTS, anything or None for a synthetic model)
PointEvaluator = Callable[[dict[str, float], int], tuple[dict[str, float], Any]]


def liggghts_evaluator(
    material: Material, settings: CalibrationSettings, root: Path, slots: Slots, profile=None
) -> PointEvaluator:
    """The real evaluator: bulk density + direct shear of ``material`` with the
    point's contact parameters; packing k uses seed_offset = settings.seed_offset + k."""
    from ..run.engine import LaunchProfile

    profile = profile or LaunchProfile()

    def run(params: dict[str, float], packing: int) -> tuple[dict[str, float], Evaluation]:
        st = settings if packing == 0 else dataclasses.replace(settings, seed_offset=settings.seed_offset + packing)
        ev = evaluate(material.with_contact(**params), st, root, slots, profile)
        return ev.measured(), ev

    return run


@dataclass
class Point:
    """One evaluation of the search: a parameter point on ``len(packings)`` packings."""

    index: int
    parameters: dict[str, float]
    unit: list[float]  # the point in the method's unit coordinates
    measured: dict[str, float]  # means over the packings
    packings: list[dict[str, float]]  # each packing's measured values
    evaluations: list[Any]  # what the evaluator kept per packing (runner.Evaluation)
    misfit: float
    errors: dict[str, float]  # (mean - target) / tolerance
    within_tolerance: bool
    wall_time_s: float
    reused: bool
    stage: str  # "initial" (the first, parallel batch) or "sequential"
    settled: bool = True  # False: a packing jittered instead of settling (runner.agitated_cases)
    failed: str = ""  # why a test of this point did not finish ("" when all did)

    def score(self, targets: dict[str, float], scale: dict[str, float]) -> None:
        """Means, errors and verdicts from the packings measured so far."""
        self.measured = {t: float(np.mean([q[t] for q in self.packings])) for t in TARGETS}
        self.misfit = misfit(self.measured, targets, scale)
        self.errors = scaled_errors(self.measured, targets, scale)
        self.settled = all(getattr(e, "settled", True) for e in self.evaluations)
        # an agitated packing describes no static soil: never a match
        self.within_tolerance = within_tolerance(self.measured, targets, scale) and self.settled

    def spread(self) -> dict[str, float]:
        """max - min over the packings, per quantity (0 for one packing)."""
        if not self.packings:
            return {t: float("nan") for t in TARGETS}
        return {t: float(max(p[t] for p in self.packings) - min(p[t] for p in self.packings)) for t in TARGETS}

    def std(self) -> dict[str, float]:
        """Sample standard deviation over the packings (0 for one packing)."""
        n = len(self.packings)
        if n == 0:
            return {t: float("nan") for t in TARGETS}
        return {t: float(np.std([p[t] for p in self.packings], ddof=1)) if n > 1 else 0.0 for t in TARGETS}

    def to_record(self) -> dict[str, Any]:
        return {
            "index": self.index,
            "parameters": dict(self.parameters),
            "measured": dict(self.measured),
            "misfit": self.misfit,
            "wall_time_s": self.wall_time_s,
            "reused": self.reused,
            # added with packings and tolerances
            "packings": len(self.packings),
            "settled": self.settled,
            "measured_packings": [dict(p) for p in self.packings],
            "spread": self.spread(),
            "std": self.std(),
            "errors_in_tolerances": dict(self.errors),
            "within_tolerance": self.within_tolerance,
            "stage": self.stage,
            "unit": list(self.unit),
            "failed": self.failed,
        }


@dataclass
class SearchRecord:
    method: str
    budget: int
    evaluations: list[dict[str, Any]] = field(default_factory=list)
    best_index: int = -1
    stopped_because: str = ""
    packings: int = 1
    tolerances: dict[str, float] = field(default_factory=dict)
    targets: dict[str, float] = field(default_factory=dict)
    transform: str = KC_TRANSFORM
    method_name: str = DEFAULT_METHOD
    bounds: dict[str, list[float]] = field(default_factory=dict)

    def to_dict(self) -> dict[str, Any]:
        return {
            "method": self.method,
            "budget": self.budget,
            "evaluations": self.evaluations,
            "best_index": self.best_index,
            "stopped_because": self.stopped_because,
            "method_name": self.method_name,
            "packings": self.packings,
            "kc_transform": self.transform,
            "targets": dict(self.targets),
            "tolerances": dict(self.tolerances),
            "bounds": dict(self.bounds),
            "within_tolerance": bool(
                self.evaluations and self.best_index >= 0 and self.evaluations[self.best_index]["within_tolerance"]
            ),
        }


def make_proposer(
    method: str,
    targets: dict[str, float],
    scale: dict[str, float],
    bounds: np.ndarray,
    transform: str = KC_TRANSFORM,
    seed: int = 0,
) -> Proposer:
    if method not in METHODS:
        raise ConfigError(f"unknown search method {method!r}: one of {', '.join(METHODS)}")
    return METHODS[method](targets, scale, bounds, transform, seed=seed)


def run_search(
    evaluate_point: PointEvaluator,
    bounds: np.ndarray,
    targets: dict[str, float],
    *,
    budget: int = DEFAULT_BUDGET,
    packings: int = DEFAULT_PACKINGS,
    method: str | Proposer = DEFAULT_METHOD,
    transform: str = KC_TRANSFORM,
    stop_at_tolerance: bool = True,
    seed: int = 0,
    workers: int | None = None,
    on_point: Callable[[Point], None] | None = None,
    confirm_packings: int = DEFAULT_CONFIRM_PACKINGS,
) -> tuple[list[Point], SearchRecord]:
    """The search loop, whatever evaluates a point.

    Spends at most ``budget`` evaluations (each on ``packings`` packings);
    stops early once an evaluation's means are within tolerance on all three
    quantities (``stop_at_tolerance``) or when the method has nothing new to
    propose. The first batch and the packings of one point are evaluated in
    parallel (``workers`` threads; the evaluator bounds the solver processes).
    Returns every point and the record; ``record.best_index`` is the point of
    least misfit. The best point is then measured on more packings, up to
    ``confirm_packings`` in all: the search explores on few, but the figures
    a tuned soil ships with rest on several.
    """
    if budget < DESIGN_POINTS:
        raise ConfigError(f"search budget must be at least {DESIGN_POINTS} evaluations (the first design)")
    if not 1 <= packings <= MAX_PACKINGS:
        raise ConfigError(f"packings must lie in 1..{MAX_PACKINGS} (independent insertion seeds)")
    scale = tolerances(targets)
    proposer = make_proposer(method, targets, scale, bounds, transform, seed) if isinstance(method, str) else method
    record = SearchRecord(
        method=proposer.description,
        budget=budget,
        packings=packings,
        tolerances=scale,
        targets=dict(targets),
        transform=transform,
        method_name=proposer.name,
        bounds={p: [float(lo), float(hi)] for p, (lo, hi) in zip(PARAMETERS, bounds)},
    )
    points: list[Point] = []

    def measure(batch: Sequence[np.ndarray], stage: str) -> None:
        params = [to_params(x, bounds, transform) for x in batch]
        jobs = [(i, k) for i in range(len(batch)) for k in range(packings)]
        start = time.perf_counter()
        n = workers or len(jobs)

        def attempt(ik: tuple[int, int]) -> tuple[dict[str, float], Any] | GslrunError:
            # one failed test (a mould that would not fill, a blown-up shear)
            # costs its point, not the search and the points beside it
            try:
                return evaluate_point(params[ik[0]], ik[1])
            except GslrunError as exc:
                log.warning("search point %s, packing %d failed: %s", fmt_params(params[ik[0]]), ik[1], exc)
                return exc

        if n > 1 and len(jobs) > 1:
            with ThreadPoolExecutor(max_workers=n) as pool:
                results = list(pool.map(attempt, jobs))
        else:
            results = [attempt(ik) for ik in jobs]
        wall = time.perf_counter() - start
        for i, p in enumerate(params):
            got = [results[j] for j, (ii, _k) in enumerate(jobs) if ii == i]
            failures = [str(r) for r in got if isinstance(r, GslrunError)]
            if failures:
                pt = _failed_point(len(points), p, bounds, transform, stage, "; ".join(failures))
                points.append(pt)
                record.evaluations.append(pt.to_record())
                if on_point:
                    on_point(pt)
                continue
            evs = [e for _m, e in got]
            pt = Point(
                index=len(points),
                parameters=p,
                unit=[float(v) for v in to_unit(p, bounds, transform)],
                measured={},
                packings=[{t: float(m[t]) for t in TARGETS} for m, _e in got],
                evaluations=evs,
                misfit=math.inf,
                errors={},
                within_tolerance=False,
                # the packings run side by side: the slowest is the point's elapsed time
                wall_time_s=(
                    max(float(getattr(e, "wall_time_s", 0.0)) for e in evs)
                    if all(hasattr(e, "wall_time_s") for e in evs)
                    else wall
                ),
                reused=all(bool(getattr(e, "reused", False)) for e in evs),
                stage=stage,
            )
            pt.score(targets, scale)
            points.append(pt)
            record.evaluations.append(pt.to_record())
            if on_point:
                on_point(pt)

    def done() -> bool:
        if stop_at_tolerance:
            for pt in points:
                if pt.within_tolerance:
                    record.stopped_because = f"evaluation #{pt.index} is within tolerance on all three"
                    return True
        return False

    first = proposer.initial()[:budget]
    measure(first, "initial")
    record.stopped_because = "budget spent"
    while not done() and len(points) < budget:
        # the models learn from settled soils only (an agitated one is no data point)
        fit_on = [pt for pt in points if pt.settled] or [pt for pt in points if not pt.failed]
        if not fit_on:
            record.stopped_because = "every evaluation so far failed"
            break
        xs = np.array([pt.unit for pt in fit_on])
        ys = np.array([[pt.measured[t] for t in TARGETS] for pt in fit_on])
        x_new = proposer.next(xs, ys, np.array([pt.misfit for pt in fit_on]))
        if x_new is None:
            record.stopped_because = proposer.why or "the method proposed nothing new"
            break
        measure([away_from_failures(x_new, points)], "sequential")
    record.best_index = best_index(points)
    _confirm(points[record.best_index], confirm_packings, evaluate_point, targets, scale, record, workers)
    return points, record


def _confirm(
    best: Point,
    packings: int,
    evaluate_point: PointEvaluator,
    targets: dict[str, float],
    scale: dict[str, float],
    record: SearchRecord,
    workers: int | None,
) -> None:
    """Measure ``best`` on packings len(best.packings) .. packings-1 and update its figures."""
    extra = list(range(len(best.packings), min(packings, MAX_PACKINGS)))
    if not extra:
        return
    with ThreadPoolExecutor(max_workers=workers or len(extra)) as pool:
        got = list(pool.map(lambda k: evaluate_point(best.parameters, k), extra))
    best.packings += [{t: float(m[t]) for t in TARGETS} for m, _e in got]
    best.evaluations += [e for _m, e in got]
    best.score(targets, scale)
    rec = best.to_record()
    rec["confirmed_on_packings"] = len(best.packings)
    record.evaluations[best.index] = rec


def away_from_failures(x: np.ndarray, points: Sequence[Point], steps: int = 8) -> np.ndarray:
    """``x``, or a point on the way from it to the best settled point when ``x``
    was already tried and failed or jittered.

    The models learn from settled soils only, so they propose the same unusable
    point again; each failure there halves the step, a backtracking line search
    towards the best soil measured.
    """
    bad = [np.asarray(p.unit) for p in points if not p.settled]
    good = [p for p in points if p.settled]
    if not bad or not good:
        return x
    anchor = np.asarray(min(good, key=lambda p: p.misfit).unit)
    for _ in range(steps):
        if all(np.max(np.abs(x - b)) > 1e-6 for b in bad):
            return x
        x = 0.5 * (x + anchor)
    return x


def best_index(points: Sequence[Point]) -> int:
    """The point within tolerance of least misfit, else the point of least misfit."""
    inside = [p for p in points if p.within_tolerance]
    pool = inside or [p for p in points if p.settled] or [p for p in points if not p.failed]
    if not pool:
        raise SolverError("every evaluation of the search failed: " + "; ".join(p.failed for p in points))
    return min(pool, key=lambda p: p.misfit).index


def _failed_point(
    index: int, params: dict[str, float], bounds: np.ndarray, transform: str, stage: str, why: str
) -> Point:
    """A point whose tests did not all finish: recorded, never fitted or chosen."""
    nan = {t: float("nan") for t in TARGETS}
    return Point(
        index=index,
        parameters=params,
        unit=[float(v) for v in to_unit(params, bounds, transform)],
        measured=nan,
        packings=[],
        evaluations=[],
        misfit=float("inf"),
        errors=dict(nan),
        within_tolerance=False,
        wall_time_s=0.0,
        reused=False,
        stage=stage,
        settled=False,
        failed=why,
    )


def search(
    material: Material,
    settings: CalibrationSettings,
    root: Path,
    slots: Slots,
    budget: int = DEFAULT_BUDGET,
    profile=None,
    on_point: Callable[[Point], None] | None = None,
    *,
    packings: int = DEFAULT_PACKINGS,
    method: str = DEFAULT_METHOD,
    transform: str = KC_TRANSFORM,
    stop_at_tolerance: bool = True,
    evaluator: PointEvaluator | None = None,
    confirm_packings: int = DEFAULT_CONFIRM_PACKINGS,
) -> tuple[Evaluation, list[Evaluation], SearchRecord]:
    """The LIGGGHTS search: spend at most ``budget`` evaluations of ``packings`` packings.

    Returns the best point's first-packing Evaluation (for the report's
    curves; the record holds the means), every Evaluation run (all packings,
    in order), and the record. ``evaluator`` replaces the LIGGGHTS tests
    (tests, benchmarks).
    """
    bounds = bounds_of(material)
    targets = targets_of(material)
    ev_fn = evaluator or liggghts_evaluator(material, settings, root, slots, profile)
    points, record = run_search(
        ev_fn,
        bounds,
        targets,
        budget=budget,
        packings=packings,
        method=method,
        transform=transform,
        stop_at_tolerance=stop_at_tolerance,
        on_point=on_point,
        confirm_packings=confirm_packings,
    )
    evals = [e for p in points for e in p.evaluations]
    return points[record.best_index].evaluations[0], evals, record


def _params(ev: Evaluation) -> tuple[float, float, float]:
    ss = ev.material.soil_soil
    return (ss.sliding_friction, ss.rolling_friction, ev.material.cohesion_energy_density)


def tuned_provenance(
    record: SearchRecord, best: Evaluation, source: Path, settings: CalibrationSettings, command: str
) -> dict[str, Any]:
    """The record written into the tuned material file."""
    best_rec = record.evaluations[record.best_index] if 0 <= record.best_index < len(record.evaluations) else {}
    return {
        "tuned_by": "gslrun calibrate --search",
        "rolling_model": best.material.rolling_model,
        "command": command,
        "date": datetime.now(UTC).strftime("%Y-%m-%dT%H:%M:%SZ"),
        "from_material_file": str(source),
        "fidelity": settings.fidelity.name,
        "grain_radius_m": settings.radius,
        "youngs_modulus_pa": settings.youngs_modulus,
        "normal_stresses_pa": list(settings.normal_stresses),
        "method": record.method,
        "budget": record.budget,
        "evaluations_spent": len(record.evaluations),
        "stopped_because": record.stopped_because,
        "best_index": record.best_index,
        # the mean over the packings (best.measured() is its first packing)
        "best_measured": best_rec.get("measured", best.measured()),
        "packings": record.packings,
        "best_measured_packings": best_rec.get("measured_packings", [best.measured()]),
        "best_spread": best_rec.get("spread", {}),
        "best_within_tolerance": best_rec.get("within_tolerance"),
        "tolerances": dict(record.tolerances),
        "kc_transform": record.transform,
        "evaluations": record.evaluations,
    }


def tuned_material(
    material: Material, best: Evaluation, youngs_modulus: float | None = None, preset: str = ""
) -> Material:
    """The input material with the best evaluation's contact parameters and sources.

    ``youngs_modulus``: the E the search ran at (its preset's, at the reference
    gravity). A material that does not name the E its k_c holds at gets this
    one, so that a preset of another E scales the tuned k_c (Material.youngs_ratio).
    """
    p = dict(zip(PARAMETERS, _params(best)))
    tuned = material.with_contact(**p)
    sources = dict(material.sources)
    note = "tuned by `gslrun calibrate --search` (see provenance)"
    sources["soil_soil.sliding_friction"] = note
    sources["soil_soil.rolling_friction"] = note
    sources["cohesion.energy_density"] = note
    changes: dict[str, Any] = {}
    if material.cohesion_reference_youngs_modulus is None and youngs_modulus is not None:
        changes["cohesion_reference_youngs_modulus"] = youngs_modulus
        sources["cohesion.reference_youngs_modulus"] = (
            f"the Young's modulus of the {preset or 'calibration'} preset, at which "
            "`gslrun calibrate --search` tuned energy_density"
        )
    return dataclasses.replace(tuned, sources=sources, name=material.name, **changes)


def fmt_params(p: dict[str, float]) -> str:
    return (
        f"mu={p['sliding_friction']:.3g} mu_r={p['rolling_friction']:.3g} k_c={p['cohesion_energy_density']:.4g} J/m3"
    )


__all__ = [
    "search",
    "run_search",
    "liggghts_evaluator",
    "PointEvaluator",
    "Point",
    "Proposer",
    "ResponseSurface",
    "METHODS",
    "DEFAULT_METHOD",
    "make_proposer",
    "propose",
    "design_points",
    "misfit",
    "scales",
    "tolerances",
    "scaled_errors",
    "within_tolerance",
    "best_index",
    "to_params",
    "to_unit",
    "tuned_material",
    "tuned_provenance",
    "METHOD",
    "DEFAULT_BUDGET",
    "DEFAULT_PACKINGS",
    "KC_TRANSFORM",
    "KC_TRANSFORMS",
    "PARAMETERS",
    "TARGETS",
    "SearchRecord",
]
