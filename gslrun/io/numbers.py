"""How gslrun reads a number, in every input file and on the command line: one set of rules.

A number means what the person wrote, or it is refused with the reason. The
same grammar reads a YAML value (study, material, Slurm profile, benchmark
plan, machine file, ``--set`` and ``--try``), a cell of a measured CSV and
a command-line option; docs/reference/numbers.md lists the rules with
examples.

- A number is written in ASCII decimal: an optional sign, digits with an
  optional point (``.5`` and ``5.`` are fine), an optional exponent
  (``1e3``, ``2.5E-4``). Without a point or an exponent it is an integer,
  read exactly; with one it is a float, rounded to the nearest double.
- Refused, with the reason: a leading zero (``017``: octal 15 to YAML 1.1,
  17 to others), hexadecimal, octal and binary (``0x10``, ``0o17``,
  ``0b101``), digit separators (``1_000``, ``1,000``, ``1 000``), a
  decimal comma (``1,5``), a clock time (``1:30``: 90 to YAML 1.1), other
  scripts' digits, a unit in the value (``0.4 s``), NaN and infinities in
  any spelling, a value beyond a float (``1e400``), a nonzero value below
  the smallest float (``1e-400``, which would be read as 0), and text of
  more than :data:`MAX_CHARS` characters.
- Negative zero is zero (``-0.0`` is read as 0.0: one run, one key).

For values a YAML file has already typed (:func:`real_value`,
:func:`count_value`): a boolean is not a number (``true``, ``yes``, ``on``
are not 1); text is not a number, quoted or not (``"3"`` is text: write
3); a float is not a count (``3.0`` seeds are refused: write 3); an integer
where a real is expected must be exactly a float (``9007199254740993`` is
refused: it would be read as ...992). YAML spellings the rules refuse reach
a field as :class:`RefusedNumber`, text that carries its reason, so a text
field keeps what was written (a name ``017`` stays "017").

A flag (a yes-or-no field) is ``true`` or ``false`` (``True``, ``FALSE``...):
YAML 1.1 and 1.2 agree on those. ``yes``, ``no``, ``on`` and ``off`` are
booleans to YAML 1.1 and text to YAML 1.2, so they reach a field as
:class:`RefusedFlag`: a flag refuses them with the reason
(:func:`flag_value`), a text field keeps the text (a partition ``on``), a
number field refuses them as it refuses any text. A number is not a flag
(``1``, ``0``).

Values computed from inputs (scaled by the GSL, converted to SI, carried to
another gravity) are checked with :func:`finite`: finite as written is not
enough.
"""

from __future__ import annotations

import math
import re
import unicodedata
from typing import Any

#: No number of an input is longer; a longer text is refused before it is read
#: (an integer of thousands of digits would cost Python's int() its time limit).
MAX_CHARS = 100

#: Integers a LIGGGHTS deck may hold (``run N``, ``variable loop N``, ``print N``: a C int).
DECK_INT_MAX = 2**31 - 1

_NUMBER = re.compile(r"(?P<sign>[-+]?)(?P<int>[0-9]*)(?P<frac>\.[0-9]*)?(?P<exp>[eE][-+]?[0-9]+)?", re.ASCII)
_PREFIXED = re.compile(r"[-+]?0[xXoObB][0-9A-Za-z_]*", re.ASCII)
_SEPARATED = re.compile(r"[-+]?[0-9]+(?:[_ ][0-9]+)+(?:\.[0-9]*)?(?:[eE][-+]?[0-9]+)?", re.ASCII)
_COMMA = re.compile(r"[-+]?[0-9]*(?:,[0-9]+)+(?:\.[0-9]*)?", re.ASCII)
_CLOCK = re.compile(r"[-+]?[0-9]+(?::[0-9]+)+(?:\.[0-9]*)?", re.ASCII)
_NOT_FINITE = re.compile(r"[-+]?\.?(?:inf|infinity|nan)", re.ASCII | re.IGNORECASE)
_WITH_UNIT = re.compile(
    r"[-+]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][-+]?[0-9]+)?\s*(?P<unit>[^\s0-9.,:+-].*)", re.ASCII | re.DOTALL
)


