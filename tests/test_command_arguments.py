"""Issue 36, item 5: every command refuses bad arguments before any solver starts,
``wheel-run`` and ``predict`` included, with the study file's rules; no traceback.
"""

import os

import pytest
from cli_checks import assert_refused, invoke


@pytest.mark.parametrize(
    "args, field",
    [
        (["--gravity", "nan"], "--gravity"),
        (["--gravity", "inf"], "--gravity"),
        (["--gravity", "0"], "--gravity"),
        (["--omega", "nan"], "--omega"),
        (["--omega", "0"], "--omega"),
        (["--omega", "1e9"], "--omega"),
        (["--seed", "-1"], "--seed"),
        (["--seed", "10000000"], "--seed"),
        (["--interval", "0"], "--interval"),
        (["--interval", "nan"], "--interval"),
        (["--sink", "0"], "--sink"),
        (["--drive", "inf"], "--drive"),
        (["--mass", "-1"], "--mass"),
        (["--theta", "75"], "--theta"),
    ],
)
def test_wheel_run_refuses_bad_numbers_before_any_bed_settles(tmp_path, no_solver, args, field):
    case, beds = tmp_path / "case", tmp_path / "beds"
    outcome = invoke(["wheel-run", "--case", case, "--beds", beds, "--fidelity", "tiny", *args], tmp_path)
    assert_refused(outcome, field)


@pytest.fixture
def measured_csv(tmp_path):
    path = tmp_path / "test.csv"
    path.write_text("t,V,s,h,P\n0,0.1,0.2,0.01,1\n1,0.1,0.2,0.01,1\n2,0.1,0.2,0.01,1\n")
    return path


@pytest.mark.parametrize(
    "args, field",
    [
        (["--gamma", "1e200"], "--gamma"),
        (["--gamma", "1e-300"], "--gamma"),
        (["--beta", "1e300"], "--beta"),
        (["--alpha", "1e-200"], "--alpha"),
        (["--gamma", "nan"], "--gamma"),
    ],
)
def test_predict_refuses_factors_that_overflow(measured_csv, tmp_path, args, field):
    out = tmp_path / "report"
    assert_refused(invoke(["predict", measured_csv, "--omega", "pi", "--out", out, *args], out), field)


def test_predict_refuses_a_value_that_overflows_in_si(tmp_path):
    path = tmp_path / "kw.csv"
    path.write_text("t,P [kW]\n0,1e306\n1,1\n")
    out = tmp_path / "report"
    assert_refused(invoke(["predict", path, "--omega", "pi", "--out", out], out), "P [kW]", "overflows")


def test_predict_refuses_a_direct_run_on_another_time_range(measured_csv, tmp_path):
    late = tmp_path / "late.csv"
    late.write_text("t,V,s,h,P\n100,0.1,0.2,0.01,1\n101,0.1,0.2,0.01,1\n")
    out = tmp_path / "report"
    assert_refused(
        invoke(["predict", measured_csv, "--omega", "pi", "--against", late, "--out", out], out),
        "--against",
        "do not overlap",
    )


@pytest.mark.parametrize(
    "make",
    [
        lambda lock: lock.mkdir(),
        lambda lock: os.symlink(lock.parent.parent / "victim", lock),
        lambda lock: os.mkfifo(lock),
    ],
    ids=["folder", "symlink", "fifo"],
)
def test_a_lock_file_that_is_not_a_file_is_refused_and_nothing_it_points_to_is_touched(
    write_study, tmp_path, no_solver, make, solver_looks_installed
):
    victim = tmp_path / "victim"
    victim.write_text("keep me\n")
    out = tmp_path / "out"
    out.mkdir()
    make(out / ".gslrun.lock")
    outcome = invoke(["sweep", write_study(), "--output", out], None)
    assert outcome.exit_code == 2 and not outcome.traceback, outcome.describe()
    assert ".gslrun.lock" in outcome.output, outcome.describe()
    assert victim.read_text() == "keep me\n"


