"""What a calibration run is: grain, sizes, stresses, rates. No I/O.

The grain (radius, polydispersity, Young's modulus, time step) comes from the
wheel runs' fidelity preset (:mod:`gslrun.model.fidelity`), so the soil is
calibrated at the particle size and stiffness it is used at. Sizes of the
shear box and the mould are given in mean grain diameters; the report states
those ratios.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Any

from ..errors import ConfigError
from ..io import numbers
from ..model.fidelity import Fidelity
from ..model.presets import get_fidelity

EARTH_G = 9.81

# Normal stresses of the direct shear tests [Pa]. A ~150 mm wheel of a few kg
# puts a few kPa on loose soil (load / contact patch); 10 kPa brackets it from
# above. Three points is the minimum for a fit with a residual.
DEFAULT_NORMAL_STRESSES: tuple[float, ...] = (2.0e3, 5.0e3, 10.0e3)

# Prime seeds for LIGGGHTS' random streams (fixed: a case is reproducible).
PRIMES = (15485863, 15485867, 32452843, 32452867, 49979687, 49979693)


MAX_POUR_LAYERS = 100


def prime_seed(k: int) -> int:
    """A prime for LIGGGHTS' random streams (it wants primes > 10 000), distinct for each k >= 0.

    The smallest prime at or above 10 000 019 + 7919 k: prime gaps near 1e7 are
    far below 7919, so different k never meet.
    """
    if k < 0:
        raise ConfigError("calibration: seed index must not be negative")
    n = 10_000_019 + 7919 * int(k)
    n += 1 - n % 2
    while any(n % p == 0 for p in range(3, int(n**0.5) + 1, 2)):
        n += 2
    return n


@dataclass(frozen=True)
class Sizes:
    """Scene sizes in mean grain diameters."""

    box_length: float = 30.0  # shear box, along the shear direction x
    box_width: float = 30.0  # along y
    half_height: float = 5.0  # height of each half; specimen ~ 2 halves
    mould_diameter: float = 30.0
    mould_height: float = 20.0
    pour_layer: float = 4.0  # height of one pour layer


# Sizes per fidelity: box and mould several tens of grains where affordable;
# `tiny` (tests only) is small on purpose and says so in its report.
SIZES: dict[str, Sizes] = {
    "tiny": Sizes(box_length=10.0, box_width=10.0, half_height=3.5, mould_diameter=12.0, mould_height=8.0),
    "quick": Sizes(box_length=20.0, box_width=20.0, half_height=4.0, mould_diameter=20.0, mould_height=14.0),
    "standard": Sizes(),
    "reference": Sizes(),
}


@dataclass(frozen=True)
class CalibrationSettings:
    """Everything besides the material that fixes a calibration's result."""

    fidelity: Fidelity
    sizes: Sizes
    normal_stresses: tuple[float, ...] = DEFAULT_NORMAL_STRESSES
    gravity: float = EARTH_G  # the lab is on Earth
    # Shear rate: the inertial number I = v / (band * sqrt(sigma/rho)) stays
    # ~1e-3 (quasi-static) for a shear band ~10 grains thick at a few kPa.
    # Measured on one standard specimen at 5 kPa (docs/reference/calibration-tests.md,
    # "Numbers the decks fix, and why"): tau/sigma at 20 mm displacement 0.485 / 0.515 / 0.565 at
    # 10 / 20 / 50 mm/s. The soil is rate-sensitive even here, so the rate is
    # part of what a calibration means; it stays at 20 mm/s.
    shear_velocity: float = 0.02  # [m/s]
    shear_strain: float = 0.15  # final displacement / box length
    consolidate_time: float = 0.15  # [s] servo run before the settle check
    # Plate speed limit: per time step the plate moves at most this fraction of
    # the Hertz overlap that the target stress makes (jitter stays small).
    servo_step_fraction: float = 0.03
    servo_vel_cap: float = 0.05  # [m/s] and never faster than this
    # Servo gain. LIGGGHTS moves the plate at vel_max * kp * (relative force
    # error) (fix_mesh_surface_stress_servo.cpp normalises the error by the
    # target), so kp is dimensionless and alike for every box and stress.
    # Response time ~ delta_col / (1.5 vel_max kp) for a specimen that a
    # stress compresses by delta_col (a few mm): kp = 4 gives ~10-20 ms,
    # slower than a wave's transit of the specimen (~5 ms) and settled
    # well within the first chunk.  (It was 250 / F_target [1/N] before,
    # i.e. kp = 0.28 at 10 kPa: a time constant of ~0.2 s.)
    servo_kp: float = 4.0
    output_every: float = 2.0e-3  # [s] between series rows
    split_gap: float = 0.0  # gap between the box halves, in smallest-grain diameters (< 1)
    residual_window: float = 0.25  # last fraction of the displacement averaged for the residual
    seed_offset: int = 0  # replicate index: shifts the insertion seed
    fill_fraction: float = 0.30  # volume fraction of the grains in the insertion column
    pour_fraction: float = 0.45  # the same for the mould's column: a short fall
    # Each pour layer runs this many times its fall time before the next one
    # is inserted above the surface (the layer must have landed, not rested).
    pour_layer_wait: float = 1.25  # 2.0 gave the same density (1540 vs 1537 kg/m3, standard), 39 % more pour steps
    packing_fraction: float = 0.58  # expected settled packing (sizes the fill column)
    # settled when KE per grain < this * m g r (mean speed ~ 4 mm/s for 5 mm
    # grains, a fifth of the shear rate). At 2e-5 a cohesive specimen with
    # rolling resistance (mu 0.8, mu_r 0.45 epsd2, k_c 8.4e5 J/m3, standard)
    # crept at 1-2.5 times the threshold for 30 chunks and more; the specimen
    # is settled again under the servo plate at the same level before it shears.
    settle_ke_per_grain: float = 1e-4
    consolidated_ke_per_grain: float = 1e-4  # the same under the servo plate (it jitters)
    # ... or once the kinetic energy has not fallen by a fifth for this many
    # 0.1 s chunks: a cohesive packing with rolling resistance can jitter on
    # at 10-100 times the threshold (mu 0.8, mu_r 0.45 epsd2, k_c 8.4e5 J/m3)
    settle_stall_chunks: int = 5
    consolidated_force_tolerance: float = 0.05  # plate force within this of its target
    max_rayleigh_fraction: float = 0.1  # time step cap, see timestep()

    def __post_init__(self) -> None:
        if len(self.normal_stresses) < 3:
            raise ConfigError("calibration: at least three normal stresses are needed for a fit with a residual")
        if not all(math.isfinite(s) and s > 0 for s in self.normal_stresses):
            raise ConfigError("calibration: --stresses: normal stresses must be positive, finite numbers (kPa)")
        if len(set(self.normal_stresses)) != len(self.normal_stresses):
            raise ConfigError("calibration: normal stresses must differ")
        if not 0.02 <= self.shear_strain <= 0.4:
            raise ConfigError("calibration: shear_strain must lie in [0.02, 0.4]")

    # ---- grains ------------------------------------------------------------
    @property
    def radius(self) -> float:
        return self.fidelity.particle_radius

    @property
    def youngs_modulus(self) -> float:
        """The preset's Young's modulus at the lab's gravity (presets may scale E with g)."""
        return self.youngs_modulus_at(self.gravity)

    def youngs_modulus_at(self, gravity: float) -> float:
        """The preset's Young's modulus under ``gravity``."""
        at = getattr(self.fidelity, "youngs_modulus_at", None)
        return float(at(gravity)) if at else float(self.fidelity.youngs_modulus)

    def youngs_ratio(self, material) -> float:
        """The lab's E over the E at which ``material``'s cohesion holds (Material.youngs_ratio)."""
        return material.youngs_ratio(self.youngs_modulus, self.youngs_modulus_at(material.reference_gravity))

    @property
    def diameter(self) -> float:
        return 2.0 * self.fidelity.particle_radius

    def timestep(self, grain_density: float, poisson_ratio: float) -> float:
        """The preset's time step, but at most ``max_rayleigh_fraction`` t_R.

        Under a few kPa the Hertz contacts are much stiffer than in a bed
        settling under its own weight; at the presets' 0.2-0.25 t_R a loaded
        specimen kept vibrating (KE per grain stuck near 1e-5 J, tiny preset,
        5 kPa), at 0.11 t_R it came to rest.
        """
        from ..model.fidelity import rayleigh_time

        t_r = rayleigh_time(self.fidelity.min_radius, grain_density, self.youngs_modulus, poisson_ratio)
        return min(self.fidelity.rayleigh_fraction, self.max_rayleigh_fraction) * t_r

    def grains(self) -> list[dict[str, Any]]:
        """Particle templates as in the wheel bed: three radii, volume shares 1:2:1."""
        return [
            {"radius": r, "fraction": w, "seed": PRIMES[i]}
            for i, (r, w) in enumerate(zip(self.fidelity.radii, self.fidelity.radius_weights))
        ]

    def deck_context(self, material, settle_max_chunks: int) -> dict[str, Any]:
        """Numbers every calibration deck shares: step, grains, seeds, settling."""
        dt = self.timestep(material.grain_density, material.poisson_ratio)
        thermo = max(1, int(round(0.01 / dt)))
        return {
            "timestep": dt,
            "skin": self.fidelity.skin,
            "gravity": self.gravity,
            "grain_density": material.grain_density,
            "grains": self.grains(),
            "seed_distribution": PRIMES[3],
            "seed_insert": prime_seed(self.seed_offset),
            "thermo_steps": thermo,
            "settle_chunk_steps": 10 * thermo,
            "settle_max_chunks": settle_max_chunks,
            "settle_stall_chunks": self.settle_stall_chunks,
            "settle_ke_per_grain": self.settle_threshold(material.grain_density),
        }

    def layer_seed(self, layer: int) -> int:
        """Insertion seed of pour layer ``layer`` of the mould (distinct per packing)."""
        if not 0 <= layer < MAX_POUR_LAYERS:
            raise ConfigError(f"calibration: a mould pour has at most {MAX_POUR_LAYERS} layers")
        return prime_seed(1000 + MAX_POUR_LAYERS * self.seed_offset + layer)

    def settle_threshold(self, grain_density: float, factor: float | None = None) -> float:
        """KE per grain [J] below which a packing counts as settled."""
        r = self.radius
        mass = grain_density * 4.0 / 3.0 * math.pi * r**3
        f = self.settle_ke_per_grain if factor is None else factor
        return f * mass * self.gravity * r

    def identity(self) -> dict[str, Any]:
        """Plain data that determines results (for hashing and records)."""
        fid = self.fidelity
        return {
            # only what the calibration scenes use: a new bed-only field of the
            # preset must not invalidate finished calibration runs
            "fidelity": {
                "name": fid.name,
                "radii": list(fid.radii),
                "radius_weights": list(fid.radius_weights),
                "youngs_modulus": self.youngs_modulus,
                "rayleigh_fraction": fid.rayleigh_fraction,
                "skin": fid.skin,
            },
            "sizes": dataclasses.asdict(self.sizes),
            "normal_stresses": list(self.normal_stresses),
            "gravity": self.gravity,
            "shear_velocity": self.shear_velocity,
            "shear_strain": self.shear_strain,
            "consolidate_time": self.consolidate_time,
            "servo_step_fraction": self.servo_step_fraction,
            "servo_vel_cap": self.servo_vel_cap,
            "servo_kp": self.servo_kp,
            "output_every": self.output_every,
            "split_gap": self.split_gap,
            "seed_offset": self.seed_offset,
            "fill_fraction": self.fill_fraction,
            "packing_fraction": self.packing_fraction,
            "pour_fraction": self.pour_fraction,
            "pour_layer_wait": self.pour_layer_wait,
            "settle_ke_per_grain": self.settle_ke_per_grain,
            "consolidated_ke_per_grain": self.consolidated_ke_per_grain,
            "settle_stall_chunks": self.settle_stall_chunks,
            "consolidated_force_tolerance": self.consolidated_force_tolerance,
            "max_rayleigh_fraction": self.max_rayleigh_fraction,
        }