class NumberError(ValueError):
    """A text or value that the rules do not read as a number; the message says why."""


class RefusedNumber(str):
    """A YAML value that YAML 1.1 would read as a number but these rules refuse (``017``,
    ``0x10``, ``1_000``, ``1:30``, ``.inf``, ``1e400``): the text as written, and why."""

    reason: str

    def __new__(cls, text: str, reason: str = "") -> RefusedNumber:
        made = super().__new__(cls, text)
        made.reason = reason
        return made

    def __reduce__(self):  # pickled (a study sent to a Slurm job) with its reason
        return (RefusedNumber, (str(self), self.reason))


class RefusedFlag(str):
    """A YAML value that YAML 1.1 reads as a boolean and YAML 1.2 as text (``yes``, ``no``,
    ``on``, ``off``, in any of their cases): the text as written, and why a flag refuses it."""

    reason: str

    def __new__(cls, text: str) -> RefusedFlag:
        made = super().__new__(cls, text)
        made.reason = f"{text!r} is a boolean to YAML 1.1 and text to YAML 1.2; write true or false"
        return made

    def __reduce__(self):
        return (RefusedFlag, (str(self),))


def flag_value(value: Any) -> bool:
    """A flag's value: true or false as YAML reads them in every version, nothing else."""
    if isinstance(value, bool):
        return value
    if isinstance(value, RefusedFlag):
        raise NumberError(f"expected true or false: {value.reason}")
    if value is None:
        raise NumberError("expected true or false, got null")
    text = repr(value)
    raise NumberError(f"expected true or false, got {text if len(text) <= 40 else text[:37] + '...'}")


def shown(text: str) -> str:
    """``text`` as a message shows it: quoted, cut at 40 characters."""
    return repr(text if len(text) <= 40 else text[:37] + "...")


def parse_number(text: str) -> int | float:
    """The number ``text`` spells (an int without a point or exponent, else a float).

    Leading and trailing blanks are dropped. :class:`NumberError` says why a
    text is not read, starting with the text itself.
    """
    s = text.strip()
    if not s:
        raise NumberError("empty: no number")
    if len(s) > MAX_CHARS:
        raise NumberError(f"{shown(s)} is not a number: more than {MAX_CHARS} characters")
    match = _NUMBER.fullmatch(s)
    if match is None or not (match["int"] or (match["frac"] or "")[1:]):
        raise NumberError(_why_not(s))
    digits = match["int"]
    if len(digits) > 1 and digits[0] == "0":
        plain = digits.lstrip("0") or "0"
        rest = (match["frac"] or "") + (match["exp"] or "")
        sign = match["sign"].replace("+", "")
        octal = _octal(digits)
        if not rest and octal is not None and octal != plain:
            raise NumberError(
                f"{shown(s)}: a leading zero, which YAML 1.1 reads as octal ({sign}{octal}) "
                f"and other readers as {sign}{plain}; write {sign}{plain}"
            )
        raise NumberError(f"{shown(s)}: a leading zero; write {sign}{plain}{rest}")
    if match["frac"] is None and match["exp"] is None:
        return int(s) + 0  # -0 is 0
    value = float(s)
    if math.isinf(value):
        raise NumberError(f"{shown(s)} is beyond the largest number a float holds (about 1.8e308)")
    mantissa = digits + (match["frac"] or "")
    if value == 0.0 and any(c in "123456789" for c in mantissa):
        raise NumberError(
            f"{shown(s)} is not zero, but below the smallest number a float holds (it would be read as 0)"
        )
    return value + 0.0  # -0.0 is 0.0


def _octal(digits: str) -> str | None:
    try:
        return str(int(digits, 8))
    except ValueError:
        return None


