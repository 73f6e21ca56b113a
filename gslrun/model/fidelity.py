"""Fidelity presets: how fine (and how expensive) a wheel scene is.

A preset fixes the DEM grain (its mean RADIUS, ``particle_radius``; the
diameter is twice that, and docs and tables state grains as diameters, as
the paper does; a small polydispersity), the softened
Young's modulus, the time step as a fraction of the Rayleigh time, the bed's
cross-section relative to the wheel, the margins that size the bed length
from the travel a run can reach, and the default output interval.

The Rayleigh time is computed here, printed in the decks and checked by
LIGGGHTS' ``fix check/timestep/gran`` (its ``f_ts[1]`` must equal
:meth:`Fidelity.rayleigh_fraction`).

Coarse graining is by hand: the grain is far larger than FJS-1's (about
0.23 mm in diameter: the paper's 3.5 mm parcel is its mean grain scaled up
15 times, see gslrun/model/paper_scene.py); hertz + history is self-similar under that scaling, cohesion and
rolling resistance are not exactly, so a material should be calibrated at
the preset's grain size (see ``gslrun calibrate``).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, fields, replace

from ..errors import ConfigError
from ..io import numbers
from ..io.schema_types import within

__all__ = ["Fidelity", "rayleigh_time", "BedDims"]


def rayleigh_time(radius: float, density: float, youngs_modulus: float, poisson_ratio: float) -> float:
    """t_R = pi r sqrt(rho/G) / (0.1631 nu + 0.8766), G = E / (2 (1 + nu))."""
    shear = youngs_modulus / (2.0 * (1.0 + poisson_ratio))
    return math.pi * radius * math.sqrt(density / shear) / (0.1631 * poisson_ratio + 0.8766)


@dataclass(frozen=True)
class BedDims:
    """Soil bed inside its walls: x in [0, length], y in [-width/2, width/2], z in [0, depth]."""

    length: float
    width: float
    depth: float

    def to_dict(self) -> dict:
        return asdict(self)


@dataclass(frozen=True)
class Fidelity:
    name: str
    particle_radius: float  # mean grain RADIUS [m]; the grain's diameter is twice this
    polydispersity: float  # radii r(1-p), r, r(1+p) in volume shares 1:2:1
    youngs_modulus: float  # [Pa], softened
    rayleigh_fraction: float  # dt / t_Rayleigh (smallest grain)
    bed_width_factor: float  # bed width / wheel width B
    bed_depth_factor: float  # bed depth / wheel diameter D
    output_interval: float  # default output interval [s of the target run]
    travel_margin: float = 0.25  # extra travel allowed beyond rim speed * drive time
    end_margin_factor: float = 0.5  # clear soil kept before start / after stop, in D
    max_bed_length: float = 2.4  # the paper's box length [m]
    min_bed_length_factor: float = 3.0  # in D
    length_quantum: float = 0.05  # bed lengths are rounded up to this [m]: more cache hits
    skin_factor: float = 0.4  # neighbour skin / mean radius
    settle_time: float = 0.4  # settling time at 9.81 m/s2 [s]; scaled by sqrt(9.81/g)
    settle_ke_per_grain: float = 1e-5  # settled when KE per grain < this * m g r
    # True: the settle ends at the first chunk after the pour (the second chunk at the
    # earliest) whose KE per grain is below the threshold; settle_time then only sets
    # the cap (3 settle_time). False: the bed settles for at least settle_time. Beds
    # meet the threshold about 20 % of their steps before settle_time
    # (docs/results/speed-and-cost.md, "Where a bed's steps go"); on a 7-seed check its
    # steady means stayed within their noise, but all moved one way at +10 deg: off.
    settle_until_quiet: bool = False
    # Tiled beds: a block this long [m], periodic along x, is poured and settled by the
    # bed's own rule, copied end to end to the bed's length (a whole number of blocks)
    # and settled briefly between the end walls (gslrun/run/tiled_bed.py). None pours
    # the whole bed. Assumed, not yet shown to leave the steady means within their noise
    # (docs/results/speed-and-cost.md, "Tiled beds").
    bed_block_length: float | None = None
    # insert/pack volume fraction (0.45 is not reached: LIGGGHTS inserts large grains first and drops the small ones)
    fill_fraction: float = 0.30
    # Softened grains are not scaled by the GSL: E/(rho g d) differs by alpha
    # between a target and its test.  With this switch on, E is taken at
    # stiffness_reference_gravity and scaled with g, so relative overlaps (and
    # dt in units of sqrt(D/g)) match between gravities.  Off by default: the
    # paper ran one material under both gravities.  See docs/results/grain-stiffness.md.
    stiffness_scales_with_gravity: bool = False
    stiffness_reference_gravity: float = 9.81
    fill_height_ratio: float = 1.56  # fill region height / bed depth (measured: settles to ~depth)
    # Frozen far field: grains further than this many wheel diameters beyond
    # the wheel's rim (along x) are not integrated and their mutual contacts
    # are not computed; the window follows the wheel between deck chunks.
    # None integrates the whole bed.  See docs/results/speed-and-cost.md for its cost.
    freeze_beyond: float | None = None
    # Parked far field: frozen soil more than a thin shell away from the window
    # is taken out of the scene (ahead: written to slab files, read back when
    # the window reaches it; behind: deleted), so that the solver's cost follows
    # the active soil. False keeps every frozen grain resident (the layout
    # before 2026-12-15, kept for the benchmark). Only with freeze_beyond.
    park_far_field: bool = True
    # The sink-in ends when the wheel has settled (docs/reference/wheel-scene.md, "Phases"):
    # over a check of sink_check_time sqrt(D/g), the axle's mean vertical speed
    # is below sink_settle_speed sqrt(g D) and the mean normal contact force
    # (over this check and the one before) is within sink_settle_force M g of
    # M g cos(theta), for sink_settle_checks checks in a row; the study's sink
    # time is the cap. All four are in units
    # that the GSL maps onto each other, so a target and its test settle by the
    # same dimensionless criterion. None: a fixed sink-in of the whole sink time.
    # Assumed values, chosen on tiny runs (docs/results/steady-state.md, "The sink-in").
    sink_settle_speed: float | None = 0.01
    sink_settle_force: float = 0.05
    sink_check_time: float = 0.25
    sink_settle_checks: float = 2

    def __post_init__(self) -> None:
        problems = field_problems(asdict(self))
        if problems:
            field, message = problems[0]
            raise ConfigError(f"fidelity {self.name}: {field} {message}")

    # ---- grains and time step -------------------------------------------
    @property
    def radii(self) -> tuple[float, float, float]:
        r, p = self.particle_radius, self.polydispersity
        return (r * (1 - p), r, r * (1 + p))

    @property
    def radius_weights(self) -> tuple[float, float, float]:
        return (0.25, 0.5, 0.25)

    @property
    def min_radius(self) -> float:
        return min(self.radii)

    @property
    def max_radius(self) -> float:
        return max(self.radii)

    @property
    def skin(self) -> float:
        return self.skin_factor * self.particle_radius

    def youngs_modulus_at(self, gravity: float | None = None) -> float:
        """Young's modulus used under ``gravity`` (the preset's own unless scaled)."""
        if gravity is None or not self.stiffness_scales_with_gravity:
            return self.youngs_modulus
        return self.youngs_modulus * gravity / self.stiffness_reference_gravity

    def youngs_ratio(self, gravity: float, material) -> float:
        """E under ``gravity`` over the E at which ``material``'s cohesion holds
        (what its cohesion scaling needs, Material.youngs_ratio)."""
        return material.youngs_ratio(
            self.youngs_modulus_at(gravity), self.youngs_modulus_at(material.reference_gravity)
        )

    def rayleigh_time(self, grain_density: float, poisson_ratio: float, gravity: float | None = None) -> float:
        return rayleigh_time(self.min_radius, grain_density, self.youngs_modulus_at(gravity), poisson_ratio)

    def timestep(self, grain_density: float, poisson_ratio: float, gravity: float | None = None) -> float:
        return self.rayleigh_fraction * self.rayleigh_time(grain_density, poisson_ratio, gravity)

    # ---- bed ---------------------------------------------------------------
    def bed_cross_section(self, wheel) -> tuple[float, float]:
        """(width, depth) of the bed for ``wheel`` (a WheelGeometry)."""
        width = max(self.bed_width_factor * wheel.width, wheel.width + 8 * self.particle_radius)
        depth = max(self.bed_depth_factor * wheel.diameter, 6 * self.particle_radius)
        return width, depth

    def start_x(self, wheel) -> float:
        """Axle x at placement: one outer radius plus the end margin from the wall."""
        return wheel.outer_radius + self.end_margin_factor * wheel.diameter

    def bed_length(self, wheel, omega: float, drive_time: float) -> float:
        """Length that holds the travel a run can reach, rounded up and capped.

        travel = rim speed * drive time * (1 + margin) covers any slip >= -margin;
        a run that gets further stops early when it nears the far end.
        """
        travel = abs(omega) * wheel.radius * drive_time * (1.0 + self.travel_margin)
        need = 2 * self.start_x(wheel) + travel
        need = max(need, self.min_bed_length_factor * wheel.diameter)
        q = self.length_quantum
        need = math.ceil(need / q - 1e-9) * q
        return min(need, self.max_bed_length)

    def bed_dims(self, wheel, omega: float, drive_time: float, bed_length: float | None = None) -> BedDims:
        width, depth = self.bed_cross_section(wheel)
        length = bed_length if bed_length is not None else self.bed_length(wheel, omega, drive_time)
        if length < 2 * self.start_x(wheel) + wheel.diameter * 0.5:
            raise ConfigError(
                f"bed length {length:.3f} m is too short for a wheel of D={wheel.diameter} m "
                f"(needs at least {2 * self.start_x(wheel) + 0.5 * wheel.diameter:.3f} m)"
            )
        return BedDims(length=round(length, 9), width=round(width, 9), depth=round(depth, 9))

    def to_dict(self) -> dict:
        """The preset's values, as every key holds them; a field added after runs were keyed
        is left out at its default (:data:`KEYED_ONLY_WHEN_SET`), so those runs keep their keys."""
        values = asdict(self)
        for name, default in KEYED_ONLY_WHEN_SET.items():
            if values[name] == default:
                del values[name]
        return values

    def settling_dict(self) -> dict:
        """The fields a bed's settling can depend on (drive-only knobs left out, so they reuse beds)."""
        return {k: v for k, v in self.to_dict().items() if k not in DRIVE_ONLY_FIELDS}

    def with_changes(self, **changes) -> Fidelity:
        return replace(self, **changes)

    def with_named_changes(self, changes: dict, where: str = "fidelity") -> Fidelity:
        """``with_changes`` for values read from a file or the command line.

        Each name must be a field and each value fit its annotation ("float",
        "bool" or "float | None"); errors name ``where.field``.
        """
        types = {f.name: str(f.type) for f in fields(self) if f.name != "name"}
        checked = {}
        for key, value in changes.items():
            if key not in types:
                raise ConfigError(f"{where}.{key}: not a fidelity field; choose from {', '.join(sorted(types))}")
            checked[key] = _field_value(f"{where}.{key}", value, types[key])
        problems = field_problems({**asdict(self), **checked})
        if problems:
            field, message = problems[0]
            raise ConfigError(f"{where}.{field}: {message}")
        return replace(self, **checked)


