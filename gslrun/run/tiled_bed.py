"""Beds made of copies of one settled block (the preset's ``bed_block_length``).

A block of that length, periodic along x (side walls and floor only), is
poured and settled by the bed's own rule at the bed's gravity and seed
(templates/tile_block_insert.j2, tile_block_settle.j2); Python copies it end
to end to the bed's length (:mod:`gslrun.run.bed_tiling`) and the copies
settle again between the bed's end walls for a few chunks
(tile_bed_settle.j2), which write ``bed.restart`` and ``bed.data`` as
bed_settle.j2 does. The re-settle is there because a data file keeps no
contact history. The block costs its grains times the whole settle rule, the
re-settle the bed's grains times a few chunks.
"""

from __future__ import annotations

import dataclasses
import math
import re
from pathlib import Path

from ..errors import ParseError, SolverError
from ..io.workspace import atomic_write_text
from ..scene import decks
from . import bed_tiling
from .bed import BedSpec, _settle_figures, bed_record, check_lost, settle_context
from .engine import LaunchProfile, run_deck, tail

BLOCK_DATA = "block.data"  # the settled block (scratch)
TILED_DATA = "tiled.data"  # its copies, before they settle again (scratch)
#: The re-settle's chunks, each as long as the bed settle's: at least two (the first is
#: never judged), at most as many as a bed poured whole settles at the least (its minimum
#: time), so a tiled bed never settles its full grain count for longer than a fresh one.
#: Its kinetic energy is that of the grains next to the end walls, which slide into the
#: room the dropped copies leave (docs/results/speed-and-cost.md, "Tiled beds").
RESETTLE_MIN_CHUNKS = 2
#: The re-settle's quiet is judged on the grains further than the bed's depth from the end
#: walls: nearer, the grains slide into the room the dropped copies leave. Measured on the
#: standard lunar 0.8 m bed at 1e7 Pa (docs/results/speed-and-cost.md, "Tiled beds"): in a
#: 6-chunk re-settle the median grain within 2 diameters of a wall moved 0.5 r, 3-5 diameters out
#: 0.04 r, 5-10 out (the bed is 7.5 deep) 0.004 r, further and at the seams 0.001 r. The
#: wheel starts an outer radius plus fidelity.end_margin_factor diameters from the wall.


def block_spec(spec: BedSpec) -> BedSpec:
    """The block's bed: the bed's cross-section, gravity and seed, the preset's block length."""
    block = spec.fidelity.bed_block_length
    if block is None:
        raise ValueError("block_spec needs a preset with bed_block_length")
    return dataclasses.replace(spec, dims=dataclasses.replace(spec.dims, length=block))


def block_context(spec: BedSpec) -> dict:
    """The block decks' context: the settle context of a bed as long as the block, its
    box exactly one period along x. Its fill region is that bed's (all grains inside it,
    clear of x = 0 and the period), so no two grains overlap across the period's ends and
    the block holds as many grains per metre as a bed poured whole."""
    bed_tiling.block_count(spec.dims.length, spec.fidelity.bed_block_length)  # refuse early
    ctx = settle_context(block_spec(spec))
    ctx["box"] = {**ctx["box"], "xlo": 0.0, "xhi": spec.fidelity.bed_block_length}
    ctx["block_data"] = BLOCK_DATA
    return ctx


def resettle_context(spec: BedSpec) -> dict:
    """The tiled bed's deck context: the bed's own settle context, a short settle."""
    ctx = settle_context(spec)
    ctx["blocks"] = bed_tiling.block_count(spec.dims.length, spec.fidelity.bed_block_length)
    ctx["max_chunks"] = max(RESETTLE_MIN_CHUNKS, ctx["min_chunks"])
    ctx["min_chunks"] = RESETTLE_MIN_CHUNKS
    ctx["tiled_data"] = TILED_DATA
    ctx["end_zone"] = spec.dims.depth
    return ctx


def _run(template: str, folder: Path, ctx: dict, profile: LaunchProfile, keep_as: str | None):
    """Run one deck in ``folder``; its stdout and log renamed ``keep_as.*`` unless None (the last deck's)."""
    run = run_deck(decks.render(template, folder / template.replace(".j2", ".in"), ctx), folder, profile)
    text = run.stdout_path.read_text(errors="replace")
    stdout = run.stdout_path
    if keep_as:
        for name in (run.stdout_path, run.log_path):
            name.replace(folder / f"{keep_as}.{name.name}")
        stdout = folder / f"{keep_as}.{run.stdout_path.name}"
    return run, text, stdout


