"""Map a study's test runs back to the target and report how well they predict it.

The study-level driver: it asks the store for the finished runs' series,
applies the arithmetic of :mod:`gslrun.metrics` and writes the report and
its figures. Every error is computed over the whole driving time, transient
included, on the target run's time grid.
"""
from __future__ import annotations

import io
import math
from dataclasses import dataclass
from pathlib import Path

import pandas as pd

from . import cohesion_report, integrity, tables
from .errors import ConfigError, ParseError
from .metrics import (METRICS, STEADY_FRACTION, compare_series, grouser_pitch_time, map_to_target,
                      seed_mean, seed_spread)
from .study import Case, Method, RunSpec, Study
from .workspace import atomic_write_text


@dataclass
class ComparisonReport:
    table: pd.DataFrame
    folder: Path
    figures: list[Path]
    missing: list[str]


def parse_series(data: bytes, path: Path) -> pd.DataFrame:
    """A run's series from the bytes of its ``series.csv`` (``path`` names it in errors)."""
    try:
        df = pd.read_csv(io.BytesIO(data))
    except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError) as err:
        raise ParseError(f"{path}: unreadable series: {err}") from err
    missing = [c for c in ("t", *METRICS) if c not in df.columns]
    if missing:
        raise ParseError(f"{path}: series lacks column(s) {', '.join(missing)}")
    return df


def read_series(study: Study) -> tuple[dict[RunSpec, pd.DataFrame], list[str]]:
    """The verified series of every finished run, and a line for every run without one.

    The store answers: a run counts only when its ``done.json`` verifies
    and the bytes read match it; a damaged one is named with its file and
    left out, never used in part.
    """
    from . import sweep

    store = sweep.store_of(study)
    located = sweep.locate(study)
    by_key: dict[str, pd.DataFrame | None] = {}
    missing: list[str] = []
    for state in {s.key: s for s in located.values()}.values():
        if state.status != sweep.Status.REUSED:
            missing.append(f"{state.label} [{state.key}]: {state.found.describe()}")
            by_key[state.key] = None
            continue
        path = state.folder / "series.csv"
        try:
            by_key[state.key] = parse_series(store.read(state.key, "series.csv"), path)
        except (integrity.DamagedFile, ParseError) as err:
            missing.append(f"{state.label} [{state.key}]: damaged: {err}; `gslrun sweep` runs it again")
            by_key[state.key] = None
    series = {spec: by_key[state.key] for spec, state in located.items() if by_key[state.key] is not None}
    return series, missing


def compare_study(study: Study, plots: bool = True) -> ComparisonReport:
    """Compare every method with the target runs of ``study``; write the report."""
    done, missing = read_series(study)
    if not done:
        listed = "".join(f"\n  {line}" for line in missing[:20])
        more = f"\n  ... and {len(missing) - 20} more" if len(missing) > 20 else ""
        raise ConfigError(f"{study.path}: no finished runs under {study.output_dir}; "
                          f"run `gslrun sweep` first{listed}{more}")

    rows: list[dict] = []
    series_for_plots: list[tuple[Case, Method, pd.DataFrame, pd.DataFrame]] = []
    by_condition: dict = {}
    pairs: dict = {}  # (condition, method) -> [(target, prediction)] over seeds
    for case in study.cases:
        if case.target not in done:
            continue
        target = done[case.target]
        by_condition.setdefault(case.condition, []).append(target)
        pitch = grouser_pitch_time(case.target.n_grousers, case.target.omega)
        for method in study.methods:
            spec = case.tests[method.name]
            if spec not in done:
                continue
            prediction = map_to_target(done[spec], method.factors)
            for row in compare_series(target, prediction, pitch):
                rows.append({"method": method.name, "omega": case.condition.omega,
                             "theta_deg": case.condition.theta_deg, "seed": case.seed, **row})
            series_for_plots.append((case, method, target, prediction))
            pairs.setdefault((case.condition, method.name), []).append((target, prediction))

    table = pd.DataFrame(rows)
    if table.empty:
        raise ConfigError(f"{study.path}: no condition has both its target and a test finished yet")
    for condition, targets in by_condition.items():
        if len(targets) < 2:
            continue
        pitch = grouser_pitch_time(study.cases[0].target.n_grousers, condition.omega)
        for metric, values in seed_spread(targets, pitch).items():
            sel = ((table["omega"] == condition.omega) & (table["theta_deg"] == condition.theta_deg)
                   & (table["metric"] == metric))
            for name, value in values.items():
                table.loc[sel, name] = value

    # With several seeds, the mean series of the targets against the mean of
    # the predictions: the scatter of single runs averages out as 1/sqrt(n).
    mean_rows = []
    for (condition, method_name), runs in pairs.items():
        if len(runs) < 2:
            continue
        pitch = grouser_pitch_time(study.cases[0].target.n_grousers, condition.omega)
        for row in compare_series(seed_mean([t for t, _ in runs]), seed_mean([p for _, p in runs]), pitch):
            mean_rows.append({"method": method_name, "omega": condition.omega,
                              "theta_deg": condition.theta_deg, "seeds": len(runs), **row})
    mean_table = pd.DataFrame(mean_rows)

    folder = study.output_dir / "report"
    folder.mkdir(parents=True, exist_ok=True)
    atomic_write_text(folder / "errors.csv", table.to_csv(index=False))
    if not mean_table.empty:
        atomic_write_text(folder / "errors_seed_mean.csv", mean_table.to_csv(index=False))
    atomic_write_text(folder / "errors.md", markdown_table(table, study, missing, mean_table))
    cohesion_report.write(study, done, folder)
    figures: list[Path] = []
    if plots:
        from . import plots as plots_mod
        figures = plots_mod.write_figures(study, table, series_for_plots, folder)
    return ComparisonReport(table, folder, figures, missing)


def markdown_table(table: pd.DataFrame, study: Study, missing: list[str],
                   mean_table: pd.DataFrame | None = None) -> str:
    lines = [
        f"# {study.name}: prediction errors",
        "",
        "Each test run is mapped to the target with its method's factors (gsl: Eq. 4,",
        "values and time; baselines: taken as they are) and interpolated onto the",
        "target run's time grid. `rmse_raw` compares the series as simulated;",
        "`rmse_pitch_avg` compares both after a centred moving average over one",
        "grouser pitch, 2 pi / (N omega), which removes the grouser ripple.",
        f"Steady values are means over the last {STEADY_FRACTION:.0%} of the driving time.",
        "",
    ]
    cols = ["method", "omega", "theta_deg", "seed", "metric", "unit", "rmse_raw", "rmse_pitch_avg",
            "steady_target", "steady_predicted", "steady_diff"]
    if "seed_rmse_pitch_avg" in table:
        cols += ["seed_rmse_pitch_avg", "seed_steady_std"]
    lines += tables.markdown(table, cols, {"omega": lambda v: f"{v / math.pi:.3g} pi"})
    if mean_table is not None and not mean_table.empty:
        lines += ["", "## Means over seeds", "",
                  "The mean of the seeds' target series against the mean of their predictions "
                  "(on the first target's time grid): the scatter of single runs averages out.", ""]
        lines += tables.markdown(mean_table, ["method", "omega", "theta_deg", "seeds", "metric", "unit", "rmse_raw",
                                              "rmse_pitch_avg", "steady_target", "steady_predicted", "steady_diff"],
                                 {"omega": lambda v: f"{v / math.pi:.3g} pi"})
    if missing:
        lines += ["", f"Runs without a usable result ({len(missing)}, left out):", *[f"- {m}" for m in missing]]
    return "\n".join(lines) + "\n"
