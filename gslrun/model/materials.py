"""Soil parameters, lab targets and where each number came from.

A material file (``studies/materials/*.yaml``) gives every value as
``{value: ..., source: ...}``; the loader keeps the values in a frozen
:class:`Material` and the sources beside them, so reports can say which
numbers were measured and which were assumed.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

import pydantic
import yaml

from ..io import units
from ..io.schema_errors import config_error
from ..io.schema_types import Flag, Text, real, within
from ..io.workspace import atomic_write_text
from ..io.yamlio import load_yaml

ROLLING_MODELS = ("cdt", "epsd2", "none")


# ---- the file's schema -----------------------------------------------------


class _Strict(pydantic.BaseModel):
    model_config = pydantic.ConfigDict(extra="forbid")


class Sourced(_Strict):
    value: real()
    unit: Text | None = None
    source: Text = pydantic.Field(min_length=1)


class _TargetFile(Sourced):
    # the state (density, test) a lab value belongs to: a friction angle
    # means little without it
    state: Text | None = None


class SourcedText(_Strict):
    value: Text
    source: Text = pydantic.Field(min_length=1)


class _PairFile(_Strict):
    restitution: Sourced
    sliding_friction: Sourced
    rolling_friction: Sourced


class SourcedFlag(_Strict):
    value: Flag
    source: Text = pydantic.Field(min_length=1)


class _MeasuredCohesionFile(_Strict):
    """k_c that a shear at another gravity found to make the cohesion the soil's
    kind asks there, on one grain (mean radius, preset E at the reference gravity)."""

    gravity: Sourced
    particle_radius: Sourced
    youngs_modulus: Sourced
    scales_with_gravity: Flag  # the kind of cohesion it makes: true c ~ g, false c fixed
    # true: measured on the grain softened with gravity (a fidelity's
    # stiffness_scales_with_gravity), so it acted at youngs_modulus x g / g_ref
    stiffness_scales_with_gravity: Flag = False
    energy_density: Sourced


class _CohesionFile(_Strict):
    energy_density: Sourced
    wall_energy_density: Sourced | None = None
    scales_with_gravity: Flag = True
    reference_gravity: Sourced
    # k_c ~ g^n prescribed (e.g. 1, the law of gslrun before 2026-12-21);
    # absent: derived from the contact model so that the macroscopic cohesion
    # scales as scales_with_gravity asks (Material.cohesion_at)
    gravity_exponent: Sourced | None = None
    # the Young's modulus (of the fidelity preset) at which energy_density
    # holds; a preset with another E gets k_c scaled by the contact law
    # (Material.youngs_ratio); absent: energy_density holds at every preset's own E
    reference_youngs_modulus: Sourced | None = None
    # true: the soil is poured and settled without cohesion, which is switched
    # on once it lies (mould, shear specimen, wheel bed); see Material.as_poured
    after_pour: SourcedFlag | None = None
    # where the contact-area law does not carry the cohesion to another gravity
    # (a strong bond under a weak load sets its own contact areas), the k_c
    # measured there; it replaces the law at that gravity, grain and kind
    measured_at: list[_MeasuredCohesionFile] = []


class _GrainFile(_Strict):
    """Soil-soil contact values calibrated at one grain other than the file's own:
    a grain (mean radius, preset Young's modulus at the reference gravity) on
    which the file's top-level values do not reproduce the targets."""

    particle_radius: Sourced
    youngs_modulus: Sourced
    sliding_friction: Sourced
    rolling_friction: Sourced
    # told at cohesion.reference_youngs_modulus, as the top-level k_c, so that
    # the contact law carries both alike (a file without it: at the grain's own E)
    cohesion_energy_density: Sourced
    provenance: dict[str, Any] | None = None


class _MaterialFile(_Strict):
    name: Text = pydantic.Field(min_length=1)
    grain_density: Sourced
    poisson_ratio: Sourced
    soil_soil: _PairFile
    soil_wall: _PairFile
    rolling_model: SourcedText
    cohesion: _CohesionFile
    targets: dict[Text, _TargetFile] = {}
    search_bounds: dict[Text, tuple[real(), real()]] = {}
    grains: list[_GrainFile] = []
    provenance: dict[str, Any] | None = None


#: Each number of a material file: its quantity (units.QUANTITIES) and where it may lie, in SI.
_PAIR = {
    "restitution": ("dimensionless", "(0, 1]"),
    "sliding_friction": ("dimensionless", "[0, 2]"),
    "rolling_friction": ("dimensionless", "[0, 1]"),
}
FIELDS: dict[str, tuple[str, str]] = {
    "grain_density": ("density", "[100, 30000]"),
    "poisson_ratio": ("dimensionless", "(0, 0.5)"),
    **{f"{pair}.{name}": spec for pair in ("soil_soil", "soil_wall") for name, spec in _PAIR.items()},
    "cohesion.energy_density": ("energy_density", "[0, 1e7]"),
    "cohesion.wall_energy_density": ("energy_density", "[0, 1e7]"),
    "cohesion.reference_gravity": ("acceleration", "(0, 100]"),
    "cohesion.gravity_exponent": ("dimensionless", "[-3, 3]"),
    "cohesion.reference_youngs_modulus": ("stress", "[1e4, 1e12]"),
}
TARGETS: dict[str, tuple[str, str]] = {
    "min_bulk_density": ("density", "[100, 30000]"),
    "cohesion": ("stress", "[0, 1e6]"),
    "friction_angle": ("angle", "(0, 90)"),
}
#: The numbers of a ``grains:`` entry.
GRAIN_FIELDS: dict[str, tuple[str, str]] = {
    "particle_radius": ("length", "(0, 0.05]"),
    "youngs_modulus": ("stress", "[1e4, 1e12]"),
    "sliding_friction": _PAIR["sliding_friction"],
    "rolling_friction": _PAIR["rolling_friction"],
    "cohesion_energy_density": ("energy_density", "[0, 1e7]"),
}
#: The numbers of a ``cohesion.measured_at`` entry.
MEASURED_COHESION_FIELDS: dict[str, tuple[str, str]] = {
    "gravity": ("acceleration", "(0, 100]"),
    "particle_radius": GRAIN_FIELDS["particle_radius"],
    "youngs_modulus": GRAIN_FIELDS["youngs_modulus"],
    "energy_density": ("energy_density", "[0, 1e7]"),
}
#: calibrate --search's parameters (SI, no units) and where their bounds may lie.
SEARCH_BOUNDS = {"sliding_friction": "[0, 2]", "rolling_friction": "[0, 1]", "cohesion_energy_density": "[0, 1e7]"}


# ---- the values the code uses ------------------------------------------------


@dataclass(frozen=True)
class ContactPair:
    restitution: float
    sliding_friction: float
    rolling_friction: float


@dataclass(frozen=True)
class Target:
    value: float
    unit: str | None
    source: str
    state: str | None = None

    @property
    def assumed(self) -> bool:
        return self.source.strip().lower().startswith("assumed")


def _same_grain(radius_a: float, youngs_a: float, radius_b: float, youngs_b: float) -> bool:
    """One grain: the same mean radius and preset E (to rounding)."""
    return math.isclose(radius_a, radius_b, rel_tol=1e-6) and math.isclose(youngs_a, youngs_b, rel_tol=1e-6)


@dataclass(frozen=True)
class GrainCalibration:
    """Contact values of one grain (a ``grains:`` entry), in SI."""

    particle_radius: float
    youngs_modulus: float
    sliding_friction: float
    rolling_friction: float
    cohesion_energy_density: float  # told at the file's cohesion.reference_youngs_modulus
    sources: dict[str, str] = field(default_factory=dict, compare=False, hash=False)
    provenance: dict[str, Any] | None = field(default=None, compare=False, hash=False)

    def matches(self, particle_radius: float, youngs_modulus: float) -> bool:
        return _same_grain(self.particle_radius, self.youngs_modulus, particle_radius, youngs_modulus)


@dataclass(frozen=True)
class MeasuredCohesion:
    """A ``cohesion.measured_at`` entry in SI: the k_c that makes the soil's
    kind of cohesion (c ~ g, or c fixed) at ``gravity``, on one grain at the E
    it was measured with."""

    gravity: float
    particle_radius: float
    youngs_modulus: float  # the grain's preset E at the reference gravity
    scales_with_gravity: bool
    energy_density: float
    sources: dict[str, str] = field(default_factory=dict, compare=False, hash=False)
    # measured with E ~ g (the fidelity's stiffness_scales_with_gravity): then it
    # acted at youngs_modulus x gravity / g_ref, else at youngs_modulus
    stiffness_scales_with_gravity: bool = False

    def matches_grain(self, particle_radius: float, youngs_modulus: float) -> bool:
        return _same_grain(self.particle_radius, self.youngs_modulus, particle_radius, youngs_modulus)

    def acting_youngs_modulus(self, reference_gravity: float) -> float:
        """The E the grains had in the measurement."""
        if self.stiffness_scales_with_gravity:
            return self.youngs_modulus * self.gravity / reference_gravity
        return self.youngs_modulus


@dataclass(frozen=True)
class Material:
    name: str
    grain_density: float
    poisson_ratio: float
    soil_soil: ContactPair
    soil_wall: ContactPair
    rolling_model: Literal["cdt", "epsd2", "none"]
    cohesion_energy_density: float
    wall_cohesion_energy_density: float = 0.0
    cohesion_scales_with_gravity: bool = True
    reference_gravity: float = 9.81
    cohesion_after_pour: bool = False
    cohesion_gravity_exponent: float | None = None  # None: derived (cohesion_at)
    cohesion_reference_youngs_modulus: float | None = None  # None: k_c holds at every preset's E
    targets: dict[str, Target] = field(default_factory=dict, compare=False, hash=False)
    search_bounds: dict[str, tuple[float, float]] = field(default_factory=dict, compare=False, hash=False)
    sources: dict[str, str] = field(default_factory=dict, compare=False, hash=False)
    # contact values of other grains (for_grain picks the scene's); not physics
    # until picked, so they stay out of every key
    grains: tuple[GrainCalibration, ...] = field(default=(), compare=False, hash=False)
    # cohesion.measured_at, every grain's (not physics); for_grain picks the
    # scene's grain's into cohesion_measured_here, which cohesion_at uses
    cohesion_measurements: tuple[MeasuredCohesion, ...] = field(default=(), compare=False, hash=False)
    cohesion_measured_here: tuple[MeasuredCohesion, ...] = ()
    # the grain (mean radius, preset E) the top-level contact values were calibrated on,
    # from the file's provenance (None: it does not say); not physics
    calibrated_on: tuple[float, float] | None = field(default=None, compare=False, hash=False)

    def for_grain(self, particle_radius: float, youngs_modulus: float) -> Material:
        """The soil on a scene of this grain (mean radius, preset E at the reference gravity).

        A ``grains:`` entry for exactly that grain replaces the soil-soil
        friction, rolling friction and cohesion with its own. Its k_c is told at
        the same reference E as the top-level one (``cohesion.reference_youngs_modulus``),
        so the contact law carries both to a preset's E alike, and a scene run
        with the entry has the key of a file holding those values at top level.
        Any other grain gets the top-level values. Either way the soil keeps the
        ``cohesion.measured_at`` entries of this grain only (cohesion_measured_here).
        """
        here = tuple(m for m in self.cohesion_measurements if m.matches_grain(particle_radius, youngs_modulus))
        entry = self.calibrated_grain(particle_radius, youngs_modulus)
        if entry is None:
            return (
                self if here == self.cohesion_measured_here else dataclasses.replace(self, cohesion_measured_here=here)
            )
        # the entry's field names, as the file's top-level fields
        named = {
            "sliding_friction": "soil_soil.sliding_friction",
            "rolling_friction": "soil_soil.rolling_friction",
            "cohesion_energy_density": "cohesion.energy_density",
        }
        sources = {**self.sources, **{named[k]: v for k, v in entry.sources.items() if k in named}}
        picked = self.with_contact(
            sliding_friction=entry.sliding_friction,
            rolling_friction=entry.rolling_friction,
            cohesion_energy_density=entry.cohesion_energy_density,
        )
        # the picked values are this grain's own: they were calibrated on it
        calibrated_on = (entry.particle_radius, entry.youngs_modulus)
        return dataclasses.replace(
            picked, sources=sources, grains=(), cohesion_measured_here=here, calibrated_on=calibrated_on
        )

    def for_fidelity(self, fidelity) -> Material:
        """:meth:`for_grain` of a fidelity preset's grain: its mean radius and its E at the reference gravity."""
        return self.for_grain(fidelity.particle_radius, fidelity.youngs_modulus_at(self.reference_gravity))

    def calibrated_grain(self, particle_radius: float, youngs_modulus: float) -> GrainCalibration | None:
        """The ``grains:`` entry of that grain, if the file has one."""
        return next((g for g in self.grains if g.matches(particle_radius, youngs_modulus)), None)

    def calibration_points(self) -> list[tuple[float, float]]:
        """The grains (mean radius, preset E) whose contact values were calibrated:
        the top level's (if the file's provenance names it) and each ``grains:`` entry's."""
        top = [self.calibrated_on] if self.calibrated_on else []
        return top + [(g.particle_radius, g.youngs_modulus) for g in self.grains]

    def calibrated_for(self, particle_radius: float, youngs_modulus: float) -> bool | None:
        """Whether this file's values were calibrated on that grain; None when no ``grains:``
        entry is that grain and the file does not say where its top-level values were."""
        if self.calibrated_grain(particle_radius, youngs_modulus) is not None:
            return True
        if self.calibrated_on is None:
            return None
        return _same_grain(*self.calibrated_on, particle_radius, youngs_modulus)

    def cohesion_at(self, gravity: float, youngs_ratio: float = 1.0) -> float:
        """SJKR cohesion energy density k_c (J/m3) to use under ``gravity``.

        ``youngs_ratio`` is the E of the run over the E at which k_c holds
        (:meth:`youngs_ratio`: 1 at the calibration's own preset and gravity,
        unless the preset scales E with g). SJKR pulls a
        contact together with k_c times its contact area, and a Hertz contact's
        area grows with its load like (F / E)^(2/3); loads follow g. So k_c ~ g
        (the paper's adhesion f_adh m g, Eq. A.4, is a force ~ g) would make
        the bond-to-weight ratio shrink like g^(2/3) at fixed E: the lunar soil
        keeps only 0.30 of the Earth soil's relative cohesion (measured 0.31,
        docs/results/soil-calibration.md, "At another gravity"). Instead k_c is
        set so that the MACROSCOPIC cohesion c goes like g (similar soil, the
        GSL's premise) or stays fixed (``scales_with_gravity: false``):
        k_c(g) = k_c,ref (c(g) / c_ref) / A(g), A(g) = ((g / g_ref) / youngs_ratio)^(2/3).
        The same area argument carries k_c to a preset of another E: a load
        sigma d^2 makes a contact area d^2 (sigma / E)^(2/3), so c ~ k_c E^(-2/3)
        at any grain size, and k_c ~ E^(2/3) keeps c.
        A prescribed ``gravity_exponent`` n gives k_c ~ g^n instead, and a
        ``measured_at`` entry of the scene's grain (picked by :meth:`for_grain`)
        gives its own k_c at its gravity, E and kind of cohesion.
        """
        return self.cohesion_energy_density * self._energy_density_ratio(gravity, youngs_ratio)

    def youngs_ratio(self, youngs_modulus: float, preset_reference_youngs_modulus: float) -> float:
        """A run's E over the E at which k_c holds (what :meth:`cohesion_at` takes).

        That E is ``cohesion.reference_youngs_modulus`` when the file gives it
        (the calibration preset's), else the run's preset's own E at the
        reference gravity, ``preset_reference_youngs_modulus``.
        """
        reference = self.cohesion_reference_youngs_modulus or preset_reference_youngs_modulus
        return youngs_modulus / reference

    def wall_cohesion_at(self, gravity: float, youngs_ratio: float = 1.0) -> float:
        return self.wall_cohesion_energy_density * self._energy_density_ratio(gravity, youngs_ratio)

    def macroscopic_cohesion_ratio(self, gravity: float, youngs_ratio: float = 1.0) -> float:
        """c(g) / c(g_ref) of the soil this material makes: measured where a
        ``measured_at`` entry holds, else by the contact-area argument above."""
        if self.measured_cohesion(gravity, youngs_ratio) is not None:
            return gravity / self.reference_gravity if self.cohesion_scales_with_gravity else 1.0
        return self._energy_density_ratio(gravity, youngs_ratio) * _contact_area_ratio(
            gravity / self.reference_gravity, youngs_ratio
        )

    def measured_cohesion(self, gravity: float, youngs_ratio: float = 1.0) -> MeasuredCohesion | None:
        """The ``measured_at`` entry that sets k_c under ``gravity`` on this scene's grain, if any:
        the same gravity, the soil's kind of cohesion, and the E it was measured at
        (the preset's, or the preset's softened with gravity)."""
        for m in self.cohesion_measured_here:
            # the run's E: youngs_ratio times the E at which k_c holds (the grain's own, unless the file names one)
            run_e = youngs_ratio * (self.cohesion_reference_youngs_modulus or m.youngs_modulus)
            if (
                math.isclose(m.gravity, gravity, rel_tol=1e-6)
                and m.scales_with_gravity == self.cohesion_scales_with_gravity
                and math.isclose(run_e, m.acting_youngs_modulus(self.reference_gravity), rel_tol=1e-6)
            ):
                return m
        return None

    def _energy_density_ratio(self, gravity: float, youngs_ratio: float) -> float:
        g_ratio = gravity / self.reference_gravity
        if self.cohesion_gravity_exponent is not None:
            return g_ratio**self.cohesion_gravity_exponent
        measured = self.measured_cohesion(gravity, youngs_ratio)
        if measured is not None and self.cohesion_energy_density > 0:  # the wall's k_c follows by the same factor
            return measured.energy_density / self.cohesion_energy_density
        wanted = g_ratio if self.cohesion_scales_with_gravity else 1.0
        return wanted / _contact_area_ratio(g_ratio, youngs_ratio)

    def physics(self) -> dict[str, Any]:
        """The values that determine a simulation (for hashing), no sources."""
        data = dataclasses.asdict(self)
        for key in ("targets", "search_bounds", "sources", "name", "grains", "cohesion_measurements", "calibrated_on"):
            data.pop(key)
        if not self.cohesion_measured_here:
            data.pop("cohesion_measured_here")  # absent before the option: cases keep their keys
        for entry in data.get("cohesion_measured_here", ()):
            if not entry["stiffness_scales_with_gravity"]:
                entry.pop("stiffness_scales_with_gravity")  # absent before the option: cases keep their keys
        if not self.cohesion_after_pour:
            data.pop("cohesion_after_pour")  # absent before the option: old cases keep their keys
        if self.cohesion_gravity_exponent is None:
            data.pop("cohesion_gravity_exponent")  # the derived law: Earth cases keep their keys
        if self.cohesion_reference_youngs_modulus is None:
            data.pop("cohesion_reference_youngs_modulus")  # absent before the option: cases keep their keys
        return data

    _COHESION_FIELDS = (
        "cohesion_energy_density",
        "wall_cohesion_energy_density",
        "cohesion_scales_with_gravity",
        "reference_gravity",
        "cohesion_gravity_exponent",
        "cohesion_reference_youngs_modulus",
        "cohesion_measured_here",
    )

    def physics_besides_cohesion(self) -> dict[str, Any]:
        """:meth:`physics` without the cohesion fields: what runs at every gravity share."""
        data = self.physics()
        for key in self._COHESION_FIELDS:
            data.pop(key, None)
        return data

    def cohesion_acting_at(self, gravity: float, youngs_ratio: float = 1.0) -> dict[str, float]:
        """The cohesion as it acts under ``gravity``: what a run there depends on.

        A soil whose cohesion scales with g and one whose cohesion is fixed are
        the same soil at the reference gravity, so their Earth runs share a key.
        """
        return {
            "cohesion_energy_density_at_g": self.cohesion_at(gravity, youngs_ratio),
            "wall_cohesion_energy_density_at_g": self.wall_cohesion_at(gravity, youngs_ratio),
        }

    def as_poured(self) -> Material:
        """The soil as it is poured and settled: without cohesion if it acts only after the pour.

        Decks that pour (the mould, the shear fill, the wheel bed) take this;
        the decks that load the settled soil take the material itself.
        """
        if not self.cohesion_after_pour:
            return self
        # no cohesion: how it would scale no longer matters, so every variant pours one bed
        return dataclasses.replace(
            self,
            cohesion_energy_density=0.0,
            wall_cohesion_energy_density=0.0,
            cohesion_after_pour=False,
            cohesion_scales_with_gravity=True,
            reference_gravity=9.81,
            cohesion_gravity_exponent=None,
            cohesion_reference_youngs_modulus=None,
            cohesion_measured_here=(),
        )

    def with_contact(
        self,
        *,
        sliding_friction: float | None = None,
        rolling_friction: float | None = None,
        cohesion_energy_density: float | None = None,
    ) -> Material:
        """A copy with soil-soil contact parameters changed (for calibration)."""
        pair = self.soil_soil
        if sliding_friction is not None:
            pair = dataclasses.replace(pair, sliding_friction=sliding_friction)
        if rolling_friction is not None:
            pair = dataclasses.replace(pair, rolling_friction=rolling_friction)
        changes: dict[str, Any] = {"soil_soil": pair}
        if cohesion_energy_density is not None:
            changes["cohesion_energy_density"] = cohesion_energy_density
        return dataclasses.replace(self, **changes)


def _contact_area_ratio(g_ratio: float, youngs_ratio: float) -> float:
    """A Hertz contact's area under a load ~ g, relative to the reference: (g / E)^(2/3)."""
    return (g_ratio / youngs_ratio) ** (2.0 / 3.0)


def _si_values(m: _MaterialFile, path: Path) -> tuple[dict[str, float], dict[str, Target]]:
    """Every number of the file in SI units, checked for its unit and range.

    Raises one ConfigError listing every problem, each naming its field.
    """
    from ..errors import ConfigError

    problems: list[str] = []

    def si(field: str, item: Sourced, quantity: str, interval: str) -> float:
        try:
            value, _ = units.to_si(item.value, item.unit, quantity)
        except ValueError as err:
            problems.append(f"{field}.unit: {err}")
            return item.value
        if not within(value, interval):
            shown = f"{item.value:g} {item.unit}" if item.unit else f"{item.value:g}"
            problems.append(f"{field}.value: must lie in {interval} {units.QUANTITIES[quantity][0]}, got {shown}")
        return value

    values = {}
    for name, (quantity, interval) in FIELDS.items():
        item = m
        for part in name.split("."):
            item = getattr(item, part)
        if item is not None:
            values[name] = si(name, item, quantity, interval)
    targets = {}
    for key, item in m.targets.items():
        if key not in TARGETS:
            problems.append(f"targets.{key}: unknown target; the calibration matches {', '.join(TARGETS)}")
            continue
        quantity, interval = TARGETS[key]
        targets[key] = Target(
            si(f"targets.{key}", item, quantity, interval), units.QUANTITIES[quantity][0], item.source, item.state
        )
    bulk, grain = targets.get("min_bulk_density"), values.get("grain_density")
    if bulk is not None and grain is not None and bulk.value >= grain:
        problems.append(
            f"targets.min_bulk_density.value: must be below grain_density ({bulk.value:g} >= {grain:g} kg/m3)"
        )
    if m.rolling_model.value not in ROLLING_MODELS:
        problems.append(
            f"rolling_model.value: must be one of {', '.join(ROLLING_MODELS)}, got {m.rolling_model.value!r}"
        )
    for key, (low, high) in m.search_bounds.items():
        if key not in SEARCH_BOUNDS:
            problems.append(f"search_bounds.{key}: unknown parameter; choose from {', '.join(SEARCH_BOUNDS)}")
        elif not (within(low, SEARCH_BOUNDS[key]) and within(high, SEARCH_BOUNDS[key])):
            problems.append(
                f"search_bounds.{key}: both bounds must lie in {SEARCH_BOUNDS[key]}, got [{low:g}, {high:g}]"
            )
        elif not low <= high:
            problems.append(f"search_bounds.{key}: lower bound above upper bound")
    seen: list[tuple[float, float]] = []
    for i, entry in enumerate(m.grains):
        for name, (quantity, interval) in GRAIN_FIELDS.items():
            values[f"grains[{i}].{name}"] = si(f"grains[{i}].{name}", getattr(entry, name), quantity, interval)
        grain = (values[f"grains[{i}].particle_radius"], values[f"grains[{i}].youngs_modulus"])
        if any(_same_grain(*grain, r, e) for r, e in seen):
            problems.append(
                f"grains[{i}]: a second entry for the grain of radius {grain[0]:g} m "
                f"and E {grain[1]:g} Pa; give each grain once"
            )
        seen.append(grain)
    points: list[tuple[float, float, float, bool]] = []
    for i, entry in enumerate(m.cohesion.measured_at):
        where = f"cohesion.measured_at[{i}]"
        for name, (quantity, interval) in MEASURED_COHESION_FIELDS.items():
            values[f"{where}.{name}"] = si(f"{where}.{name}", getattr(entry, name), quantity, interval)
        point = (
            values[f"{where}.gravity"],
            values[f"{where}.particle_radius"],
            values[f"{where}.youngs_modulus"],
            (entry.scales_with_gravity, entry.stiffness_scales_with_gravity),
        )
        reference = values.get("cohesion.reference_gravity")
        if reference is not None and math.isclose(point[0], reference, rel_tol=1e-6):
            problems.append(
                f"{where}.gravity: the reference gravity, where cohesion.energy_density holds; give another gravity"
            )
        if any(
            math.isclose(point[0], q[0], rel_tol=1e-6) and _same_grain(*point[1:3], *q[1:3]) and point[3] == q[3]
            for q in points
        ):
            problems.append(
                f"{where}: a second entry for this gravity, grain, kind of cohesion and of stiffness; give each once"
            )
        points.append(point)
    if m.cohesion.measured_at and m.cohesion.gravity_exponent is not None:
        problems.append(
            "cohesion.measured_at: a prescribed cohesion.gravity_exponent sets k_c at every gravity; drop one of them"
        )
    if m.cohesion.measured_at and values.get("cohesion.energy_density", 1.0) <= 0:
        problems.append("cohesion.measured_at: the soil has no cohesion (cohesion.energy_density 0) to carry")
    if problems:
        raise ConfigError(f"{path}: invalid values\n" + "\n".join("  " + p for p in problems))
    return values, targets


def _calibrated_on(provenance: dict[str, Any] | None) -> tuple[float, float] | None:
    """(mean grain radius, E) of a search's provenance record, if it names both as numbers."""
    prov = provenance or {}
    radius, youngs = prov.get("grain_radius_m"), prov.get("youngs_modulus_pa")
    numbers = all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in (radius, youngs))
    return (float(radius), float(youngs)) if numbers else None  # type: ignore[arg-type]


