"""The decks' ``fix print`` tables print the columns their parsers read (no solver).

The column lists live in Python (series.RAW_COLUMNS, direct_shear.SERIES_COLUMNS)
and are handed to the templates, so the title line and the values come from
one list; a column the template cannot print fails at render time.
"""

import re
import shlex

import jinja2
import pytest
from conftest import EARTH_OMEGA, FJS1, tiny_drive_context

from gslrun.calibration import direct_shear, runner
from gslrun.calibration.settings import settings_for
from gslrun.io.series import RAW_COLUMNS
from gslrun.model.materials import load_material
from gslrun.model.presets import get_fidelity
from gslrun.scene import decks


def _series_line(deck: str) -> tuple[list[str], list[str]]:
    line = next(ln for ln in deck.splitlines() if ln.startswith("fix series all print"))
    words = shlex.split(line, posix=True)
    values = words[5].split()
    return values, words[words.index("title") + 1].split()


def _wheel_context():
    return tiny_drive_context(get_fidelity("tiny"), omega=EARTH_OMEGA, sink_time=0.1)


def test_the_wheel_deck_prints_the_columns_the_parser_reads():
    values, title = _series_line(decks.render_text("wheel_drive.j2", _wheel_context()))
    assert title == RAW_COLUMNS
    assert len(values) == len(RAW_COLUMNS) and all(re.fullmatch(r"\$\{\w+\}", v) for v in values)


def test_a_column_the_wheel_deck_cannot_print_fails_when_it_renders():
    ctx = {**_wheel_context(), "series_columns": [*RAW_COLUMNS, "spin"]}
    with pytest.raises(jinja2.UndefinedError):
        decks.render_text("wheel_drive.j2", ctx)


def _shear_context(tmp_path):
    material, settings = load_material(FJS1), settings_for("tiny")
    ctx = direct_shear.shear_context(material, settings, tmp_path, 20000.0)
    return {"s": ctx, "contact": runner._contact(material, settings)}


def test_the_shear_deck_prints_the_columns_its_reader_reads(tmp_path):
    values, title = _series_line(decks.render_text(direct_shear.SHEAR_TEMPLATE, _shear_context(tmp_path)))
    assert title == list(direct_shear.SERIES_COLUMNS) and len(values) == len(title)


def test_a_column_the_shear_deck_cannot_print_fails_when_it_renders(tmp_path):
    ctx = _shear_context(tmp_path)
    ctx["s"]["series_columns"] = [*direct_shear.SERIES_COLUMNS, "spin"]
    with pytest.raises(jinja2.UndefinedError):
        decks.render_text(direct_shear.SHEAR_TEMPLATE, ctx)
