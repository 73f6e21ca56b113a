"""Map a study's test runs back to the target and report how well they predict it.

The study-level driver: it asks the store for the finished runs' series,
applies the arithmetic of :mod:`gslrun.law.metrics` and writes the report and
its figures. Every error is computed over the whole driving time, transient
included, on the target run's time grid.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path

import pandas as pd

from ..batch import study_runs
from ..batch.caseloop import Status
from ..batch.results import not_found_hint, read_series
from ..errors import ConfigError
from ..io import tables
from ..io.workspace import atomic_write_json, atomic_write_text
from ..law import gsl_stats, steady
from ..law.metrics import (
    PRECISION_SE,
    STEADY_FRACTION,
    compare_series,
    difference_over_seeds,
    grouser_pitch_time,
    map_to_target,
    seed_mean,
    seed_spread,
)
from ..model.run_spec import RunSpec
from ..plan.study import Case, Method, Study
from ..store import integrity, provenance
from . import cohesion_report, report_html, verdict


@dataclass
class ComparisonReport:
    table: pd.DataFrame
    folder: Path
    figures: list[Path]
    missing: list[str]
    steady: pd.DataFrame | None = None  # steady differences per condition, over its seeds
    seeds: list | None = None  # seeding.ConditionSeeds per condition, for a study with a precision
    bias: pd.DataFrame | None = None  # the common bias across conditions and their scatter (common_bias_table)
    provenance: dict | None = None  # who made the report, and the builds of the runs it read (provenance.json)
    unsettled: list[str] | None = None  # the runs that began driving before the wheel settled (sink.settled false)
    verdict: str = ""  # the one-paragraph verdict (gslrun.analysis.verdict), at the top of errors.md and the page
    page: Path | None = None  # report/index.html: the verdict, the tables and the figures on one page


def read_sink_ends(study: Study) -> dict[RunSpec, dict]:
    """Each finished run's sink-in record from its verified ``meta.json`` (``{}`` when it has none)."""
    store = study_runs.store_of(study)
    found: dict[RunSpec, dict] = {}
    for spec, state in study_runs.locate(study).items():
        if state.status != Status.REUSED:
            continue
        try:
            found[spec] = json.loads(store.read(state.key, "meta.json")).get("sink") or {}
        except (integrity.DamagedFile, ValueError, AttributeError):
            found[spec] = {}
    return found


def _sink_columns(target: dict, test: dict, time_factor: float) -> dict:
    """When the target and the test began to drive, in target time, and whether each had settled."""

    def end(record: dict, factor: float) -> float:
        value = record.get("end_time")
        return float(value) * factor if isinstance(value, (int, float)) else math.nan

    return {
        "target_sink_end": end(target, 1.0),
        "predicted_sink_end": end(test, time_factor),
        "target_settled": target.get("settled"),
        "predicted_settled": test.get("settled"),
    }