def _why_not(s: str) -> str:
    """Why ``s`` (not a number by the grammar) is refused: the message for it."""
    if _NOT_FINITE.fullmatch(s):
        return f"{shown(s)} is not a finite number"
    if _PREFIXED.fullmatch(s):
        return f"{shown(s)} is not a number: hexadecimal, octal and binary are refused; write the number in decimal"
    if _SEPARATED.fullmatch(s):
        plain = re.sub(r"[_ ]", "", s)
        return f"{shown(s)} is not a number: digits are not grouped by '_' or blanks; write {plain}"
    if _COMMA.fullmatch(s):
        plain = s.replace(",", "")
        if s.count(",") == 1:
            return (
                f"{shown(s)} is not a number: a comma is a decimal comma to some readers and a thousands "
                f"separator to others ({s.replace(',', '.')} or {plain}); write a point for decimals, no separators"
            )
        return f"{shown(s)} is not a number: digits are not grouped by commas; write {plain}"
    if _CLOCK.fullmatch(s):
        return (
            f"{shown(s)} is not a number: a clock time, which YAML 1.1 reads in base 60 "
            f"({base60(s)}) and others as minutes:seconds or hours:minutes; write one number"
        )
    if any(unicodedata.category(c) == "Nd" and not c.isascii() for c in s):
        return f"{shown(s)} is not a number: write ASCII digits 0-9"
    if re.fullmatch(r"[-+]?[0-9.]+[eE][-+]?", s):
        return f"{shown(s)} is not a number: an exponent needs its digits (1e3)"
    unit = _WITH_UNIT.fullmatch(s)
    if unit and "pi" in unit["unit"]:
        return f"{shown(s)} is not a number: a multiple of pi is read only where an angular velocity (omega) is"
    if unit:
        return (
            f"{shown(s)} is not a number: a unit ({unit['unit'].strip()!r}) is not part of a value; "
            "write the number alone, in the field's unit"
        )
    return f"{shown(s)} is not a number"


def base60(s: str) -> str:
    """A clock time ``1:30`` as YAML 1.1 reads it, in base 60 ("90")."""
    sign = -1 if s.startswith("-") else 1
    total = 0.0
    for part in s.lstrip("+-").split(":"):
        total = total * 60 + float(part)
    value = sign * total
    return f"{value:g}"


def yaml_number(text: str, tag: str | None = None) -> int | float | RefusedNumber:
    """A YAML plain scalar that looks like a number: the number, or the text marked with why not.

    ``tag`` "float" (an explicit ``!!float``) gives a float, "int" refuses a fraction.
    """
    try:
        value = parse_number(text)
    except NumberError as err:
        return RefusedNumber(text, str(err))
    if tag == "float":
        return float(value) + 0.0
    if tag == "int" and not isinstance(value, int):
        return RefusedNumber(text, f"{shown(text)}: !!int of a number with a point or exponent")
    return value


# ---- values a YAML file has typed ------------------------------------------------------


def _not_a_number(value: Any, kind: str) -> str | None:
    """Why ``value`` (as YAML typed it) is not a number of ``kind`` ("number", "integer"); None: it is one."""
    if isinstance(value, RefusedNumber):
        return value.reason
    if isinstance(value, RefusedFlag):
        return (
            f"expected a valid {kind}, got {str(value)!r}, a boolean to YAML 1.1 and text to YAML 1.2; "
            f"neither is a {kind}"
        )
    if isinstance(value, bool):
        return (
            f"expected a valid {kind}, got {'true' if value else 'false'}, a boolean "
            "(true, yes and on are not 1; false, no and off are not 0)"
        )
    if value is None:
        return f"expected a valid {kind}, got null"
    if isinstance(value, str):
        try:
            parse_number(value)
        except NumberError as err:
            return f"expected a valid {kind}, got the text {shown(value)}: {err}"
        return f"expected a valid {kind}, got the text {shown(value)}: write it without quotes"
    if not isinstance(value, (int, float)):
        text = repr(value)
        return (
            f"expected a valid {kind}, got a {type(value).__name__} ({text if len(text) <= 40 else text[:37] + '...'})"
        )
    return None


