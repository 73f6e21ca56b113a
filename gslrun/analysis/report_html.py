"""The report as one HTML page, ``report/index.html``: the verdict, the tables and the figures.

The page needs no server and nothing from the network: its style is inline
and its images are the report's own PNG files, named relative to the page, so
the folder opens (and moves, or zips) as it is. Numbers are the same as the
CSV files' (sinkage shown in mm); the CSVs and ``errors.md`` stay the full
record, linked from the page.
"""

from __future__ import annotations

import html
import math
import re
from collections.abc import Callable, Sequence
from pathlib import Path

import pandas as pd

from ..io import tables
from ..io.workspace import atomic_write_text
from ..law.metrics import PRECISION_SE
from ..store import provenance
from . import verdict

__all__ = ["PAGE", "figure_caption", "page", "write"]

#: The page's file name in the report folder.
PAGE = "index.html"

STYLE = """
body { font-family: system-ui, sans-serif; max-width: 1150px; margin: 1.5em auto; padding: 0 1em; color: #222; }
h1 { font-size: 1.5em; } h2 { font-size: 1.2em; margin-top: 1.8em; border-bottom: 1px solid #ccc; }
p.verdict { background: #f3f6fa; border-left: 4px solid #1f77b4; padding: 0.8em 1em; line-height: 1.45; }
table { border-collapse: collapse; font-size: 0.85em; margin: 0.6em 0; }
th, td { border: 1px solid #ccc; padding: 0.2em 0.5em; text-align: right; }
th { background: #f0f0f0; } td.text, th.text { text-align: left; }
figure { margin: 1.2em 0; } figure img { max-width: 100%; height: auto; border: 1px solid #ddd; }
figcaption { font-size: 0.9em; color: #444; margin-top: 0.3em; }
.note { font-size: 0.9em; color: #555; }
"""

#: Files of the report the page links to, with what each holds, when they exist.
RECORDS = [
    ("errors.md", "the full report in Markdown: every table, the per-seed errors"),
    ("errors.csv", "per method, condition, seed and metric: RMSE, steady values and their SEs"),
    ("steady_differences.csv", "per method, condition and metric: the steady difference over the seeds"),
    ("errors_seed_mean.csv", "the seeds' mean target series against the mean of their predictions"),
    ("gsl_bias.csv", "the error common to the conditions and their scatter around it"),
    ("seeds.csv", "seeds per condition, for a study with a precision"),
]


def figure_caption(path: Path) -> str:
    """What a report figure shows, from its file name (:mod:`gslrun.analysis.plots`)."""
    name = Path(path).stem
    if name == "steady_vs_slope":
        return (
            "Steady slip, sinkage and power against slope, one column per omega: the target's mean over its "
            f"seeds and each method's prediction, with bars of {PRECISION_SE:g} SE (the larger of the SE "
            "across seeds and the batch-means SE of the mean)."
        )
    if name == "errors_by_method":
        return (
            "Every method per condition. Left: the pitch-averaged RMSE (mean over seeds); the black bar is "
            "the RMSE between two seeds of the target, what a perfect prediction scores. Right: the steady "
            f"difference, prediction minus target, with {PRECISION_SE:g} SE bars; the grey band is +- the "
            "standard deviation of the target's steady value over its seeds."
        )
    if name.startswith("timeseries_"):
        method, _, omega = name[len("timeseries_") :].rpartition("_omega")
        return (
            f"Time series of the {verdict.method_name(method)} prediction and the target at omega = "
            f"{omega.replace('pi', ' pi')} rad/s: lines are means over the seeds, bands +- one standard "
            "deviation over them; the shaded steady window is where the steady values are taken."
        )
    if name.startswith("rmse_"):
        method = name[len("rmse_") :]
        return f"RMSE of the {verdict.method_name(method)} prediction per slope, raw and pitch-averaged."
    return name


def _cell(value, formatter: Callable[[object], str] | None = None) -> str:
    text = formatter(value) if formatter else tables.format_cell(value)
    return html.escape(text if text != "nan" else "")


