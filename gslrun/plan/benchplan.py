"""What a benchmark runs, as data: a plan file (YAML) and its checked form.

A plan names a base scene and a reference scene, the conditions the scenes
run at, the knobs to move one at a time, the presets to score, the
stability sweeps and the spread section. The shipped plans are
``studies/benchmarks/plans/full.yaml`` (``gslrun bench``) and ``quick.yaml``
(``gslrun bench --quick``); ``gslrun bench --plan FILE`` reads another.
Every bad field is a :class:`~gslrun.errors.ConfigError` naming the file
and the field, before any run starts.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import pydantic

from ..errors import ConfigError
from ..io import shipped
from ..io.schema_errors import config_error
from ..io.schema_types import Seed, Text, count, real
from ..io.yamlio import load_yaml, parse_assignments
from ..law import gsl
from ..model.fidelity import Fidelity
from ..model.geometry import WheelGeometry
from ..model.materials import ROLLING_MODELS, Material
from ..model.presets import get_fidelity
from .study import Gravity, Omega, Slope, same_omega

if TYPE_CHECKING:
    import pandas as pd

MOON = gsl.GRAVITY_BY_NAME["moon"]
#: Knobs that are the material's, not the fidelity's (moved on the material).
MATERIAL_KNOBS = ("rolling_model",)


@dataclass(frozen=True)
class Condition:
    name: str
    gravity: float
    omega: float
    theta_deg: float


@dataclass(frozen=True)
class Durations:
    sink: float = 0.4
    drive: float = 1.5


@dataclass(frozen=True)
class BenchPlan:
    """What a benchmark runs: a base scene, its reference, conditions, knobs."""

    base: str
    reference: Fidelity
    conditions: tuple[Condition, ...]  # the first is where knobs and the reference run
    durations: Durations
    knob_steps: dict
    presets: tuple[str, ...]
    dt_fractions: tuple[float, ...]
    stiffnesses: tuple[float, ...]
    stability_durations: Durations
    stability_condition: Condition | None = None  # default: the first condition
    replicas: int = 1  # runs per scene in the spread section (start shifts on one bed)
    spread: tuple[tuple[str, dict], ...] = ()  # (name, changes to the base) scored with replicas
    seeds: tuple[int, ...] = ()  # bed seeds of the base scene in the spread section
    frozen_windows: tuple[float, ...] = ()  # freeze_beyond values [D] of the frozen-cost section
    frozen_repeats: int = 1  # runs per scene there (start shifts on one bed)
    source: Path | None = None  # the plan file


# ---- the file's schema -------------------------------------------------------------


class _Strict(pydantic.BaseModel):
    model_config = pydantic.ConfigDict(extra="forbid")


class ConditionItem(_Strict):
    name: Text
    gravity: Gravity
    omega: Omega
    theta_deg: Slope = 0.0


class EarthTestItem(_Strict):
    """The Earth-gravity test of a listed condition, by the scaling law (alpha = 9.81 / g)."""

    name: Text
    earth_test_of: Text


class DurationsItem(_Strict):
    sink: real(gt=0, le=100)  # s of the target's time
    drive: real(gt=0, le=100)


class SceneItem(pydantic.BaseModel):
    """A preset and changes to its fields (``{preset: tiny, rayleigh_fraction: 0.1}``), renamed by ``name``."""

    model_config = pydantic.ConfigDict(extra="allow")
    preset: Text
    name: Text | None = None


class StabilitySection(_Strict):
    condition: ConditionItem | EarthTestItem | None = None  # default: the first condition
    durations: DurationsItem
    dt_fractions: list[real(gt=0, le=5)] = []
    stiffnesses: list[real(gt=0, le=1e12)] = []


class SpreadScene(_Strict):
    name: Text
    changes: dict[str, Any] = {}


class SpreadSection(_Strict):
    replicas: count(ge=1, le=100) = 1
    seeds: list[Seed] = []
    scenes: list[SpreadScene] = []


class FrozenSection(_Strict):
    """The frozen-soil cost: the base scene with these windows, parked and resident."""

    windows: list[real(gt=0, le=100)] = []  # freeze_beyond, wheel diameters
    repeats: count(ge=1, le=100) = 1  # runs per scene, the wheel started a little further each time


class PlanFile(_Strict):
    base: Text
    reference: SceneItem
    conditions: list[ConditionItem] = pydantic.Field(min_length=1)
    durations: DurationsItem
    knobs: dict[str, list[Any]] = {}
    presets: list[Text] = []
    stability: StabilitySection
    spread: SpreadSection = SpreadSection()
    frozen: FrozenSection = FrozenSection()


# ---- reading a plan -------------------------------------------------------------


def plan_path(name: str) -> Path:
    """A shipped plan by name (``full``, ``quick``)."""
    path = shipped.shipped_dir("studies") / "benchmarks" / "plans" / f"{name}.yaml"
    if not path.is_file():
        raise ConfigError(f"no shipped benchmark plan {name!r} (in {path.parent})")
    return path


def load_plan(path: Path) -> BenchPlan:
    """The plan in ``path``, every field checked."""
    path = Path(path)
    try:
        parsed = PlanFile.model_validate(load_yaml(path))
    except pydantic.ValidationError as err:
        raise config_error(err, path) from None
    where = str(path)
    base = _preset(parsed.base, f"{where}: base")
    reference = _scene(parsed.reference, f"{where}: reference")
    conditions = tuple(Condition(c.name, c.gravity, c.omega, c.theta_deg) for c in parsed.conditions)
    names = [c.name for c in conditions]
    if len(set(names)) != len(names):
        raise ConfigError(f"{where}: conditions: the name {_first_repeat(names)!r} is given twice")
    for i, c in enumerate(conditions):  # one condition under two names: one run scored twice
        twin = next((d for d in conditions[:i] if _same_condition(c, d)), None)
        if twin is not None:
            raise ConfigError(
                f"{where}: conditions[{i}]: {c.name!r} is the condition {twin.name!r} again "
                f"(g = {c.gravity:g} m/s2, omega = {c.omega:.10g} rad/s, theta = {c.theta_deg:g} deg); give it once"
            )
    for i, preset in enumerate(parsed.presets):
        _preset(preset, f"{where}: presets[{i}]")
    knobs = {
        knob: tuple(_knob_value(base, knob, value, f"{where}: knobs") for value in values)
        for knob, values in parsed.knobs.items()
    }
    stab = parsed.stability
    # a value listed twice is one point run (or keyed) twice, or one silently dropped
    for field, values in [
        ("presets", parsed.presets),
        ("stability.dt_fractions", stab.dt_fractions),
        ("stability.stiffnesses", stab.stiffnesses),
        ("spread.seeds", parsed.spread.seeds),
        ("frozen.windows", parsed.frozen.windows),
        *((f"knobs.{knob}", values) for knob, values in knobs.items()),
    ]:
        values = list(values)
        twice = [v for i, v in enumerate(values) if v in values[:i]]  # ==: 1 and 1.0 are one value
        if twice:
            raise ConfigError(f"{where}: {field}: {twice[0]!r} is given twice")
    stability_condition = _stability_condition(stab.condition, conditions, f"{where}: stability.condition")
    spread = []
    for i, scene in enumerate(parsed.spread.scenes):
        base.with_named_changes(scene.changes, where=f"{where}: spread.scenes[{i}].changes")
        spread.append((scene.name, dict(scene.changes)))
    scene_names = [name for name, _ in spread] + [reference.name]
    if len(set(scene_names)) != len(scene_names):
        raise ConfigError(
            f"{where}: spread.scenes: the name {_first_repeat(scene_names)!r} is given twice "
            "(the reference's name counts too)"
        )
    return BenchPlan(
        base=parsed.base,
        reference=reference,
        conditions=conditions,
        durations=Durations(parsed.durations.sink, parsed.durations.drive),
        knob_steps=knobs,
        presets=tuple(parsed.presets),
        dt_fractions=tuple(stab.dt_fractions),
        stiffnesses=tuple(stab.stiffnesses),
        stability_durations=Durations(stab.durations.sink, stab.durations.drive),
        stability_condition=stability_condition,
        replicas=parsed.spread.replicas,
        spread=tuple(spread),
        seeds=tuple(parsed.spread.seeds),
        frozen_windows=tuple(parsed.frozen.windows),
        frozen_repeats=parsed.frozen.repeats,
        source=path,
    )


def full_plan() -> BenchPlan:
    return load_plan(plan_path("full"))


def quick_plan() -> BenchPlan:
    return load_plan(plan_path("quick"))


def _preset(name: str, where: str) -> Fidelity:
    try:
        return get_fidelity(name)
    except ConfigError as err:
        raise ConfigError(f"{where}: {err}") from None


def _scene(item: SceneItem, where: str) -> Fidelity:
    fid = _preset(item.preset, f"{where}.preset")
    fid = fid.with_named_changes(dict(item.model_extra or {}), where=where)
    return dataclasses.replace(fid, name=item.name) if item.name else fid


def _knob_value(base: Fidelity, knob: str, value: Any, where: str) -> Any:
    if knob in MATERIAL_KNOBS:
        if value not in ROLLING_MODELS:
            raise ConfigError(f"{where}.{knob}: must be one of {', '.join(ROLLING_MODELS)}, got {value!r}")
        return value
    base.with_named_changes({knob: value}, where=where)  # names where.knob
    return value


def _stability_condition(item, conditions: tuple[Condition, ...], where: str) -> Condition | None:
    if item is None:
        return None
    if isinstance(item, ConditionItem):
        return Condition(item.name, item.gravity, item.omega, item.theta_deg)
    by_name = {c.name: c for c in conditions}
    if item.earth_test_of not in by_name:
        raise ConfigError(
            f"{where}.earth_test_of: {item.earth_test_of!r} is not one of the conditions ({', '.join(by_name)})"
        )
    return earth_condition(item.name, by_name[item.earth_test_of])


def _same_condition(a: Condition, b: Condition) -> bool:
    """One condition written twice: its gravity and omega (to rounding: moon and 1.635) and slope."""
    return (
        math.isclose(a.gravity, b.gravity, rel_tol=1e-9) and same_omega(a.omega, b.omega) and a.theta_deg == b.theta_deg
    )


def _first_repeat(names: list[str]) -> str:
    seen = set()
    for n in names:
        if n in seen:
            return n
        seen.add(n)
    return ""


# ---- conditions and the scaling law ------------------------------------------------------


def target_condition(condition: Condition, wheel: WheelGeometry) -> gsl.WheelCondition:
    """A benchmark condition with the benchmark's wheel, as the scaling law sees it."""
    return gsl.WheelCondition(
        condition.gravity, wheel.mass, wheel.diameter, wheel.width, condition.omega, math.radians(condition.theta_deg)
    )


