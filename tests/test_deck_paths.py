"""Issue 36, item 1: no user-supplied path or string reaches a LIGGGHTS deck.

Decks run in their own folder and name only files in it, by plain relative
names; every string Python hands a template is checked by decks.deck_word.
"""

import shutil
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from conftest import FJS1, tiny_drive_context
from typer.testing import CliRunner

from gslrun.cli import app
from gslrun.errors import ConfigError
from gslrun.model.geometry import WheelGeometry
from gslrun.model.materials import load_material
from gslrun.model.presets import get_fidelity
from gslrun.model.run_spec import RunSpec
from gslrun.run import wheel_run
from gslrun.run.bed import Bed
from gslrun.scene import decks

#: Folder names an adversary (or an unlucky user) may pick: each would split,
#: comment out, expand or extend a LIGGGHTS command if it reached a deck.
HOSTILE = [
    "with space",
    "new\nshell touch PWNED\nline",
    "carriage\rreturn",
    "tab\there",
    "quote'single",
    'quote"double',
    "dollar$(shell)",
    "dollar${x}",
    "hash#comment",
    "amp&continued",
    "caf\u00e9 \u00fcber \u6e2c\u8a66",
    "semi;colon",
]


#: Fresh names of the same classes (issue 36's kept-back check): other line breaks to other
#: readers, a command substitution, leading dashes, invisible characters, a long name.
FRESH = [
    "vertical\vtab\fform feed",
    "u2028\u2028shell touch PWNED",
    "nel\u0085shell touch PWNED",
    "para\u2029graph",
    "back`touch PWNED`tick",
    "-leading-dash",
    "--wrap=x",
    "bidi\u202eevil",
    "zero\u200bwidth",
    "esc\x1b[31mred",
    "x" * 250,
]


class _StandInBed(Bed):
    """A bed with a flat surface, so that run_wheel gets as far as the deck without a solver."""

    def track_surface(self, halfwidth):
        return pd.DataFrame({"x": np.linspace(0, 0.45, 10), "z": np.full(10, 0.045)})


class _Stop(Exception):
    pass


def _deck_run_wheel(tmp_path: Path, name: str, monkeypatch) -> tuple[str, Path]:
    """The wheel deck run_wheel writes when its bed cache and case folder sit under ``name``;
    LIGGGHTS itself is replaced by a stub that reads the deck and stops."""
    root = tmp_path / name
    bed_folder = root / "beds" / "key"
    bed_folder.mkdir(parents=True)
    (bed_folder / "bed.restart").write_bytes(b"restart bytes")
    meta = {
        "inputs": {"dims": {"depth": 0.045, "length": 0.45, "width": 0.132}},
        "box": {"xlo": -0.0075, "xhi": 0.4575, "ylo": -0.0735, "yhi": 0.0735, "zlo": -0.0075, "zhi": 0.33},
        "hub_park": {"diameter": 0.00585, "x": 0.225, "y": 0.0, "z": 0.3157},
        "n_grains": 1093,
        "settle_wall_time_s": 0.0,
    }
    bed = _StandInBed(bed_folder, "key", bed_folder / "bed.restart", pd.DataFrame(), meta, True)
    seen = {}

    def fake_run_deck(deck, cwd, profile):
        seen["deck"] = Path(deck).read_text()
        seen["restart"] = (Path(cwd) / wheel_run.RESTART).read_bytes()
        raise _Stop

    monkeypatch.setattr(wheel_run, "run_deck", fake_run_deck)
    fid = get_fidelity("tiny")
    run = RunSpec(
        gravity=9.81,
        theta_deg=0.0,
        omega=3.0,
        wheel=WheelGeometry(),
        sink_time=0.1,
        drive_time=0.1,
        output_interval=fid.output_interval,
    )
    spec = wheel_run.WheelRunSpec(run, load_material(FJS1), fid)
    case = root / "runs" / "case"
    with pytest.raises(_Stop):
        wheel_run.run_wheel(spec, case, bed)
    assert seen["restart"] == b"restart bytes", "the deck's restart is the bed's"
    assert not (case / wheel_run.RESTART).exists(), "the linked restart is scratch"
    return seen["deck"], root


@pytest.mark.parametrize("name", HOSTILE + FRESH, ids=range(len(HOSTILE + FRESH)))
def test_a_hostile_folder_adds_no_command_and_no_path_to_the_wheel_deck(tmp_path, monkeypatch, name):
    plain, plain_root = _deck_run_wheel(tmp_path, "plain", monkeypatch)
    deck, root = _deck_run_wheel(tmp_path, name, monkeypatch)
    # the same deck, line for line: the folder changed nothing in it
    assert deck.splitlines() == plain.splitlines()
    assert str(tmp_path) not in deck and str(root) not in deck
    assert "PWNED" not in deck and "shell" not in deck
    assert "read_restart bed.restart" in deck.splitlines()


