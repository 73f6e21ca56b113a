"""Figures of a comparison, in the spirit of the paper's Figs. 3 and 4, and of the benchmark."""

from __future__ import annotations

import math
import textwrap
import warnings
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from ..io.workspace import atomic_savefig  # noqa: E402
from ..law.metrics import METRICS, PRECISION_SE, STEADY_FRACTION, difference_over_seeds, interpolate_onto  # noqa: E402

LABELS = {
    "s": "slip ratio s [-]",
    "h": "sinkage h [mm]",
    "P": "power P [W]",
    "V": "velocity V [m/s]",
}
SCALE = {"s": 1.0, "h": 1e3, "P": 1.0, "V": 1.0}  # sinkage plotted in mm
METHOD_TITLES = {
    "gsl": "GSL prediction from the Earth test",
    "reduced_weight": "reduced-weight baseline (M/alpha, Earth g, same omega)",
    "equal_mass": "equal-mass baseline (same M and omega, Earth g)",
}


def method_title(method: str) -> str:
    if method.startswith("gsl_g"):  # study.scaled_wheel_name
        return f"GSL prediction from an Earth test of a wheel scaled by gamma = {method[len('gsl_g') :]}"
    return METHOD_TITLES.get(method, method)


def _omega_label(omega: float) -> str:
    return f"{omega / math.pi:.3g}$\\pi$\u00a0rad/s"  # no break before the unit when a title wraps


#: Colours and markers of the target and of each method, the same in every figure of a report.
TARGET_STYLE = {"color": "black", "marker": "o"}
METHOD_STYLES = {
    "gsl": {"color": "tab:blue", "marker": "s"},
    "reduced_weight": {"color": "tab:orange", "marker": "^"},
    "equal_mass": {"color": "tab:green", "marker": "D"},
}
_MORE_STYLES = [
    {"color": "tab:purple", "marker": "v"},
    {"color": "tab:brown", "marker": "P"},
    {"color": "tab:pink", "marker": "X"},
    {"color": "tab:olive", "marker": "<"},
]
#: The quantities of the summary figures (velocity follows from slip).
SUMMARY_METRICS = ("s", "h", "P")
#: Font sizes of the summary figures, in points: readable when a figure is shown at the report's width.
FONT = {"font.size": 10, "axes.titlesize": 10, "axes.labelsize": 10, "legend.fontsize": 9}


def method_style(method: str, methods) -> dict:
    """The colour and marker of ``method`` (scaled wheels and unknown names take the spare ones in order)."""
    if method in METHOD_STYLES:
        return METHOD_STYLES[method]
    extra = [m for m in methods if m not in METHOD_STYLES]
    return _MORE_STYLES[extra.index(method) % len(_MORE_STYLES)] if method in extra else _MORE_STYLES[0]


def short_method_name(method: str) -> str:
    """A legend's name of a method: "GSL", "reduced weight", "GSL, wheel x 0.5"."""
    if method == "gsl":
        return "GSL"
    if method.startswith("gsl_g"):
        return f"GSL, wheel x {method[len('gsl_g') :]}"
    return method.replace("_", " ")


def write_figures(
    study, table: pd.DataFrame, series, folder: Path, steady_table: pd.DataFrame | None = None
) -> list[Path]:
    """The report's figures: the summaries over all methods, then time series per method and omega, and RMSE bars.

    ``series`` holds (case, method, target, prediction) per pair, every seed;
    ``steady_table`` (``steady_differences.csv``) adds the figure of RMSE and
    steady differences of every method on shared axes.
    """
    paths: list[Path] = []
    methods = list(dict.fromkeys(m.name for _, m, _, _ in series))
    if not table.empty and "steady_target" in table:
        paths.append(steady_vs_slope_figure(study.name, study.target_gravity, table, methods, folder))
        if steady_table is not None and not steady_table.empty:
            paths.append(method_errors_figure(study.name, table, steady_table, methods, folder))
    for method in sorted(methods, key=lambda m: m != "gsl"):  # the GSL first, then as the study lists them
        by_condition: dict[tuple[float, float], tuple[list, list]] = {}
        for case, m, target, prediction in sorted(series, key=lambda item: item[0].seed):
            if m.name == method:
                runs = by_condition.setdefault((case.condition.omega, case.condition.theta_deg), ([], []))
                runs[0].append(target)
                runs[1].append(prediction)
        for omega in sorted({omega for omega, _ in by_condition}):
            items = [(theta, t, p) for (o, theta), (t, p) in by_condition.items() if o == omega]
            paths.append(_timeseries_figure(study.name, study.target_gravity, method, omega, items, folder))
        paths.append(_rmse_figure(study.name, method, table[table["method"] == method], folder))
    return paths