def compare_study(study: Study, plots: bool = True) -> ComparisonReport:
    """Compare every method with the target runs of ``study``; write the report."""
    from ..batch import seeding

    study = seeding.realised(study)  # a precision's seeds: those run so far
    records: list[dict] = []
    done, missing = read_series(study, records)
    sinks = read_sink_ends(study)
    if not done:
        listed = "".join(f"\n  {line}" for line in missing[:20])
        more = f"\n  ... and {len(missing) - 20} more" if len(missing) > 20 else ""
        raise ConfigError(
            f"{study.path}: no finished runs under {Path(study.output_dir).resolve()}{not_found_hint(study)}; "
            f"run `gslrun sweep` first{listed}{more}"
        )

    rows: list[dict] = []
    series_for_plots: list[tuple[Case, Method, pd.DataFrame, pd.DataFrame]] = []
    by_condition: dict = {}
    pairs: dict = {}  # (condition, method) -> [(target, prediction)] over seeds
    for case in study.cases:
        if case.target not in done:
            continue
        target = done[case.target]
        by_condition.setdefault(case.condition, []).append(target)
        pitch = grouser_pitch_time(case.target.wheel.n_grousers, case.target.omega)
        for method in study.methods:
            spec = case.tests[method.name]
            if spec not in done:
                continue
            prediction = map_to_target(done[spec], method.factors)
            sink = _sink_columns(sinks.get(case.target, {}), sinks.get(spec, {}), method.factors.time)
            for row in compare_series(target, prediction, pitch):
                rows.append(
                    {
                        "method": method.name,
                        "omega": case.condition.omega,
                        "theta_deg": case.condition.theta_deg,
                        "seed": case.seed,
                        **row,
                        **sink,
                    }
                )
            series_for_plots.append((case, method, target, prediction))
            pairs.setdefault((case.condition, method.name), []).append((target, prediction))

    table = pd.DataFrame(rows)
    if table.empty:
        raise ConfigError(f"{study.path}: no condition has both its target and a test finished yet")
    for condition, targets in by_condition.items():
        if len(targets) < 2:
            continue
        pitch = grouser_pitch_time(study.cases[0].target.wheel.n_grousers, condition.omega)
        for metric, values in seed_spread(targets, pitch).items():
            sel = (
                (table["omega"] == condition.omega)
                & (table["theta_deg"] == condition.theta_deg)
                & (table["metric"] == metric)
            )
            for name, value in values.items():
                table.loc[sel, name] = value

    # With several seeds, the mean series of the targets against the mean of
    # the predictions: the scatter of single runs averages out as 1/sqrt(n).
    mean_rows = []
    for (condition, method_name), runs in pairs.items():
        if len(runs) < 2:
            continue
        pitch = grouser_pitch_time(study.cases[0].target.wheel.n_grousers, condition.omega)
        for row in compare_series(seed_mean([t for t, _ in runs]), seed_mean([p for _, p in runs]), pitch):
            mean_rows.append(
                {
                    "method": method_name,
                    "omega": condition.omega,
                    "theta_deg": condition.theta_deg,
                    "seeds": len(runs),
                    **row,
                }
            )
    mean_table = pd.DataFrame(mean_rows)
    steady_table = steady_differences(table, condition_steadiness(pairs, study.cases[0].target.wheel.n_grousers))
    bias_table = common_bias_table(table)
    seeds = seeding.evaluate(study, done) if study.seed_precision is not None else None

    folder = study.output_dir / "report"
    folder.mkdir(parents=True, exist_ok=True)
    atomic_write_text(folder / "errors.csv", table.to_csv(index=False))
    atomic_write_text(folder / "steady_differences.csv", steady_table.to_csv(index=False))
    atomic_write_text(folder / "gsl_bias.csv", bias_table.to_csv(index=False))
    if not mean_table.empty:
        atomic_write_text(folder / "errors_seed_mean.csv", mean_table.to_csv(index=False))
    if seeds is not None:
        atomic_write_text(folder / "seeds.csv", pd.DataFrame([c.to_dict() for c in seeds]).to_csv(index=False))
    unsettled = unsettled_runs(study, done, sinks)
    made = {**provenance.record(), "runs_by_build": provenance.builds_of(records)}
    atomic_write_json(folder / "provenance.json", made)
    paragraph = verdict.paragraph(steady_table, table)
    atomic_write_text(
        folder / "errors.md",
        markdown_table(
            table, study, missing, mean_table, steady_table, seeds, bias_table, paragraph + caution_text(study)
        )
        + "".join(f"{line}\n" for line in unsettled_lines(unsettled))
        + "\n"
        + "\n".join(provenance.report_lines(made))
        + "\n",
    )
    cohesion_report.write(study, done, folder)
    figures: list[Path] = []
    if plots:
        from . import plots as plots_mod

        figures = plots_mod.write_figures(study, table, series_for_plots, folder, steady_table)
    page = report_html.write(
        folder,
        study.name,
        paragraph,
        figures,
        steady_table,
        table,
        bias_table,
        missing,
        unsettled,
        made,
        cautions=study.warnings,
    )
    return ComparisonReport(
        table, folder, figures, missing, steady_table, seeds, bias_table, made, unsettled, paragraph, page
    )


