"""The tool commands: the scaling law by hand (scale), the set-up (doctor, init, docs, presets), the
benchmark and one wheel run on its own. Each parses its options, makes one library call and prints."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Optional

import typer

from ..errors import ConfigError
from ..io import shipped
from ..io.schema_types import SEED_MAX
from ..model.geometry import WheelGeometry
from . import views
from .options import MAX_JOBS, integer, real
from .views import err, out


def scale(
    gravity: str = typer.Option("moon", help="Target gravity: moon, earth, mars, or m/s2."),
    mass: float = real(WheelGeometry().mass, help="Wheel mass M, kg."),
    diameter: float = real(WheelGeometry().diameter, help="Rim diameter D, m."),
    width: float = real(WheelGeometry().width, help="Wheel width B, m."),
    omega: str = typer.Option("pi", help="Angular velocity omega, rad/s or a multiple of pi ('2 pi'), as predict."),
    theta: float = real(0.0, help="Slope, degrees (positive climbs)."),
    alpha: Optional[float] = real(None, help="Gravity factor; default: an Earth-gravity test."),
    beta: float = real(1.0, help="Mass factor."),
    gamma: float = real(1.0, help="Length factor."),
    as_json: bool = typer.Option(False, "--json", help="Print JSON for scripts."),
) -> None:
    """Print the test condition that predicts a target, by the scaling law (Eq. 4)."""
    from ..analysis.scale import scaled_test

    scaled = scaled_test(gravity, mass, diameter, width, omega, theta, alpha, beta, gamma)
    if as_json:
        print(json.dumps(scaled.as_json(), indent=2))
        return
    views.print_scale(scaled)


def doctor() -> None:
    """Check that LIGGGHTS, MPI and stdbuf are installed, with their versions."""
    from ..run import doctor as checks

    found = checks.diagnose()
    views.print_doctor(found, checks.HINTS)
    if found.missing:
        err.print(f"missing: {', '.join(found.missing)}. Install them as shown, then run `gslrun doctor` again.")
        raise typer.Exit(3)


def presets_cmd(
    markdown: bool = typer.Option(False, "--markdown", help="Print a Markdown table (docs/reference/presets.md)."),
    sinkage: Optional[float] = real(
        None,
        help="Sinkage h for the contact patch, m; default: 13.3 mm, measured on a 7 mm scene "
        "(docs/reference/presets.md).",
    ),
) -> None:
    """List the fidelity presets: grain DIAMETER, stiffness, time step, bed, and how fine each is
    against the paper's wheel (grouser height and width in grains, grains under the contact patch)."""
    from ..scene.resolution import PATCH_SINKAGE, markdown_lines, patch_note, preset_table

    h = PATCH_SINKAGE if sinkage is None else sinkage
    lines = markdown_lines(preset_table(sinkage=h))
    if markdown:
        print("\n".join(lines))
    else:
        views.print_presets(lines)
    out.print(patch_note(sinkage=h), highlight=False, markup=False, soft_wrap=True)


def init_cmd(
    folder: Optional[Path] = typer.Argument(
        None, help="Folder for the new study (made if missing); not needed with --list or --slurm-profile alone."
    ),
    example: str = typer.Option(
        shipped.DEFAULT_EXAMPLE,
        "--from",
        help="The example to start from: " + ", ".join(e.name for e in shipped.USER_EXAMPLES) + " (--list says "
        "what each is).",
    ),
    name: Optional[str] = typer.Option(
        None, help="The study's name (its output folder is runs/<name>); default: the folder's name."
    ),
    slurm_profile: Optional[Path] = typer.Option(
        None,
        "--slurm-profile",
        metavar="FILE.yaml",
        help="Write the example Slurm profile to FILE.yaml, for sweep --executor slurm --cluster FILE.yaml "
        "(docs/how-to/run-on-slurm.md); with or without a study.",
    ),
    list_examples: bool = typer.Option(False, "--list", help="List the examples to start from, and exit."),
) -> None:
    """Start a study of your own: a shipped example's study file, a short copy of its material (the values,
    pointing to the shipped file for where they came from) and any file it needs, in FOLDER.

    Existing files are never overwritten. Edit FOLDER/study.yaml, then sweep it.
    """
    from ..plan.starter import init_study, write_slurm_profile
    from ..plan.study_checks import check_output_dir

    if list_examples:
        views.print_examples(shipped.USER_EXAMPLES, shipped.DEFAULT_EXAMPLE)
        return
    if folder is None and slurm_profile is None:
        raise ConfigError("give a FOLDER for the new study (or --slurm-profile FILE.yaml, or --list)")
    if folder is not None:
        check_output_dir(folder, "FOLDER")
        lines = views.init_lines(init_study(folder, example, name, profile=slurm_profile))
    else:
        profile = write_slurm_profile(slurm_profile)
        lines = [
            f"Slurm profile: {profile}",
            f"next: edit it for your site, then gslrun sweep STUDY --executor slurm --cluster {profile} --dry-run",
        ]
    out.print("\n".join(lines), highlight=False, markup=False, soft_wrap=True)