def single_run_figures(
    name: str,
    target_gravity: float,
    method: str,
    omega: float,
    theta_deg: float,
    target: pd.DataFrame | None,
    prediction: pd.DataFrame,
    table: pd.DataFrame,
    folder: Path,
) -> list[Path]:
    """The figures of :func:`write_figures` for one prediction (``gslrun predict``).

    ``target`` is the direct run to compare with, or None: then the time
    series shows the prediction alone and there is no RMSE figure.
    """
    targets = [target] if target is not None else []
    items = [(theta_deg, targets, [prediction])]
    paths = [_timeseries_figure(name, target_gravity, method, omega, items, folder, say_seeds=False)]
    if target is not None:
        paths.append(_rmse_figure(name, method, table, folder))
    return paths


def _over_seeds(runs: list[pd.DataFrame], grid: np.ndarray, metric: str) -> tuple[np.ndarray, np.ndarray | None]:
    """The mean of ``metric`` over the runs on ``grid``, and its standard deviation over them (None with one run)."""
    values = np.array([interpolate_onto(run, grid, (metric,))[metric].to_numpy(float) for run in runs])
    # where no run has a value (one drive is shorter), the mean is NaN and so drawn as a gap;
    # numpy says so with a RuntimeWarning, which is not the user's to read
    with np.errstate(all="ignore"), warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        mean = np.nanmean(values, axis=0) if len(runs) > 1 else values[0]
        sd = np.nanstd(values, axis=0, ddof=1) if len(runs) > 1 else None
    return mean, sd


def _timeseries_figure(name, target_gravity, method, omega, items, folder: Path, say_seeds: bool = True) -> Path:
    """Panels of METRICS (rows) per slope (columns); items are (theta_deg, targets, predictions) over seeds.

    With several seeds each line is their mean and the band its mean +- one
    standard deviation over the seeds; the steady window (the last
    STEADY_FRACTION of the drive, whose means the report compares) is shaded.
    """
    items = sorted(items, key=lambda x: x[0])
    ncols = len(items)
    seeds = max(max(len(t), len(p)) for _, t, p in items)
    width = max(5.5, min(12.0, 2.3 * ncols + 1.4))
    with plt.rc_context(FONT):
        fig, axes = plt.subplots(
            len(METRICS),
            ncols,
            figsize=(width, 1.9 * len(METRICS) + 1.4),
            sharex="col",
            squeeze=False,
            layout="constrained",
        )
        target_label = f"target (direct run, g = {target_gravity:.3g} m/s$^2$)"
        prediction_label = f"{short_method_name(method)} prediction"
        if seeds > 1:
            target_label += ", mean $\\pm$ 1 SD over seeds"
            prediction_label += ", mean $\\pm$ 1 SD over seeds"
        colour = method_style(method, [method])["color"]
        legend: dict[str, object] = {}  # label -> handle: a band and its line make one entry
        for j, (theta_deg, targets, predictions) in enumerate(items):
            runs = targets or predictions
            grid = runs[0]["t"].to_numpy(float)
            t_end = float(grid[-1]) if len(grid) else 0.0
            n = max(len(targets), len(predictions))
            for i, metric in enumerate(METRICS):
                ax = axes[i][j]
                window = ax.axvspan(t_end * (1 - STEADY_FRACTION), t_end, color="0.88", lw=0)
                legend.setdefault(f"steady window (last {STEADY_FRACTION * 100:g} % of the drive)", window)
                for side, color, style, label in (
                    (targets, "tab:red", "-", target_label),
                    (predictions, colour, "--", prediction_label),
                ):
                    present = [run for run in side if metric in run]
                    if not present:
                        continue
                    mean, sd = _over_seeds(present, grid, metric)
                    (line,) = ax.plot(grid, mean * SCALE[metric], color=color, lw=1.2, ls=style)
                    handle: object = line
                    if sd is not None:
                        low, high = (mean - sd) * SCALE[metric], (mean + sd) * SCALE[metric]
                        handle = (ax.fill_between(grid, low, high, color=color, alpha=0.2, lw=0), line)
                    legend.setdefault(label, handle)
                if not any(metric in run for run in predictions):
                    ax.text(0.5, 0.5, "not measured", transform=ax.transAxes, ha="center", va="center", color="grey")
                if i == 0:
                    seeds_note = f", {n} seeds" if seeds > 1 else ""
                    ax.set_title(f"$\\theta$ = {theta_deg:+g}$^\\circ${seeds_note}")
                if j == 0:
                    ax.set_ylabel(LABELS[metric])
                if i == len(METRICS) - 1:
                    ax.set_xlabel("time from drive start [s]")
                ax.grid(alpha=0.3)
        title = f"{name}: {method_title(method)}, $\\omega$ = {_omega_label(omega)}"
        fig.suptitle(_wrapped(f"{title} (one seed)" if seeds == 1 and say_seeds else title, width))
        fig.legend(
            list(legend.values()),
            list(legend),
            loc="outside lower center",
            ncol=legend_columns(list(legend), width),
            frameon=False,
        )
        path = folder / f"timeseries_{method}_omega{omega / math.pi:.3g}pi.png"
        atomic_savefig(fig, path, dpi=110)
        plt.close(fig)
    return path


