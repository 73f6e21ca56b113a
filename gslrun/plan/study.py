"""A study file: its schema, and its expansion into cases and runs.

A *condition* is one (omega, theta) to predict at the target gravity. For
each condition and seed, the study runs the *target* directly and one *test*
per prediction method, each a :class:`gslrun.model.run_spec.RunSpec` (all but the
material and fidelity that determines a run's result), so equal runs (say,
two methods that ask for the same test) are run once.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any, Literal

import pydantic

from ..errors import ConfigError
from ..io import numbers
from ..io.schema_errors import config_error
from ..io.schema_types import Flag, Seed, Text, count, real
from ..io.yamlio import load_yaml
from ..law import gsl
from ..model.geometry import WheelGeometry
from ..model.materials import Material, load_material
from ..model.run_spec import RunSpec, check_slope
from . import study_checks

if TYPE_CHECKING:  # fidelity is imported where a study is loaded (presets)
    from ..model.fidelity import Fidelity

METHODS = ("gsl", "reduced_weight", "equal_mass")
#: a multiple of pi: "pi", "2pi", "2 pi", "2*pi", "pi/2", "1.5 pi / 3"; its numbers by gslrun.io.numbers' rules
_PI_EXPR = re.compile(r"^\s*(?:([^\s*/]+?)\s*\*?\s*)?pi\s*(?:/\s*(\S+))?\s*$", re.ASCII)


def parse_angular_velocity(value: Any, text: bool = False) -> float:
    """A number in rad/s, or a multiple of pi written as "pi", "2pi", "2*pi", "pi/2".

    ``value`` as a YAML file types it: a number, or text that is a multiple
    of pi (a number in quotes is text, and refused). ``text=True`` reads a
    command line's text, where a number is text too ("6.28"). Either way
    its numbers follow :mod:`gslrun.io.numbers`.
    """
    if isinstance(value, str) and not isinstance(value, numbers.RefusedNumber):
        match = _PI_EXPR.match(value)
        if match:
            factor = _pi_part(match.group(1), value, "factor") if match.group(1) else 1.0
            divisor = _pi_part(match.group(2), value, "divisor") if match.group(2) else 1.0
            if divisor == 0:
                raise ValueError(f"{value!r} divides by zero")
            return factor * math.pi / divisor
        if text:
            try:
                return numbers.real_value(numbers.parse_number(value))
            except numbers.NumberError as err:
                raise ValueError(f"expected rad/s as a number or a multiple of pi such as '2 pi': {err}") from None
    try:
        return numbers.real_value(value)
    except numbers.NumberError as err:
        raise ValueError(f"expected rad/s as a number or a multiple of pi such as '2 pi': {err}") from None


def _pi_part(part: str, value: str, what: str) -> float:
    try:
        return numbers.real_value(numbers.parse_number(part))
    except numbers.NumberError as err:
        raise ValueError(f"{value!r}: its {what}: {err}") from None


def _gravity(value: Any) -> Any:
    """A gravity name (moon, earth, mars) as m/s2; numbers are checked as numbers."""
    if isinstance(value, str) and not isinstance(value, numbers.RefusedNumber):
        key = value.strip().lower()
        if key in gsl.GRAVITY_BY_NAME:
            return gsl.GRAVITY_BY_NAME[key]
        names = ", ".join(sorted(gsl.GRAVITY_BY_NAME))
        try:
            numbers.parse_number(value)
        except numbers.NumberError as err:
            raise ValueError(f"gravity {value!r} is neither m/s2 as a number nor one of: {names} ({err})") from None
        raise ValueError(f"gravity {value!r} is text: write m/s2 as a number without quotes, or one of: {names}")
    return value


def _study_name(name: str) -> str:
    if not _NAME.match(name):
        raise ValueError(
            f"{name[:40]!r}{'...' if len(name) > 40 else ''} is not a study name: use at most "
            "64 letters, digits, '_', '.' or '-', not starting with '.' or '-' (it names "
            "the output folder runs/<name>)"
        )
    return name


#: Options a study file may no longer hold, and why they went (section, field): reason.
REMOVED_FIELDS = {
    ("beds", "shared_packing"): (
        "common random numbers did not narrow the spread of the GSL difference at equal cost "
        '(measured in docs/results/shared-packing.md, "Common random numbers"); delete the beds section'
    ),
}

_NAME = re.compile(r"^[A-Za-z0-9_][A-Za-z0-9_.-]{0,63}$")

MAX_OMEGA = 1000.0  # rad/s
MAX_SECONDS = 100.0  # a phase of a run, s of target time
Omega = Annotated[real(gt=0, le=MAX_OMEGA), pydantic.BeforeValidator(parse_angular_velocity)]
Slope = Annotated[real(), pydantic.AfterValidator(check_slope)]
Gravity = Annotated[real(gt=0, le=1000), pydantic.BeforeValidator(_gravity)]
# a GSL scale factor; bounded both ways, so that no scaled length, time or gravity
# of a test over- or underflows (gamma^-2 of 1e-300 is inf)
Factor = real(ge=gsl.FACTOR_MIN, le=gsl.FACTOR_MAX)


class _Strict(pydantic.BaseModel):
    model_config = pydantic.ConfigDict(extra="forbid")


#: The one default wheel (the paper's, mass assumed): gslrun.model.geometry.WheelGeometry.
DEFAULT_WHEEL = WheelGeometry()
WheelMass = real(gt=0, le=1e5)  # kg


class WheelSection(_Strict):
    diameter: real(gt=0, le=10) = DEFAULT_WHEEL.diameter  # m
    width: real(gt=0, le=10) = DEFAULT_WHEEL.width
    n_grousers: count(ge=0, le=1000) = DEFAULT_WHEEL.n_grousers
    grouser_height: real(ge=0, le=1) = DEFAULT_WHEEL.grouser_height
    grouser_thickness: real(gt=0, le=1) = DEFAULT_WHEEL.grouser_thickness
    mass: WheelMass = DEFAULT_WHEEL.mass


class TargetSection(_Strict):
    gravity: Gravity = pydantic.Field("moon", validate_default=True)


class CaseItem(_Strict):
    omega: Omega
    theta_deg: Slope = 0.0


class GridSection(_Strict):
    omega: list[Omega] = pydantic.Field(min_length=1)
    theta_deg: list[Slope] = pydantic.Field(default_factory=lambda: [0.0], min_length=1)


class ConditionsSection(_Strict):
    grid: GridSection | None = None
    cases: list[CaseItem] | None = None

    @pydantic.model_validator(mode="after")
    def _one_of(self) -> ConditionsSection:
        if self.grid is None and not self.cases:
            raise ValueError("give a 'grid' (lists of omega and theta_deg) or a non-empty list of 'cases'")
        return self


Seconds = real(gt=0, le=MAX_SECONDS)


def _seconds(value: Any, where: str = "") -> float:
    try:
        value = numbers.real_value(value)
    except numbers.NumberError as err:
        raise ValueError(f"{where}expected seconds as a number: {err}") from None
    if not 0 < value <= MAX_SECONDS:
        raise ValueError(f"{where}must be greater than 0 and at most {MAX_SECONDS:g} s, got {value!r}")
    return float(value)


def _drive(value: Any) -> float | dict[float, float]:
    """A drive time, or one per omega: {pi: 1.5, 2 pi: 3.0} (one message, not one per union branch)."""
    if not isinstance(value, dict):
        return _seconds(value)
    if not value:
        raise ValueError("give one drive time per omega, e.g. {pi: 1.5, 2 pi: 3.0}")
    drives = {}
    written = {}
    for key, seconds in value.items():
        omega = parse_angular_velocity(key)
        if not 0 < omega <= MAX_OMEGA:
            raise ValueError(f"omega {key!r}: must be greater than 0 and at most {MAX_OMEGA:g} rad/s")
        # two spellings of one omega ("pi" and 3.14159265359): which would win is a guess
        twin = next((w for w in drives if same_omega(w, omega)), None)
        if twin is not None:
            raise ValueError(
                f"omega {written[twin]!r} and {key!r} are the same omega ({omega:.10g} rad/s); give its drive time once"
            )
        drives[omega] = _seconds(seconds, f"omega {key}: ")
        written[omega] = key
    return drives


def same_omega(a: float, b: float) -> bool:
    """One omega written two ways ("2 pi" and 6.283185307)."""
    return math.isclose(a, b, rel_tol=1e-9)


class DurationsSection(_Strict):
    sink: Seconds = 0.5  # s of target time
    # s of target time; or one per omega ({pi: 1.5, 2 pi: 3.0}): a faster
    # wheel takes longer to reach its speed from rest (docs/results/steady-state.md)
    drive: Annotated[Any, pydantic.BeforeValidator(_drive)] = 2.0
    output_interval: Seconds | None = None

    def drive_for(self, omega: float) -> float | None:
        """The drive time of a condition at ``omega`` (None: the mapping has no entry for it)."""
        if not isinstance(self.drive, dict):
            return self.drive
        return next((seconds for listed, seconds in self.drive.items() if same_omega(listed, omega)), None)

    @property
    def shortest_drive(self) -> float:
        return min(self.drive.values()) if isinstance(self.drive, dict) else self.drive


class RunOptions(_Strict):
    """One run's numbers given on a command line (``wheel-run``), by the study file's rules."""

    gravity: Gravity
    theta: Slope = 0.0
    omega: Omega
    mass: WheelMass | None = None
    sink: Seconds
    drive: Seconds
    interval: Seconds | None = None
    seed: Seed = 1


class ConditionOptions(_Strict):
    """A wheel condition's numbers given on a command line (``scale``, ``predict``), by the study
    file's rules: the target's gravity (``target`` or ``gravity``) and the test's, the wheel,
    omega, the slope and the GSL factors. Left out (None): the command's default."""

    target: Gravity | None = None
    gravity: Gravity | None = None
    mass: WheelMass | None = None
    diameter: real(gt=0, le=10) | None = None
    width: real(gt=0, le=10) | None = None
    grousers: count(ge=0, le=1000) | None = None
    omega: Omega | None = None
    theta: Slope | None = None
    alpha: Factor | None = None
    beta: Factor | None = None
    gamma: Factor | None = None


