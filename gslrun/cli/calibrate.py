"""`gslrun calibrate`: the command function (registered by gslrun/cli/__init__.py).

It parses nothing itself beyond Typer's options, calls the library, prints a
short summary and the report's path. It catches nothing: the CLI layer turns
:class:`~gslrun.errors.GslrunError` into a message and an exit code.
"""

from __future__ import annotations

import logging
import shlex
import sys
from pathlib import Path
from typing import Optional

import typer

from ..calibration import options, session
from ..calibration.search import (
    DEFAULT_BUDGET,
    DEFAULT_METHOD,
    DEFAULT_PACKINGS,
    MAX_PACKINGS,
    METHODS,
    Point,
    fmt_params,
)
from ..calibration.session import PLAIN_PACKINGS
from ..model.presets import PRESETS
from .options import integer, positive_seconds, real

#: Most evaluations --search may be given (each is minutes of solver time).
MAX_BUDGET = 10_000

log = logging.getLogger(__name__)


def _command_line() -> str:
    """`gslrun calibrate ...` as typed (for the report and the tuned file's record)."""
    args = sys.argv[1:]
    if "calibrate" in args:
        args = args[args.index("calibrate") + 1 :]
    return " ".join(["gslrun calibrate", *(shlex.quote(a) for a in args)])


def _default_jobs() -> int:
    from ..io.procs import default_jobs

    return default_jobs(1)  # a calibration case runs on 1 rank


def calibrate_command(
    material: Optional[Path] = typer.Option(
        None,
        "--material",
        "-m",
        exists=True,
        dir_okay=False,
        readable=True,
        help="Material file (YAML) whose contact parameters are tested; its `targets:` are the lab "
        "values to match and its `search_bounds:` bound --search. Never modified. "
        "Default: the shipped FJS-1 (studies/materials/fjs1.yaml).",
    ),
    fidelity: str = typer.Option(
        "standard",
        "--fidelity",
        "-f",
        help=f"Fidelity preset of the wheel runs ({', '.join(PRESETS)}): the tests use its "
        "grain size and Young's modulus, since cohesion and rolling resistance do not scale "
        "exactly with grain size.",
    ),
    grain_diameter: Optional[float] = real(
        None,
        "--grain-diameter",
        metavar="<metres>",
        help="Mean grain DIAMETER [m] instead of the preset's, the preset's other values (Young's "
        "modulus, time step) kept: e.g. 0.007 for a 7 mm grain of the convergence studies "
        "(studies/convergence/). Default: the preset's grain.",
    ),
    search: bool = typer.Option(
        False,
        "--search",
        help="Tune sliding friction, rolling friction and cohesion energy density to the targets "
        f"(sequential linear response surfaces, at most {DEFAULT_BUDGET} evaluations by default, "
        "stopping once within tolerance) and write "
        "a NEW material file with a record of how it was obtained.",
    ),
    jobs: int = integer(
        _default_jobs(),
        "--jobs",
        "-j",
        ge=1,
        le=256,
        help="LIGGGHTS runs at once (the tests of one evaluation, and the first design of a search, run in parallel).",
    ),
    out: Optional[Path] = typer.Option(
        None,
        "--out",
        "-o",
        file_okay=False,
        help="Output folder: report.md/json, figures, the case folders (cases/) and any tuned "
        "material. Default: runs/calibration/<material>-<fidelity>. A rerun reuses finished "
        "cases.",
    ),
    stresses: str = typer.Option(
        "2,5,10",
        "--stresses",
        help="Normal stresses of the direct shear tests, in kPa, comma-separated (at least three).",
    ),
    budget: int = integer(
        DEFAULT_BUDGET,
        "--budget",
        ge=5,
        le=MAX_BUDGET,
        help="Most evaluations --search may spend (one evaluation = bulk density + every shear test).",
    ),
    packings: Optional[int] = integer(
        None,
        "--packings",
        ge=1,
        le=MAX_PACKINGS,
        help=f"Independent packings per evaluation (insertion seeds seed_offset 0..N-1), reported as "
        f"their mean with each packing and the spread. Default: {PLAIN_PACKINGS} for a plain "
        f"calibration, {DEFAULT_PACKINGS} per --search evaluation.",
    ),
    method: str = typer.Option(
        DEFAULT_METHOD,
        "--method",
        help="Search method: " + ", ".join(METHODS) + " (see docs/explanation/calibration-search.md).",
    ),
    stop_at_tolerance: bool = typer.Option(
        True,
        "--stop-at-tolerance/--spend-budget",
        help="Stop --search at the first evaluation within tolerance on all three quantities "
        "(bulk density 3 %, phi 1.5 deg, c 15 % or 0.5 kPa), or spend the whole budget.",
    ),
    ranks: int = integer(
        1,
        "--ranks",
        ge=1,
        le=256,
        help="MPI ranks per LIGGGHTS run: 1 (cases run side by side "
        "with --jobs; more ranks are refused, see docs/reference/calibration-tests.md).",
    ),
    timeout: float = real(3600.0, "--timeout", callback=positive_seconds, help="Wall-time limit per LIGGGHTS run [s]."),
    assignments: Optional[list[str]] = typer.Option(
        None,
        "--set",
        metavar="FIELD=VALUE",
        help="Change a field of the fidelity preset, as a study's fidelity does (repeatable), e.g. "
        "--set youngs_modulus=2e7 --set rayleigh_fraction=0.15.",
    ),
) -> None:
    """Calibrate a DEM soil: loose-pour bulk density and direct shear tests in LIGGGHTS.

    Runs the minimum bulk density test (loose pour into a mould, strike-off)
    and direct shear tests at each normal stress (split box, servo top
    plate, slow constant-rate shear), fits Mohr-Coulomb through the peaks,
    and reports measured versus target (bulk density, cohesion c, friction
    angle phi) with errors and the source of each target; targets marked
    assumed in the material file are flagged. With --search it tunes the
    contact parameters within the file's bounds and writes a new material
    file next to the report.
    """
    setup = options.prepare(
        material,
        fidelity,
        grain_diameter,
        stresses,
        out,
        list(assignments or []),
        method=method,
        ranks=ranks,
        timeout=timeout,
        search=search,
    )
    if setup.grain_note is not None:
        typer.echo(setup.grain_note)
    mat, settings, out = setup.material, setup.settings, setup.out

    done = session.calibrate(
        mat,
        setup.material_file,
        settings,
        out,
        jobs,
        setup.profile,
        _command_line(),
        search=search,
        packings=packings,
        budget=budget,
        method=method,
        stop_at_tolerance=stop_at_tolerance,
        on_start=_start_line(mat, settings, search, budget, method, jobs),
        on_point=_print_point,
    )
    _print_outcome(done, out, search)