#: Where each number of a preset may lie. Wide on purpose (the benchmark tries
#: odd scenes), but every value outside would break a deck or a formula.
RANGES: dict[str, str] = {
    "particle_radius": "(0, 0.05]",  # m
    "polydispersity": "[0, 0.5)",
    "youngs_modulus": "(0, 1e12]",  # Pa
    # Above ~0.3 t_R runs lose accuracy and soon blow up; values up to 5
    # are accepted so that the stability benchmark can show where.
    "rayleigh_fraction": "(0, 5]",
    "bed_width_factor": "(0, 20]",
    "bed_depth_factor": "(0, 10]",
    "output_interval": "(0, 10]",  # s
    "travel_margin": "[0, 10]",
    "end_margin_factor": "[0, 10]",
    "max_bed_length": "(0, 20]",  # m
    "min_bed_length_factor": "(0, 100]",
    "length_quantum": "(0, 1]",  # m
    "skin_factor": "(0, 10]",
    "settle_time": "(0, 100]",  # s
    "settle_ke_per_grain": "(0, 1]",
    "fill_fraction": "(0, 0.74]",  # densest sphere packing
    "stiffness_reference_gravity": "(0, 100]",  # m/s2
    "fill_height_ratio": "(0, 10]",
    "bed_block_length": "(0, 20]",  # m; None: the bed is poured whole
    "freeze_beyond": "(0, 100]",  # wheel diameters; None: nothing frozen
    "sink_settle_speed": "(0, 1]",  # of sqrt(g D); None: a fixed sink-in
    "sink_settle_force": "(0, 1]",  # of M g
    "sink_check_time": "(0, 10]",  # of sqrt(D / g)
    "sink_settle_checks": "[1, 1000]",
}
#: Fields that may be None (the feature is off).
NULLABLE = frozenset({"freeze_beyond", "sink_settle_speed", "bed_block_length"})