def check_condition_options(**options: Any) -> ConditionOptions:
    """``options`` checked as :class:`ConditionOptions`; a bad one is a ConfigError naming its flag."""
    return _checked_options(ConditionOptions, {k: v for k, v in options.items() if v is not None})


def gravity_option(text: str, flag: str) -> float:
    """A gravity option (a name or m/s2) as a number, or a ConfigError naming ``flag``."""
    try:
        return gsl.parse_gravity(text)
    except (ValueError, gsl.ScalingError) as exc:
        raise ConfigError(f"{flag}: {exc}") from None


def omega_option(text: str, flag: str = "--omega") -> float:
    """An angular velocity option as predict and the study files read it: rad/s or a multiple of pi."""
    try:
        return parse_angular_velocity(text, text=True)
    except ValueError as exc:
        raise ConfigError(f"{flag}: {exc}") from None


def factor_option(name: str, value: float) -> float:
    """A scaling factor ``name`` checked as the law needs it, or a ConfigError."""
    try:
        return gsl.check_factor(name, value)
    except gsl.ScalingError as exc:
        raise ConfigError(str(exc)) from None


def check_run_options(**options: Any) -> RunOptions:
    """``options`` checked as :class:`RunOptions`; a bad one is a ConfigError naming its flag."""
    return _checked_options(RunOptions, options)