def load_material(path: Path) -> Material:
    """Read and validate a material file; a bad one raises ConfigError naming the field."""
    path = Path(path)
    raw = load_yaml(path)
    try:
        parsed = _MaterialFile.model_validate(raw)
    except pydantic.ValidationError as err:
        raise config_error(err, path) from None
    values, targets = _si_values(parsed, path)

    sources: dict[str, str] = {}

    def take(name: str, item: Sourced | SourcedText):
        sources[name] = item.source
        return values.get(name, item.value)

    def pair(prefix: str, p: _PairFile) -> ContactPair:
        return ContactPair(
            restitution=take(f"{prefix}.restitution", p.restitution),
            sliding_friction=take(f"{prefix}.sliding_friction", p.sliding_friction),
            rolling_friction=take(f"{prefix}.rolling_friction", p.rolling_friction),
        )

    wall = parsed.cohesion.wall_energy_density
    after_pour = parsed.cohesion.after_pour
    exponent = parsed.cohesion.gravity_exponent
    youngs = parsed.cohesion.reference_youngs_modulus
    from ..errors import ConfigError

    if exponent is not None and not parsed.cohesion.scales_with_gravity:
        raise ConfigError(
            f"{path}: cohesion.gravity_exponent: a prescribed k_c ~ g^n scales with gravity; "
            "drop it, or set cohesion.scales_with_gravity: true"
        )
    if after_pour:
        sources["cohesion.after_pour"] = after_pour.source
    return Material(
        name=parsed.name,
        grain_density=take("grain_density", parsed.grain_density),
        poisson_ratio=take("poisson_ratio", parsed.poisson_ratio),
        soil_soil=pair("soil_soil", parsed.soil_soil),
        soil_wall=pair("soil_wall", parsed.soil_wall),
        rolling_model=take("rolling_model", parsed.rolling_model),  # type: ignore[arg-type]
        cohesion_energy_density=take("cohesion.energy_density", parsed.cohesion.energy_density),
        wall_cohesion_energy_density=take("cohesion.wall_energy_density", wall) if wall else 0.0,
        cohesion_scales_with_gravity=parsed.cohesion.scales_with_gravity,
        reference_gravity=take("cohesion.reference_gravity", parsed.cohesion.reference_gravity),
        cohesion_after_pour=after_pour.value if after_pour else False,
        cohesion_gravity_exponent=(take("cohesion.gravity_exponent", exponent) if exponent is not None else None),
        cohesion_reference_youngs_modulus=(
            take("cohesion.reference_youngs_modulus", youngs) if youngs is not None else None
        ),
        targets=targets,
        calibrated_on=_calibrated_on(parsed.provenance),
        search_bounds={k: (float(a), float(b)) for k, (a, b) in parsed.search_bounds.items()},
        sources=sources,
        grains=tuple(
            GrainCalibration(
                **{name: values[f"grains[{i}].{name}"] for name in GRAIN_FIELDS},
                sources={name: getattr(entry, name).source for name in GRAIN_FIELDS},
                provenance=entry.provenance,
            )
            for i, entry in enumerate(parsed.grains)
        ),
        cohesion_measurements=tuple(
            MeasuredCohesion(
                **{name: values[f"cohesion.measured_at[{i}].{name}"] for name in MEASURED_COHESION_FIELDS},
                scales_with_gravity=entry.scales_with_gravity,
                stiffness_scales_with_gravity=entry.stiffness_scales_with_gravity,
                sources={name: getattr(entry, name).source for name in MEASURED_COHESION_FIELDS},
            )
            for i, entry in enumerate(parsed.cohesion.measured_at)
        ),
    )