def field_problems(values: dict) -> list[tuple[str, str]]:
    """(field, what is wrong) for each value of a preset outside its range or of the wrong type."""
    problems = []
    for name, interval in RANGES.items():
        value = values.get(name)
        if value is None and name in NULLABLE:
            continue
        if not _is_number(value) or not math.isfinite(value):
            problems.append((name, f"must be a finite number, got {value!r}"))
        elif not within(value, interval):
            problems.append((name, f"must lie in {interval}, got {value!r}"))
    for flag in ("stiffness_scales_with_gravity", "park_far_field", "settle_until_quiet"):
        try:
            numbers.flag_value(values.get(flag))
        except numbers.NumberError as err:
            problems.append((flag, str(err)))
    checks = values.get("sink_settle_checks")
    if _is_number(checks) and math.isfinite(checks) and checks != int(checks):
        problems.append(("sink_settle_checks", f"must be a whole number, got {checks!r}"))
    return problems


def _is_number(value) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def _field_value(name: str, value, annotation: str):
    """A value from a file or a command line for a field of this annotation, by
    :mod:`gslrun.io.numbers`' rules (a number is finite and written as one; true is not 1)."""
    if annotation == "bool":
        try:
            return numbers.flag_value(value)
        except numbers.NumberError as err:
            raise ConfigError(f"{name}: {err}") from None
    if value is None and "None" in annotation:
        return None
    try:
        return numbers.real_value(value)
    except numbers.NumberError as err:
        kind = "a number or null" if "None" in annotation else "a number"
        raise ConfigError(f"{name}: expected {kind}: {err}") from None