def _checked_options(model: type[pydantic.BaseModel], options: dict[str, Any]):
    try:
        return model.model_validate(options)
    except pydantic.ValidationError as err:
        problems = []
        for item in err.errors():
            flag = "--" + str(item["loc"][0]).replace("_", "-") if item["loc"] else "options"
            message = item["msg"].removeprefix("Value error, ")
            if item["type"] != "value_error" and "input" in item:
                message += f", got {item['input']!r}"
            problems.append(f"{flag}: {message}")
        raise ConfigError("; ".join(problems)) from None


class CohesionSection(_Strict):
    # the material's cohesion.scales_with_gravity, for this study: false runs the
    # soil with a physical cohesion (c the same under every gravity)
    scales_with_gravity: Flag


class LaunchSection(_Strict):
    # the axle's speed when the drive starts, as a slip: V = (1 - slip) omega D/2.
    # 1 starts from rest. A dimensionless state, so a GSL test starts at the same one.
    slip: real(ge=0, le=1) = 1.0


class GslMethod(_Strict):
    alpha: Factor | None = None  # None: an Earth-gravity test
    beta: Factor = 1.0
    gamma: Factor = 1.0


class EmptyMethod(_Strict):
    pass


class ScaledWheelMethod(_Strict):
    """A GSL Earth test of a wheel scaled by gamma (D' = gamma D), beyond the paper."""

    gamma: Factor
    # None: beta = gamma^2, so that B' = beta gamma^-2 B = B. The grain is the
    # soil's, not the wheel's, so the width keeps the grains across the wheel
    # that the target has; the diameter, grousers and mass shrink.
    beta: Factor | None = None