def earth_test(condition: Condition, wheel: WheelGeometry) -> gsl.WheelCondition:
    """The Earth-gravity test that predicts ``condition`` by the scaling law (alpha = 9.81 / g)."""
    return gsl.predicting_test(
        target_condition(condition, wheel), gsl.ScalingFactors.earth_test(condition.gravity)
    ).condition


def earth_condition(name: str, condition: Condition) -> Condition:
    """The Earth-gravity test of ``condition`` (by the scaling law), as a condition of its own."""
    test = earth_test(condition, WheelGeometry())
    return Condition(name, test.gravity, test.omega, condition.theta_deg)


# ---- candidates from the command line ------------------------------------------------------


def parse_candidate(text: str, base: Fidelity) -> tuple[str, dict]:
    """``"NAME: field=value, field=value"`` as a spread candidate (name, changes).

    Values are read as YAML scalars (``1e7``, ``true``, ``null``) and checked
    against the fidelity's fields, so a typo is an error naming the field.
    """
    name, sep, rest = text.partition(":")
    name = name.strip()
    if not sep or not name or not rest.strip():
        raise ConfigError(f"--try {text!r}: expected 'NAME: field=value[, field=value ...]'")
    changes = parse_assignments(rest.split(","), where=f"--try {name}")
    base.with_named_changes(changes, where=f"--try {name}")  # raises on a bad field or value
    return name, changes


