"""`gslrun init`: start a study of one's own from a shipped example.

The example's text is copied with its comments; only its ``name:`` and
``material:`` lines change. Beside it go a short copy of the material it
names (its values, pointing to the shipped file for where they came from:
:mod:`gslrun.plan.short_material`) and the files the example needs (the measured
files of ``predict-example``), so the study runs from its new folder. The
example Slurm profile can be written too. Nothing existing is overwritten.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

from .. import __version__
from ..errors import ConfigError
from ..io import shipped
from ..io.yamlio import load_yaml
from .short_material import short_material

STUDY_FILE = "study.yaml"


@dataclass(frozen=True)
class Started:
    """What `gslrun init` wrote."""

    study: Path
    material: Path
    files: tuple[Path, ...]  # the example's other files, copied beside the study
    profile: Path | None  # the example Slurm profile, if asked for
    then: str | None  # what to run after the dry run, if the example says


def init_study(
    folder: Path, example: str = shipped.DEFAULT_EXAMPLE, name: str | None = None, profile: Path | None = None
) -> Started:
    """Write ``folder/study.yaml``, its material and the example's files from the shipped ``example``.

    The study is named ``name`` (default: the folder's name), which names
    its output folder ``runs/<name>``. With ``profile``, the example Slurm
    profile is written there too. Nothing is written if any of these exists.
    """
    from .study import _study_name

    chosen, source = shipped.user_example(example)
    material_src = (source.parent / load_yaml(source)["material"]).resolve()
    folder = Path(folder)
    field = "--name" if name is not None else f"{folder}: the folder's name (give --name)"
    name = name if name is not None else folder.resolve().name
    try:
        _study_name(name)
    except ValueError as err:
        raise ConfigError(f"{field}: {err}") from None
    study_dst, material_dst = folder / STUDY_FILE, folder / material_src.name
    companions = [(source.parent / f, folder / f) for f in chosen.files]
    targets = [study_dst, material_dst, *(dst for _, dst in companions)] + ([Path(profile)] if profile else [])
    _refuse_existing(targets)
    text = _with_value(_with_value(source.read_text(), "name", name, source), "material", material_dst.name, source)
    header = (
        f"# Started by `gslrun init` (gslrun {__version__}) from the shipped example "
        f"{example!r}; the material is {material_dst.name}, next to this file.\n"
    )
    try:
        folder.mkdir(parents=True, exist_ok=True)
        _write_new(material_dst, short_material(material_src))
        for src, dst in companions:
            _write_new(dst, src.read_text(encoding="utf-8"))
        _write_new(study_dst, header + text)
        written_profile = write_slurm_profile(profile) if profile is not None else None
    except FileExistsError as err:
        raise ConfigError(f"{err.filename} already exists; nothing more written") from None
    except OSError as err:
        raise ConfigError(f"{folder}: cannot write the study there: {err.strerror}") from None
    then = chosen.then.format(folder=folder, study=study_dst) if chosen.then else None
    return Started(study_dst, material_dst, tuple(dst for _, dst in companions), written_profile, then)


def write_slurm_profile(path: Path) -> Path:
    """Write the example Slurm profile (docs/how-to/run-on-slurm.md's) to ``path``, never over a file."""
    path = Path(path)
    _refuse_existing([path])
    try:
        _write_new(path, shipped.slurm_profile_path().read_text(encoding="utf-8"))
    except FileExistsError:
        raise ConfigError(f"{path} already exists; nothing written") from None
    except OSError as err:
        raise ConfigError(f"{path}: cannot write the Slurm profile there: {err.strerror}") from None
    return path


def _refuse_existing(paths: list[Path]) -> None:
    existing = [str(p) for p in paths if p.exists() or p.is_symlink()]
    if existing:
        raise ConfigError(
            f"{' and '.join(existing)} already exist{'s' if len(existing) == 1 else ''}; "
            "nothing written (choose another folder, or move them away)"
        )


def _with_value(text: str, key: str, value: str, source: Path) -> str:
    """``text`` with the top-level ``key:`` line's value replaced, its comment kept."""
    import json

    import yaml

    if yaml.safe_load(value) != value:  # `2024`, `true`, `1e3`: quoted, to stay a string
        value = json.dumps(value)
    pattern = re.compile(rf"^({re.escape(key)}:[ \t]*)[^#\n]*?([ \t]*(#.*)?)$", re.M)
    new, count = pattern.subn(lambda m: f"{m.group(1)}{value}{m.group(2)}", text, count=1)
    if count != 1:  # a shipped example always has both keys at the top level
        raise ConfigError(f"{source}: no top-level `{key}:` line to set")
    return new


def _write_new(path: Path, text: str) -> None:
    with open(path, "x", encoding="utf-8") as handle:
        handle.write(text)