class MethodsSection(_Strict):
    gsl: GslMethod | None = None
    reduced_weight: EmptyMethod | None = None
    equal_mass: EmptyMethod | None = None
    scaled_wheels: list[ScaledWheelMethod] = []


class FidelitySection(pydantic.BaseModel):
    """A preset and changes to its fields: ``{preset: standard, freeze_beyond: null}``."""

    model_config = pydantic.ConfigDict(extra="allow")
    preset: Text = "standard"


#: Most seeds a precision may add to one condition (seeds.max).
MAX_SEEDS_PER_CONDITION = 1000
#: Seeds a condition starts with when ``seeds.min`` is not given: two seeds
#: give a spread with one degree of freedom, three with two.
DEFAULT_MIN_SEEDS = 3


class SeedsPrecisionSection(_Strict):
    """``seeds: {precision: 0.01, max: 12}``: seeds are added to a condition until
    the 95 % t half-width of its steady GSL slip difference is at most ``precision``
    (for every GSL test of the study: ``gsl`` and each scaled wheel)."""

    precision: real(gt=0, le=1)  # slip, dimensionless
    max: count(ge=1, le=MAX_SEEDS_PER_CONDITION)
    min: count(ge=1, le=MAX_SEEDS_PER_CONDITION) | None = None  # None: 3, or max if smaller


class StudyFile(_Strict):
    name: Annotated[Text, pydantic.AfterValidator(_study_name)]
    material: Text
    wheel: WheelSection = WheelSection()
    target: TargetSection = TargetSection()
    conditions: ConditionsSection
    durations: DurationsSection = DurationsSection()
    launch: LaunchSection = LaunchSection()
    cohesion: CohesionSection | None = None
    fidelity: Text | FidelitySection = "standard"
    seeds: list[Seed] = pydantic.Field(default_factory=lambda: [1], min_length=1)
    methods: MethodsSection = MethodsSection(gsl=GslMethod())
    output: Text | None = None


# ---- what the rest of the code uses -----------------------------------------


@dataclass(frozen=True)
class Condition:
    """One target condition to predict."""

    omega: float
    theta_deg: float

    @property
    def label(self) -> str:
        # enough digits to tell apart any two conditions a study lists (runs
        # are keyed by their hash, the label is for people)
        return f"w={self.omega / math.pi:.6g}pi th={self.theta_deg:+.6g}"

    @property
    def key(self) -> str:
        return f"w{self.omega:.4f}_th{self.theta_deg:+.1f}"


@dataclass(frozen=True)
class Method:
    name: str  # "gsl", "reduced_weight", "equal_mass" or a scaled wheel's "gsl_g0.5"
    factors: gsl.ScalingFactors  # how the test maps back (identity for baselines)
    # the rule its test follows: a scaled wheel is a GSL test with its own gamma
    kind: Literal["gsl", "reduced_weight", "equal_mass"]


def scaled_wheel_name(gamma: float) -> str:
    return f"gsl_g{gamma:.6g}"


@dataclass(frozen=True)
class Case:
    """A condition, a seed, and the runs that answer it: the target and one test per method."""

    condition: Condition
    seed: int
    target: RunSpec
    tests: dict[str, RunSpec]


@dataclass(frozen=True)
class SeedPrecision:
    """A study's ``seeds: {precision, max, min}``: seeds 1, 2, ... per condition, at least
    ``min`` and at most ``max``, until the steady GSL slip difference is known to
    ``precision`` (the half-width of its 95 % t interval). :mod:`gslrun.batch.seeding` adds them."""

    precision: float
    min: int
    max: int


