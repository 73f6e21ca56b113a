"""Checked number types for the file schemas (study and material).

Every number read from a file is strict: a boolean is not a number, a
quoted "3" is not a number, NaN and infinities are refused, and each field
has a range. Integers must be written as integers (``seed: 1e30`` is a
float, and refused).
"""

from __future__ import annotations

from typing import Annotated

import pydantic


def real(*, gt: float | None = None, ge: float | None = None, lt: float | None = None, le: float | None = None):
    """A finite float (ints accepted, booleans and strings not) within the bounds."""
    return Annotated[float, pydantic.Strict(), pydantic.Field(allow_inf_nan=False, gt=gt, ge=ge, lt=lt, le=le)]


def count(*, ge: int = 0, le: int | None = None):
    """An integer (not a boolean, not a float such as 1e30) within the bounds."""
    return Annotated[int, pydantic.Strict(), pydantic.Field(ge=ge, le=le)]


Flag = pydantic.StrictBool
Text = pydantic.StrictStr

#: Seeds become LIGGGHTS' prime seeds (bed.seed_primes: about 10007 + 7919 * seed),
#: which must stay below INT_MAX (2**31 - 1); this bound keeps them far below.
SEED_MAX = 100_000
Seed = count(ge=0, le=SEED_MAX)


def within(value: float, interval: str) -> bool:
    """Whether ``value`` lies in an interval written "(0, 1]", "[0, 0.5)"..."""
    low, high = (float(part) for part in interval[1:-1].split(","))
    above = value >= low if interval[0] == "[" else value > low
    below = value <= high if interval[-1] == "]" else value < high
    return above and below
