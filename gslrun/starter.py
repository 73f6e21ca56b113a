"""`gslrun init`: start a study of one's own from a shipped example.

The example's text is copied with its comments; only its ``name:`` and
``material:`` lines change, and the material file it names is copied next
to it. Nothing existing is overwritten.
"""

from __future__ import annotations

import re
from pathlib import Path

from . import __version__, shipped
from .errors import ConfigError
from .yamlio import load_yaml

STUDY_FILE = "study.yaml"


def init_study(folder: Path, example: str = shipped.DEFAULT_EXAMPLE, name: str | None = None) -> tuple[Path, Path]:
    """Write ``folder/study.yaml`` and its material from the shipped ``example``.

    The study is named ``name`` (default: the folder's name), which names
    its output folder ``runs/<name>``. Returns the study file and the
    material file written.
    """
    from .study import _study_name

    source = shipped.example_path(example)
    material_src = (source.parent / load_yaml(source)["material"]).resolve()
    folder = Path(folder)
    field = "--name" if name is not None else f"{folder}: the folder's name (give --name)"
    name = name if name is not None else folder.resolve().name
    try:
        _study_name(name)
    except ValueError as err:
        raise ConfigError(f"{field}: {err}") from None
    study_dst, material_dst = folder / STUDY_FILE, folder / material_src.name
    existing = [str(p) for p in (study_dst, material_dst) if p.exists() or p.is_symlink()]
    if existing:
        raise ConfigError(
            f"{' and '.join(existing)} already exist{'s' if len(existing) == 1 else ''}; "
            "nothing written (choose another folder, or move them away)"
        )
    text = _with_value(_with_value(source.read_text(), "name", name, source), "material", material_dst.name, source)
    header = (
        f"# Started by `gslrun init` (gslrun {__version__}) from the shipped example "
        f"{example!r}; the material is {material_dst.name}, next to this file.\n"
    )
    try:
        folder.mkdir(parents=True, exist_ok=True)
        _write_new(material_dst, material_src.read_text())
        _write_new(study_dst, header + text)
    except FileExistsError as err:
        raise ConfigError(f"{err.filename} already exists; nothing more written") from None
    except OSError as err:
        raise ConfigError(f"{folder}: cannot write the study there: {err.strerror}") from None
    return study_dst, material_dst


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
