"""predict reads the condition an exported file states, and refuses what contradicts it (issue 38, item 5).

Before: the exported Earth test's header says omega 7.6953 rad/s and
--against's 3.14159; --omega pi was accepted and the errors silently
changed; and --omega was required although the file states it.
"""

import math
from pathlib import Path

import pytest
from typer.testing import CliRunner

from gslrun.analysis import predict
from gslrun.cli import app
from gslrun.io import measured

EXAMPLES = Path(__file__).resolve().parent.parent / "studies" / "examples"
EARTH = EXAMPLES / "predict-example-earth.csv"
MOON = EXAMPLES / "predict-example-moon.csv"
STUDY = EXAMPLES / "predict-example.yaml"
runner = CliRunner()


def invoke(*args):
    result = runner.invoke(app, ["predict", *map(str, args), "--no-plots"])
    return result, " ".join(result.output.split())


def test_the_header_states_the_condition():
    stated = predict.stated_condition(measured.read_measured(EARTH))
    assert stated["omega"] == 7.6953 and stated["gravity"] == 9.81 and stated["mass"] == 3
    assert stated["diameter"] == 0.15 and stated["width"] == 0.08 and stated["theta_deg"] == 0
    assert stated["n_grousers"] == 24
    assert predict.stated_condition(measured.parse_measured("t,s\n0,0.1\n1,0.2\n")) is None


def test_no_omega_needed_when_the_file_states_it(tmp_path):
    result, text = invoke(EARTH, "--against", MOON, "--out", tmp_path / "p")
    assert result.exit_code == 0, text
    assert "omega = 3.142 rad/s" in text and "g = 1.635 m/s2" in text


def test_a_contradicting_omega_is_refused_naming_both(tmp_path):
    result, text = invoke(EARTH, "--omega", "pi", "--against", MOON, "--out", tmp_path / "p")
    assert result.exit_code == 2
    assert "omega 7.6953 rad/s, but --omega pi has 3.14159 rad/s" in text and str(EARTH) in text
    assert not (tmp_path / "p").exists()
    # the same value written another way is no contradiction
    result, text = invoke(EARTH, "--omega", repr(math.pi * math.sqrt(6)), "--out", tmp_path / "q")
    assert result.exit_code == 0, text


def test_other_stated_fields_are_checked_too(tmp_path):
    result, text = invoke(EARTH, "--gravity", "moon", "--out", tmp_path / "p")
    assert result.exit_code == 2 and "g 9.81 m/s2, but --gravity moon has 1.635 m/s2" in text
    result, text = invoke(EARTH, "--mass", "1.5", "--grousers", "12", "--out", tmp_path / "p")
    assert result.exit_code == 2 and "M 3 kg, but --mass 1.5 has 1.5 kg" in text and "24 grousers" in text


def test_against_must_be_the_target_the_test_predicts(tmp_path):
    # the Earth test as its own 'direct run at the target': its header says g 9.81, omega 7.6953
    result, text = invoke(EARTH, "--against", EARTH, "--out", tmp_path / "p")
    assert result.exit_code == 2
    assert f"--against {EARTH}" in text and "the target the test predicts has 1.635 m/s2" in text


def test_p_must_be_t_omega(tmp_path):
    lines = EARTH.read_text().splitlines()
    header = next(i for i, line in enumerate(lines) if not line.startswith("#"))
    names = lines[header].split(",")
    p_col = names.index("P [W]")
    doubled = lines[: header + 1]
    for line in lines[header + 1 :]:
        cells = line.split(",")
        cells[p_col] = repr(2 * float(cells[p_col]))
        doubled.append(",".join(cells))
    bad = tmp_path / "bad.csv"
    bad.write_text("\n".join(doubled) + "\n")
    result, text = invoke(bad, "--out", tmp_path / "p")
    assert result.exit_code == 2 and "P / T = 15.3906 rad/s" in text and "7.6953 rad/s" in text
    # without a header, --omega is the one checked
    plain = tmp_path / "plain.csv"
    plain.write_text("\n".join(line for line in doubled if not line.startswith("#")) + "\n")
    result, text = invoke(plain, "--omega", repr(math.pi * math.sqrt(6)), "--out", tmp_path / "p")
    assert result.exit_code == 2 and "P must be T x omega" in text and "--omega" in text


def test_a_file_without_a_header_still_needs_omega(tmp_path):
    plain = tmp_path / "plain.csv"
    plain.write_text("\n".join(line for line in EARTH.read_text().splitlines() if not line.startswith("#")) + "\n")
    result, text = invoke(plain, "--out", tmp_path / "p")
    assert result.exit_code == 2 and "--omega: give the test's angular velocity" in text


@pytest.mark.parametrize("omega, ok", [(None, True), ("2 pi", False)])
def test_with_a_study_the_header_is_checked_against_its_gsl_test(tmp_path, omega, ok):
    args = [EARTH, "--study", STUDY, "--out", tmp_path / "p"] + (["--omega", omega] if omega else [])
    result, text = invoke(*args)
    assert (result.exit_code == 0) is ok, text
    if not ok:
        assert "omega 7.6953 rad/s, but --omega 2 pi has 6.28319 rad/s" in text
