"""Where the files shipped with gslrun are: the deck templates, the example
studies and their materials, the example Slurm profile, the documentation's
pages.

In the repository they stay at its top level (``templates/``, ``studies/``,
``docs/``); a built wheel carries them inside the package (``gslrun/templates``,
``gslrun/studies``, ``gslrun/docs``, mapped by ``[tool.setuptools.package-dir]``
in pyproject.toml). :func:`shipped_dir` is the one place that knows both, so a
checkout, an editable install and a wheel install find the same files.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import gslrun

from ..errors import ConfigError

#: The package's folder (a wheel holds templates/, studies/ and docs/ in it; a checkout beside it).
_PACKAGE = Path(gslrun.__file__).resolve().parent
KINDS = ("templates", "studies", "docs")
#: The material `gslrun calibrate` and `gslrun bench` use unless given one.
DEFAULT_MATERIAL = "fjs1"
#: The example `gslrun init` copies unless given one.
DEFAULT_EXAMPLE = "quick"


def shipped_dir(kind: str) -> Path:
    """The folder of shipped ``kind`` (``templates``, ``studies`` or ``docs``).

    Inside the installed package (a wheel), else at the top level of the
    repository the package sits in (a checkout or an editable install).
    """
    if kind not in KINDS:
        raise ValueError(f"unknown kind of shipped files {kind!r}")
    for folder in (_PACKAGE / kind, _PACKAGE.parent / kind):
        if folder.is_dir():
            return folder
    raise ConfigError(
        f"the shipped {kind}/ folder is missing: neither {_PACKAGE / kind} nor "
        f"{_PACKAGE.parent / kind} exists; reinstall gslrun"
    )


def material_path(name: str = DEFAULT_MATERIAL) -> Path:
    """A shipped material file by name (``fjs1``)."""
    path = shipped_dir("studies") / "materials" / f"{name}.yaml"
    if not path.is_file():
        raise ConfigError(f"no shipped material {name!r} (in {path.parent})")
    return path


#: Folders of shipped YAML files that are not studies: materials, benchmark plans, machine figures,
#: the Slurm profile.
NOT_STUDIES = ("materials", "plans", "machines", "slurm")


def examples() -> dict[str, Path]:
    """Every shipped study by name (their file's stem), the folders of NOT_STUDIES left out: the user's
    examples and the project's own benchmark, convergence, regime and regression studies."""
    root = shipped_dir("studies")
    files = sorted(p for p in root.rglob("*.yaml") if not set(NOT_STUDIES) & set(p.relative_to(root).parts))
    return {p.stem: p for p in files}


@dataclass(frozen=True)
class Example:
    """A shipped study a user may start from (`gslrun init --from NAME`)."""

    name: str
    file: str  # under studies/
    about: str
    #: files beside the study it needs, copied with it (its material is found from its `material:`)
    files: tuple[str, ...] = ()
    #: what to run next, beyond the dry run: {folder} and {study} are the copies' paths
    then: str | None = None


#: The examples `gslrun init` offers; the other shipped studies are the project's own
#: (benchmarks, convergence, regime campaigns, the golden study) and stay out of it.
USER_EXAMPLES = (
    Example(
        "quick",
        "quick.yaml",
        "2 lunar conditions at the coarse quick preset, each predicted by the GSL Earth test and the "
        "reduced-weight baseline: 6 runs, a few minutes",
    ),
    Example(
        "omura2025",
        "omura2025.yaml",
        "the paper's study at its 10 kg wheel (mass inferred), which sinks and slips: 10 lunar conditions "
        "(omega pi and 2 pi, slopes -10 to +10 deg) with their GSL Earth tests, 3 seeds, standard preset: "
        "60 runs",
    ),
    Example(
        "omura2025-light-wheel",
        "omura2025-light-wheel.yaml",
        "the paper's study at an assumed 3 kg wheel, which rides on the grain tops: the light-wheel "
        "results were made with it; 60 runs",
    ),
    Example(
        "omura2025-fixed-cohesion",
        "omura2025-fixed-cohesion.yaml",
        "omura2025-light-wheel (3 kg wheel) with a cohesion that does not scale with gravity (a physical "
        "bond): its lunar runs; the Earth tests are the light-wheel study's, adopted when it ran beside it",
    ),
    Example(
        "scaled-wheel",
        "scaled-wheel.yaml",
        "3 of the paper's conditions predicted from Earth tests of smaller wheels (gamma 0.5 and 0.75) "
        "and of the paper's own (gamma 1), 3 seeds",
    ),
    Example(
        "predict-example",
        "examples/predict-example.yaml",
        "one lunar condition at the tiny preset with its GSL Earth test, and those two runs exported "
        "as the measured files gslrun predict maps",
        files=("predict-example-earth.csv", "predict-example-moon.csv"),
        then="gslrun predict {folder}/predict-example-earth.csv --study {study} "
        "--against {folder}/predict-example-moon.csv",
    ),
)


def user_example(name: str = DEFAULT_EXAMPLE) -> tuple[Example, Path]:
    """An example `gslrun init` offers, by name, and its study file."""
    found = {e.name: e for e in USER_EXAMPLES}
    if name not in found:
        what = "not an example to start from" if name in examples() else "no such example"
        raise ConfigError(
            f"--from {name!r}: {what}; choose one of {', '.join(found)} (gslrun init --list describes them)"
        )
    example = found[name]
    path = shipped_dir("studies") / example.file
    if not path.is_file():
        raise ConfigError(f"the shipped example {name!r} is missing ({path}); reinstall gslrun")
    return example, path


def slurm_profile_path() -> Path:
    """The example Slurm profile (docs/how-to/run-on-slurm.md's)."""
    path = shipped_dir("studies") / "slurm" / "site.yaml"
    if not path.is_file():
        raise ConfigError(f"the shipped Slurm profile is missing ({path}); reinstall gslrun")
    return path
