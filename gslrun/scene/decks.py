"""Render LIGGGHTS decks from the Jinja templates in ``templates/`` (see shipped.py).

All LIGGGHTS syntax lives in the templates; Python hands them numbers.
StrictUndefined turns a missing variable into an error instead of a blank
that LIGGGHTS would misread.
"""

from __future__ import annotations

import dataclasses
import math
import numbers
import os
import re
from functools import lru_cache
from pathlib import Path
from typing import Any

import jinja2

from ..errors import ConfigError
from ..io.shipped import shipped_dir
from ..io.workspace import atomic_write_text
from ..model.materials import Material

SOIL, WALL, HUB = 1, 2, 3  # atom types shared by every deck
N_TYPES = 3
#: Pa; a smaller Young's modulus needs `soft_particles yes` (contact_model.j2 sets it)
LIGGGHTS_SI_MIN_YOUNGS_MODULUS = 5e6


def templates_dir() -> Path:
    """The templates folder: $GSLRUN_TEMPLATES if set, else the shipped one."""
    env = os.environ.get("GSLRUN_TEMPLATES")
    return Path(env) if env else shipped_dir("templates")


@lru_cache(maxsize=4)
def _environment(root: str) -> jinja2.Environment:
    env = jinja2.Environment(
        loader=jinja2.FileSystemLoader(root),
        undefined=jinja2.StrictUndefined,
        keep_trailing_newline=True,
        trim_blocks=True,
        lstrip_blocks=True,
    )
    env.filters["g"] = _number  # LIGGGHTS wants plain numbers, no numpy reprs
    return env


def _number(value: Any) -> str:
    if isinstance(value, bool):
        return "1" if value else "0"
    if isinstance(value, int):
        return str(value)
    return f"{float(value):.10g}"


#: A word a deck may hold: a keyword, a style or a file name in or below the deck's folder.
#: LIGGGHTS splits a command at blanks and reads '#', '$', '&' and quotes itself, so a
#: string outside this set could change a command or add one.
_DECK_WORD = re.compile(r"[A-Za-z0-9_][A-Za-z0-9_.+-]*(/[A-Za-z0-9_][A-Za-z0-9_.+-]*)*")


def deck_word(field: str, value: str) -> str:
    """``value`` if it may stand in a deck as one word, else a ConfigError naming ``field``.

    File names must be relative and stay in the folder the deck runs in.
    """
    if not isinstance(value, str) or not _DECK_WORD.fullmatch(value) or ".." in value.split("/"):
        raise ConfigError(
            f"{field}: {value!r} cannot go into a LIGGGHTS deck; it must be a plain "
            "relative name (letters, digits, '_', '.', '+', '-', '/'; no '..')"
        )
    return value


def check_context(context: Any, field: str = "deck") -> None:
    """Refuse any string in a deck context that is not a :func:`deck_word`, and any
    number that is not finite (LIGGGHTS would read 'nan' or 'inf' as a name)."""
    if isinstance(context, dict):
        for key, value in context.items():
            deck_word(f"{field} key", key)
            check_context(value, f"{field}.{key}")
    elif dataclasses.is_dataclass(context) and not isinstance(context, type):
        for f in dataclasses.fields(context):
            check_context(getattr(context, f.name), f"{field}.{f.name}")
    elif isinstance(context, (list, tuple)):
        for i, value in enumerate(context):
            check_context(value, f"{field}.{i}")
    elif isinstance(context, str):
        deck_word(field, context)
    elif isinstance(context, numbers.Real) and not math.isfinite(context):
        raise ConfigError(f"{field}: {context!r} cannot go into a LIGGGHTS deck; it must be finite")
    elif not (context is None or isinstance(context, numbers.Real)):
        raise ConfigError(f"{field}: a {type(context).__name__} cannot go into a LIGGGHTS deck")


def render_text(template_name: str, context: dict[str, Any]) -> str:
    check_context(context)  # every value Python hands a deck, whichever template
    template = _environment(str(templates_dir())).get_template(template_name)
    return template.render(**context)


def render(template_name: str, out_path: Path, context: dict[str, Any]) -> Path:
    """Render ``template_name`` with ``context`` into ``out_path``."""
    atomic_write_text(Path(out_path), render_text(template_name, context))
    return Path(out_path)


def scene_contact(material: Material, fidelity, gravity: float) -> dict[str, Any]:
    """:func:`contact_context` with a fidelity preset's E (and its scaling with g) at ``gravity``."""
    return contact_context(
        material, fidelity.youngs_modulus_at(gravity), gravity, fidelity.youngs_ratio(gravity, material)
    )


def contact_context(
    material: Material, youngs_modulus: float, gravity: float, youngs_ratio: float = 1.0
) -> dict[str, Any]:
    """Numbers for ``contact_model.j2``: per-type and per-type-pair tables.

    ``youngs_ratio``: E here over the E at which the material's cohesion
    holds (its scaling with g and E depends on it, Material.youngs_ratio).

    Types: 1 soil, 2 walls and wheel mesh, 3 the hub atom (it never touches
    a grain; it gets wall values so that the tables are complete).
    """
    ss, sw = material.soil_soil, material.soil_wall
    coh_ss = material.cohesion_at(gravity, youngs_ratio)
    coh_sw = material.wall_cohesion_at(gravity, youngs_ratio)

    def table(soil_soil: float, soil_wall: float) -> list[list[float]]:
        # wall-wall and hub pairs never interact; they repeat the soil-wall value
        return [
            [soil_soil if (i == SOIL and j == SOIL) else soil_wall for j in range(1, N_TYPES + 1)]
            for i in range(1, N_TYPES + 1)
        ]

    return {
        "n_types": N_TYPES,
        "youngs_modulus": [youngs_modulus] * N_TYPES,
        "poisson_ratio": [material.poisson_ratio] * N_TYPES,
        "restitution": table(ss.restitution, sw.restitution),
        "friction": table(ss.sliding_friction, sw.sliding_friction),
        "rolling_friction": table(ss.rolling_friction, sw.rolling_friction),
        "cohesion": table(coh_ss, coh_sw),
        "rolling_model": material.rolling_model,
        "use_cohesion": coh_ss > 0 or coh_sw > 0,
        "grain_density": material.grain_density,
        # LIGGGHTS refuses E below this in SI units unless told the grains are soft
        "soft_particles": youngs_modulus < LIGGGHTS_SI_MIN_YOUNGS_MODULUS,
    }