def settle_tiled(spec: BedSpec, folder: Path, profile: LaunchProfile) -> dict:
    """Make the tiled bed of ``spec`` in ``folder``: the files and figures of :func:`gslrun.run.bed.settle_bed`,
    and the block's length, grains and steps, the re-settle's steps and the copies dropped at the end walls."""
    bctx, tctx = block_context(spec), resettle_context(spec)
    placed, placed_text, _ = _run(
        "tile_block_insert.j2", folder, bctx, dataclasses.replace(profile, ranks=1), "tile_block_insert"
    )
    settled, settled_text, block_stdout = _run("tile_block_settle.j2", folder, bctx, profile, "tile_block_settle")
    (folder / bctx["inserted"]).unlink(missing_ok=True)
    block_figs = _settle_figures(placed_text + settled_text)
    block_inserted = block_figs["n_inserted"] or block_figs["n_grains"]
    block_lost = block_inserted - block_figs["n_grains"]
    check_lost(block_lost, block_inserted, bctx, folder, block_stdout)
    block_path = folder / BLOCK_DATA
    if not block_path.is_file():
        raise SolverError("the block settle left no block.data", folder=folder, log_tail=tail(block_stdout))
    text = block_path.read_text(errors="replace")
    block = bed_tiling.read_grains(text, source=str(block_path))
    period = _period(text, block_path)
    if abs(period - spec.fidelity.bed_block_length) > bed_tiling.LENGTH_TOLERANCE:
        raise ParseError(f"{block_path}: the block's box is {period!r} m long, not {spec.fidelity.bed_block_length!r}")
    tiling = bed_tiling.tile(block, period, tctx["blocks"])
    title = f"{tctx['blocks']} copies of a {period:g} m block, {tiling.dropped} dropped at the end walls"
    atomic_write_text(
        folder / TILED_DATA, bed_tiling.data_text(tiling.grains, tctx["box"], tctx["contact"]["n_types"], title)
    )
    block_path.unlink()
    resettle, resettle_text, _ = _run("tile_bed_settle.j2", folder, tctx, profile, None)
    (folder / TILED_DATA).unlink(missing_ok=True)
    figs = _settle_figures(resettle_text)
    written = len(tiling.grains)
    lost = written - figs["n_grains"]
    check_lost(lost, written, tctx, folder, resettle.stdout_path)
    block_steps = block_figs["settle_chunks"] * bctx["chunk_steps"] + bctx["pour_steps"]
    resettle_steps = figs["settle_chunks"] * tctx["chunk_steps"]
    return bed_record(
        spec,
        folder,
        tctx,
        figs,
        resettle.stdout_path,
        {
            "n_lost_in_settling": int(tiling.blocks * block_lost + lost),
            "settle_wall_time_s": placed.wall_time_s + settled.wall_time_s + resettle.wall_time_s,
            "settle_chunks": figs["settle_chunks"],
            # the steps the bed's own grains were settled for; the block's are below
            "settle_steps": resettle_steps,
            "tiled": {
                "block_length": period,
                "blocks": tiling.blocks,
                "block_grains": tiling.block_grains,
                "block_settle_chunks": block_figs["settle_chunks"],
                "block_settle_steps": block_steps,
                "block_settled_quiet": block_figs["quiet"],
                "resettle_chunks": figs["settle_chunks"],
                "resettle_steps": resettle_steps,
                "dropped_at_end_walls": tiling.dropped,
                "end_zone": tctx["end_zone"],  # the quiet is judged beyond it (ke_per_grain_final)
                "ke_per_grain_whole_bed": _whole_bed_ke(resettle_text),
                "grain_steps": tiling.block_grains * block_steps + written * resettle_steps,
            },
        },
    )


_WHOLE_BED = re.compile(r"^GSLRUN_WHOLE_BED ke_per_grain=(\S+)", re.MULTILINE)


def _whole_bed_ke(text: str) -> float:
    m = _WHOLE_BED.search(text)
    if not m:
        raise ParseError("tiled bed settle log has no GSLRUN_WHOLE_BED line (run truncated?)")
    return float(m.group(1))


def _period(text: str, source: Path) -> float:
    """The x extent of a data file's box (its ``xlo xhi`` line)."""
    for line in text.splitlines()[:40]:
        parts = line.split()
        if parts[2:4] == ["xlo", "xhi"]:
            lo, hi = float(parts[0]), float(parts[1])
            if math.isfinite(lo) and math.isfinite(hi):
                return hi - lo
    raise ParseError(f"{source}: no xlo xhi line in its header")