@dataclass(frozen=True)
class Study:
    name: str
    path: Path
    material_path: Path
    material: Material
    fidelity: Fidelity  # the preset with the study's changes
    target_gravity: float
    methods: tuple[Method, ...]
    cases: tuple[Case, ...]
    output_dir: Path
    raw: dict[str, Any] = field(compare=False, repr=False, default_factory=dict)
    warnings: tuple[str, ...] = ()  # inputs that are allowed but suspect (a slope beyond repose)
    #: ``seeds: {precision: ...}``: ``cases`` then hold the first ``min`` seeds,
    #: and :func:`gslrun.batch.seeding.realised` the seeds run so far
    seed_precision: SeedPrecision | None = None

    @property
    def conditions(self) -> list[Condition]:
        """The study's conditions, in study order."""
        return list(dict.fromkeys(case.condition for case in self.cases))

    def seeds_of(self, condition: Condition) -> list[int]:
        return [case.seed for case in self.cases if case.condition == condition]

    def with_seeds(self, seeds: dict[Condition, list[int]]) -> Study:
        """The same study with these seeds per condition (a condition left out keeps its own).

        A seed changes only the bed's packing, so the runs of a new seed are
        those of the condition's first case with the seed replaced.
        """
        first = {}
        for case in self.cases:
            first.setdefault(case.condition, case)
        cases = []
        for condition, case in first.items():
            for seed in seeds.get(condition, self.seeds_of(condition)):
                cases.append(
                    Case(
                        condition,
                        seed,
                        replace(case.target, seed=seed),
                        {name: replace(spec, seed=seed) for name, spec in case.tests.items()},
                    )
                )
        return replace(self, cases=tuple(cases))

    def runs(self) -> list[tuple[str, RunSpec]]:
        """Every distinct run as (label, spec), in study order.

        Runs are told apart by their spec (what determines the result), never
        by the label: a run several roles share appears once, with the label
        of its first role.
        """
        seen: dict[RunSpec, str] = {}
        for case in self.cases:
            for role, spec in [("target", case.target), *case.tests.items()]:
                seen.setdefault(spec, f"{role} {case.condition.label} s{case.seed}")
        return [(label, spec) for spec, label in seen.items()]


def load_study_or_folder(path: Path, output: Path | None = None) -> Study:
    """A study from its file, or from a sweep's output folder (the study.yaml the sweep kept there)."""
    path = Path(path)
    if path.is_dir():
        saved = path / "study.yaml"
        if not saved.is_file():
            raise ConfigError(f"{path}: not a study output folder (no study.yaml inside)")
        return load_study(saved, output_dir=output or path)
    return load_study(path, output_dir=output)


