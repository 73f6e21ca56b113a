"""The measured-test CSV format (gslrun.io.measured): what it reads, what it refuses, where."""

import random

import pandas as pd
import pytest
from typer.testing import CliRunner

from gslrun.cli import app
from gslrun.errors import ConfigError
from gslrun.io import measured
from gslrun.io.units import QUANTITIES

GOOD = "t [s],s [-],h [m]\n0,0.5,0.01\n0.1,0.4,0.011\n0.2,0.3,0.012\n"

#: One bad file per failure kind: (id, text, what the message must say).
REFUSALS = [
    ("empty file", "", ["empty: no header line"]),
    ("comments only", "# a note\n\n# another\n", ["empty: no header line"]),
    ("no time column", "V [m/s],s\n0.1,0.2\n0.2,0.2\n", ["line 1", "no time column"]),
    (
        "no output column",
        "t [s],current [A]\n0,1\n0.1,1\n",
        ["line 1", "no output column", "left out as unknown: column 2 (current [A])"],
    ),
    (
        "a second column of one name",
        "t,s,slip\n0,0.1,0.1\n0.1,0.1,0.1\n",
        ["line 1, column 3 (slip)", "a second s column (the first is column 2)"],
    ),
    (
        "unit of another quantity",
        "t [s],h [W]\n0,0.01\n0.1,0.01\n",
        ["line 1, column 2 (h [W])", "unit 'W' is not a unit of length", "mm"],
    ),
    (
        "slip in seconds",
        "# from the rig\nt [s],s [s]\n0,0.1\n0.1,0.1\n",
        ["line 2, column 2 (s [s])", "not a unit of a ratio"],
    ),
    ("time in an unknown unit", "t [h],s\n0,0.1\n1,0.1\n", ["line 1, column 1 (t [h])", "not a unit of time"]),
    ("non-numeric cell", "t,s\n0,0.1\n# a gap\n0.1,abc\n", ["line 4, column 2 (s)", "'abc' is not a number"]),
    ("empty cell", "t,s,h\n0,0.1,0.01\n0.1,,0.01\n", ["line 3, column 2 (s)", "empty cell"]),
    ("non-finite cell", "t,s\n0,0.1\n0.1,nan\n", ["line 3, column 2 (s)", "'nan' is not a finite number"]),
    ("short row", "t,s,h\n0,0.1,0.01\n0.1,0.1\n", ["line 3: 2 cell(s)", "header on line 1 has 3"]),
    (
        "time going back",
        "t [s],s\n0,0.1\n0.2,0.1\n0.1,0.1\n",
        ["line 4, column 1 (t [s])", "time 0.1 does not come after 0.2 on line 3", "increasing time"],
    ),
    (
        "time repeated",
        "time,slip\n0,0.1\n0.1,0.1\n0.1,0.2\n",
        ["line 4, column 1 (time)", "time 0.1 does not come after 0.1 on line 3"],
    ),
    ("negative time", "t,s\n-0.1,0.1\n0,0.1\n", ["line 2, column 1 (t)", "negative time -0.1"]),
    ("one data row", "t,s\n0,0.1\n", ["1 data row(s) after the header on line 1", "at least 2"]),
]


@pytest.mark.parametrize("text,says", [r[1:] for r in REFUSALS], ids=[r[0] for r in REFUSALS])
def test_a_bad_file_is_refused_with_its_line_and_column(text, says):
    with pytest.raises(ConfigError) as caught:
        measured.parse_measured(text, "rig.csv")
    message = str(caught.value)
    assert message.startswith("rig.csv: ")
    for part in says:
        assert part in message, message


runner = CliRunner()


@pytest.mark.parametrize("text,says", [r[1:] for r in REFUSALS], ids=[r[0] for r in REFUSALS])
def test_the_cli_refuses_it_without_a_traceback_and_writes_nothing(tmp_path, text, says):
    path = tmp_path / "rig.csv"
    path.write_text(text)
    out = tmp_path / "report"
    result = runner.invoke(app, ["predict", str(path), "--omega", "7.7", "--out", str(out)])
    assert result.exit_code == 2, result.output
    assert says[0] in result.output and "Traceback" not in result.output
    assert not out.exists()


def test_bytes_that_are_not_utf8_and_a_missing_file_are_refused(tmp_path):
    path = tmp_path / "rig.csv"
    path.write_bytes(b"t,s\n0,0.1\n0.1,\xff\n")
    with pytest.raises(ConfigError, match=r"rig.csv: line 3: not UTF-8 text"):
        measured.read_measured(path)
    with pytest.raises(ConfigError, match="cannot read the measured test"):
        measured.read_measured(tmp_path / "absent.csv")
    with pytest.raises(ConfigError, match="cannot read the measured test"):
        measured.read_measured(tmp_path)  # a folder