def real_value(value: Any) -> float:
    """A real number field's value: an int or a float, finite, exactly as written, never -0.0."""
    problem = _not_a_number(value, "number")
    if problem:
        raise NumberError(problem)
    if isinstance(value, int):
        try:
            as_float = float(value)
        except OverflowError:
            raise NumberError(
                f"{_int_shown(value)} is beyond the largest number a float holds (about 1.8e308)"
            ) from None
        if as_float != value:
            raise NumberError(
                f"{_int_shown(value)} has more digits than a float holds: it would be read as {as_float!r}"
            )
        return as_float + 0.0
    if not math.isfinite(value):
        raise NumberError(f"expected a finite number, got {value!r}")
    return value + 0.0


def count_value(value: Any) -> int:
    """An integer field's value (a count, a seed): an int written as an integer, no float."""
    problem = _not_a_number(value, "integer")
    if problem:
        raise NumberError(problem)
    if isinstance(value, float):
        if math.isfinite(value) and value == int(value) and abs(value) < 1e15:
            raise NumberError(
                f"expected a valid integer, got {value!r}: write a whole number without a point or exponent "
                f"({int(value)})"
            )
        raise NumberError(f"expected a valid integer, got {value!r}")
    return value


def _int_shown(value: int) -> str:
    text = str(value)
    return text if len(text) <= 30 else f"{text[:12]}...({len(text)} digits)"


def not_finite(value: Any) -> bool:
    """Whether ``value`` is NaN or an infinity, as a float or in any spelling the rules refuse as one."""
    if isinstance(value, float):
        return not math.isfinite(value)
    return isinstance(value, str) and bool(_NOT_FINITE.fullmatch(value.strip()))


# ---- numbers computed from the inputs --------------------------------------------------


def finite(value: float, what: str) -> float:
    """``value`` if finite, else a NumberError: ``what`` says which number (after scaling, in SI...)."""
    if not math.isfinite(value):
        raise NumberError(f"{what} would be {value!r}: it overflows once computed")
    return value


# ---- the command line --------------------------------------------------------------------


def _interval_text(gt, ge, lt, le) -> str:
    low = f"> {gt:g}" if gt is not None else (f">= {ge:g}" if ge is not None else "")
    high = f"< {lt:g}" if lt is not None else (f"<= {le:g}" if le is not None else "")
    return " and ".join(part for part in (low, high) if part)


def _check_bounds(value: float, gt, ge, lt, le) -> None:
    ok = (
        (gt is None or value > gt)
        and (ge is None or value >= ge)
        and (lt is None or value < lt)
        and (le is None or value <= le)
    )
    if not ok:
        raise NumberError(f"must be {_interval_text(gt, ge, lt, le)}, got {value:g}")


def real_option(*, gt: float | None = None, ge: float | None = None, lt: float | None = None, le: float | None = None):
    """A parser for a real command-line option: the number rules, finite, within the bounds."""

    def real(text: Any) -> float:
        if isinstance(text, (int, float)) and not isinstance(text, bool):  # a default
            value = real_value(text)
        else:
            value = real_value(parse_number(str(text)))
        _check_bounds(value, gt, ge, lt, le)
        return value

    return real


def count_option(*, ge: int | None = None, le: int | None = None):
    """A parser for an integer command-line option: the number rules, an integer within the bounds."""

    def integer(text: Any) -> int:
        if isinstance(text, int) and not isinstance(text, bool):  # a default
            value = text
        else:
            number = parse_number(str(text))
            if not isinstance(number, int):
                raise NumberError(f"{shown(str(text).strip())} is not a whole number; write an integer")
            value = number
        if not ((ge is None or value >= ge) and (le is None or value <= le)):
            raise NumberError(f"must be {_interval_text(None, ge, None, le)}, got {value}")
        return value

    return integer