def _table(df: pd.DataFrame, columns: Sequence[tuple[str, str]], formatters: dict | None = None) -> str:
    """An HTML table of ``columns`` (column, heading) of ``df``; text columns left-aligned."""
    formatters = formatters or {}
    text_columns = {c for c, _ in columns if not pd.api.types.is_numeric_dtype(df[c])} if not df.empty else set()
    head = "".join(
        f'<th class="{"text" if c in text_columns else ""}">{html.escape(title)}</th>' for c, title in columns
    )
    rows = []
    for _, row in df.iterrows():
        cells = "".join(
            f'<td class="{"text" if c in text_columns else ""}">{_cell(row[c], formatters.get(c))}</td>'
            for c, _ in columns
        )
        rows.append(f"<tr>{cells}</tr>")
    return f"<table><thead><tr>{head}</tr></thead><tbody>{''.join(rows)}</tbody></table>"


def _in_display_units(df: pd.DataFrame, columns: Sequence[str]) -> pd.DataFrame:
    """Sinkage rows in mm (the figures' unit), the rest as they are."""
    out = df.copy()
    if "metric" not in out or out.empty:
        return out
    sinkage = out["metric"] == "h"
    for column in columns:
        if column in out:
            out[column] = out[column].astype(float)
            out.loc[sinkage, column] = out.loc[sinkage, column] * 1e3
    if "unit" in out:
        out.loc[sinkage, "unit"] = "mm"
    return out


def _omega(value) -> str:
    try:
        return "" if not math.isfinite(float(value)) else tables.omega_in_pi(float(value))
    except (TypeError, ValueError):
        return ""


def _scores_section(found: pd.DataFrame) -> str:
    if found.empty:
        return ""
    shown = _in_display_units(found, ["mean_steady_diff", "mean_rmse_pitch_avg", "seed_rmse_pitch_avg"])
    reference = verdict.reference_method(list(dict.fromkeys(found["method"])))
    shown.loc[shown["method"] == reference, "rmse_ratio"] = math.nan  # the reference against itself
    shown = shown.assign(
        quantity=shown["metric"].map(verdict.QUANTITY),
        name=shown["method"].map(verdict.method_name),
        within=[f"{a} of {n}" for a, n in zip(shown["within_2se"], shown["conditions"])],
        within_t=[f"{a} of {n}" if n else "" for a, n in zip(shown["within_ci95"], shown["judged_ci95"])],
    )
    return "\n".join(
        [
            "<h2>At a glance</h2>",
            '<p class="note">Per method and quantity: the conditions whose steady difference (prediction minus '
            f"target, mean over seeds) lies within {PRECISION_SE:g} SE of zero, and within its 95 % t interval "
            "(conditions with two or more seeds); the mean over conditions of the pitch-averaged RMSE, its "
            "ratio to the reference method's, and the RMSE between two seeds of one target.</p>",
            _table(
                shown,
                [
                    ("name", "method"),
                    ("quantity", "quantity"),
                    ("unit", "unit"),
                    ("within", f"within {PRECISION_SE:g} SE"),
                    ("within_t", "within 95 % t"),
                    ("mean_steady_diff", "mean difference"),
                    ("mean_rmse_pitch_avg", "mean RMSE"),
                    ("rmse_ratio", f"RMSE / {verdict.method_name(reference or '')}'s"),
                    ("seed_rmse_pitch_avg", "seed-to-seed RMSE"),
                ],
            ),
        ]
    )