def rmse_summary(table: pd.DataFrame) -> pd.DataFrame:
    """Mean and largest RMSE (raw, pitch-averaged) over conditions, per method and metric."""
    return table.groupby(["method", "metric"])[["rmse_raw", "rmse_pitch_avg"]].agg(["mean", "max"])


def unsettled_runs(study: Study, done: dict, sinks: dict[RunSpec, dict]) -> list[str]:
    """The compared runs whose sink-in reached its cap before the wheel settled (``sink.settled`` false)."""
    labels = {spec: label for label, spec in study.runs()}
    return [labels[spec] for spec in labels if spec in done and sinks.get(spec, {}).get("settled") is False]


def caution_text(study: Study) -> str:
    """errors.md's list of the study's input warnings, under the verdict: a soil used off the grain it
    was calibrated on, a slope beyond repose. The numbers below hold for those inputs."""
    if not study.warnings:
        return ""
    items = "".join(f"\n- {warning}" for warning in study.warnings)
    return f"\n\nRead the numbers below with the study's inputs, which gslrun warned about:{items}"


def unsettled_lines(unsettled: list[str]) -> list[str]:
    """errors.md's paragraph on the runs that began driving before the wheel settled."""
    if not unsettled:
        return []
    return [
        "",
        f"{len(unsettled)} run(s) began driving before the wheel settled. {verdict.UNSETTLED_WHY} The runs: "
        + ", ".join(f"`{label}`" for label in unsettled)
        + ".",
    ]


def condition_steadiness(pairs: dict, n_grousers: int) -> dict:
    """Per (method, omega, theta, metric): the steady-state test over the seeds of the targets and of the predictions.

    ``pairs`` maps (condition, method name) to the (target, prediction)
    series of its seeds, both in target units and time
    (:func:`gslrun.law.steady.ensemble_steady`).
    """
    found = {}
    targets_found = {}  # the methods of a condition share its target runs: judge them once
    for (condition, method_name), runs in pairs.items():
        pitch = grouser_pitch_time(n_grousers, condition.omega)
        targets, predictions = [t for t, _ in runs], [p for _, p in runs]
        for metric in steady.METRICS:
            same = (condition.omega, condition.theta_deg, metric, tuple(id(t) for t in targets))
            if same not in targets_found:
                targets_found[same] = steady.ensemble_steady([(t["t"], t[metric]) for t in targets], pitch, metric)
            found[(method_name, condition.omega, condition.theta_deg, metric)] = (
                targets_found[same],
                steady.ensemble_steady([(p["t"], p[metric]) for p in predictions], pitch, metric),
            )
    return found


def _verdict(found: steady.EnsembleSteady | None) -> str:
    if found is None or found.steady is None:
        return ""
    return "yes" if found.steady else "no"


def over_seeds_summary(steady_table: pd.DataFrame) -> str:
    """One sentence: how many condition verdicts over seeds failed, against what chance alone fails.

    Each verdict is a 95 % test, so a study of many conditions has about 5 %
    of them "no" even where every quantity is steady: one "no" among dozens
    is not yet a transient; a "no" repeated with more seeds or at a longer
    drive is.
    """
    rows = steady_table[steady_table["metric"].isin(steady.METRICS)]
    verdicts = []
    if "prediction_steady_over_seeds" in rows:
        verdicts += list(rows["prediction_steady_over_seeds"])
    if "target_steady_over_seeds" in rows:
        # every method of a condition repeats its targets' verdict: count it once
        condition = [c for c in ("omega", "theta_deg", "metric") if c in rows]
        once = rows.drop_duplicates(condition) if "omega" in rows else rows
        verdicts += list(once["target_steady_over_seeds"])
    verdicts = [v for v in verdicts if isinstance(v, str) and v]
    if not verdicts:
        return "Steady over seeds: not judged (one seed per condition)."
    failed = sum(v == "no" for v in verdicts)
    return (
        f"Steady over seeds: {failed} of {len(verdicts)} verdicts (slip, sinkage and power of the targets "
        f'and the predictions) are "no"; at a 95 % test chance alone fails about '
        f"{0.05 * len(verdicts):.1f} of {len(verdicts)} where every quantity is steady."
    )


