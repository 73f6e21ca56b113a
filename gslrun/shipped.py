"""Where the files shipped with gslrun are: the deck templates, the example
studies and their materials.

In the repository they stay at its top level (``templates/``, ``studies/``);
a built wheel carries them inside the package (``gslrun/templates``,
``gslrun/studies``, mapped by ``[tool.setuptools.package-dir]`` in
pyproject.toml). :func:`shipped_dir` is the one place that knows both, so a
checkout, an editable install and a wheel install find the same files.
"""

from __future__ import annotations

from pathlib import Path

from .errors import ConfigError

_PACKAGE = Path(__file__).resolve().parent
KINDS = ("templates", "studies")
#: The material `gslrun calibrate` and `gslrun bench` use unless given one.
DEFAULT_MATERIAL = "fjs1"
#: The example `gslrun init` copies unless given one.
DEFAULT_EXAMPLE = "quick"


def shipped_dir(kind: str) -> Path:
    """The folder of shipped ``kind`` (``templates`` or ``studies``).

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


#: Folders of shipped YAML files that are not studies: materials and benchmark plans.
NOT_STUDIES = ("materials", "plans")


def examples() -> dict[str, Path]:
    """The shipped example studies by name (their file's stem), materials and benchmark plans left out."""
    root = shipped_dir("studies")
    files = sorted(p for p in root.rglob("*.yaml") if not set(NOT_STUDIES) & set(p.relative_to(root).parts))
    return {p.stem: p for p in files}


def example_path(name: str = DEFAULT_EXAMPLE) -> Path:
    """A shipped example study by name (``quick``, ``omura2025``, ...)."""
    found = examples()
    if name not in found:
        raise ConfigError(f"--from {name!r}: no such example; choose one of {', '.join(found)}")
    return found[name]