def _steady_section(steady_table: pd.DataFrame | None) -> str:
    if steady_table is None or steady_table.empty:
        return ""
    half = f"steady_diff_{PRECISION_SE:g}se"
    rows = steady_table[steady_table["metric"].isin(verdict.METRICS)]
    methods = list(dict.fromkeys(rows["method"]))
    order = rows.assign(
        _metric=rows["metric"].map(verdict.METRICS.index), _method=rows["method"].map(methods.index)
    )  # slip first, then sinkage and power; within each, condition by condition
    rows = order.sort_values(["_metric", "omega", "theta_deg", "_method"], kind="stable")
    numbers = ["steady_target", "steady_predicted", "steady_diff", half, "steady_diff_ci95", "rmse_pitch_avg"]
    shown = _in_display_units(rows, numbers)
    columns = [
        ("method", "method"),
        ("omega", "omega [rad/s]"),
        ("theta_deg", "theta [deg]"),
        ("metric", "metric"),
        ("unit", "unit"),
        ("seeds", "seeds"),
        ("steady_target", "target"),
        ("steady_predicted", "predicted"),
        ("steady_diff", "difference"),
        (half, f"{PRECISION_SE:g} SE"),
        ("steady_diff_ci95", "95 % t +-"),
        ("rmse_pitch_avg", "RMSE"),
    ]
    columns += [
        (c, title)
        for c, title in (
            ("target_steady_over_seeds", "target steady"),
            ("prediction_steady_over_seeds", "prediction steady"),
        )
        if c in shown
    ]
    return "\n".join(
        [
            "<h2>Steady differences per condition</h2>",
            '<p class="note">Steady values are means over the last half of the drive; the difference is the '
            "prediction minus the target, averaged over the seeds; slip first, then sinkage and power "
            "(steady_differences.csv has every column, velocity too).</p>",
            _table(shown, columns, {"omega": _omega}),
        ]
    )


def _bias_section(bias_table: pd.DataFrame | None) -> str:
    if bias_table is None or bias_table.empty:
        return ""
    rows = bias_table[bias_table["metric"].isin(verdict.METRICS)]
    shown = _in_display_units(rows, ["bias", "bias_ci95", "scatter_sd", "spread_sd", "noise_sd"])
    return "\n".join(
        [
            "<h2>The error common to the conditions</h2>",
            '<p class="note">The mean of the conditions\' steady differences with its 95 % interval, the seed '
            "treated as a bed effect shared by the conditions, and the conditions' scatter around it beyond "
            "the noise (gsl_bias.csv, docs/explanation/gsl-statistics.md).</p>",
            _table(
                shown,
                [
                    ("method", "method"),
                    ("metric", "metric"),
                    ("unit", "unit"),
                    ("scope", "scope"),
                    ("omega", "omega [rad/s]"),
                    ("conditions", "conditions"),
                    ("bias", "bias"),
                    ("bias_ci95", "95 % +-"),
                    ("bias_resolved", "resolved"),
                    ("scatter_sd", "scatter SD"),
                    ("conditions_excluding_bias", "conditions leaving it out"),
                ],
                {"omega": _omega},
            ),
        ]
    )


def _code_spans(markdown: str) -> str:
    """Plain text with Markdown `code` spans, as HTML."""
    return re.sub(r"`([^`]*)`", r"<code>\1</code>", html.escape(markdown))


def _cautions_section(cautions: Sequence[str]) -> str:
    """The study's input warnings (a soil off its calibrated grain, a slope beyond repose), under the verdict."""
    if not cautions:
        return ""
    items = "".join(f"<li>{html.escape(c)}</li>" for c in cautions)
    return f'<h2 id="inputs">Read with the study\'s inputs ({len(cautions)} warning(s))</h2><ul>{items}</ul>'


def _unsettled_section(labels: Sequence[str]) -> str:
    """The runs whose sink-in reached its cap: their drive began from a wheel still moving."""
    if not labels:
        return ""
    items = "".join(f"<li>{html.escape(label)}</li>" for label in labels)
    return (
        f'<h2 id="unsettled">Runs that began driving before the wheel settled ({len(labels)})</h2>'
        f"<p>{_code_spans(verdict.UNSETTLED_WHY)}</p><ul>{items}</ul>"
    )


