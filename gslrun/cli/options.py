"""The CLI's numeric options, read by the rules of every input (:mod:`gslrun.io.numbers`).

Typer's own float and int options read ``nan``, ``inf`` and ``1_000``
(and its ranges let NaN through: every comparison with NaN is false);
:func:`real` and :func:`integer` make options whose text is read as a
file's numbers are, finite and within their bounds, and refused with the
option's name as a usage error (exit 2) before anything runs.
"""

from __future__ import annotations

import math
from typing import Any, Optional

import typer

from ..io import numbers


def _range(gt=None, ge=None, lt=None, le=None) -> str:
    low = f"{gt:g}<x" if gt is not None else (f"{ge:g}<=x" if ge is not None else "x")
    high = f"<{lt:g}" if lt is not None else (f"<={le:g}" if le is not None else "")
    return "" if low == "x" and not high else f" [{low}{high}]"


def real(
    default: Any,
    *param_decls: str,
    gt: float | None = None,
    ge: float | None = None,
    lt: float | None = None,
    le: float | None = None,
    **options: Any,
) -> Any:
    """A real typer.Option read by gslrun's number rules: finite, within the bounds."""
    options.setdefault("metavar", "FLOAT" + _range(gt, ge, lt, le))
    return typer.Option(default, *param_decls, parser=numbers.real_option(gt=gt, ge=ge, lt=lt, le=le), **options)


#: The most runs, ranks or evaluations any integer option may ask for: a typo such as a
#: budget of 10**23 is refused, not started.
MAX_COUNT = 1_000_000
#: Most runs (or MPI ranks) at once a command accepts.
MAX_JOBS = 256


def integer(default: Any, *param_decls: str, ge: int | None = None, le: int = MAX_COUNT, **options: Any) -> Any:
    """An integer typer.Option read by gslrun's number rules: a whole number within the bounds
    (every integer option has an upper one)."""
    options.setdefault("metavar", "INTEGER" + _range(ge=ge, le=le))
    return typer.Option(default, *param_decls, parser=numbers.count_option(ge=ge, le=le), **options)


def positive_seconds(value: Optional[float]) -> Optional[float]:
    """A wall-time limit: positive and finite, or none."""
    if value is not None and not (math.isfinite(value) and value > 0):
        raise typer.BadParameter(f"must be a positive, finite number of seconds, got {value:g}")
    return value
