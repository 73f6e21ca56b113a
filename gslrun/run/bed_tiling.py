"""A settled block, periodic along x, copied end to end into a bed's data file.

Pure logic, no solver: :mod:`gslrun.run.tiled_bed` settles the block (its
``write_data`` file) and settles the tiled bed this module writes. A data file
of the granular style has ``Atoms`` lines ``id type diameter density x y z ix
iy iz`` and ``Velocities`` lines ``id vx vy vz wx wy wz``.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

import numpy as np

from ..errors import ConfigError, ParseError

FIELD = "fidelity.bed_block_length"
#: how far a bed's length may be from a whole number of blocks [m]: well under a
#: grain, well over the rounding of lengths written to 9 decimals (BedDims)
LENGTH_TOLERANCE = 1e-6


def block_count(bed_length: float, block_length: float) -> int:
    """How many blocks of ``block_length`` make a bed of ``bed_length``; refused unless a whole number."""
    if not block_length > 0 or not math.isfinite(block_length):
        raise ConfigError(f"{FIELD}: must be a positive length in metres, got {block_length!r}")
    n = round(bed_length / block_length)
    if n < 1 or abs(n * block_length - bed_length) > LENGTH_TOLERANCE:
        raise ConfigError(
            f"{FIELD}: the bed is {bed_length:.6g} m long, not a whole number of {block_length:.6g} m blocks "
            f"(within {LENGTH_TOLERANCE:g} m); choose a block length that divides every bed length of the study"
        )
    return n


@dataclass(frozen=True)
class Grains:
    """Grains of a data file, one row each (arrays in the file's order)."""

    ids: np.ndarray  # int
    types: np.ndarray  # int
    diameter: np.ndarray
    density: np.ndarray
    pos: np.ndarray  # (n, 3)
    image: np.ndarray  # (n, 3) int
    vel: np.ndarray  # (n, 6): vx vy vz wx wy wz; zero where the file lists none

    def __len__(self) -> int:
        return len(self.ids)


def section_lines(text: str, name: str) -> list[tuple[int, str]] | None:
    """The numbered lines (1-based, stripped) of a data file's section ``name`` (``Atoms``,
    ``Velocities``), up to its first blank line or next header; None if the file has no such section."""
    m = re.search(rf"^{name}\b.*$", text, re.MULTILINE)
    if not m:
        return None
    lines: list[tuple[int, str]] = []
    first = text.count("\n", 0, m.end())  # lines before the rest of the header line
    for number, line in enumerate(text[m.end() :].splitlines(), start=first + 1):
        line = line.strip()
        if not line:
            if lines:
                break
            continue
        if line[0].isalpha():
            break
        lines.append((number, line))
    return lines


def _section(text: str, name: str) -> list[list[str]] | None:
    lines = section_lines(text, name)
    return None if lines is None else [line.split() for _, line in lines]


def read_grains(text: str, source: str = "data file") -> Grains:
    """The grains of a ``write_data`` file: positions, image flags and velocities."""
    atoms = _section(text, "Atoms")
    if not atoms:
        raise ParseError(f"{source}: no Atoms section (file cut short?)")
    try:
        arr = np.array([[float(v) for v in row[:10]] for row in atoms])
    except ValueError as err:
        raise ParseError(f"{source}: an Atoms line is not numbers: {err}") from None
    if arr.ndim != 2 or arr.shape[1] not in (7, 10) or not np.isfinite(arr).all():
        raise ParseError(f"{source}: Atoms lines must be id type diameter density x y z [ix iy iz]")
    image = arr[:, 7:10].astype(int) if arr.shape[1] == 10 else np.zeros((len(arr), 3), dtype=int)
    ids = arr[:, 0].astype(int)
    vel = np.zeros((len(arr), 6))
    rows = _section(text, "Velocities") or []
    if rows:
        try:
            v = np.array([[float(x) for x in row[:7]] for row in rows])
        except ValueError as err:
            raise ParseError(f"{source}: a Velocities line is not numbers: {err}") from None
        if v.ndim != 2 or v.shape[1] != 7 or len(v) != len(arr):
            raise ParseError(f"{source}: Velocities must list id vx vy vz wx wy wz for every atom")
        where = {int(i): k for k, i in enumerate(ids)}
        for row in v:
            k = where.get(int(row[0]))
            if k is None:
                raise ParseError(f"{source}: Velocities name atom {int(row[0])}, which Atoms does not list")
            vel[k] = row[1:]
    return Grains(ids, arr[:, 1].astype(int), arr[:, 2], arr[:, 3], arr[:, 4:7].copy(), image, vel)


@dataclass(frozen=True)
class Tiling:
    grains: Grains  # the tiled bed's grains, ids 1..n
    blocks: int
    block_grains: int
    dropped: int  # copies that would overlap an end wall of the bed


def tile(block: Grains, block_length: float, blocks: int) -> Tiling:
    """``blocks`` copies of a block periodic along x over [0, block_length), end to end.

    Each grain is first put back into the period by its unwrapped x (x plus
    its image flag times the period), so a grain written just outside the box
    or with a crossing count lands where it sits in the period; copies whose
    grain would cut an end wall (x = 0 or the bed's length) are dropped. The
    copies keep their grain's velocity; image flags are 0 (the bed is walled).
    """
    if set(np.unique(block.types)) - {1}:
        raise ParseError("a block holds soil grains (type 1) only")
    length = blocks * block_length
    unwrapped = block.pos[:, 0] + block.image[:, 0] * block_length
    x = unwrapped - np.floor(unwrapped / block_length) * block_length
    x = np.where(x >= block_length, x - block_length, x)  # floor's rounding at the period's end
    shifts = np.repeat(np.arange(blocks) * block_length, len(block))
    xs = np.tile(x, blocks) + shifts
    radius = np.tile(block.diameter, blocks) / 2
    keep = (xs - radius >= 0.0) & (xs + radius <= length)
    pos = np.tile(block.pos, (blocks, 1))
    pos[:, 0] = xs
    n = int(keep.sum())
    out = Grains(
        ids=np.arange(1, n + 1),
        types=np.tile(block.types, blocks)[keep],
        diameter=np.tile(block.diameter, blocks)[keep],
        density=np.tile(block.density, blocks)[keep],
        pos=pos[keep],
        image=np.zeros((n, 3), dtype=int),
        vel=np.tile(block.vel, (blocks, 1))[keep],
    )
    return Tiling(out, blocks, len(block), int((~keep).sum()))


def _num(value) -> str:
    return repr(float(value))  # shortest text that reads back the same double


def data_text(grains: Grains, box: dict, n_types: int, title: str) -> str:
    """A data file for ``read_data``: ``grains`` in ``box`` (xlo..zhi), ``n_types`` atom types."""
    lines = [
        f"gslrun: {title}",
        "",
        f"{len(grains)} atoms",
        f"{n_types} atom types",
        "",
        *(f"{_num(box[a + 'lo'])} {_num(box[a + 'hi'])} {a}lo {a}hi" for a in "xyz"),
        "",
        "Atoms",
        "",
    ]
    for i in range(len(grains)):
        numbers = (grains.diameter[i], grains.density[i], *grains.pos[i])
        flags = " ".join(str(int(f)) for f in grains.image[i])
        lines.append(f"{grains.ids[i]} {grains.types[i]} " + " ".join(_num(v) for v in numbers) + f" {flags}")
    lines += ["", "Velocities", ""]
    for i in range(len(grains)):
        lines.append(f"{grains.ids[i]} " + " ".join(_num(v) for v in grains.vel[i]))
    return "\n".join(lines) + "\n"