def test_the_wheel_deck_names_no_absolute_path():
    deck = decks.render_text("wheel_drive.j2", tiny_drive_context(get_fidelity("tiny"), omega=3.0, sink_time=0.1))
    for line in deck.splitlines():
        words = line.split("#")[0].split()
        assert not any(w.startswith("/") for w in words), line


@pytest.mark.parametrize(
    "value", [*HOSTILE, "/abs/bed.restart", "../bed.restart", "a/../../b", "", "caf\u00e9.restart", "x\x00y"]
)
def test_deck_word_refuses_what_could_change_a_command_and_names_the_field(value):
    with pytest.raises(ConfigError, match=r"^restart: .*cannot go into a LIGGGHTS deck"):
        decks.deck_word("restart", value)


@pytest.mark.parametrize(
    "value", ["bed.restart", "wheel.stl", "post/soil_1.vtk", "epsd2", "calib_lower.stl", "park1.dump", "x", "F+x"]
)
def test_deck_word_takes_plain_relative_names(value):
    assert decks.deck_word("f", value) == value


@pytest.mark.parametrize(
    "context, field",
    [
        ({"restart": "/tmp/x y/bed.restart"}, "deck.restart"),
        ({"s": {"mesh_lower": "a\nshell rm -rf x"}}, "deck.s.mesh_lower"),
        ({"s": {"columns": ["t", "x$y"]}}, "deck.s.columns.1"),
        ({"dt": float("nan")}, "deck.dt"),
        ({"dt": float("inf")}, "deck.dt"),
        ({"thing": object()}, "deck.thing"),
    ],
)
def test_every_template_refuses_a_context_string_that_is_not_a_plain_word(context, field):
    # render_text checks the context before it looks for the template: every deck is covered
    with pytest.raises(ConfigError, match="^" + field.replace(".", r"\.") + ": "):
        decks.render_text("wheel_drive.j2", context)


def _tiny_study_under(folder: Path, write_study, tmp_path: Path, monkeypatch) -> Path:
    """A one-condition tiny study (2 runs) with its material and bed cache, all under ``folder``."""
    monkeypatch.setenv("GSLRUN_BED_CACHE", str(folder / "beds"))
    shutil.copytree(tmp_path / "materials", folder / "materials", dirs_exist_ok=True)
    study = write_study(
        {
            "conditions": {"cases": [{"omega": "pi", "theta_deg": 0}]},
            "durations": {"sink": 0.1, "drive": 0.1},
            "methods": {"reduced_weight": {}},
        }
    )
    return Path(shutil.copy(study, folder / "study.yaml"))


@pytest.mark.solver
def test_a_real_sweep_from_a_folder_with_a_space_and_non_ascii_runs(write_study, tmp_path, monkeypatch):
    """The issue's space-in-path failure (`Illegal read_restart command`), on the real binary:
    the output folder, the bed cache and the study all under such a path."""
    hostile = tmp_path / "my runs caf\u00e9 \u6e2c\u8a66 & $HOME #1"
    hostile.mkdir()
    study = _tiny_study_under(hostile, write_study, tmp_path, monkeypatch)
    out = hostile / "out"
    result = CliRunner().invoke(app, ["sweep", str(study), "--output", str(out), "--jobs", "2"])
    assert result.exit_code == 0, result.output
    assert "0 failed" in result.output, result.output
    series = list(out.glob("runs/*/series.csv"))
    assert len(series) == 2
    for path in series:
        assert len(pd.read_csv(path)) > 0
    for deck in out.glob("runs/*/wheel_drive.in"):
        assert str(hostile) not in deck.read_text()


@pytest.mark.solver
def test_a_real_sweep_into_a_symlinked_output_under_a_hostile_path_runs(write_study, tmp_path, monkeypatch):
    """Fresh names on the real binary: the study under a folder whose name holds a tab, U+2028,
    quotes, a backtick and a leading dash; its output folder a symbolic link to another such folder."""
    hostile = tmp_path / "-x\tq'\"`id` \u2028 \u00fcber"
    elsewhere = tmp_path / "target ; $(id) \u6e2c"
    hostile.mkdir()
    elsewhere.mkdir()
    study = _tiny_study_under(hostile, write_study, tmp_path, monkeypatch)
    out = hostile / "out"
    out.symlink_to(elsewhere, target_is_directory=True)
    result = CliRunner().invoke(app, ["sweep", str(study), "--output", str(out), "--jobs", "2"])
    assert result.exit_code == 0 and "0 failed" in result.output, result.output
    series = list(elsewhere.glob("runs/*/series.csv"))
    assert len(series) == 2 and all(len(pd.read_csv(path)) > 0 for path in series)
    for deck in elsewhere.glob("runs/*/wheel_drive.in"):
        text = deck.read_text()
        assert str(hostile) not in text and str(elsewhere) not in text and "id" not in text.split()