# ---- fresh cases of the same classes (issue 36's kept-back check) ----------------------------
# scale and predict read their wheel, condition and factors by the study file's rules
# (study.ConditionOptions), each option named; every integer option has an upper bound;
# every command's output folder is checked by study_checks.check_output_dir first.


@pytest.mark.parametrize(
    "args, field",
    [
        (["--gravity", "venus"], "--gravity"),
        (["--gravity", "0"], "--gravity"),
        (["--gravity", "1e-320"], "--gravity"),  # an Earth test's alpha would be inf
        (["--mass", "0"], "--mass"),
        (["--mass", "1e308", "--beta", "100"], "--mass"),
        (["--diameter", "1e300", "--gamma", "1e10"], "--diameter"),
        (["--width", "-1"], "--width"),
        (["--omega", "1e300 pi", "--gamma", "1e-10"], "--omega"),
        (["--omega", "0"], "--omega"),
        (["--theta", "89"], "--theta"),
        (["--alpha", "-6"], "--alpha"),
        (["--beta", "0"], "--beta"),
        (["--gamma", "1e-320"], "--gamma"),  # was an OverflowError
    ],
)
def test_scale_reads_its_options_by_the_study_files_rules(args, field):
    assert_refused(invoke(["scale", *args]), field)


@pytest.mark.parametrize(
    "args, field",
    [
        (["--target", "pluto"], "--target"),
        (["--target", "0"], "--target"),
        (["--gravity", "1e400"], "--gravity"),
        (["--theta", "90"], "--theta"),
        (["--mass", "-3"], "--mass"),
        (["--width", "0"], "--width"),
        (["--omega", "0"], "--omega"),
        (["--alpha", "1e-320"], "--alpha"),
    ],
)
def test_predict_names_each_option_it_refuses(measured_csv, tmp_path, args, field):
    out = tmp_path / "report"
    extra = [] if "--omega" in args else ["--omega", "pi"]
    assert_refused(invoke(["predict", measured_csv, *extra, "--out", out, *args], out), field)


def test_every_integer_option_of_every_command_has_an_upper_bound():
    """A typo such as --budget 100000000000000000000000 is refused, not started (it started a calibration)."""
    import typer.main

    from gslrun.cli import app

    group = typer.main.get_command(app)
    unbounded = []

    def walk(command, path):
        for param in command.params:
            metavar = str(getattr(param, "metavar", "") or "")
            if metavar.startswith("INTEGER") and "<=x<=" not in metavar:
                unbounded.append(f"{path} {param.opts[0]} ({metavar})")
        for name, sub in getattr(command, "commands", {}).items():
            walk(sub, f"{path} {name}".strip())

    walk(group, "")
    assert not unbounded, unbounded


@pytest.mark.parametrize("budget", ["100000000000000000000000", "10001"])
def test_calibrate_refuses_a_budget_no_search_could_spend(tmp_path, budget):
    out = tmp_path / "cal"
    assert_refused(invoke(["calibrate", "--budget", budget, "--out", out], out, env={"PATH": ""}), "--budget")


@pytest.mark.parametrize(
    "args, field",
    [(["--interval", "1e-300"], "--interval"), (["--interval", "10"], "--interval")],  # shorter than a step; no output
)
def test_wheel_run_refuses_an_output_interval_the_run_cannot_keep(tmp_path, no_solver, args, field):
    case, beds = tmp_path / "case", tmp_path / "beds"
    outcome = invoke(["wheel-run", "--case", case, "--beds", beds, "--fidelity", "tiny", *args], tmp_path)
    assert_refused(outcome, field)


def test_a_study_output_interval_shorter_than_a_time_step_is_refused(write_study, tmp_path):
    path = write_study({"durations": {"sink": 0.2, "drive": 0.5, "output_interval": 1e-300}})
    out = tmp_path / "out"
    assert_refused(invoke(["sweep", path, "--dry-run", "--output", out], out), "durations.output_interval", "time step")


