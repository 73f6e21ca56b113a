"""Predict a target run from a measured test with the scaling law, and report it as compare does.

A rover team's Earth test (a single-wheel testbed, or a DEM run exported by
:func:`export_run`) is a file of :mod:`gslrun.io.measured`. Its series maps to
the target with Eq. 4 (:func:`gslrun.law.metrics.map_to_target`, the mapping
``compare`` applies to a study's GSL tests), and the report has
``compare``'s table and figures for that one run: ``errors.csv`` and
``errors.md`` (steady values of the prediction; with a direct run at the
target given, its RMSE and steady differences as well),
``timeseries_gsl_omega<k>pi.png`` and, with a direct run,
``rmse_gsl.png``; plus ``prediction.csv``, the predicted series in the
measured format.
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from ..batch import study_runs
from ..batch.caseloop import Status
from ..errors import ConfigError, ParseError
from ..io import measured, numbers, tables
from ..io.workspace import atomic_write_text
from ..law import gsl
from ..law.metrics import (
    METRICS,
    STEADY_FRACTION,
    UNITS,
    compare_series,
    grouser_pitch_time,
    map_to_target,
    steady_mean,
)
from ..model.geometry import WheelGeometry
from ..store import integrity, provenance

METHOD = "gsl"
#: The test's wheel unless told: the one default wheel (gslrun.model.geometry.WheelGeometry).
DEFAULT_WHEEL = {name: getattr(WheelGeometry(), name) for name in ("mass", "diameter", "width", "n_grousers")}
TABLE_COLUMNS = [
    "method",
    "omega",
    "theta_deg",
    "metric",
    "unit",
    "rmse_raw",
    "rmse_pitch_avg",
    "steady_target",
    "steady_predicted",
    "steady_diff",
    "signal_max_abs",
    "coverage",
]


@dataclass(frozen=True)
class Setup:
    """What a prediction needs besides the data: the factors, the test and the target it stands for."""

    factors: gsl.ScalingFactors
    test: gsl.WheelCondition
    target: gsl.WheelCondition
    n_grousers: int
    origin: str  # where the factors came from: "options" or the study file


@dataclass
class PredictionReport:
    folder: Path
    setup: Setup
    prediction: pd.DataFrame
    table: pd.DataFrame
    figures: list[Path]
    measured: measured.MeasuredTest


def setup_from_options(
    *,
    target: str | float | None = None,
    gravity: str | float | None = None,
    alpha: float | None = None,
    beta: float | None = None,
    gamma: float | None = None,
    mass: float | None = None,
    diameter: float | None = None,
    width: float | None = None,
    n_grousers: int | None = None,
    omega: str | float | None = None,
    theta_deg: float | None = None,
) -> Setup:
    """The setup from command-line values; None takes the default.

    Target gravity: the Moon unless told. The test's gravity is Earth's
    unless told, or ``alpha`` times the target's when only ``alpha`` is
    given; given both, they must agree. The wheel is the shipped studies'
    unless told; ``omega`` (the test's, rad/s) has no default.
    """
    g_target = gsl.parse_gravity("moon" if target is None else target)
    if gravity is None:
        g_test = gsl.EARTH_GRAVITY if alpha is None else alpha * g_target
    else:
        g_test = gsl.parse_gravity(gravity)
    if alpha is None:
        alpha = g_test / g_target
    elif not math.isclose(alpha * g_target, g_test, rel_tol=1e-6):
        raise ConfigError(
            f"--alpha {alpha:g} and --gravity {g_test:g} m/s2 disagree: alpha is the test's gravity "
            f"over the target's ({g_target:.4g} m/s2), here {g_test / g_target:.6g}; give one of them"
        )
    try:
        given = (
            ("--alpha", alpha),
            ("--beta", 1.0 if beta is None else beta),
            ("--gamma", 1.0 if gamma is None else gamma),
        )
        factors = gsl.ScalingFactors(*(gsl.check_factor(flag, value) for flag, value in given))
    except gsl.ScalingError as err:
        raise ConfigError(str(err)) from None
    if omega is None:
        raise ConfigError("--omega: give the test's angular velocity (rad/s, or a multiple of pi such as '2 pi')")
    wheel = {
        **DEFAULT_WHEEL,
        **{
            k: v
            for k, v in (("mass", mass), ("diameter", diameter), ("width", width), ("n_grousers", n_grousers))
            if v is not None
        },
    }
    test = _condition(
        g_test, wheel["mass"], wheel["diameter"], wheel["width"], omega, 0.0 if theta_deg is None else theta_deg
    )
    return Setup(factors, test, _predicted(test, factors), int(wheel["n_grousers"]), "options")


def setup_from_study(study, *, omega: str | float | None = None, theta_deg: float | None = None) -> Setup:
    """The setup of a study's GSL method: its factors, its target gravity and wheel.

    The test's omega and slope default to those of the GSL test of the
    study's only condition; a study of several conditions needs them told.
    """
    method = next((m for m in study.methods if m.name == METHOD), None)
    if method is None:
        raise ConfigError(f"{study.path}: methods: no gsl method; predict maps a test by the GSL")
    tests = {case.condition: case.tests[METHOD] for case in study.cases}
    if omega is None and len(tests) > 1:
        listed = ", ".join(sorted({f"{spec.omega:.6g}" for spec in tests.values()}))
        raise ConfigError(
            f"--omega: {study.path} has {len(tests)} conditions; give the test's --omega "
            f"(rad/s; its GSL tests run at {listed}) and --theta"
        )
    case = study.cases[0]
    spec = case.tests[METHOD]
    if omega is None and theta_deg is None:  # the study's own condition, its target exactly as it ran
        return Setup(method.factors, spec.condition, case.target.condition, spec.wheel.n_grousers, str(study.path))
    omega_value = spec.omega if omega is None else omega
    theta = (spec.theta_deg if len(tests) == 1 else 0.0) if theta_deg is None else theta_deg
    wheel = spec.wheel
    test = _condition(spec.gravity, wheel.mass, wheel.diameter, wheel.width, omega_value, theta)
    return Setup(method.factors, test, _predicted(test, method.factors), wheel.n_grousers, str(study.path))


def _predicted(test: gsl.WheelCondition, factors: gsl.ScalingFactors) -> gsl.WheelCondition:
    """The target ``test`` stands for, refused (naming the factors) when a value of it leaves the numbers."""
    try:
        return gsl.predicted_condition(test, factors)
    except (gsl.ScalingError, OverflowError, ZeroDivisionError) as err:
        raise ConfigError(
            f"--alpha/--beta/--gamma ({factors.alpha:g}, {factors.beta:g}, {factors.gamma:g}): "
            f"the target this test predicts is out of range: {err}"
        ) from None


def _condition(gravity, mass, diameter, width, omega, theta_deg) -> gsl.WheelCondition:
    from ..plan.study import parse_angular_velocity

    try:
        omega = parse_angular_velocity(omega, text=True)
    except ValueError as err:
        raise ConfigError(f"--omega: {err}") from None
    try:
        return gsl.WheelCondition(gravity, mass, diameter, width, omega, math.radians(theta_deg))
    except gsl.ScalingError as err:
        raise ConfigError(f"the test's wheel: {err}") from None


# ---- the condition a file states -------------------------------------------------

#: A condition's fields: (name in a WheelCondition, as a header writes it, unit, the predict option)
FIELDS = (
    ("gravity", "g", "m/s2", "--gravity"),
    ("mass", "M", "kg", "--mass"),
    ("diameter", "D", "m", "--diameter"),
    ("width", "B", "m", "--width"),
    ("omega", "omega", "rad/s", "--omega"),
    ("theta_deg", "theta", "deg", "--theta"),
)
_NUMBER = r"(\S+)"  # read by gslrun.io.numbers' rules (stated_condition)
#: the header line gslrun export writes: 'condition: g 9.81 m/s2, M 3 kg, ..., theta +0 deg; 24 grousers'
_STATED = re.compile(
    r"^condition: "
    + ", ".join(f"{short} {_NUMBER} {re.escape(unit)}" for _, short, unit, _ in FIELDS)
    + r"(?:; (\S+) grousers)?"
)
#: Header values have 6 significant digits (gslrun export): equal within this share.
STATED_TOLERANCE = 1e-5
#: P = T omega within this share (the median of P / T over the rows with torque).
POWER_TOLERANCE = 0.02


def stated_condition(test: measured.MeasuredTest) -> dict | None:
    """The condition a measured file's header states (as gslrun export writes it), or None.

    ``{"gravity": ..., "mass": ..., "diameter": ..., "width": ..., "omega": ..., "theta_deg": ...,
    "n_grousers": int or None, "line": the comment line}``.
    """
    for line in test.comments:
        match = _STATED.match(line)
        if match:
            values = {}
            for i, (name, short, unit, _) in enumerate(FIELDS):
                values[name] = _stated_number(test.source, line, f"{short} ... {unit}", match.group(i + 1))
            grousers = match.group(len(FIELDS) + 1)
            count = None
            if grousers is not None:
                try:
                    count = numbers.count_value(numbers.parse_number(grousers))
                except numbers.NumberError as err:
                    raise ConfigError(f"{test.source}: its header ('# {line}'): the grousers: {err}") from None
            return {**values, "n_grousers": count, "line": line}
    return None


def _stated_number(source: str, line: str, what: str, text: str) -> float:
    try:
        return numbers.real_value(numbers.parse_number(text))
    except numbers.NumberError as err:
        raise ConfigError(f"{source}: its header ('# {line}'): {what}: {err}") from None


def _same(a: float, b: float) -> bool:
    return math.isclose(a, b, rel_tol=STATED_TOLERANCE, abs_tol=1e-9)


def check_stated(
    source: str, stated: dict | None, condition: gsl.WheelCondition, n_grousers: int, origin: dict[str, str]
) -> None:
    """Refuse a ``condition`` that contradicts what the file ``source`` states; ``origin`` names, by
    field, where each value of ``condition`` came from (an option, a study, the prediction)."""
    if stated is None:
        return
    wrong = []
    for name, short, unit, _ in FIELDS:
        value = getattr(condition, name)
        if not _same(stated[name], value):
            wrong.append(
                f"{short} {stated[name]:.6g} {unit}, but {origin.get(name, origin['*'])} has {value:.6g} {unit}"
            )
    if stated["n_grousers"] is not None and stated["n_grousers"] != n_grousers:
        wrong.append(f"{stated['n_grousers']} grousers, but {origin.get('n_grousers', origin['*'])} has {n_grousers}")
    if wrong:
        raise ConfigError(
            f"{source}: its header states the condition ('# {stated['line']}'): " + "; ".join(wrong) + ". "
            "Leave the option out to take the file's value, or check which is right"
        )


#: the options of setup_from_options that a header states, with their flags
_STATED_OPTIONS = {
    "gravity": "--gravity",
    "mass": "--mass",
    "diameter": "--diameter",
    "width": "--width",
    "n_grousers": "--grousers",
    "omega": "--omega",
    "theta_deg": "--theta",
}


def fill_from_header(stated: dict | None, options: dict, study: str | None = None) -> tuple[dict, dict[str, str]]:
    """``options`` (setup_from_options' or, with ``study``, setup_from_study's) with the values the
    file states where none was given; and where each value comes from, by field, for the messages."""
    origin: dict[str, str] = {"*": f"the gsl test of {study}" if study else "the default"}
    filled = dict(options)
    for name, flag in _STATED_OPTIONS.items():
        if name not in options:
            continue
        if options[name] is not None:
            origin[name] = f"{flag} {options[name]}"
        elif stated is not None and not (name == "gravity" and options.get("alpha") is not None):
            filled[name] = stated[name]
            origin[name] = "the header"
        elif name == "gravity" and options.get("alpha") is not None:
            origin[name] = f"--alpha {options['alpha']} (x the target's gravity)"
    return filled, origin


def check_power(source: str, series: pd.DataFrame, omega: float, origin: str) -> None:
    """Refuse a series whose P and T (both given) do not make P = T omega at the condition's ``omega``."""
    if "P" not in series or "T" not in series:
        return
    torque, power = series["T"].to_numpy(float), series["P"].to_numpy(float)
    big = np.abs(torque) > 1e-6 * max(np.abs(torque).max(), 1e-300)
    if big.sum() < 2:
        return
    ratio = float(np.median(power[big] / torque[big]))
    if not math.isclose(ratio, omega, rel_tol=POWER_TOLERANCE):
        raise ConfigError(
            f"{source}: P and T give omega = P / T = {ratio:.6g} rad/s (median over {int(big.sum())} rows), "
            f"but {origin} is {omega:.6g} rad/s: P must be T x omega (a wrong --omega, or P or T in other units?)"
        )


def predict_series(test: measured.MeasuredTest, factors: gsl.ScalingFactors) -> pd.DataFrame:
    """The target's series predicted from the measured test: Eq. 4 on values and time."""
    return map_to_target(test.series, factors)


def prediction_table(setup: Setup, prediction: pd.DataFrame, target: pd.DataFrame | None = None) -> pd.DataFrame:
    """compare's table for one run: per output, the steady prediction; against a direct run, its errors."""
    head = {"method": METHOD, "omega": setup.target.omega, "theta_deg": setup.target.theta_deg}
    outputs = [m for m in (*METRICS, "T") if m in prediction]
    if target is None:
        rows = [
            {**head, "metric": m, "unit": UNITS[m], "steady_predicted": steady_mean(prediction, m)} for m in outputs
        ]
    else:
        # no common instant: every error would be nan, a report that says nothing
        lo, hi = max(prediction["t"].min(), target["t"].min()), min(prediction["t"].max(), target["t"].max())
        if not lo < hi:
            raise ConfigError(
                f"--against: the direct run's time ({target['t'].min():g} to {target['t'].max():g} s) "
                f"and the prediction's ({prediction['t'].min():g} to {prediction['t'].max():g} s, "
                "on the target's clock) do not overlap"
            )
        common = [m for m in outputs if m in target]
        if not common:
            raise ConfigError(f"--against: the direct run has none of the predicted outputs ({', '.join(outputs)})")
        pitch = grouser_pitch_time(setup.n_grousers, setup.target.omega)
        rows = [{**head, **row} for row in compare_series(target, prediction, pitch, common)]
    return pd.DataFrame(rows).reindex(columns=TABLE_COLUMNS)


def predict_file(
    path: Path,
    setup: Setup,
    folder: Path,
    against: Path | None = None,
    plots: bool = True,
    origin: dict[str, str] | None = None,
) -> PredictionReport:
    """Read the measured test (and the direct run), map it, write the report in ``folder``.

    Every file is read and checked before anything is written: a refused
    input leaves no folder behind. A file whose header states its condition
    (:func:`stated_condition`) must agree with the test (the direct run: with
    the target); where a file has both P and T, P = T omega must hold.
    ``origin`` names, by field, where each value of the test came from.
    """
    test = measured.read_measured(path)
    direct = measured.read_measured(against) if against is not None else None
    where = origin or {"*": "the test" if setup.origin == "options" else f"the gsl test of {setup.origin}"}
    where = {"*": "the test", **where}
    check_stated(str(path), stated_condition(test), setup.test, setup.n_grousers, where)
    check_power(str(path), test.series, setup.test.omega, f"the test's omega ({where.get('omega', where['*'])})")
    if direct is not None:
        target = {"*": "the target the test predicts"}
        check_stated(f"--against {against}", stated_condition(direct), setup.target, setup.n_grousers, target)
        check_power(f"--against {against}", direct.series, setup.target.omega, "the target's omega")
    folder = Path(folder)
    if folder.exists() and not folder.is_dir():
        raise ConfigError(f"--out {folder}: exists and is not a folder")
    prediction = predict_series(test, setup.factors)
    for column in prediction.columns:  # finite in the file, finite mapped: else a silent inf/nan report
        if not np.isfinite(prediction[column].to_numpy(float)).all():
            scale = gsl.output_factor(column, setup.factors) if column in gsl.OUTPUT_SCALE else 1.0
            raise ConfigError(
                f"{path}: column {column}: a value overflows once mapped to the target (scale factor {scale:g})"
            )
    table = prediction_table(setup, prediction, direct.series if direct else None)
    figures: list[Path] = []
    try:
        folder.mkdir(parents=True, exist_ok=True)
        atomic_write_text(folder / "prediction.csv", measured.format_measured(prediction, _provenance(test, setup)))
        atomic_write_text(folder / "errors.csv", table.to_csv(index=False))
        made = provenance.record()
        atomic_write_text(
            folder / "errors.md",
            markdown_report(test, setup, table, direct) + "\n" + "\n".join(provenance.report_lines(made)) + "\n",
        )
        if plots:
            from . import plots as plots_mod

            figures = plots_mod.single_run_figures(
                Path(test.source).stem,
                setup.target.gravity,
                METHOD,
                setup.target.omega,
                setup.target.theta_deg,
                direct.series if direct else None,
                prediction,
                table,
                folder,
            )
    except OSError as err:
        raise ConfigError(f"--out {folder}: cannot write the report: {err.strerror or err}") from None
    return PredictionReport(folder, setup, prediction, table, figures, test)


def predict_from_options(
    measured_file: Path,
    folder: Path | None,
    *,
    study_file: Path | None = None,
    target: str | None = None,
    gravity: str | None = None,
    alpha: float | None = None,
    beta: float | None = None,
    gamma: float | None = None,
    mass: float | None = None,
    diameter: float | None = None,
    width: float | None = None,
    grousers: int | None = None,
    omega: str | None = None,
    theta: float | None = None,
    against: Path | None = None,
    plots: bool = True,
    on_study: Callable | None = None,
) -> PredictionReport:
    """``gslrun predict``: every option checked by the study file's rules (each named) before the file is
    read, the condition taken from MEASURED's header where not given, then :func:`predict_file`.

    ``folder`` None: runs/predict/<MEASURED's name>. ``on_study`` sees the study of ``study_file`` once loaded.
    """
    from ..plan.study import check_condition_options, gravity_option, load_study_or_folder, omega_option
    from ..plan.study_checks import check_output_dir

    test_options = {
        "--target": target,
        "--gravity": gravity,
        "--alpha": alpha,
        "--beta": beta,
        "--gamma": gamma,
        "--mass": mass,
        "--diameter": diameter,
        "--width": width,
        "--grousers": grousers,
    }
    folder = folder or Path("runs/predict") / Path(measured_file).stem
    check_output_dir(folder, "--out")
    check_condition_options(  # the study file's rules, each option named, before the file is read
        target=None if target is None else gravity_option(target, "--target"),
        gravity=None if gravity is None else gravity_option(gravity, "--gravity"),
        omega=None if omega is None else omega_option(omega),
        theta=theta,
        mass=mass,
        diameter=diameter,
        width=width,
        grousers=grousers,
        alpha=alpha,
        beta=beta,
        gamma=gamma,
    )
    # the condition an exported file states: taken where not given, and checked against what is
    stated = stated_condition(measured.read_measured(measured_file))
    if study_file is not None:
        given = [name for name, value in test_options.items() if value is not None]
        if given:
            raise ConfigError(f"{', '.join(given)}: --study {study_file} sets them; give one or the other")
        study = load_study_or_folder(study_file)
        if on_study is not None:
            on_study(study)
        several = len({case.condition for case in study.cases}) > 1
        options, origin = fill_from_header(
            stated if several else None, {"omega": omega, "theta_deg": theta}, str(study_file)
        )
        setup = setup_from_study(study, omega=options["omega"], theta_deg=options["theta_deg"])
    else:
        options, origin = fill_from_header(
            stated,
            {
                "gravity": gravity,
                "alpha": alpha,
                "mass": mass,
                "diameter": diameter,
                "width": width,
                "n_grousers": grousers,
                "omega": omega,
                "theta_deg": theta,
            },
        )
        setup = setup_from_options(target=target, beta=beta, gamma=gamma, **options)
    return predict_file(measured_file, setup, folder, against=against, plots=plots, origin=origin)


def _provenance(test: measured.MeasuredTest, setup: Setup) -> list[str]:
    f = setup.factors
    return [
        f"predicted by gslrun predict from {test.source} (GSL, Eq. 4: alpha {f.alpha:.6g}, beta {f.beta:.6g}, "
        f"gamma {f.gamma:.6g}, from {setup.origin})",
        f"target: {_describe(setup.target)}",
        f"test: {_describe(setup.test)}",
        _made_by(provenance.record()),
    ]


def _run_made_with(record: dict) -> str:
    """One comment line: what made the run (its done.json's provenance)."""
    prov = record.get("provenance") if isinstance(record, dict) else None
    if not isinstance(prov, dict):
        return "the run was made before gslrun recorded its provenance"
    return (
        f"the run was made by gslrun {prov.get('gslrun')} with {provenance.describe(prov.get('liggghts'))} "
        f"on {prov.get('host')} at {prov.get('time')}"
    )


def _made_by(prov: dict, verb: str = "made") -> str:
    """One comment line: who wrote the file, with what, where and when."""
    return (
        f"{verb} by gslrun {prov['gslrun']} ({provenance.describe(prov['liggghts'])}) on {prov['host']} "
        f"at {prov['time']}: {prov['command']}"
    )


def _describe(c: gsl.WheelCondition) -> str:
    return (
        f"g {c.gravity:.6g} m/s2, M {c.mass:.6g} kg, D {c.diameter:.6g} m, B {c.width:.6g} m, "
        f"omega {c.omega:.6g} rad/s, theta {c.theta_deg:+.6g} deg"
    )


def markdown_report(
    test: measured.MeasuredTest, setup: Setup, table: pd.DataFrame, direct: measured.MeasuredTest | None
) -> str:
    f = setup.factors
    conditions = pd.DataFrame(
        [
            {"": name, "unit": unit, "test": getattr(setup.test, attr), "target": getattr(setup.target, attr)}
            for name, unit, attr in (
                ("gravity g", "m/s2", "gravity"),
                ("mass M", "kg", "mass"),
                ("diameter D", "m", "diameter"),
                ("width B", "m", "width"),
                ("omega", "rad/s", "omega"),
                ("theta", "deg", "theta_deg"),
            )
        ]
    )
    lines = [
        f"# {Path(test.source).stem}: GSL prediction from a measured test",
        "",
        f"The measured test `{test.source}` mapped to the target with Eq. 4 (alpha {f.alpha:.6g}, "
        f"beta {f.beta:.6g}, gamma {f.gamma:.6g}, from {setup.origin}): values and time, "
        "as `gslrun compare` maps a study's GSL tests.",
        "",
        *tables.markdown(conditions, ["", "unit", "test", "target"]),
        "",
        f"Steady values are means over the last {STEADY_FRACTION:.0%} of the driving time.",
    ]
    if direct is None:
        lines += ["No direct run at the target was given (`--against`): the prediction's steady values only.", ""]
        cols = ["metric", "unit", "steady_predicted"]
    else:
        lines += [
            f"Compared with the direct run `{direct.source}` on its time grid. `rmse_raw` compares the "
            "series as they are; `rmse_pitch_avg` both after a centred moving average over one grouser "
            "pitch, 2 pi / (N omega).",
            "",
        ]
        cols = ["metric", "unit", "rmse_raw", "rmse_pitch_avg", "steady_target", "steady_predicted", "steady_diff"]
    lines += tables.markdown(table, cols)
    if test.ignored:
        lines += ["", f"Columns of the measured file left out (not outputs gslrun maps): {', '.join(test.ignored)}."]
    return "\n".join(lines) + "\n"


# ---- a study's run as a measured test ------------------------------------------


def export_run(study, label: str) -> str:
    """The finished run ``label`` of ``study`` (as `gslrun sweep` names it) in the measured format.

    The series is the verified ``series.csv`` compare reads, cut to the
    measured columns, every number kept exactly; comment lines say which run.
    """
    from ..batch.results import parse_series

    by_label = dict(study.runs())
    if label not in by_label:
        names = list(by_label)
        more = f", ... ({len(names)} runs)" if len(names) > 12 else ""
        raise ConfigError(f"--run {label!r}: no such run in {study.path}; its runs are: {', '.join(names[:12])}{more}")
    spec = by_label[label]
    state = study_runs.locate(study)[spec]
    if state.status != Status.REUSED:
        from ..batch.results import not_found_hint, where

        raise ConfigError(
            f"--run {label!r} [{state.key}]: {where(state)}{not_found_hint(study)}; run `gslrun sweep` first"
        )
    path = state.folder / "series.csv"
    try:
        series = parse_series(study_runs.store_of(study).read(state.key, "series.csv"), path)
    except (integrity.DamagedFile, ParseError) as err:
        raise ConfigError(f"--run {label!r} [{state.key}]: damaged: {err}; `gslrun sweep` runs it again") from None
    columns = [c for c in measured.COLUMNS if c in series.columns]
    comments = [
        f"run {label!r} [{state.key}] of study {study.name} ({study.path}), exported by gslrun export",
        f"condition: {_describe(spec.condition)}; {spec.wheel.n_grousers} grousers",
        f"fidelity preset {study.fidelity.name}, seed {spec.seed}; t is the time since driving started",
        _run_made_with(state.found.record),
        _made_by(provenance.record(), "exported"),
    ]
    return measured.format_measured(series[columns], comments)