def steady_differences(table: pd.DataFrame, over_seeds: dict | None = None) -> pd.DataFrame:
    """Per method, condition and metric: the steady difference over the seeds with its SEs, next to the RMSE.

    ``steady_diff`` is the mean over the seeds of prediction minus target;
    ``steady_diff_se`` its standard error across seeds (with one seed, the
    pair's batch-means SE) and ``steady_diff_se_within`` the batch-means SE
    of the mean (:func:`gslrun.law.metrics.difference_over_seeds`), and
    ``steady_diff_2se`` twice the larger of the two. The 95 % interval
    (:func:`gslrun.law.gsl_stats.condition_interval`) is ``steady_diff`` +-
    ``steady_diff_ci95``: the Student t quantile ``steady_diff_t95`` at
    ``steady_diff_dof`` = seeds - 1 degrees of freedom times the larger SE
    (``steady_diff_ci95_low`` / ``_high`` its ends; NaN with one seed). ``steady``
    counts the runs whose steady state was reached (targets / predictions)
    and ``target_t_steady_max`` is the latest time a target reached it
    (empty when one did not). ``over_seeds`` (:func:`condition_steadiness`)
    adds the condition's own verdict over its seeds, for the targets and the
    predictions: ``*_steady_over_seeds`` (yes / no; empty with one seed),
    the mean drift between the last two quarters and the largest one called
    steady, and the time the seed-averaged series reached steady state.
    """
    over_seeds = over_seeds or {}
    rows = []
    keys = ["method", "omega", "theta_deg", "metric"]
    for (method, omega, theta, metric), group in table.groupby(keys, sort=False):
        stats = difference_over_seeds(group["steady_diff"], group["steady_diff_se"])
        interval = gsl_stats.condition_interval(group["steady_diff"], group["steady_diff_se"])
        t_steady = pd.to_numeric(group["target_t_steady"], errors="coerce")
        rows.append(
            {
                "method": method,
                "omega": omega,
                "theta_deg": theta,
                "metric": metric,
                "unit": group["unit"].iloc[0],
                "seeds": len(group),
                "rmse_pitch_avg": float(group["rmse_pitch_avg"].mean()),
                "steady_target": float(group["steady_target"].mean()),
                "steady_predicted": float(group["steady_predicted"].mean()),
                "steady_diff": stats["mean"],
                "steady_diff_se": stats["se"],
                "steady_diff_se_within": stats["se_within"],
                f"steady_diff_{PRECISION_SE:g}se": stats["half_width"],
                "steady_diff_dof": interval.dof if interval.n else math.nan,
                "steady_diff_t95": interval.t,
                "steady_diff_ci95": interval.half_width,
                "steady_diff_ci95_low": interval.low,
                "steady_diff_ci95_high": interval.high,
                "targets_steady": int(group["target_steady"].astype(bool).sum()),
                "predictions_steady": int(group["predicted_steady"].astype(bool).sum()),
                "target_t_steady_max": float(t_steady.max()) if t_steady.notna().all() else math.nan,
            }
        )
        target_found, predicted_found = over_seeds.get((method, omega, theta, metric), (None, None))
        for side, found in (("target", target_found), ("prediction", predicted_found)):
            rows[-1].update(
                {
                    f"{side}_steady_over_seeds": _verdict(found),
                    f"{side}_drift_over_seeds": found.drift if found else math.nan,
                    f"{side}_drift_tolerance": found.tolerance if found else math.nan,
                    f"{side}_t_steady_over_seeds": (
                        found.t_steady if found and found.t_steady is not None else math.nan
                    ),
                }
            )
    return pd.DataFrame(rows)


BIAS_COLUMNS = [
    "method",
    "metric",
    "unit",
    "scope",
    "omega",
    "conditions",
    "left_out",
    "seeds",
    "seeds_common",
    "bias",
    "bias_se",
    "bias_se_independent",
    "dof",
    "t95",
    "bias_ci95",
    "bias_ci95_low",
    "bias_ci95_high",
    "bias_resolved",
    "spread_sd",
    "noise_sd",
    "scatter_sd",
    "seed_correlation",
    "conditions_excluding_bias",
]


