"""Every page a command, a message or a shipped file points to (docs/...md) is shipped and
found by `gslrun docs` (issue 38 item 5); tests/test_install.py checks the same from a wheel."""

import re
import subprocess
import tomllib
from pathlib import Path

import pytest
from typer.testing import CliRunner

from gslrun.cli import app
from gslrun.errors import ConfigError
from gslrun.io import doc_pages

ROOT = Path(__file__).resolve().parent.parent
runner = CliRunner()
#: a page named in text: docs/how-to/run-on-slurm.md (not a `git show <commit>:docs/...` of history)
POINTER = re.compile(r"(?<![:\w/])docs/[A-Za-z0-9_./-]+\.md")
#: The one stale pointer left: the bed deck's comment names a page since split up. The
#: template's text is hashed into every bed's key, so it changes with the next re-key.
KNOWN_STALE = {("templates/bed_insert.j2", "docs/resolution.md")}


def pointers() -> set[tuple[str, str]]:
    """(file, page) for every page named in the package's code, the templates and the shipped studies."""
    files = [*(ROOT / "gslrun").rglob("*.py"), *(ROOT / "templates").glob("*.j2"), *(ROOT / "studies").rglob("*.yaml")]
    return {
        (f.relative_to(ROOT).as_posix(), m.group(0))
        for f in files
        for m in POINTER.finditer(f.read_text(encoding="utf-8"))
    }


def test_the_pointers_are_many_and_every_one_is_a_shipped_page():
    found = pointers()
    assert len({page for _, page in found}) >= 25  # the grep finds what it should
    assert ("gslrun/cli/__init__.py", "docs/how-to/run-on-slurm.md") in found
    missing = {(f, page) for f, page in found if not _resolves(page)}
    assert missing == KNOWN_STALE


def _resolves(page: str) -> bool:
    try:
        return doc_pages.find(page) == ROOT / page
    except ConfigError:
        return False


def test_the_shipped_pages_are_the_wheels_package_data():
    data = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]
    assert data["package-dir"]["gslrun.docs"] == "docs"
    assert tuple(data["package-data"]["gslrun.docs"]) == doc_pages.PATTERNS
    # no tracked page is left behind (a checkout may also hold ignored, generated reports under docs/)
    tracked = subprocess.run(["git", "ls-files", "docs/*.md"], cwd=ROOT, capture_output=True, text=True, check=True)
    assert {ROOT / line for line in tracked.stdout.split()} <= set(doc_pages.pages().values())


@pytest.mark.parametrize(
    "name",
    [
        "docs/how-to/run-on-slurm.md",
        "how-to/run-on-slurm",
        "how-to/run-on-slurm.md",
        "run-on-slurm",
        "../how-to/run-on-slurm.md#what-you-must-set-for-your-site",
    ],
)
def test_a_page_is_found_by_any_name_a_message_gives(name):
    assert doc_pages.find(name) == ROOT / "docs" / "how-to" / "run-on-slurm.md"


def test_gslrun_docs_lists_prints_and_locates_pages():
    listed = runner.invoke(app, ["docs"])
    assert listed.exit_code == 0, listed.output
    assert "how-to/run-on-slurm" in listed.output and "How to run a study on Slurm" in listed.output
    page = runner.invoke(app, ["docs", "docs/reference/material-file.md"])
    assert page.exit_code == 0 and page.output == (ROOT / "docs/reference/material-file.md").read_text()
    where = runner.invoke(app, ["docs", "material-file", "--path"])
    assert where.exit_code == 0 and where.output.strip() == str(ROOT / "docs/reference/material-file.md")


@pytest.mark.parametrize(
    "name, words", [("run-on-slurn", ("no such page", "how-to/run-on-slurm")), ("report", ("several pages",))]
)
def test_an_unknown_or_ambiguous_page_is_a_clear_error(name, words):
    result = runner.invoke(app, ["docs", name])
    assert result.exit_code == 2 and "Traceback" not in result.output, result.output
    assert all(w in result.output for w in words), result.output


def test_the_main_help_says_where_the_docs_are():
    result = runner.invoke(app, ["--help"])
    assert result.exit_code == 0 and "gslrun docs" in result.output