def _made_in(tmp_path, kind):
    """An output folder argument of a hostile kind, made in ``tmp_path``."""
    if kind == "file":
        (tmp_path / "f").write_text("x")
        return tmp_path / "f"
    if kind == "under a file":
        (tmp_path / "f").write_text("x")
        return tmp_path / "f" / "out"
    if kind == "device":
        return "/dev/null"
    if kind == "dangling link":
        os.symlink(tmp_path / "nowhere", tmp_path / "link")
        return tmp_path / "link"
    if kind == "name too long":
        return tmp_path / ("o" * 300)
    raise AssertionError(kind)


OUTPUT_KINDS = ["file", "under a file", "device", "dangling link", "name too long"]


@pytest.mark.parametrize("kind", OUTPUT_KINDS)
@pytest.mark.parametrize(
    "command, flag",
    [
        ("sweep", "--output"),
        ("predict", "--out"),
        ("bench", "--out"),
        ("golden", "--output"),
        ("wheel-run --case", "--case"),
        ("wheel-run --beds", "--beds"),
        ("calibrate", "--out"),
        ("init", "FOLDER"),
        ("export", "-o"),
    ],
)
def test_every_commands_output_folder_is_checked_before_anything_runs(
    tmp_path, write_study, measured_csv, no_solver, command, flag, kind
):
    target = str(_made_in(tmp_path, kind))
    if command == "export" and kind == "file":
        pytest.skip("an existing file is what -o replaces")
    argv = {
        "sweep": ["sweep", write_study(), "--dry-run", "--output", target],
        "predict": ["predict", measured_csv, "--omega", "pi", "--out", target],
        "bench": ["bench", "--quick", "--report-only", "--out", target],
        "golden": ["golden", "--output", target],
        "wheel-run --case": ["wheel-run", "--fidelity", "tiny", "--beds", tmp_path / "beds", "--case", target],
        "wheel-run --beds": ["wheel-run", "--fidelity", "tiny", "--case", tmp_path / "case", "--beds", target],
        "calibrate": ["calibrate", "--fidelity", "tiny", "--out", target],
        "init": ["init", target],
        "export": ["export", write_study(), "--run", "gsl w=1pi th=+0 s1", "-o", f"{target}/x.csv"],
    }[command]
    outcome = invoke(argv, env={"PATH": ""} if command in ("calibrate", "bench", "golden") else None)
    assert outcome.exit_code != 0 and not outcome.traceback, outcome.describe()
    assert flag in outcome.output, outcome.describe()
    assert not (tmp_path / "beds").exists() and not (tmp_path / "case").exists()


def test_golden_refuses_a_folder_that_already_holds_runs(tmp_path, no_solver):
    (tmp_path / "runs" / "abc").mkdir(parents=True)
    assert_refused(invoke(["golden", "--output", tmp_path]), "--output", "already holds runs")


def test_store_rekey_refuses_a_folder_that_holds_neither_runs_nor_beds(tmp_path):
    (tmp_path / "x.yaml").write_text("a: 1\n")
    outcome = invoke(["store", "rekey", tmp_path])
    assert_refused(outcome, str(tmp_path), "neither")


@pytest.mark.parametrize("args", [["--interval", "10"], ["--set", "park_far_field=on"]])
def test_a_refused_wheel_run_leaves_the_process_logging_as_it_was(tmp_path, no_solver, monkeypatch, args):
    """It set up logging before its last checks: in one process (the reliability report) later
    commands' messages then went to a closed stream and three fault tests failed."""
    import logging

    root = logging.getLogger()
    monkeypatch.setattr(root, "handlers", [])  # as in a plain process (pytest's own are put back after)
    outcome = invoke(["wheel-run", "--case", tmp_path / "c", "--beds", tmp_path / "b", "--fidelity", "tiny", *args])
    assert outcome.exit_code == 2, outcome.describe()
    assert root.handlers == []
