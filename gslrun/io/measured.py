"""A measured wheel test as a CSV file: the format, its reader and its writer.

The format (docs/how-to/predict-from-a-test.md; ``gslrun predict --help``):

- UTF-8 text, one sample a line, cells separated by commas. Blank lines
  and lines starting with ``#`` (comments: where the data came from) are
  skipped wherever they are.
- The first other line is the header: a name per column, optionally its
  unit in square brackets, ``h [mm]``. A column without a unit is in the SI
  unit of :data:`COLUMNS`; a unit of another quantity (``h [W]``) is
  refused, a known one (``mm``) converted.
- ``t`` (or ``time``) is required: the time since the wheel started
  driving, never negative, increasing from row to row. Then one or more of
  ``V``/``speed``, ``s``/``slip``, ``h``/``sinkage``, ``P``/``power``,
  ``T``/``torque``. Single-letter names are case-sensitive (``t`` is time,
  ``T`` torque); the long ones are not. Any other column is left out and
  named in :attr:`MeasuredTest.ignored`.
- Every cell of a known column is a finite number, written as
  :mod:`gslrun.io.numbers` reads numbers (``0.5``, ``5e-3``; not ``1,5``,
  ``1_000``, ``nan``, ``0.5 s``); at least two rows.

Pure: text in, a :class:`MeasuredTest` out (or a :class:`ConfigError` that
names the line and column); :func:`format_measured` writes the same format.
"""

from __future__ import annotations

import csv
import math
import re
from dataclasses import dataclass, field
from pathlib import Path

import pandas as pd

from ..errors import ConfigError
from . import numbers, units
from .characters import unsafe_character
from .yamlio import read_input_bytes

#: name -> (quantity in gslrun.io.units, long names, what it is)
COLUMNS: dict[str, tuple[str, tuple[str, ...], str]] = {
    "t": ("time", ("time",), "time since the wheel started driving"),
    "V": ("velocity", ("speed", "velocity"), "travel speed of the axle"),
    "s": ("ratio", ("slip",), "slip ratio 1 - V / (omega D / 2)"),
    "h": ("length", ("sinkage",), "sinkage below the undisturbed surface"),
    "P": ("power", ("power",), "driving power, torque x omega"),
    "T": ("torque", ("torque",), "driving torque about the axle"),
}
OUTPUTS = ("V", "s", "h", "P", "T")
MIN_ROWS = 2
#: a measured test is a time series of a few thousand rows (a logger at 1 kHz for 200 s
#: writes 200,000); a larger file is not one, and would cost minutes to read
MAX_CSV_BYTES = 16 * 1024 * 1024
MAX_ROWS = 200_000
#: the line breaks of every CSV reader; a line holding another (U+2028, a form feed) is refused
_LINE_BREAK = re.compile(r"\r\n|\r|\n")
_HEADER_CELL = re.compile(r"^(?P<name>[^\[\]]*?)\s*(?:\[(?P<unit>[^\[\]]*)\])?$")
_BY_LONG_NAME = {alias: name for name, (_, aliases, _) in COLUMNS.items() for alias in aliases}


@dataclass(frozen=True)
class MeasuredTest:
    """A measured test: its series in SI (``t`` and the outputs it has, in :data:`COLUMNS` order)."""

    series: pd.DataFrame
    source: str
    units: dict[str, str] = field(default_factory=dict)  # column -> the unit the file wrote it in
    ignored: tuple[str, ...] = ()  # "column 7 (current [A])" of columns gslrun does not map
    comments: tuple[str, ...] = ()

    @property
    def outputs(self) -> tuple[str, ...]:
        return tuple(c for c in self.series.columns if c != "t")


def _column(name: str) -> str | None:
    if name in COLUMNS:
        return name
    return _BY_LONG_NAME.get(name.lower())


def read_measured(path: Path) -> MeasuredTest:
    """The measured test in ``path``; a bad file is a ConfigError naming its line and column."""
    path = Path(path)
    # a regular file of bounded size: a FIFO or /dev/zero given here must not hang the command
    data = read_input_bytes(path, "measured test (CSV)", MAX_CSV_BYTES)
    try:
        text = data.decode("utf-8-sig")
    except UnicodeDecodeError as err:
        line = data[: err.start].count(b"\n") + 1
        raise ConfigError(f"{path}: line {line}: not UTF-8 text (byte {err.start})") from None
    return parse_measured(text, str(path))


