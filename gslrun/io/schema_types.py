"""Checked number types for the file schemas (study, material, Slurm profile, benchmark plan).

Every number goes through the one set of rules in :mod:`gslrun.io.numbers`
(docs/reference/numbers.md): a boolean is not a number, text (a quoted
"3", ``0x10``, ``1_000``, ``0.4 s``) is not a number, NaN and infinities
are refused, an integer where a real is expected must be exactly a float,
and each field has a range. Integers must be written as integers
(``seed: 1e30`` and ``seed: 3.0`` are floats, and refused).
"""

from __future__ import annotations

from typing import Annotated

import pydantic

from . import numbers


def _real(value):
    try:
        return numbers.real_value(value)
    except numbers.NumberError as err:
        raise ValueError(str(err)) from None


def _count(value):
    try:
        return numbers.count_value(value)
    except numbers.NumberError as err:
        raise ValueError(str(err)) from None


def real(*, gt: float | None = None, ge: float | None = None, lt: float | None = None, le: float | None = None):
    """A finite float (ints accepted when exact, booleans and text not) within the bounds."""
    return Annotated[
        float,
        pydantic.BeforeValidator(_real),
        pydantic.Strict(),
        pydantic.Field(allow_inf_nan=False, gt=gt, ge=ge, lt=lt, le=le),
    ]


def count(*, ge: int = 0, le: int | None = None):
    """An integer (not a boolean, not a float such as 1e30 or 3.0) within the bounds."""
    return Annotated[int, pydantic.BeforeValidator(_count), pydantic.Strict(), pydantic.Field(ge=ge, le=le)]


def _flag(value):
    try:
        return numbers.flag_value(value)
    except numbers.NumberError as err:
        raise ValueError(str(err)) from None


#: A yes-or-no field: true or false only (``yes``/``on`` are text to YAML 1.2; 1 is a number).
Flag = Annotated[bool, pydantic.BeforeValidator(_flag), pydantic.Strict()]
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
