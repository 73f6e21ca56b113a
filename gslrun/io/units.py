"""Units a material file or a measured test may write, and their factors to the SI unit the code uses.

A value with no unit is taken in the SI unit of its field. A unit the table
does not know, or one of another quantity (kg/m3 on a friction coefficient),
is refused; a known one (g/cm3 for a density) is converted explicitly.
"""

from __future__ import annotations

#: quantity -> (SI unit, {accepted spelling: factor to the SI unit})
QUANTITIES: dict[str, tuple[str, dict[str, float]]] = {
    "density": (
        "kg/m3",
        {
            "kg/m3": 1.0,
            "kg/m^3": 1.0,
            "kg m-3": 1.0,
            "g/cm3": 1e3,
            "g/cm^3": 1e3,
            "g/cc": 1e3,
            "t/m3": 1e3,
            "t/m^3": 1e3,
        },
    ),
    "energy_density": ("J/m3", {"J/m3": 1.0, "J/m^3": 1.0, "kJ/m3": 1e3, "kJ/m^3": 1e3}),
    "acceleration": ("m/s2", {"m/s2": 1.0, "m/s^2": 1.0, "m s-2": 1.0}),
    "stress": ("Pa", {"Pa": 1.0, "kPa": 1e3, "MPa": 1e6, "N/m2": 1.0, "N/m^2": 1.0}),
    "angle": ("deg", {"deg": 1.0, "degree": 1.0, "degrees": 1.0}),
    "dimensionless": ("1", {"1": 1.0, "-": 1.0}),
    # the columns of a measured wheel test (gslrun.io.measured)
    "time": ("s", {"s": 1.0, "ms": 1e-3}),
    "length": ("m", {"m": 1.0, "cm": 1e-2, "mm": 1e-3}),
    "velocity": ("m/s", {"m/s": 1.0, "cm/s": 1e-2, "mm/s": 1e-3}),
    "ratio": ("-", {"-": 1.0, "1": 1.0, "%": 1e-2}),
    "power": ("W", {"W": 1.0, "mW": 1e-3, "kW": 1e3}),
    "torque": ("N m", {"N m": 1.0, "Nm": 1.0, "N*m": 1.0, "N.m": 1.0, "mN m": 1e-3}),
}
_NAMES = {"energy_density": "energy density", "dimensionless": "a dimensionless number", "ratio": "a ratio"}


def to_si(value: float, unit: str | None, quantity: str) -> tuple[float, str]:
    """``value`` in the quantity's SI unit, and that unit; ValueError names a wrong unit."""
    si, accepted = QUANTITIES[quantity]
    if unit is None:
        return value, si
    factor = accepted.get(unit.strip())
    if factor is None:
        raise ValueError(
            f"unit {unit!r} is not a unit of {_NAMES.get(quantity, quantity)}; "
            f"write one of {', '.join(accepted)} (or leave it out for {si})"
        )
    return value * factor, si