def load_study(path: Path, output_dir: Path | None = None) -> Study:
    """Read, validate and expand a study file. Nothing runs."""
    path = Path(path)
    raw = load_yaml(path)
    _refuse_removed(raw, path)
    data, precision = _seed_form(raw, path)
    try:
        parsed = StudyFile.model_validate(data)
    except pydantic.ValidationError as err:
        raise config_error(err, path) from None

    material_path = (path.parent / parsed.material).resolve()
    if not material_path.is_file():
        raise ConfigError(f"{path}: material: file not found: {material_path}")
    fidelity = _fidelity(parsed.fidelity, path)
    # the soil on this scene's grain: the file's values, or its grains entry for this grain
    material = load_material(material_path).for_fidelity(fidelity)
    if parsed.cohesion is not None:
        material = _with_cohesion_scaling(material, parsed.cohesion.scales_with_gravity, path)

    methods = _methods(parsed, path)
    if precision is not None and not any(m.kind == "gsl" for m in methods):
        raise ConfigError(
            f"{path}: seeds.precision: is the precision of the steady GSL slip difference, "
            "but methods has no gsl test (gsl or scaled_wheels)"
        )
    conditions = _conditions(parsed.conditions)
    # the same omega may be written two ways ("2 pi", 6.283185307): equal within same_omega.
    # Sorted, two such are neighbours: a 300 x 300 grid is checked in n log n, not n^2
    ordered = sorted((c.theta_deg, c.omega) for c in conditions)
    for (theta_a, omega_a), (theta_b, omega_b) in zip(ordered, ordered[1:]):
        if theta_a == theta_b and same_omega(omega_a, omega_b):
            raise ConfigError(
                f"{path}: conditions: the same (omega, theta) is listed twice: "
                f"omega = {_pi_label(omega_b)} rad/s, theta = {theta_b:g} deg"
            )
    if len(set(parsed.seeds)) != len(parsed.seeds):
        raise ConfigError(f"{path}: seeds: a seed is listed twice")

    _check_drives(path, parsed.durations, conditions)
    study_checks.check_output_interval(path, parsed.durations, fidelity)
    target_g = parsed.target.gravity
    wheel = _wheel(parsed.wheel, path)
    cases = []
    for condition in conditions:
        for seed in parsed.seeds:
            target = _target_spec(parsed, wheel, condition, seed, fidelity)
            tests = {m.name: _scaled_test(path, m, target) for m in methods}
            cases.append(Case(condition, seed, target, tests))
    study_checks.check_runs(path, _roles(cases), fidelity, material)
    warnings = study_checks.slope_warnings(path, (c.theta_deg for c in conditions), material, material_path)
    warnings += study_checks.calibration_warnings(path, material, material_path, fidelity)

    if output_dir:
        out, field = Path(output_dir), "--output"
    elif parsed.output:
        out, field = Path(parsed.output), f"{path}: output"
        out = out if out.is_absolute() else path.parent / out
    else:
        out, field = Path("runs") / parsed.name, f"{path}: name"
    study_checks.check_output_dir(out, field)
    return Study(
        parsed.name,
        path,
        material_path,
        material,
        fidelity,
        target_g,
        tuple(methods),
        tuple(cases),
        out,
        raw,
        tuple(warnings),
        precision,
    )


def _refuse_removed(raw: Any, path: Path) -> None:
    """A removed option is named with the reason it went, not called an unknown key."""
    if not isinstance(raw, dict):
        return
    for (section, name), why in REMOVED_FIELDS.items():
        part = raw.get(section)
        if isinstance(part, dict) and name in part:
            raise ConfigError(f"{path}: invalid content\n  {section}.{name}: this option was removed: {why}")


def _seed_form(raw: Any, path: Path) -> tuple[Any, SeedPrecision | None]:
    """The file's ``seeds`` as the list the schema checks, and the precision it asks for.

    Three forms: a list of seeds (as they are), a count N (seeds 1 .. N), or
    ``{precision, max, min}`` (seeds 1 .. min to start with).
    """
    if not isinstance(raw, dict) or "seeds" not in raw:
        return raw, None
    value = raw["seeds"]
    if isinstance(value, dict):
        try:
            section = SeedsPrecisionSection.model_validate(value)
        except pydantic.ValidationError as err:
            raise config_error(err, path, prefix="seeds") from None
        least = section.min if section.min is not None else min(DEFAULT_MIN_SEEDS, section.max)
        if least > section.max:
            raise ConfigError(f"{path}: invalid content\n  seeds.min: {least} is more than seeds.max ({section.max})")
        return {**raw, "seeds": list(range(1, least + 1))}, SeedPrecision(section.precision, least, section.max)
    if isinstance(value, (numbers.RefusedNumber, bool, float)):
        try:
            numbers.count_value(value)
        except numbers.NumberError as err:
            raise ConfigError(f"{path}: invalid content\n  seeds: a count of seeds (seeds 1 .. N): {err}") from None
    if isinstance(value, int) and not isinstance(value, bool):
        if not 1 <= value <= MAX_SEEDS_PER_CONDITION:
            raise ConfigError(
                f"{path}: invalid content\n  seeds: a count of seeds (seeds 1 .. N) must lie in "
                f"1 .. {MAX_SEEDS_PER_CONDITION}, got {value}"
            )
        return {**raw, "seeds": list(range(1, value + 1))}, None
    if not isinstance(value, list):
        raise ConfigError(
            f"{path}: invalid content\n  seeds: give a list of seeds ([1, 2, 3]), a count "
            f"(3: seeds 1 .. 3) or a precision ({{precision: 0.01, max: 12}}), got {_shown(value)}"
        )
    return raw, None