def material_to_dict(m: Material, provenance: dict[str, Any] | None = None) -> dict[str, Any]:
    """The file form of ``m`` (inverse of :func:`load_material`)."""
    src = m.sources

    def s(name: str, value: Any, unit: str | None = None) -> dict[str, Any]:
        item: dict[str, Any] = {"value": value}
        if unit:
            item["unit"] = unit
        item["source"] = src.get(name, "assumed")
        return item

    def pair(prefix: str, p: ContactPair) -> dict[str, Any]:
        return {
            "restitution": s(f"{prefix}.restitution", p.restitution),
            "sliding_friction": s(f"{prefix}.sliding_friction", p.sliding_friction),
            "rolling_friction": s(f"{prefix}.rolling_friction", p.rolling_friction),
        }

    data: dict[str, Any] = {
        "name": m.name,
        "grain_density": s("grain_density", m.grain_density, "kg/m3"),
        "poisson_ratio": s("poisson_ratio", m.poisson_ratio),
        "soil_soil": pair("soil_soil", m.soil_soil),
        "soil_wall": pair("soil_wall", m.soil_wall),
        "rolling_model": s("rolling_model", m.rolling_model),
        "cohesion": {
            "energy_density": s("cohesion.energy_density", m.cohesion_energy_density, "J/m3"),
            "wall_energy_density": s("cohesion.wall_energy_density", m.wall_cohesion_energy_density, "J/m3"),
            "scales_with_gravity": m.cohesion_scales_with_gravity,
            "reference_gravity": s("cohesion.reference_gravity", m.reference_gravity, "m/s2"),
            **({"after_pour": s("cohesion.after_pour", True)} if m.cohesion_after_pour else {}),
            **(
                {"gravity_exponent": s("cohesion.gravity_exponent", m.cohesion_gravity_exponent)}
                if m.cohesion_gravity_exponent is not None
                else {}
            ),
            **(
                {
                    "reference_youngs_modulus": s(
                        "cohesion.reference_youngs_modulus", m.cohesion_reference_youngs_modulus, "Pa"
                    )
                }
                if m.cohesion_reference_youngs_modulus is not None
                else {}
            ),
            **(
                {"measured_at": [measured_cohesion_to_dict(c) for c in m.cohesion_measurements]}
                if m.cohesion_measurements
                else {}
            ),
        },
        "targets": {
            k: {
                "value": t.value,
                **({"unit": t.unit} if t.unit else {}),
                **({"state": t.state} if t.state else {}),
                "source": t.source,
            }
            for k, t in m.targets.items()
        },
        "search_bounds": {k: list(v) for k, v in m.search_bounds.items()},
    }
    if m.grains:
        data["grains"] = [grain_to_dict(g) for g in m.grains]
    if provenance:
        data["provenance"] = provenance
    return data