def common_bias_table(table: pd.DataFrame) -> pd.DataFrame:
    """Per method and metric: the steady difference common to the conditions, and their scatter around it.

    ``table`` is the per-seed table of :func:`compare_study` (``errors.csv``).
    One row for all conditions of the study (``scope`` "all", ``omega``
    empty) and, when the study has several omegas, one per omega (``scope``
    "omega": the conditions that share their beds per seed).
    :func:`gslrun.law.gsl_stats.common_bias` with the seed as the shared random
    effect: ``bias`` (the mean of the condition means) +- ``bias_ci95`` (t at
    ``dof`` = the seeds every condition has, minus one), its SE (never
    below the runs' batch-means floor)
    ``bias_se`` next to ``bias_se_independent`` (what it would be if the
    conditions were independent), ``bias_resolved`` (yes: the interval
    excludes zero); ``spread_sd`` the SD of the condition means,
    ``noise_sd`` what noise alone would give, ``scatter_sd`` the conditions'
    own scatter around the bias beyond the noise (moments);
    ``seed_correlation`` the mean correlation of two conditions' differences
    at one seed; ``conditions_excluding_bias`` how many conditions' own 95 %
    intervals leave out the common bias.
    """
    rows = []
    if table.empty or "steady_diff" not in table:
        return pd.DataFrame(columns=BIAS_COLUMNS)
    omegas = sorted(table["omega"].unique())
    for (method, metric), group in table.groupby(["method", "metric"], sort=False):
        scopes = [("all", math.nan, group)]
        if len(omegas) > 1:
            scopes += [("omega", omega, group[group["omega"] == omega]) for omega in omegas]
        for scope, omega, part in scopes:
            if part.empty:
                continue
            found = gsl_stats.common_bias(
                zip(zip(part["omega"], part["theta_deg"]), part["seed"], part["steady_diff"], part["steady_diff_se"])
            )
            excluding = 0
            for _, cond in part.groupby(["omega", "theta_deg"]):
                own = gsl_stats.condition_interval(cond["steady_diff"], cond["steady_diff_se"])
                if math.isfinite(own.half_width) and math.isfinite(found.bias):
                    excluding += abs(own.mean - found.bias) > own.half_width
            resolved = (
                "" if not math.isfinite(found.half_width) else "yes" if abs(found.bias) > found.half_width else "no"
            )
            rows.append(
                {
                    "method": method,
                    "metric": metric,
                    "unit": part["unit"].iloc[0],
                    "scope": scope,
                    "omega": omega,
                    "conditions": found.conditions,
                    "left_out": found.left_out,
                    "seeds": found.seeds,
                    "seeds_common": found.seeds_common,
                    "bias": found.bias,
                    "bias_se": found.se,
                    "bias_se_independent": found.se_independent,
                    "dof": found.dof,
                    "t95": found.t,
                    "bias_ci95": found.half_width,
                    "bias_ci95_low": found.low,
                    "bias_ci95_high": found.high,
                    "bias_resolved": resolved,
                    "spread_sd": found.spread_sd,
                    "noise_sd": found.noise_sd,
                    "scatter_sd": found.scatter_sd,
                    "seed_correlation": found.seed_correlation,
                    "conditions_excluding_bias": excluding,
                }
            )
    return pd.DataFrame(rows, columns=BIAS_COLUMNS)