def with_candidates(plan: BenchPlan, candidates: Iterable[tuple[str, dict]]) -> BenchPlan:
    """``plan`` with more scenes in its spread section (each run ``plan.replicas`` times)."""
    extra = tuple(candidates)
    taken = {name for name, _ in plan.spread} | {plan.reference.name}
    clash = [name for name, _ in extra if name in taken]
    if clash:
        raise ConfigError(f"--try: the name {clash[0]!r} is already a scene of the benchmark")
    return dataclasses.replace(plan, spread=plan.spread + extra)


# ---- the points of a plan (what bench runs and scoring scores) ------------------------


@dataclass(frozen=True)
class Variant:
    """One scene: a fidelity (and material variant) to cost and score."""

    name: str
    knob: str
    fidelity: Fidelity
    material: Material
    bed_length: float | None = None


@dataclass
class Point:
    variant: Variant
    condition: Condition
    gravity: float
    omega: float
    durations: Durations = Durations()
    seed: int = 1
    start_shift: float = 0.0  # m: a replica on the same bed (see REPLICA_SHIFT)
    status: str = "pending"
    key: str | None = None  # the store's key (see point_key)
    folder: Path | None = None
    meta: dict = dataclasses.field(default_factory=dict)
    series: pd.DataFrame | None = None
    error: str | None = None

    @property
    def factors(self) -> gsl.ScalingFactors:
        """How the run maps to its condition: an Earth test has alpha = g_test / g; a direct run, none."""
        return gsl.ScalingFactors(alpha=self.gravity / self.condition.gravity)


#: Replica k of a point starts the wheel k * REPLICA_SHIFT further along the
#: same bed.  A run is chaotic: identical decks but for omega's tenth digit
#: gave 9.7 and 12.7 mm of sinkage, so every accuracy claim needs the spread.
REPLICA_SHIFT = 0.002