def grain_to_dict(g: GrainCalibration) -> dict[str, Any]:
    """The file form of one ``grains:`` entry (SI units)."""
    unit = {"particle_radius": "m", "youngs_modulus": "Pa", "cohesion_energy_density": "J/m3"}
    data: dict[str, Any] = {
        name: {
            "value": getattr(g, name),
            **({"unit": unit[name]} if name in unit else {}),
            "source": g.sources.get(name, "assumed"),
        }
        for name in GRAIN_FIELDS
    }
    if g.provenance:
        data["provenance"] = g.provenance
    return data


def measured_cohesion_to_dict(c: MeasuredCohesion) -> dict[str, Any]:
    """The file form of one ``cohesion.measured_at`` entry (SI units)."""
    unit = {"gravity": "m/s2", "particle_radius": "m", "youngs_modulus": "Pa", "energy_density": "J/m3"}
    data: dict[str, Any] = {
        name: {"value": getattr(c, name), "unit": unit[name], "source": c.sources.get(name, "assumed")}
        for name in MEASURED_COHESION_FIELDS
    }
    data["scales_with_gravity"] = c.scales_with_gravity
    if c.stiffness_scales_with_gravity:
        data["stiffness_scales_with_gravity"] = True
    return data


def dump_material(m: Material, path: Path, provenance: dict[str, Any] | None = None) -> None:
    """Write ``m`` as a material file; refuses to overwrite an existing file."""
    from ..errors import ConfigError

    path = Path(path)
    if path.exists():
        raise ConfigError(f"{path}: exists already; a material file is never overwritten")
    text = yaml.dump(material_to_dict(m, provenance), Dumper=_PlainDumper, sort_keys=False, allow_unicode=True)
    atomic_write_text(path, text)


class _PlainDumper(yaml.SafeDumper):
    """Writes a value met twice in full: a material file is read by people, not only parsers."""

    def ignore_aliases(self, data: Any) -> bool:
        return True