#: Fields added after runs and beds were keyed, with their defaults: a key holds one only
#: when it is set to another value (Fidelity.to_dict), so the runs keyed before keep their keys.
KEYED_ONLY_WHEN_SET: dict[str, object] = {"settle_until_quiet": False, "bed_block_length": None}

# Read by the wheel deck only; changing them must not settle a new bed.
DRIVE_ONLY_FIELDS = frozenset(
    {
        "freeze_beyond",
        "park_far_field",
        "sink_settle_speed",
        "sink_settle_force",
        "sink_check_time",
        "sink_settle_checks",
    }
)


def mean_grain_volume(fid: Fidelity) -> float:
    """Mean volume of a grain [m3]: the preset's weights are shares of MASS
    (LIGGGHTS' particledistribution/discrete), so small grains are more numerous."""
    volumes = [4.0 / 3.0 * math.pi * r**3 for r in fid.radii]
    return 1.0 / sum(w / v for w, v in zip(fid.radius_weights, volumes))


def grains_in(fid: Fidelity, dims: BedDims) -> int:
    """Grains a settled bed of ``dims`` holds, about: the preset's fill fraction of the
    poured height, over the mean grain volume (:mod:`gslrun.batch.estimate` checks it against beds)."""
    solid = fid.fill_fraction * fid.fill_height_ratio * dims.length * dims.width * dims.depth
    return int(round(solid / mean_grain_volume(fid)))