def bias_summary(bias_table: pd.DataFrame | None, method: str = "gsl", metric: str = "s") -> str:
    """One sentence: the common GSL slip bias over all conditions with its interval, and the scatter."""
    if bias_table is None or bias_table.empty:
        return ""
    rows = bias_table[
        (bias_table["method"] == method) & (bias_table["metric"] == metric) & (bias_table["scope"] == "all")
    ]
    if rows.empty:
        return ""
    r = rows.iloc[0]
    if not math.isfinite(r["bias"]):
        return f"Common {method} {metric} bias: not estimated (no condition has two seeds)."
    if not math.isfinite(r["bias_ci95"]):
        interval = "no interval (the conditions share fewer than two seeds)"
    else:
        interval = (
            f"+- {r['bias_ci95']:.2g} (95 %, t = {r['t95']:.3g} at {int(r['dof'])} dof: "
            f"{int(r['seeds_common'])} seeds shared by all conditions)"
        )
    n = int(r["conditions"])
    if n < 2:  # one condition: its own difference, with nothing to scatter around it
        return f"Common {method} {metric} bias over 1 condition: {r['bias']:+.3g} {interval} (that condition's own)."
    line = (
        f"Common {method} {metric} bias over {n} conditions: {r['bias']:+.3g} {interval}; "
        f"the conditions scatter around it by {tables.format_cell(float(r['scatter_sd']))} (SD beyond the "
        f"noise; their means spread by {tables.format_cell(float(r['spread_sd']))}, noise alone gives "
        f"{tables.format_cell(float(r['noise_sd']))}); {int(r['conditions_excluding_bias'])} of "
        f"{n} conditions' own 95 % intervals leave it out."
    )
    if r["left_out"]:
        line += f" {int(r['left_out'])} condition(s) with one seed left out."
    return line


