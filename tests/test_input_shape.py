"""Issue 36, item 3: an input's size and shape cannot hang or exhaust gslrun.

Alias bombs, deep nesting, huge files and special files (FIFOs, devices,
folders given as files) are refused within seconds, naming the file.
"""

import os
import threading
import time

import pytest
from cli_checks import assert_refused, invoke

from gslrun.errors import ConfigError
from gslrun.io import yamlio
from gslrun.io.measured import read_measured
from gslrun.io.yamlio import load_yaml


def _bomb(levels: int = 12, width: int = 10, leaf: str = "x") -> str:
    """The "billion laughs": each level lists the one below ``width`` times (width^levels values)."""
    lines = ["name: t", f"a0: &a0 [{', '.join([leaf] * width)}]"]
    lines += [f"a{i}: &a{i} [{', '.join([f'*a{i - 1}'] * width)}]" for i in range(1, levels)]
    return "\n".join(lines) + "\n"


def _quickly(call, seconds: float = 5.0):
    start = time.perf_counter()
    with pytest.raises(ConfigError) as err:
        call()
    assert time.perf_counter() - start < seconds
    return str(err.value)


def test_an_alias_bomb_is_refused_within_seconds(tmp_path):
    path = tmp_path / "bomb.yaml"
    path.write_text(_bomb())
    message = _quickly(lambda: load_yaml(path))
    assert str(path) in message and "aliases" in message


def test_a_long_string_repeated_by_aliases_is_a_bomb_too(tmp_path):
    path = tmp_path / "bomb.yaml"
    path.write_text(_bomb(levels=4, leaf="y" * 100_000))  # 1e3 copies of 100 kB: 100 MB expanded
    assert "characters" in _quickly(lambda: load_yaml(path))


def test_an_alias_bomb_in_a_checked_study_field_is_refused_by_the_command(tmp_path):
    path = tmp_path / "study.yaml"
    path.write_text(_bomb() + "conditions: {grid: {omega: *a11}}\n")
    out = tmp_path / "out"
    start = time.perf_counter()
    assert_refused(invoke(["sweep", path, "--dry-run", "--output", out], out), str(path), "aliases")
    assert time.perf_counter() - start < 10


def test_aliases_a_file_really_uses_are_fine(tmp_path):
    path = tmp_path / "ok.yaml"
    path.write_text("base: &b {mu: 0.3, e: 0.5}\nsoil: *b\nwall: {<<: *b, mu: 0.2}\n")
    assert load_yaml(path) == {
        "base": {"mu": 0.3, "e": 0.5},
        "soil": {"mu": 0.3, "e": 0.5},
        "wall": {"mu": 0.2, "e": 0.5},
    }


def test_an_alias_that_holds_itself_is_refused(tmp_path):
    path = tmp_path / "self.yaml"
    path.write_text("a: &a [1, *a]\n")
    assert "holds itself" in _quickly(lambda: load_yaml(path))


@pytest.mark.parametrize("levels", [yamlio.MAX_DEPTH + 5, 5000, 100_000])
def test_deep_nesting_is_refused(tmp_path, levels):
    path = tmp_path / "deep.yaml"
    path.write_text("a: " + "[" * levels + "]" * levels + "\n")
    assert "nested" in _quickly(lambda: load_yaml(path))


def test_nesting_within_the_limit_is_read(tmp_path):
    path = tmp_path / "nested.yaml"
    levels = yamlio.MAX_DEPTH - 5
    path.write_text("a: " + "[" * levels + "1" + "]" * levels + "\n")
    value = load_yaml(path)["a"]
    for _ in range(levels):
        value = value[0]
    assert value == 1


def test_a_huge_file_is_refused_before_it_is_read(tmp_path):
    path = tmp_path / "huge.yaml"
    with open(path, "wb") as f:
        f.truncate(yamlio.MAX_BYTES + 1)  # sparse: nothing written
    assert "too large" in _quickly(lambda: load_yaml(path), seconds=1.0)


def _fifo(tmp_path, name):
    path = tmp_path / name
    os.mkfifo(path)
    return path


@pytest.mark.parametrize("reader", [load_yaml, read_measured], ids=["yaml", "measured_csv"])
def test_a_fifo_is_refused_without_waiting_for_a_writer(tmp_path, reader):
    path = _fifo(tmp_path, "input")
    caught = []
    worker = threading.Thread(target=lambda: caught.append(_quickly(lambda: reader(path))), daemon=True)
    worker.start()
    worker.join(5)
    if worker.is_alive():  # unblock the reader so that the session does not hang
        with open(path, "w"):
            pass
        pytest.fail(f"{reader.__name__} waited on a FIFO")
    assert caught and "not a regular file" in caught[0]