def _wrapped(title: str, width_in: float) -> str:
    """A figure title broken into lines that fit ``width_in`` (about 0.55 em a character at 12 pt)."""
    return textwrap.fill(title, max(30, int(width_in * 72 / (0.55 * 12))))


def legend_columns(labels: list[str], width_in: float, fontsize: float = FONT["legend.fontsize"]) -> int:
    """The most columns a figure-wide legend of ``labels`` takes without running past the figure's width.

    An entry is about 0.55 em a character (mathtext counted as its source,
    which overestimates) plus its handle and padding, 0.8 in.
    """
    if not labels:
        return 1
    entry = max(0.55 * fontsize / 72 * len(label) for label in labels) + 0.8
    return max(1, min(len(labels), int(0.97 * width_in // entry)))


def _unique_legend(axes) -> tuple[list, list]:
    """The legend entries of all panels, each label once, in the order first met."""
    seen: dict[str, object] = {}
    for ax in np.ravel(axes):
        for handle, label in zip(*ax.get_legend_handles_labels()):
            seen.setdefault(label, handle)
    return list(seen.values()), list(seen)


def steady_levels(table: pd.DataFrame, metrics=SUMMARY_METRICS) -> pd.DataFrame:
    """Per condition and metric: the target's steady mean over its seeds and each method's prediction, with 2 SE.

    ``table`` is the per-seed table of ``errors.csv``. Rows with ``who`` =
    "target" (each target run once, whichever methods it was compared with)
    or a method's name; ``mean`` over the seeds, ``half_width``
    (:func:`gslrun.law.metrics.difference_over_seeds`: 2 times the larger of the
    SE across seeds and the batch-means SE of the mean) and ``seeds``.
    """
    rows = []
    sel = table[table["metric"].isin(metrics)]
    targets = sel.drop_duplicates(["omega", "theta_deg", "seed", "metric"])
    for who, frame, value, se in (
        ("target", targets, "steady_target", "steady_target_se"),
        *((m, sel[sel["method"] == m], "steady_predicted", "steady_predicted_se") for m in sel["method"].unique()),
    ):
        for (omega, theta, metric), group in frame.groupby(["omega", "theta_deg", "metric"], sort=True):
            stats = difference_over_seeds(group[value], group[se])
            rows.append(
                {
                    "who": who,
                    "omega": omega,
                    "theta_deg": theta,
                    "metric": metric,
                    "mean": stats["mean"],
                    "half_width": stats["half_width"],
                    "seeds": stats["n"],
                }
            )
    return pd.DataFrame(rows, columns=["who", "omega", "theta_deg", "metric", "mean", "half_width", "seeds"])


def _offsets(n: int, step: float) -> list[float]:
    return [(k - (n - 1) / 2) * step for k in range(n)]


def steady_vs_slope_figure(name, target_gravity, table: pd.DataFrame, methods, folder: Path) -> Path:
    """Steady slip, sinkage and power against slope, one column per omega: the target and every method, 2 SE bars."""
    levels = steady_levels(table)
    omegas = sorted(levels["omega"].unique())
    thetas = sorted(levels["theta_deg"].unique())
    whos = ["target", *methods]
    spacing = min(np.diff(thetas)) if len(thetas) > 1 else 1.0
    shift = dict(zip(whos, _offsets(len(whos), 0.45 * spacing / max(1, len(whos)))))
    width = max(6.0, min(12.0, 4.4 * len(omegas) + 1.2))
    with plt.rc_context(FONT):
        fig, axes = plt.subplots(
            len(SUMMARY_METRICS),
            len(omegas),
            figsize=(width, 2.6 * len(SUMMARY_METRICS) + 1.2),
            sharex=True,
            sharey="row",
            squeeze=False,
            layout="constrained",
        )
        for j, omega in enumerate(omegas):
            for i, metric in enumerate(SUMMARY_METRICS):
                ax = axes[i][j]
                for who in whos:
                    rows = levels[(levels["who"] == who) & (levels["omega"] == omega) & (levels["metric"] == metric)]
                    if rows.empty:
                        continue
                    style = TARGET_STYLE if who == "target" else method_style(who, methods)
                    label = (
                        f"target (direct run, g = {target_gravity:.3g} m/s$^2$)"
                        if who == "target"
                        else f"{short_method_name(who)} prediction"
                    )
                    ax.errorbar(
                        rows["theta_deg"] + shift[who],
                        rows["mean"] * SCALE[metric],
                        yerr=rows["half_width"].fillna(0) * SCALE[metric],
                        color=style["color"],
                        marker=style["marker"],
                        ms=5,
                        lw=0.8,
                        ls="-" if who == "target" else ":",
                        capsize=2.5,
                        label=label,
                    )
                if i == 0:
                    ax.set_title(f"$\\omega$ = {_omega_label(omega)}")
                if j == 0:
                    ax.set_ylabel("steady " + LABELS[metric])
                if i == len(SUMMARY_METRICS) - 1:
                    ax.set_xlabel("slope $\\theta$ [deg] (> 0 climbs)")
                    ax.set_xticks(thetas, [f"{t:+g}" for t in thetas])
                ax.grid(alpha=0.3)
        handles, labels = _unique_legend(axes)
        ncol = legend_columns(labels, width)
        bars = (
            "mean over seeds $\\pm$ 2 SE" if levels["seeds"].max() > 1 else "one seed, $\\pm$ 2 SE of its steady mean"
        )
        title = f"{name}: steady values against slope, the target and each prediction ({bars})"
        fig.suptitle(_wrapped(title, width))
        fig.legend(handles, labels, loc="outside lower center", ncol=ncol, frameon=False)
        path = folder / "steady_vs_slope.png"
        atomic_savefig(fig, path, dpi=120)
        plt.close(fig)
    return path


def method_errors_figure(name, table: pd.DataFrame, steady_table: pd.DataFrame, methods, folder: Path) -> Path:
    """Every method's pitch-averaged RMSE and steady difference per condition, next to the seed-to-seed scatter.

    Rows: slip, sinkage, power. Left: the RMSE (mean over seeds) as bars,
    with the targets' own RMSE between two seeds as a black bar over each
    condition. Right: the steady difference (prediction minus target, mean
    over seeds) with its 2 SE bar, over a grey band of +- the standard
    deviation of the target's steady value over its seeds.
    """
    conditions = sorted({(o, t) for o, t in zip(steady_table["omega"], steady_table["theta_deg"])})
    x = {c: k for k, c in enumerate(conditions)}
    per_condition = table.drop_duplicates(["omega", "theta_deg", "metric"]).set_index(["omega", "theta_deg", "metric"])
    half_col = f"steady_diff_{PRECISION_SE:g}se"
    bar = 0.8 / max(1, len(methods))
    offsets = dict(zip(methods, _offsets(len(methods), bar)))
    width = max(8.0, min(12.0, 0.55 * len(conditions) * max(1, len(methods)) ** 0.5 * 2 + 2.0))
    with plt.rc_context(FONT):
        fig, axes = plt.subplots(
            len(SUMMARY_METRICS),
            2,
            figsize=(width, 2.5 * len(SUMMARY_METRICS) + 1.6),
            sharex=True,
            squeeze=False,
            layout="constrained",
        )
        for i, metric in enumerate(SUMMARY_METRICS):
            rmse_ax, diff_ax = axes[i]
            scale = SCALE[metric]
            for k, c in enumerate(conditions):
                key = (*c, metric)
                if key not in per_condition.index:
                    continue
                ref = per_condition.loc[key]
                seed_rmse = float(ref.get("seed_rmse_pitch_avg", math.nan))
                seed_sd = float(ref.get("seed_steady_std", math.nan))
                if math.isfinite(seed_rmse):
                    rmse_ax.hlines(
                        seed_rmse * scale,
                        k - 0.45,
                        k + 0.45,
                        color="black",
                        lw=2,
                        label="two seeds of the target (seed-to-seed RMSE)",
                        zorder=3,
                    )
                if math.isfinite(seed_sd):
                    diff_ax.fill_between(
                        [k - 0.45, k + 0.45],
                        -seed_sd * scale,
                        seed_sd * scale,
                        color="0.8",
                        lw=0,
                        label="$\\pm$ SD of the target's steady value over seeds",
                        zorder=0,
                    )
            for method in methods:
                rows = steady_table[(steady_table["method"] == method) & (steady_table["metric"] == metric)]
                if rows.empty:
                    continue
                style = method_style(method, methods)
                pos = np.array([x[(o, t)] for o, t in zip(rows["omega"], rows["theta_deg"])], float)
                rmse_ax.bar(
                    pos + offsets[method],
                    rows["rmse_pitch_avg"] * scale,
                    bar,
                    color=style["color"],
                    label=short_method_name(method),
                    zorder=2,
                )
                diff_ax.errorbar(
                    pos + offsets[method],
                    rows["steady_diff"] * scale,
                    yerr=rows[half_col].fillna(0) * scale,
                    color=style["color"],
                    marker=style["marker"],
                    ms=5,
                    ls="none",
                    capsize=2.5,
                    zorder=2,
                )
            diff_ax.axhline(0, color="black", lw=0.8)
            unit = LABELS[metric].split("[")[-1].rstrip("]")
            quantity = LABELS[metric].split(" [")[0]
            rmse_ax.set_ylabel(f"RMSE of {quantity}\n[{unit}]")
            diff_ax.set_ylabel(f"steady {quantity},\nprediction - target [{unit}]")
            for ax in (rmse_ax, diff_ax):
                ax.grid(alpha=0.3, axis="y")
                ax.set_xlim(-0.6, len(conditions) - 0.4)
        axes[0][0].set_title("pitch-averaged RMSE")
        axes[0][1].set_title("steady difference $\\pm$ 2 SE")
        for ax in axes[-1]:
            ax.set_xticks(range(len(conditions)), [f"{t:+g}" for _, t in conditions])
            ax.set_xlabel("slope $\\theta$ [deg], grouped by $\\omega$", labelpad=16)
            _omega_groups(ax, conditions)
        for ax in np.ravel(axes):
            for k in range(1, len(conditions)):
                if conditions[k][0] != conditions[k - 1][0]:
                    ax.axvline(k - 0.5, color="0.5", lw=0.8)
        handles, labels = _unique_legend(axes)
        ncol = legend_columns(labels, width)
        several = int(steady_table["seeds"].max()) > 1
        reference = (
            "means over seeds, against the seed-to-seed scatter" if several else "one seed: no seed-to-seed scatter"
        )
        fig.suptitle(_wrapped(f"{name}: every method's error per condition ({reference})", width))
        fig.legend(handles, labels, loc="outside lower center", ncol=ncol, frameon=False)
        path = folder / "errors_by_method.png"
        atomic_savefig(fig, path, dpi=120)
        plt.close(fig)
    return path


def _omega_groups(ax, conditions) -> None:
    """Each omega's name under its slopes' ticks."""
    groups: dict[float, list[int]] = {}
    for k, (omega, _) in enumerate(conditions):
        groups.setdefault(omega, []).append(k)
    for omega, ks in groups.items():
        ax.annotate(
            f"$\\omega$ = {_omega_label(omega)}",
            xy=((min(ks) + max(ks)) / 2, 0),
            xycoords=("data", "axes fraction"),
            xytext=(0, -17),
            textcoords="offset points",
            ha="center",
            va="top",
        )


def _rmse_figure(name, method, rows: pd.DataFrame, folder: Path) -> Path:
    fig, axes = plt.subplots(1, len(METRICS), figsize=(4 * len(METRICS), 3.4), squeeze=False)
    omegas = sorted(rows["omega"].unique())
    thetas = sorted(rows["theta_deg"].unique())
    width = 0.8 / max(1, len(omegas))
    x = np.arange(len(thetas))
    for k, metric in enumerate(METRICS):
        ax = axes[0][k]
        sel = rows[rows["metric"] == metric]
        for n, omega in enumerate(omegas):
            per = sel[sel["omega"] == omega].groupby("theta_deg")
            avg = per["rmse_pitch_avg"].mean().reindex(thetas) * SCALE[metric]
            raw = per["rmse_raw"].mean().reindex(thetas) * SCALE[metric]
            pos = x + (n - (len(omegas) - 1) / 2) * width
            ax.bar(pos, raw, width, color=f"C{n}", alpha=0.3, label=f"raw, $\\omega$={_omega_label(omega)}")
            ax.bar(pos, avg, width * 0.6, color=f"C{n}", label=f"pitch-averaged, $\\omega$={_omega_label(omega)}")
        ax.set_xticks(x, [f"{t:+g}" for t in thetas])
        ax.set_xlabel("slope $\\theta$ [deg]")
        ax.set_ylabel("RMSE of " + LABELS[metric])
        ax.grid(alpha=0.3, axis="y")
    axes[0][0].legend(fontsize=7)
    fig.suptitle(f"{name}: RMSE of the {method_title(method)}")
    fig.tight_layout()
    path = folder / f"rmse_{method}.png"
    atomic_savefig(fig, path, dpi=110)
    plt.close(fig)
    return path


def pareto_figure(rows: list[dict], path: Path, title: str) -> Path:
    """The benchmark's runtime against error, each condition's points and the Pareto front."""
    df = pd.DataFrame(rows)
    df = df[(df["status"] == "ok") & np.isfinite(df["error"].astype(float))]
    fig, ax = plt.subplots(figsize=(7, 4.8))
    front = df[df["pareto"]].sort_values("cpu_s")
    for cond, sub in df.groupby("condition"):
        ax.scatter(sub["cpu_s"], 100 * sub["error"], label=f"{cond} condition", s=28)
    for _, r in df.iterrows():
        ax.annotate(
            r["variant"].split(" ", 1)[-1],
            (r["cpu_s"], 100 * r["error"]),
            fontsize=6,
            xytext=(3, 2),
            textcoords="offset points",
        )
    ax.step(front["cpu_s"], 100 * front["error"], where="post", color="black", lw=1, label="Pareto front")
    ax.set_xscale("log")
    ax.set_xlabel("solver CPU time of the wheel run [s] (log)")
    ax.set_ylabel("error vs reference [%]\n(max of |ds|/0.3, |dh|/h, |dP|/P)")
    ax.set_title(title)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    atomic_savefig(fig, path, dpi=120)
    plt.close(fig)
    return path