def _shown(value: Any) -> str:
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def _roles(cases: list[Case]):
    for case in cases:
        for role, spec in [("target", case.target), *case.tests.items()]:
            yield role, f"{role} {case.condition.label} s{case.seed}", spec


def _with_cohesion_scaling(material: Material, scales: bool, path: Path) -> Material:
    if not scales and material.cohesion_gravity_exponent is not None:
        raise ConfigError(
            f"{path}: cohesion.scales_with_gravity: false, but the material prescribes "
            "k_c ~ g^n (cohesion.gravity_exponent); drop one of them"
        )
    return replace(material, cohesion_scales_with_gravity=scales)


def _fidelity(section: str | FidelitySection, path: Path):
    """The study's fidelity: a preset, with the fields it changes checked by name and type."""
    from ..model.presets import PRESETS

    name, changes = (section, {}) if isinstance(section, str) else (section.preset, dict(section.model_extra or {}))
    where = "fidelity" if isinstance(section, str) else "fidelity.preset"
    if name not in PRESETS:
        names = ", ".join(PRESETS)
        raise ConfigError(f"{path}: {where}: unknown preset {name!r}; choose one of {names}")
    try:
        return PRESETS[name].with_named_changes(changes)
    except ConfigError as err:
        raise ConfigError(f"{path}: {err}") from None


def _methods(parsed: StudyFile, path: Path) -> list[Method]:
    g = parsed.target.gravity
    methods = []
    section = parsed.methods
    if section.gsl is not None:
        m = section.gsl
        alpha = m.alpha
        if alpha is None:  # an Earth test: its alpha follows from the target's gravity, a factor like any other
            try:
                alpha = gsl.check_factor(
                    "methods.gsl: the test's alpha (9.81 m/s2 over target.gravity)", gsl.EARTH_GRAVITY / g
                )
            except gsl.ScalingError as err:
                raise ConfigError(f"{path}: {err}") from None
        factors = gsl.ScalingFactors(alpha, m.beta, m.gamma)
        methods.append(Method("gsl", factors, "gsl"))
    if section.reduced_weight is not None:
        methods.append(Method("reduced_weight", gsl.ScalingFactors(), "reduced_weight"))
    if section.equal_mass is not None:
        methods.append(Method("equal_mass", gsl.ScalingFactors(), "equal_mass"))
    for i, scaled in enumerate(section.scaled_wheels):
        beta = scaled.beta if scaled.beta is not None else scaled.gamma**2
        name = scaled_wheel_name(scaled.gamma)
        if any(m.name == name for m in methods):
            raise ConfigError(f"{path}: methods.scaled_wheels.{i}.gamma: gamma = {scaled.gamma:g} is listed twice")
        try:
            factors = gsl.ScalingFactors.earth_test(g, beta, scaled.gamma)
        except gsl.ScalingError as err:
            raise ConfigError(f"{path}: methods.scaled_wheels.{i}: {err}") from None
        methods.append(Method(name, factors, "gsl"))
    if not methods:
        raise ConfigError(f"{path}: methods: name at least one of {', '.join(METHODS)}, scaled_wheels")
    return methods


def _conditions(section: ConditionsSection) -> list[Condition]:
    found: list[Condition] = []
    if section.grid is not None:
        found += [Condition(w, th) for w in section.grid.omega for th in section.grid.theta_deg]
    for item in section.cases or []:
        found.append(Condition(item.omega, item.theta_deg))
    return found


def _check_drives(path: Path, durations: DurationsSection, conditions: list[Condition]) -> None:
    """A drive per omega must name every omega of the conditions, and only those."""
    if not isinstance(durations.drive, dict):
        return
    omegas = sorted({c.omega for c in conditions})
    missing = [w for w in omegas if durations.drive_for(w) is None]
    if missing:
        raise ConfigError(
            f"{path}: durations.drive: no drive time for omega = "
            f"{', '.join(_pi_label(w) for w in missing)} rad/s; give one for each omega of the "
            f"conditions ({', '.join(_pi_label(w) for w in omegas)})"
        )
    unused = [w for w in durations.drive if not any(same_omega(w, c) for c in omegas)]
    if unused:
        raise ConfigError(
            f"{path}: durations.drive: omega = {', '.join(_pi_label(w) for w in unused)} rad/s "
            f"is in no condition (a typing error?); the conditions' omegas are "
            f"{', '.join(_pi_label(w) for w in omegas)}"
        )