def markdown_table(
    table: pd.DataFrame,
    study: Study,
    missing: list[str],
    mean_table: pd.DataFrame | None = None,
    steady_table: pd.DataFrame | None = None,
    seeds: list | None = None,
    bias_table: pd.DataFrame | None = None,
    paragraph: str = "",
) -> str:
    lines = [f"# {study.name}: prediction errors", ""]
    if paragraph:  # the verdict first (gslrun.analysis.verdict), then how the numbers below are made
        lines += [paragraph, ""]
    lines += [
        "Each test run is mapped to the target with its method's factors (gsl: Eq. 4,",
        "values and time; baselines: taken as they are) and interpolated onto the",
        "target run's time grid. `rmse_raw` compares the series as simulated;",
        "`rmse_pitch_avg` compares both after a centred moving average over one",
        "grouser pitch, 2 pi / (N omega), which removes the grouser ripple.",
        f"Steady values are means over the last {STEADY_FRACTION:.0%} of the driving time;",
        "`steady_diff_se` is the standard error of their difference from batch means over whole",
        "grouser pitches of both runs. `target_steady` and `predicted_steady` say whether each run",
        "reached steady state: its last two quarter-windows agree within their noise",
        '(docs/explanation/steady-state.md, "What `compare` reports"). `target_sink_end` and',
        "`predicted_sink_end`: when each run began to drive, in target time (the test's mapped",
        "by the GSL); each sink-in ends when its wheel has settled, or at the cap.",
        "",
    ]
    cols = [
        "method",
        "omega",
        "theta_deg",
        "seed",
        "metric",
        "unit",
        "rmse_raw",
        "rmse_pitch_avg",
        "steady_target",
        "steady_predicted",
        "steady_diff",
        "steady_diff_se",
        "target_steady",
        "predicted_steady",
        "target_sink_end",
        "predicted_sink_end",
    ]
    if "seed_rmse_pitch_avg" in table:
        cols += ["seed_rmse_pitch_avg", "seed_steady_std"]
    lines += tables.markdown(table, cols, tables.OMEGA)
    if mean_table is not None and not mean_table.empty:
        lines += [
            "",
            "## Means over seeds",
            "",
            "The mean of the seeds' target series against the mean of their predictions "
            "(on the first target's time grid): the scatter of single runs averages out.",
            "",
        ]
        lines += tables.markdown(
            mean_table,
            [
                "method",
                "omega",
                "theta_deg",
                "seeds",
                "metric",
                "unit",
                "rmse_raw",
                "rmse_pitch_avg",
                "steady_target",
                "steady_predicted",
                "steady_diff",
            ],
            tables.OMEGA,
        )
    if steady_table is not None and not steady_table.empty:
        half = f"steady_diff_{PRECISION_SE:g}se"
        lines += [
            "",
            "## Steady differences",
            "",
            "Per condition: the mean over its seeds of the steady difference (prediction minus target), "
            "its standard error across seeds (one seed: the pair's batch-means SE), the batch-means SE "
            f"of the mean, and {PRECISION_SE:g} times the larger of the two; the 95 % interval "
            "`steady_diff` +- `steady_diff_ci95`, the Student t quantile at `steady_diff_dof` = seeds - 1 "
            "degrees of freedom times the larger SE (with 3 seeds t = 4.30, not 2); next to the mean "
            "pitch-averaged RMSE. `targets_steady` / `predictions_steady`: runs that reached steady "
            "state; `target_t_steady_max`: the latest time a target reached it (empty: one did not). "
            "`target_steady_over_seeds` / `prediction_steady_over_seeds`: the condition's own verdict, "
            "the seeds' mean drift between the last two quarters against its noise over the seeds "
            "(a slow wander of either sign averages out, a transient does not; empty with one seed), "
            "and `target_t_steady_over_seeds`, when the seed-averaged target reached steady state.",
            "",
        ]
        lines += tables.markdown(
            steady_table,
            [
                "method",
                "omega",
                "theta_deg",
                "metric",
                "unit",
                "seeds",
                "rmse_pitch_avg",
                "steady_target",
                "steady_predicted",
                "steady_diff",
                "steady_diff_se",
                "steady_diff_se_within",
                half,
                "steady_diff_dof",
                "steady_diff_ci95",
                "targets_steady",
                "predictions_steady",
                "target_t_steady_max",
                "target_steady_over_seeds",
                "prediction_steady_over_seeds",
                "target_t_steady_over_seeds",
            ],
            tables.OMEGA,
        )
        lines += ["", over_seeds_summary(steady_table)]
    if bias_table is not None and not bias_table.empty:
        lines += [
            "",
            "## The GSL's error: a common bias and the scatter of conditions around it",
            "",
            "The conditions of a seed share its beds (every theta of an omega runs on the same beds), so "
            "their differences move together and are not independent checks. Per method and metric, "
            "over all conditions (`scope` all) and per omega: the common bias (the mean of the condition "
            "means) +- its 95 % interval, with the seed as a shared random effect (its SE from the "
            "covariance of the conditions over their shared seeds; with every condition on the same "
            "seeds, the SE of the seed means), t at `dof` = the seeds all conditions share minus one; "
            "`bias_se_independent` is what the SE would be if the conditions were independent; "
            "`scatter_sd` the SD of the conditions around the bias beyond the noise (`spread_sd` of "
            "their means less `noise_sd`, by moments); `conditions_excluding_bias`: conditions whose own "
            "95 % interval leaves the bias out (gslrun/law/gsl_stats.py).",
            "",
        ]
        lines += tables.markdown(
            bias_table,
            [
                "method",
                "metric",
                "unit",
                "scope",
                "omega",
                "conditions",
                "seeds_common",
                "bias",
                "bias_ci95",
                "dof",
                "bias_resolved",
                "bias_se",
                "bias_se_independent",
                "spread_sd",
                "noise_sd",
                "scatter_sd",
                "seed_correlation",
                "conditions_excluding_bias",
            ],
            {"omega": lambda v: "" if not math.isfinite(v) else tables.omega_in_pi(v)},
        )
        summary = bias_summary(bias_table)
        if summary:
            lines += ["", summary]
    if seeds:
        from ..batch.seeding import status_lines

        policy = study.seed_precision
        reached = sum(c.reached for c in seeds)
        lines += [
            "",
            "## Seeds per condition",
            "",
            f"`seeds: {{precision: {policy.precision:g}, min: {policy.min}, max: {policy.max}}}`: seeds "
            "are added to a condition until the 95 % t half-width of its steady GSL slip difference "
            "(`ci95_half_width`: t at n - 1 dof times the SE, as in the steady differences above) is at "
            f"most the precision, or it has max seeds. {reached} of {len(seeds)} conditions reached it. "
            "Stopping when the seeds happen to agree costs a little coverage: on synthetic studies the "
            "final 95 % interval holds the truth in 93.8-94.4 % of conditions "
            "(scripts/precision_coverage.py, docs/explanation/gsl-statistics.md).",
            "",
        ]
        lines += status_lines(seeds)
    if missing:
        lines += ["", f"Runs without a usable result ({len(missing)}, left out):", *[f"- {m}" for m in missing]]
    return "\n".join(lines) + "\n"