def _provenance_section(prov: dict | None) -> str:
    """Who made the page, with which builds, by which command (the page's copy of provenance.json)."""
    if not prov:
        return ""
    rows = [
        ("gslrun", prov.get("gslrun")),
        ("LIGGGHTS", provenance.describe(prov.get("liggghts"))),
        ("host", prov.get("host")),
        ("time", prov.get("time")),
        ("folder", prov.get("cwd")),
        ("command", prov.get("command")),
    ]
    cells = "".join(f"<tr><th>{html.escape(k)}</th><td>{html.escape(str(v))}</td></tr>" for k, v in rows)
    builds = prov.get("runs_by_build") or {}
    listed = "".join(f"<li>{count} run(s): {html.escape(str(build))}</li>" for build, count in builds.items())
    runs = f"<p>The runs it reads, by the LIGGGHTS build that made them:</p><ul>{listed}</ul>" if listed else ""
    return f'<h2 id="provenance">Provenance</h2><table>{cells}</table>{runs}'


def page(
    name: str,
    paragraph: str,
    figures: Sequence[Path],
    steady_table: pd.DataFrame | None = None,
    table: pd.DataFrame | None = None,
    bias_table: pd.DataFrame | None = None,
    missing: Sequence[str] = (),
    records: Sequence[str] = (),
    unsettled: Sequence[str] = (),
    made: dict | None = None,
    cautions: Sequence[str] = (),
) -> str:
    """The page's HTML. ``figures`` are image files in the page's folder; ``records``: files there to link;
    ``unsettled``: labels of runs that began driving before the wheel settled;
    ``made``: who made the page (provenance.json's record); ``cautions``: the study's input warnings."""
    parts = [
        "<!DOCTYPE html>",
        '<html lang="en">',
        "<head>",
        '<meta charset="utf-8">',
        f"<title>{html.escape(name)}: prediction report</title>",
        f"<style>{STYLE}</style>",
        "</head>",
        "<body>",
        f"<h1>{html.escape(name)}: does the scaling law predict the target?</h1>",
        f'<p class="verdict" id="verdict">{html.escape(paragraph or "No verdict: no steady differences yet.")}</p>',
        _cautions_section(cautions),
        _scores_section(verdict.scores(steady_table, table) if steady_table is not None else pd.DataFrame()),
    ]
    if figures:
        parts.append("<h2>Figures</h2>")
    for path in figures:
        path = Path(path)
        caption = figure_caption(path)
        parts.append(
            f'<figure><img src="{html.escape(path.name)}" alt="{html.escape(caption)}">'
            f"<figcaption>{html.escape(caption)}</figcaption></figure>"
        )
    parts += [_steady_section(steady_table), _bias_section(bias_table)]
    if missing:
        items = "".join(f"<li>{html.escape(m)}</li>" for m in missing)
        parts.append(f"<h2>Runs without a usable result ({len(missing)}, left out)</h2><ul>{items}</ul>")
    parts += [_unsettled_section(unsettled), _provenance_section(made)]
    links = [(f, what) for f, what in RECORDS if f in records]
    if links:
        items = "".join(f'<li><a href="{html.escape(f)}">{html.escape(f)}</a>: {html.escape(w)}</li>' for f, w in links)
        parts.append(f"<h2>Files</h2><ul>{items}</ul>")
    parts += ["</body>", "</html>"]
    return "\n".join(p for p in parts if p) + "\n"


def write(
    folder: Path,
    name: str,
    paragraph: str,
    figures: Sequence[Path],
    steady_table: pd.DataFrame | None = None,
    table: pd.DataFrame | None = None,
    bias_table: pd.DataFrame | None = None,
    missing: Sequence[str] = (),
    unsettled: Sequence[str] = (),
    made: dict | None = None,
    cautions: Sequence[str] = (),
) -> Path:
    """Write ``folder/index.html`` atomically; the figures must be in ``folder`` (the page names them relative)."""
    folder = Path(folder)
    outside = [str(f) for f in figures if Path(f).resolve().parent != folder.resolve()]
    if outside:
        raise ValueError(f"figures outside the report folder {folder}: {', '.join(outside)}")
    records = [f for f, _ in RECORDS if (folder / f).is_file()]
    path = folder / PAGE
    atomic_write_text(
        path,
        page(name, paragraph, figures, steady_table, table, bias_table, missing, records, unsettled, made, cautions),
    )
    return path