def parse_measured(text: str, source: str = "<measured test>") -> MeasuredTest:
    """A measured test from the text of its CSV file (``source`` names it in errors)."""
    comments: list[str] = []
    rows: list[tuple[int, list[str]]] = []
    lines = _LINE_BREAK.split(text)
    if lines and lines[-1] == "":
        lines.pop()
    if len(lines) > MAX_ROWS + 1000:  # a header and comments besides the rows
        raise ConfigError(f"{source}: {len(lines):,} lines; a measured test has at most {MAX_ROWS:,} rows")
    for number, line in enumerate(lines, start=1):
        unsafe = unsafe_character(line, allowed="\t")
        if unsafe:
            raise ConfigError(
                f"{source}: line {number}: holds {unsafe}, which some readers take as a line break "
                "or do not show; save the file as plain comma-separated text"
            )
        stripped = line.strip()
        if not stripped:
            continue
        if stripped.startswith("#"):
            comments.append(stripped[1:].strip())
            continue
        try:
            cells = next(csv.reader([line]))
        except csv.Error as err:
            raise ConfigError(f"{source}: line {number}: not a line of comma-separated cells ({err})") from None
        rows.append((number, [cell.strip() for cell in cells]))
    if not rows:
        raise ConfigError(f"{source}: empty: no header line (a name per column, e.g. 't [s],s [-],h [mm]')")
    header_line, header = rows[0]
    where = f"{source}: line {header_line}"
    known, ignored, file_units = _read_header(header, where)
    left_out = f" (left out as unknown: {', '.join(ignored)})" if ignored else ""
    if "t" not in known:
        raise ConfigError(f"{where}: no time column: name one 't' or 'time' (s, since driving started)" + left_out)
    if len(known) < 2:
        raise ConfigError(
            f"{where}: no output column: give one or more of {', '.join(OUTPUTS)} "
            "(V speed, s slip, h sinkage, P power, T torque)" + left_out
        )
    data = rows[1:]
    if len(data) < MIN_ROWS:
        raise ConfigError(
            f"{source}: {len(data)} data row(s) after the header on line {header_line}; "
            f"a series needs at least {MIN_ROWS}"
        )
    values: dict[str, list[float]] = {name: [] for name in known}
    previous: tuple[int, str, float] | None = None  # the last row's line, time cell and time in s
    for number, cells in data:
        if len(cells) != len(header):
            raise ConfigError(
                f"{source}: line {number}: {len(cells)} cell(s), the header on line {header_line} has {len(header)}"
            )
        for name, (index, factor) in known.items():
            label = f"{source}: line {number}, column {index + 1} ({header[index]})"
            written = _number(cells[index], label)
            value = written * factor + 0.0  # -0.0 is 0.0
            if not math.isfinite(value):  # finite as written, but not in SI (1e306 kW)
                raise ConfigError(f"{label}: {cells[index]!r} overflows once converted to SI")
            if value == 0 and written != 0:  # nonzero as written, 0 in SI (-1e-321 mm)
                raise ConfigError(f"{label}: {cells[index]!r} is not zero, but below the smallest float once in SI")
            values[name].append(value)
        t_cell, t = cells[known["t"][0]], values["t"][-1]
        t_label = f"{source}: line {number}, column {known['t'][0] + 1} ({header[known['t'][0]]})"
        if t < 0:
            raise ConfigError(f"{t_label}: negative time {t_cell}; t is the time since the wheel started driving")
        if previous is not None and t <= previous[2]:
            raise ConfigError(
                f"{t_label}: time {t_cell} does not come after {previous[1]} on line "
                f"{previous[0]}; the rows must be in increasing time"
            )
        previous = (number, t_cell, t)
    order = [name for name in COLUMNS if name in known]
    series = pd.DataFrame({name: values[name] for name in order})
    return MeasuredTest(series, source, {n: file_units[n] for n in order}, tuple(ignored), tuple(comments))


def _read_header(header: list[str], where: str) -> tuple[dict[str, tuple[int, float]], list[str], dict[str, str]]:
    """The known columns as name -> (index, factor to SI), the ignored ones, the units as written."""
    known: dict[str, tuple[int, float]] = {}
    ignored: list[str] = []
    written: dict[str, str] = {}
    for index, cell in enumerate(header):
        label = f"{where}, column {index + 1} ({cell or 'empty'})"
        match = _HEADER_CELL.match(cell)
        name = _column(match.group("name")) if match else None
        if name is None:
            ignored.append(f"column {index + 1} ({cell or 'empty'})")
            continue
        if name in known:
            first = known[name][0] + 1
            raise ConfigError(f"{label}: a second {name} column (the first is column {first})")
        quantity = COLUMNS[name][0]
        unit = match.group("unit")
        try:
            factor, si = units.to_si(1.0, None if unit is None else unit.strip(), quantity)
        except ValueError as err:
            raise ConfigError(f"{label}: {err}") from None
        known[name] = (index, factor)
        written[name] = si if unit is None else unit.strip()
    return known, ignored, written


def _number(cell: str, label: str) -> float:
    """A cell's number by :mod:`gslrun.io.numbers`' rules (``1,5``, ``1_000``, ``nan``, ``1e400`` refused)."""
    if not cell:
        raise ConfigError(f"{label}: empty cell; every row needs a number in every measured column")
    try:
        return numbers.real_value(numbers.parse_number(cell))
    except numbers.NumberError as err:
        raise ConfigError(f"{label}: {err}") from None


def format_measured(series: pd.DataFrame, comments: tuple[str, ...] | list[str] = ()) -> str:
    """``series`` (SI, columns of :data:`COLUMNS`) as a measured-test file, every number exact."""
    columns = [name for name in COLUMNS if name in series.columns]
    if "t" not in columns:
        raise ValueError("a measured series needs a t column")
    lines = [f"# {line}" if line else "#" for line in comments]
    lines.append(",".join(f"{name} [{units.QUANTITIES[COLUMNS[name][0]][0]}]" for name in columns))
    for row in series[columns].itertuples(index=False):
        lines.append(",".join(repr(float(value)) for value in row))
    return "\n".join(lines) + "\n"