def docs_cmd(
    page: Optional[str] = typer.Argument(
        None,
        help="The page: as messages name it (docs/how-to/run-on-slurm.md), its path under docs/ "
        "(how-to/run-on-slurm) or its name alone (run-on-slurm). Default: list the pages.",
    ),
    path: bool = typer.Option(False, "--path", help="Print where the page's file is instead of its text."),
) -> None:
    """Print a page of the documentation (Markdown), shipped with gslrun; without PAGE, list them."""
    from ..io import doc_pages

    if page is None:
        if path:
            print(doc_pages.shipped_dir())
            return
        views.print_doc_pages(doc_pages.shipped_dir(), doc_pages.pages(), doc_pages.title)
        return
    found = doc_pages.find(page)
    print(found if path else found.read_text(encoding="utf-8"), end="\n" if path else "")


def bench_cmd(
    quick: bool = typer.Option(
        False, "--quick", help="The shipped quick plan: tiny scenes, the pipeline in about a minute."
    ),
    plan_file: Optional[Path] = typer.Option(
        None,
        "--plan",
        help="A benchmark plan (YAML, like the shipped studies/benchmarks/plans/full.yaml). "
        "Default: the shipped full plan.",
    ),
    section: list[str] = typer.Option(
        None,
        "--section",
        "-s",
        help="Run only these sections (repeatable): knobs, presets, gsl, stability, spread, frozen. Default: all.",
    ),
    folder: Path = typer.Option(Path("runs/bench"), "--out", help="Folder for points, tables and plots."),
    material: Optional[Path] = typer.Option(
        None, help="Material file. Default: the shipped FJS-1 (studies/materials/fjs1.yaml)."
    ),
    jobs: int = integer(
        1,
        "--jobs",
        "-j",
        ge=1,
        le=MAX_JOBS,
        help="Runs at once. 1 keeps wall times comparable; more share the cores.",
    ),
    report_only: bool = typer.Option(
        False, "--report-only", help="Run nothing: rewrite the tables from the finished points."
    ),
    candidate: list[str] = typer.Option(
        None,
        "--try",
        help="A candidate scene for the spread section, as 'NAME: field=value, ...' changes to the base "
        "preset (repeatable), e.g. --try 'finer: particle_radius=0.00425'.",
    ),
) -> None:
    """Benchmark runtime against error: fidelity knobs, presets, GSL error, stability.

    Every point is a real wheel run, kept under --out (verified, reused by a
    rerun; one benchmark at a time per folder). Prints where the tables
    (Markdown and CSV) and the Pareto plot went.
    """
    from ..analysis import bench
    from ..model.materials import load_material
    from ..plan.study_checks import check_output_dir
    from ..run import engine

    check_output_dir(folder, "--out")
    sections = bench.sections_named(section)
    if not report_only:
        engine.check_installed(ranks=1)
    plan = bench.plan_from_options(quick, plan_file, candidate)
    written = bench.run_bench(
        load_material(material or shipped.material_path()),
        folder,
        plan,
        sections,
        jobs=jobs,
        on_progress=lambda msg: out.print(msg, highlight=False, markup=False),
        run=not report_only,
    )
    for name, path in written.items():
        out.print(f"{name}: {path}", highlight=False, markup=False)


def wheel_run_cmd(
    case: Path = typer.Option(..., "--case", help="Folder of the run (deck, log, series.csv, meta.json)."),
    beds: Path = typer.Option(..., "--beds", help="Bed cache folder."),
    fidelity: str = typer.Option("standard", help="Fidelity preset."),
    material: Optional[Path] = typer.Option(None, help="Material file. Default: the shipped FJS-1."),
    gravity: float = real(1.635, help="m/s2"),
    theta: float = real(0.0, help="Slope, degrees (> 0 climbs)."),
    omega: str = typer.Option("pi", help="rad/s, or a multiple of pi ('2 pi')."),
    mass: Optional[float] = real(None, help="Wheel mass, kg; default: the standard wheel's."),
    sink: float = real(0.4, help="Sink-in time, s."),
    drive: float = real(1.5, help="Driving time, s."),
    interval: Optional[float] = real(None, help="Output interval, s; default: the preset's."),
    seed: int = integer(1, ge=0, le=SEED_MAX, help="Bed seed."),
    launch_slip: float = real(
        1.0, "--launch-slip", ge=0.0, le=1.0, help="Slip the drive starts at: V = (1 - s) omega D/2 (1: from rest)."
    ),
    ranks: int = integer(1, ge=1, le=MAX_JOBS, help="MPI ranks."),
    vtk: bool = typer.Option(False, "--vtk", help="Write VTK/STL frames to CASE/post."),
    assignments: list[str] = typer.Option(
        None, "--set", metavar="FIELD=VALUE", help="Override a fidelity field, e.g. freeze_beyond=1.0 (repeatable)."
    ),
) -> None:
    """One wheel run on its own, outside a study (a developer's tool; studies use `gslrun sweep`).

    Its progress goes to stderr, the summary (grains, wall times, steady
    values) to stdout as JSON.
    """
    from ..batch.single_run import run_one, spec_from_options

    spec = spec_from_options(
        case,
        beds,
        fidelity=fidelity,
        material=material,
        gravity=gravity,
        theta=theta,
        omega=omega,
        mass=mass,
        sink=sink,
        drive=drive,
        interval=interval,
        seed=seed,
        launch_slip=launch_slip,
        vtk=vtk,
        assignments=assignments or [],
    )
    print(json.dumps(run_one(spec, case, beds, ranks), indent=1))
