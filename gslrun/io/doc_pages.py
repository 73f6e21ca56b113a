"""The documentation's pages, shipped with the package: `gslrun docs`.

Help texts, messages and reports name pages as a checkout holds them
(``docs/how-to/run-on-slurm.md``); an installed gslrun carries the same
pages (``gslrun/docs``, see :mod:`gslrun.io.shipped`), so a page is found by
that name, by its path under docs/ with or without ``.md``
(``how-to/run-on-slurm``), or by its file name alone when only one page
has it (``run-on-slurm``).
"""

from __future__ import annotations

import difflib
from pathlib import Path

from ..errors import ConfigError
from . import shipped

#: The pages shipped (pyproject.toml's package data of gslrun.docs): index and tutorial, the
#: how-to, reference, explanation and results pages, the calibration reports.
PATTERNS = ("*.md", "*/*.md", "calibration/*/report.md")
#: The order `gslrun docs` lists them in: as docs/index.md maps them.
ORDER = ("", "how-to", "reference", "explanation", "results", "calibration")


def pages() -> dict[str, Path]:
    """Every page by its topic: its path under docs/ without ``.md`` (``how-to/run-on-slurm``)."""
    root = shipped_dir()
    found = {p.relative_to(root).with_suffix("").as_posix(): p for pattern in PATTERNS for p in root.glob(pattern)}

    def place(topic: str) -> tuple[int, str]:
        folder = topic.split("/", 1)[0] if "/" in topic else ""
        return (ORDER.index(folder) if folder in ORDER else len(ORDER), topic)

    return {t: found[t] for t in sorted(found, key=place) if found[t].is_file()}


def shipped_dir() -> Path:
    return shipped.shipped_dir("docs")


def topic_of(name: str) -> str:
    """``name`` as a topic: ``docs/`` and ``../`` in front, ``.md`` and an ``#anchor`` behind dropped."""
    text = name.strip().split("#", 1)[0].strip().replace("\\", "/")
    while text.startswith(("../", "./")):
        text = text.split("/", 1)[1]
    text = text.removeprefix("docs/").strip("/")
    return text.removesuffix(".md")


def find(name: str) -> Path:
    """The page ``name`` names (see the module's docstring); a clear error if none or several."""
    found = pages()
    topic = topic_of(name)
    if topic in found:
        return found[topic]
    by_file = [t for t in found if t.rsplit("/", 1)[-1] == topic]
    if len(by_file) == 1:
        return found[by_file[0]]
    if by_file:
        raise ConfigError(f"{name!r}: several pages have that name: {', '.join(by_file)}; give one of these")
    close = difflib.get_close_matches(topic, list(found), n=3, cutoff=0.5)
    hint = f"; did you mean {' or '.join(close)}?" if close else ""
    raise ConfigError(f"{name!r}: no such page{hint} (`gslrun docs` lists them)")


def title(path: Path) -> str:
    """A page's first heading, without its ``#``."""
    for line in path.read_text(encoding="utf-8").splitlines():
        if line.startswith("#"):
            return line.lstrip("#").strip()
    return ""