def settings_for(
    fidelity: str | Fidelity, normal_stresses: tuple[float, ...] | None = None, **changes: Any
) -> CalibrationSettings:
    """Settings at a fidelity preset's grain, with that preset's scene sizes."""
    fid = get_fidelity(fidelity) if isinstance(fidelity, str) else fidelity
    sizes = SIZES.get(fid.name, Sizes())
    kwargs: dict[str, Any] = {"fidelity": fid, "sizes": sizes}
    if normal_stresses is not None:
        kwargs["normal_stresses"] = tuple(float(s) for s in normal_stresses)
    kwargs.update(changes)
    return CalibrationSettings(**kwargs)


def parse_stresses(text: str) -> tuple[float, ...]:
    """'2,5,10' (kPa) -> (2000.0, 5000.0, 10000.0); each number by gslrun.io.numbers' rules, finite in Pa."""
    values = []
    for part in (p for p in text.split(",") if p.strip()):
        try:
            kpa = numbers.real_value(numbers.parse_number(part))
            values.append(numbers.finite(kpa * 1e3, f"{part.strip()} kPa in Pa"))
        except numbers.NumberError as err:
            raise ConfigError(
                f"--stresses {text!r}: give comma-separated numbers in kPa, e.g. 2,5,10 ({err})"
            ) from None
    return tuple(values)


__all__ = [
    "CalibrationSettings",
    "Sizes",
    "SIZES",
    "settings_for",
    "parse_stresses",
    "DEFAULT_NORMAL_STRESSES",
    "EARTH_G",
]
