"""The command line: exit codes, messages without tracebacks, --json."""

import json
import math

import pytest
from typer.testing import CliRunner

from gslrun.cli import app

runner = CliRunner()


def test_help_lists_every_command():
    result = runner.invoke(app, ["--help"])
    assert result.exit_code == 0
    for name in ("scale", "doctor", "sweep", "compare"):
        assert name in result.output


def test_scale_json_for_the_moon_gives_an_earth_test():
    result = runner.invoke(app, ["scale", "--gravity", "moon", "--omega", str(math.pi), "--theta", "5", "--json"])
    assert result.exit_code == 0, result.output
    data = json.loads(result.output)
    assert data["factors"]["alpha"] == pytest.approx(6)
    assert data["test"]["gravity"] == pytest.approx(9.81)
    assert data["test"]["omega"] == pytest.approx(math.sqrt(6) * math.pi)
    assert data["test"]["theta"] == pytest.approx(5)
    assert data["target_over_test"]["P"] == pytest.approx(6**-1.5)


def test_scale_table_is_readable():
    result = runner.invoke(app, ["scale", "--gravity", "1.62", "--alpha", "2"])
    assert result.exit_code == 0
    assert "3.24" in result.output and "omega" in result.output


def test_bad_input_is_a_message_and_exit_code_not_a_traceback():
    result = runner.invoke(app, ["scale", "--mass", "-2"])
    assert result.exit_code == 2
    assert "--mass: Input should be greater than 0" in result.output  # the option named, the study's rule
    assert "Traceback" not in result.output


def test_dry_run_lists_the_runs_without_running(write_study, tmp_path):
    result = runner.invoke(app, ["sweep", str(write_study()), "--dry-run", "--output", str(tmp_path / "o")])
    assert result.exit_code == 0, result.output
    assert "target w=1pi th=+10 s1" in result.output and "gsl w=1pi th=+0 s1" in result.output
    assert "4 runs" in result.output
    assert not (tmp_path / "o").exists()


def test_sweep_with_a_bad_study_names_the_field(write_study):
    result = runner.invoke(app, ["sweep", str(write_study({"wheel": {"mass": -1}})), "--dry-run"])
    assert result.exit_code == 2
    assert "wheel.mass" in result.output and "Traceback" not in result.output


def test_compare_without_runs_says_what_to_do(write_study, tmp_path):
    result = runner.invoke(app, ["compare", str(write_study({"output": str(tmp_path / "nothing")}))])
    assert result.exit_code == 2
    assert "gslrun sweep" in result.output


def test_doctor_reports_versions():
    import shutil

    result = runner.invoke(app, ["doctor"])
    if shutil.which("liggghts") and shutil.which("mpirun"):
        assert result.exit_code == 0, result.output
        assert "LIGGGHTS-PUBLIC" in result.output
    else:
        assert result.exit_code == 3 and "missing" in result.output


@pytest.mark.solver  # doctor runs `liggghts -h`
def test_doctor_leaves_no_solver_log_where_it_is_run(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    runner.invoke(app, ["doctor"])
    assert list(tmp_path.iterdir()) == []  # `liggghts -h` writes log.liggghts where it runs


def test_doctor_names_what_is_missing_and_how_to_install_it(monkeypatch):
    from gslrun.run import engine

    monkeypatch.setattr(engine, "versions", lambda: {"liggghts": None, "mpirun": "4.1", "stdbuf": "9.1"})
    result = runner.invoke(app, ["doctor"])
    assert result.exit_code == 3
    assert "missing" in result.output and "apt-get install" in result.output


def test_wheel_run_refuses_a_bad_field_with_a_message_not_a_traceback(tmp_path):
    for args, says in (
        (["--set", "radius=1"], "--set fidelity.radius: not a fidelity field"),
        (["--fidelity", "ultra"], "ultra"),
    ):
        result = runner.invoke(app, ["wheel-run", "--case", str(tmp_path / "c"), "--beds", str(tmp_path / "b"), *args])
        assert result.exit_code == 2, result.output
        assert says in result.output and "Traceback" not in result.output
    assert not (tmp_path / "c").exists()