def _start_line(mat, settings, search: bool, budget: int, method: str, jobs: int):
    """What a calibration says as it starts, once its packings are known."""

    def started(packings: int) -> None:
        if search:
            typer.echo(
                f"searching {mat.name} at fidelity {settings.fidelity.name}: budget {budget} "
                f"evaluations x {packings} packing{'s' if packings > 1 else ''}, method {method}, "
                f"{jobs} LIGGGHTS runs at a time"
            )
        else:
            typer.echo(
                f"calibrating {mat.name} at fidelity {settings.fidelity.name}: "
                f"{len(settings.normal_stresses)} shear tests + bulk density, {packings} packing(s), "
                f"{jobs} LIGGGHTS runs at a time"
            )

    return started


def _print_outcome(done, out: Path, search: bool) -> None:
    """The comparison with the targets, where the report is and (after a search) the tuned file."""
    if search:
        typer.echo(f"  stopped: {done.stopped_because}; best #{done.best_index}")
        if done.tuned_was_there:
            typer.echo(f"tuned material already written by an earlier run: {done.tuned_material}")
    for row in done.report["comparison"]:
        tgt = "-" if row["target"] is None else f"{row['target']:.4g}"
        err = "" if row["relative_error"] is None else f" ({100 * row['relative_error']:+.0f} %)"
        flag = " [target assumed]" if row["assumed"] else ""
        spread = f" (spread {row['spread']:.3g} over {len(row['packings'])})" if len(row["packings"]) > 1 else ""
        typer.echo(f"  {row['label']:<28} {row['measured']:10.4g} {row['unit']:<6}{spread} target {tgt}{err}{flag}")
    typer.echo(f"report: {out / 'report.md'} ({done.elapsed_s:.0f} s)")
    if search:
        typer.echo(f"tuned material: {done.tuned_material}")


def _print_point(pt: Point) -> None:
    """One line per point a search measured."""
    if pt.failed:
        typer.echo(f"  #{pt.index}: {fmt_params(pt.parameters)} FAILED (left out of the models): {pt.failed}")
        return
    m = pt.measured
    spread = ""
    if len(pt.packings) > 1:
        sp = pt.spread()
        spread = (
            f" [spread {sp['min_bulk_density']:.0f} kg/m3, {sp['cohesion'] / 1e3:.2f} kPa, "
            f"{sp['friction_angle']:.1f} deg]"
        )
    typer.echo(
        f"  #{pt.index}: {fmt_params(pt.parameters)} -> bulk {m['min_bulk_density']:.0f} kg/m3, "
        f"c {m['cohesion'] / 1e3:.2f} kPa, phi {m['friction_angle']:.1f} deg{spread}"
        + (" within tolerance" if pt.within_tolerance else "")
        + ("" if pt.settled else " AGITATED: a packing jittered instead of settling (left out of the models)")
        + (" (reused)" if pt.reused else f" ({pt.wall_time_s:.0f} s)")
    )