def _pi_label(omega: float) -> str:
    return f"{omega / math.pi:.6g} pi"


def _wheel(section: WheelSection, path: Path) -> WheelGeometry:
    """The study's wheel; one the mesh cannot make is refused naming its field."""
    try:
        return WheelGeometry(**section.model_dump())
    except ConfigError as err:
        raise ConfigError(f"{path}: wheel.{err}") from None


def _target_spec(parsed: StudyFile, wheel: WheelGeometry, condition: Condition, seed: int, fidelity) -> RunSpec:
    d = parsed.durations
    interval = d.output_interval or fidelity.output_interval
    return RunSpec(
        gravity=parsed.target.gravity,
        theta_deg=condition.theta_deg,
        omega=condition.omega,
        wheel=wheel,
        sink_time=d.sink,
        drive_time=d.drive_for(condition.omega),
        output_interval=interval,
        seed=seed,
        launch_slip=parsed.launch.slip,
    )


#: What any run may be, the tests a method scales included: the study's own bounds
#: on a target (WheelSection, Omega, Seconds), so a scaled value beyond them is refused.
#: By field of the run or of its wheel.
RUN_BOUNDS = {
    "gravity": (0, 1000),
    "mass": (0, 1e5),
    "diameter": (0, 10),
    "width": (0, 10),
    "grouser_height": (0, 1),
    "grouser_thickness": (0, 1),
    "omega": (0, MAX_OMEGA),
    "sink_time": (0, math.inf),
    "drive_time": (0, math.inf),
    "output_interval": (0, math.inf),
}


def _scaled_test(path: Path, method: Method, target: RunSpec) -> RunSpec:
    """The test a method runs for ``target``, every number it scales finite and within :data:`RUN_BOUNDS`."""
    where = f"{path}: methods.{method.name}"
    try:
        wheel, run = _test_changes(method, target)
    except (OverflowError, ZeroDivisionError):
        raise ConfigError(
            f"{where}: the test's condition overflows: its scale factors are too far from 1 for this target"
        ) from None
    except gsl.ScalingError as err:
        raise ConfigError(f"{where}: {err}") from None
    # checked before the test is made, so a number beyond the bounds is named as such
    study_checks.check_run_numbers(
        where,
        {**wheel, **run},
        RUN_BOUNDS,
        about=f"the condition omega = {_pi_label(target.omega)} rad/s, theta = "
        f"{target.theta_deg:g} deg, at g = {target.gravity:.4g} m/s2",
    )
    try:
        return replace(target, wheel=replace(target.wheel, **wheel), **run)
    except ConfigError as err:
        raise ConfigError(f"{where}: the test's wheel: {err}") from None


def _test_changes(method: Method, target: RunSpec) -> tuple[dict[str, float], dict[str, float]]:
    """What the test a method runs for ``target`` changes: of its wheel, and of the rest of the run."""
    if method.kind == "gsl":
        wheel = target.wheel
        test = gsl.predicting_test(
            target.condition,
            method.factors,
            lengths={"grouser_height": wheel.grouser_height, "grouser_thickness": wheel.grouser_thickness},
            times={
                "sink_time": target.sink_time,
                "drive_time": target.drive_time,
                "output_interval": target.output_interval,
            },
        )
        cond = test.condition
        return (
            {"mass": cond.mass, "diameter": cond.diameter, "width": cond.width, **test.lengths},
            {"gravity": cond.gravity, "omega": cond.omega, **test.times},
        )
    alpha = gsl.EARTH_GRAVITY / target.gravity
    if method.kind == "reduced_weight":  # M/alpha under Earth gravity: the same weight
        return {"mass": target.wheel.mass / alpha}, {"gravity": gsl.EARTH_GRAVITY}
    if method.kind == "equal_mass":
        return {}, {"gravity": gsl.EARTH_GRAVITY}
    raise AssertionError(method.name)