@pytest.mark.parametrize("reader", [load_yaml, read_measured], ids=["yaml", "measured_csv"])
def test_a_device_or_a_folder_is_refused(tmp_path, reader):
    assert "not a regular file" in _quickly(lambda: reader("/dev/zero"))
    assert "is a folder" in _quickly(lambda: reader(tmp_path))


@pytest.mark.parametrize(
    "args",
    [
        lambda d: ["sweep", d / "fifo", "--dry-run", "--output", d / "out"],
        lambda d: ["sweep", d, "--dry-run", "--output", d / "out"],
        lambda d: ["predict", d / "fifo", "--target", "moon", "--omega", "pi"],
        lambda d: ["sweep", "/dev/zero", "--dry-run", "--output", d / "out"],
    ],
    ids=["sweep-fifo", "sweep-folder", "predict-fifo", "sweep-device"],
)
def test_commands_refuse_special_files_by_name(tmp_path, args):
    _fifo(tmp_path, "fifo")
    outcome = invoke(args(tmp_path), tmp_path / "out")
    assert outcome.exit_code == 2 and not outcome.traceback, outcome.describe()
    assert "not a regular file" in outcome.output or "is a folder" in outcome.output, outcome.describe()


# ---- fresh cases of the same classes (issue 36's kept-back check) ----------------------------


def test_a_merge_key_bomb_is_refused_within_seconds(tmp_path):
    """YAML's merge key (<<) repeats a mapping as an alias does: bounded the same way."""
    lines = ["name: t", "m0: &m0 {k0: 1, k1: 2}"]
    lines += [f"m{i}: &m{i} {{<<: [{', '.join([f'*m{i - 1}'] * 8)}], n{i}: {i}}}" for i in range(1, 12)]
    path = tmp_path / "bomb.yaml"
    path.write_text("\n".join(lines) + "\n")
    assert "aliases" in _quickly(lambda: load_yaml(path))


def test_a_file_of_many_small_values_is_refused_while_it_is_read(tmp_path):
    """Under the size limit, but more values than any input has: refused once the limit is passed,
    not after composing all of them (150,000 keys took 16 s to refuse)."""
    path = tmp_path / "many.yaml"
    path.write_text("a: [" + ",".join(["1"] * 300_000) + "]\n")
    assert path.stat().st_size < yamlio.MAX_BYTES
    assert f"more than {yamlio.MAX_NODES:,} values" in _quickly(lambda: load_yaml(path), seconds=15)


def test_the_limits_leave_every_shipped_input_far_inside():
    import subprocess
    from pathlib import Path

    root = Path(__file__).resolve().parent.parent
    # the repository's own YAML (a checkout also holds .venv/ and runs/, whose files are not ours)
    listed = subprocess.run(["git", "ls-files", "*.yaml"], cwd=root, capture_output=True, text=True, check=True)
    files = [root / name for name in listed.stdout.split()]
    assert files and max(p.stat().st_size for p in files) * 10 < yamlio.MAX_BYTES
    for path in files:
        load_yaml(path)  # none reaches a limit


@pytest.mark.parametrize("char", ["\u2028", "\u2029", "\x85", "\x0c", "\x0b", "\x1e", "\u202e", "\x00"])
def test_a_measured_line_holding_another_line_break_or_a_hidden_character_is_refused(tmp_path, char):
    """Python's splitlines breaks at U+2028, U+0085, a form feed...; other CSV readers do not."""
    path = tmp_path / "m.csv"
    path.write_text(f"t,s\n0,0.1{char}0.5,0.2\n1,0.3\n", encoding="utf-8")
    message = _quickly(lambda: read_measured(path))
    assert "line 2" in message and f"U+{ord(char):04X}" in message


def test_a_measured_file_of_more_rows_than_a_test_has_is_refused_before_its_cells_are_read(tmp_path):
    from gslrun.io.measured import MAX_ROWS

    path = tmp_path / "m.csv"
    path.write_text("t,s\n" + "0,1\n" * (MAX_ROWS + 2000))
    assert "rows" in _quickly(lambda: read_measured(path), seconds=5)