def test_units_are_converted_to_si_and_names_have_long_forms():
    text = (
        "# rig 2, run 14\n"
        "Time [ms], speed [mm/s], Slip [%], sinkage [mm], power [kW], T [N m], current [A]\n"
        "0, 100, 20, 12, 0.002, 1.5, x\n"
        "50, 110, 25, 13, 0.003, 1.6, y\n"
    )
    test = measured.parse_measured(text)
    df = test.series
    assert list(df.columns) == ["t", "V", "s", "h", "P", "T"]
    assert df["t"].tolist() == pytest.approx([0.0, 0.05])
    assert df["V"].tolist() == pytest.approx([0.1, 0.11])
    assert df["s"].tolist() == pytest.approx([0.2, 0.25])
    assert df["h"].tolist() == pytest.approx([0.012, 0.013])
    assert df["P"].tolist() == pytest.approx([2.0, 3.0])
    assert df["T"].tolist() == pytest.approx([1.5, 1.6])
    assert test.units == {"t": "ms", "V": "mm/s", "s": "%", "h": "mm", "P": "kW", "T": "N m"}
    # a column gslrun does not map is left out and named, its cells never read
    assert test.ignored == ("column 7 (current [A])",)
    assert test.comments == ("rig 2, run 14",)


def test_single_letters_are_case_sensitive_t_is_time_and_T_torque():
    test = measured.parse_measured("t,T\n0,1.0\n1,2.0\n")
    assert test.outputs == ("T",)
    # 'v' is not 'V': left out, and then there is no output
    with pytest.raises(ConfigError, match="no output column"):
        measured.parse_measured("t,v\n0,1\n1,1\n")


def test_a_column_without_a_unit_is_si():
    test = measured.parse_measured(GOOD.replace(" [s]", "").replace(" [m]", ""))
    assert test.series["h"].tolist() == [0.01, 0.011, 0.012]
    assert test.units["h"] == "m"


def test_the_writer_and_the_reader_round_trip_every_number_exactly():
    rng = random.Random(3)
    n = 50
    t = sorted(rng.uniform(0, 2) for _ in range(n))
    df = pd.DataFrame(
        {
            "t": t,
            **{c: [rng.uniform(-1, 1) * 10 ** rng.randint(-6, 3) for _ in range(n)] for c in ("V", "s", "h", "P", "T")},
        }
    )
    text = measured.format_measured(df, ["made by a test", ""])
    assert text.splitlines()[:3] == ["# made by a test", "#", "t [s],V [m/s],s [-],h [m],P [W],T [N m]"]
    back = measured.parse_measured(text).series
    pd.testing.assert_frame_equal(back, df, check_exact=True)


def test_the_help_documents_every_column_and_unit():
    result = runner.invoke(app, ["predict", "--help"], terminal_width=200)
    assert result.exit_code == 0
    text = " ".join(result.output.split())
    for name, (quantity, aliases, _) in measured.COLUMNS.items():
        si, accepted = QUANTITIES[quantity]
        line = f"{name} or {aliases[0]}:"
        assert line in text, line
        for unit in accepted:
            assert unit in text.split(line, 1)[1].split(";")[0], (name, unit)


def test_mangled_files_parse_or_are_refused_never_crash():
    """Random edits of the shipped example (characters, lines): a result or a ConfigError, nothing else."""
    from pathlib import Path

    text = (Path(__file__).resolve().parent.parent / "studies" / "examples" / "predict-example-earth.csv").read_text()
    rng = random.Random(11)
    alphabet = '0123456789.,-+eE [];#"\n\tnaNinf%/xyz\x00'
    outcomes = {"parsed": 0, "refused": 0}
    for _ in range(300):
        chars = list("".join(text.splitlines(keepends=True)[:15]))
        for _ in range(rng.randint(1, 6)):
            where = rng.randrange(len(chars))
            edit = rng.choice(("delete", "insert", "replace"))
            if edit == "delete":
                del chars[where]
            elif edit == "insert":
                chars.insert(where, rng.choice(alphabet))
            else:
                chars[where] = rng.choice(alphabet)
        try:
            measured.parse_measured("".join(chars), "m.csv")
            outcomes["parsed"] += 1
        except ConfigError as err:
            assert str(err).startswith("m.csv: ")
            outcomes["refused"] += 1
    assert outcomes["parsed"] > 10 and outcomes["refused"] > 10, outcomes
    with pytest.raises(ConfigError, match="line 2: not a line of comma-separated cells"):
        measured.parse_measured("t,s\n0," + "1" * 200_000 + "\n", "m.csv")


def test_a_cell_nonzero_as_written_but_zero_in_si_is_refused():
    """Found by Hypothesis (test_properties): -1E-321 mm is -0.0 m; a value must not vanish in conversion."""
    from gslrun.errors import ConfigError
    from gslrun.io.measured import parse_measured

    with pytest.raises(ConfigError, match=r"line 3, column 2 \(h \[mm\]\).*below the smallest float once in SI"):
        parse_measured("t [s],h [mm]\n0,1\n0.1,-1E-321\n0.2,1\n", "test.csv")
